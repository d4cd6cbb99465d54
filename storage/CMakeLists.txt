# The study database (SQLite): definitions, cases, leases, outcomes. Its private
# headers are under internal/.
file(GLOB storage_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cpp)
add_library(vivfarm_storage STATIC ${storage_sources})
target_link_libraries(vivfarm_storage PRIVATE vivfarm_version)  # VIVFARM_VERSION, stamped into databases
target_link_libraries(vivfarm_storage PUBLIC vivfarm_base vivfarm_study SQLite::SQLite3
  PRIVATE nlohmann_json::nlohmann_json vivfarm_warnings)
