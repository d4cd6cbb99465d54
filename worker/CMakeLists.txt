# The worker: a DEALER loop over solver threads that run cases with the
# embedded solver; and vivfarm_farm, the coordinator and the worker together.
foreach(needed vivfarm_coordinator vivfarm_study)
  if(NOT TARGET ${needed})
    message(STATUS "vivfarm_worker: needs ${needed}; not built")
    return()
  endif()
endforeach()
add_library(vivfarm_worker STATIC
  case_runner.cpp
  text_cache.cpp
  solver_pool.cpp
  worker.cpp
  worker_messages.cpp)
target_include_directories(vivfarm_worker PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vivfarm_worker
  PUBLIC vivfarm_proto vivfarm_solver vivfarm_study cppzmq spdlog::spdlog Threads::Threads
  PRIVATE vivfarm_warnings)

add_library(vivfarm_farm INTERFACE)
target_link_libraries(vivfarm_farm INTERFACE vivfarm_coordinator vivfarm_worker)
