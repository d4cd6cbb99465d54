# The coordinator: scheduling and lease logic (plain code over an injectable
# clock) and the ROUTER loop that serves workers from the study database.
file(GLOB coordinator_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vivfarm_coordinator STATIC ${coordinator_sources})
target_include_directories(vivfarm_coordinator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vivfarm_coordinator
  PUBLIC vivfarm_proto vivfarm_solver cppzmq spdlog::spdlog nlohmann_json::nlohmann_json
  PRIVATE vivfarm_warnings)
if(TARGET vivfarm_storage)
  target_link_libraries(vivfarm_coordinator PUBLIC vivfarm_storage)
endif()
