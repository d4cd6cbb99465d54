# Storage tests, on real SQLite files; the version-1 database test also exports and
# resumes its file with the real `vivfarm` program.
vivfarm_add_tests("" vivfarm_storage vivfarm_results nlohmann_json::nlohmann_json Threads::Threads)
