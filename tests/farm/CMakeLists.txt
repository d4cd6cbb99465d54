# Farm tests: the coordinator and the worker as libraries over real sockets, and the
# built `vivfarm` program as real processes.
vivfarm_add_tests("" vivfarm_coordinator vivfarm_worker vivfarm_proto vivfarm_storage
  vivfarm_results vivfarm_study)
