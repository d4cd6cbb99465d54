# Study tests: every *_test.cpp here is one GoogleTest program, named study_<file>.
# stored_study_test.cpp drives the study database too.
vivfarm_add_tests(study_ vivfarm_study vivfarm_storage)
