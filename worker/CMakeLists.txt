# The worker: a DEALER loop over solver threads that run cases with the
# embedded solver.
file(GLOB worker_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cpp)
add_library(vivfarm_worker STATIC ${worker_sources})
target_link_libraries(vivfarm_worker
  PUBLIC vivfarm_proto vivfarm_solver vivfarm_study cppzmq spdlog::spdlog Threads::Threads
  PRIVATE vivfarm_warnings)
