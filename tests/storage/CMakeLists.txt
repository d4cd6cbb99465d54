# Storage and results tests, on real SQLite files; the export command test drives the
# real `vivfarm` program.
vivfarm_add_tests("" vivfarm_storage vivfarm_results nlohmann_json::nlohmann_json Threads::Threads)
