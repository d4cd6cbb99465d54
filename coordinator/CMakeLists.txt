# The coordinator: scheduling and lease logic (plain code over an injectable
# clock) and the ROUTER loop that serves workers from the study database.
foreach(needed vivfarm_storage vivfarm_study)
  if(NOT TARGET ${needed})
    message(STATUS "vivfarm_coordinator: needs ${needed}; not built")
    return()
  endif()
endforeach()
add_library(vivfarm_coordinator STATIC
  scheduling_policy.cpp
  case_book.cpp
  worker_roster.cpp
  case_scheduler.cpp
  rate_meter.cpp
  study_catalog.cpp
  coordinator.cpp
  coordinator_messages.cpp
  coordinator_commit.cpp
  status_client.cpp)
target_include_directories(vivfarm_coordinator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vivfarm_coordinator
  PUBLIC vivfarm_proto vivfarm_storage vivfarm_study cppzmq spdlog::spdlog
  PRIVATE vivfarm_warnings)
