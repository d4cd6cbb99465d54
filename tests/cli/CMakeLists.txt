# CLI tests: the built `vivfarm` program run as a user runs it, one command or a whole
# study (`run`, `simulate`, `study create`, `case show`, `export`, `status`, `wavelet`),
# checked through what it prints, writes and exits with. Tests that start `vivfarm
# coordinator` and `vivfarm worker` to try the farm itself are in tests/farm/.
vivfarm_add_tests("" vivfarm_storage vivfarm_study vivfarm_analysis nlohmann_json::nlohmann_json)
