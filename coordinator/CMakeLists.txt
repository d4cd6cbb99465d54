# The coordinator: scheduling and lease logic (plain code over an injectable
# clock) and the ROUTER loop that serves workers from the study database.
file(GLOB coordinator_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cpp)
add_library(vivfarm_coordinator STATIC ${coordinator_sources})
target_link_libraries(vivfarm_coordinator
  PUBLIC vivfarm_proto vivfarm_storage vivfarm_results vivfarm_study cppzmq spdlog::spdlog
  PRIVATE vivfarm_warnings)
