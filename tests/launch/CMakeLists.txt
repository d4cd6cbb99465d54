# The launch library with real child processes: /bin/sh scripts that exit, hang or die
# by a signal, and the built `vivfarm` program.
vivfarm_add_tests("" vivfarm_launch)
