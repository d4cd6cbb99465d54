# The solver library: deck reading, model, integration, metrics, outputs. No sockets,
# no database.
file(GLOB_RECURSE solver_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vivfarm_solver STATIC ${solver_sources})
target_link_libraries(vivfarm_solver PUBLIC vivfarm_base Eigen3::Eigen PRIVATE vivfarm_warnings)
# -fno-math-errno: nothing here reads errno after a math function, so sqrt becomes one
# instruction with no error branch. The results are the same to the last bit.
target_compile_options(vivfarm_solver PRIVATE -fno-math-errno)
# -O3 for every build but the sanitizers': they keep their preset's -O1, which compiles
# the instrumented Eigen code faster and keeps the reports' stacks whole.
if(NOT VIVFARM_SANITIZE)
  target_compile_options(vivfarm_solver PRIVATE -O3)
endif()
