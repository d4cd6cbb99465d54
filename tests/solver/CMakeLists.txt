# Solver tests: every *_test.cpp here is one GoogleTest program.
file(GLOB solver_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${solver_tests})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE vivfarm_solver GTest::gtest_main vivfarm_warnings)
  target_compile_definitions(${name} PRIVATE
    VIVFARM_SHARED_DIR="${VIVFARM_SHARED_DIR}"
    VIVFARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endforeach()
