# Solver tests: every *_test.cpp here is one GoogleTest program.
vivfarm_add_tests("" vivfarm_solver)
