# Results tests: the Pareto archive on synthetic fronts, the exports on real SQLite files.
vivfarm_add_tests("" vivfarm_results nlohmann_json::nlohmann_json)
