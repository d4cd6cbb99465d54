# Results: the objectives of a case, the exact Pareto archive, the study's front and
# selected design, and the CSV exports. Persistence stays in storage/; this is what
# the coordinator, the CLI and the report make of what storage holds.
file(GLOB results_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cpp)
add_library(vivfarm_results STATIC ${results_sources})
target_link_libraries(vivfarm_results PUBLIC vivfarm_storage vivfarm_study
  PRIVATE nlohmann_json::nlohmann_json vivfarm_warnings)
# Boost.Math (headers only) for the Student-t quantiles of the race's confidence bounds.
find_package(Boost 1.74 REQUIRED)
target_link_libraries(vivfarm_results PRIVATE Boost::headers)
