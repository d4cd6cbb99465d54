# Launching a study on this machine: child processes with their log, and the
# supervision of one coordinator and its local workers (`vivfarm run`).
file(GLOB launch_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vivfarm_launch STATIC ${launch_sources})
target_link_libraries(vivfarm_launch
  PUBLIC vivfarm_base vivfarm_storage vivfarm_results
  PRIVATE vivfarm_coordinator vivfarm_warnings)
