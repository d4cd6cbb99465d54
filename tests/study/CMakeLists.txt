# Study tests: every *_test.cpp here is one GoogleTest program, named study_<file>.
# storage_*_test.cpp drive the study database too; command_*_test.cpp the real program.
vivfarm_add_tests(study_ vivfarm_study vivfarm_storage)
