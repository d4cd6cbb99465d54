# Robust studies through the real program: scenarios, aggregates, the race, kill and resume.
vivfarm_add_tests("" vivfarm_storage vivfarm_results vivfarm_study nlohmann_json::nlohmann_json)
