# Farm tests: the coordinator and the worker as libraries over real sockets, and as
# `vivfarm coordinator` and `vivfarm worker` processes (killed, fed bad frames). The
# program's other commands are tried in tests/cli/.
vivfarm_add_tests("" vivfarm_coordinator vivfarm_worker vivfarm_proto vivfarm_storage
  vivfarm_results vivfarm_study)
