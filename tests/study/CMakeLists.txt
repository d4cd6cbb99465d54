# Study tests: every *_test.cpp here is one GoogleTest program.
if(NOT TARGET vivfarm_study)
  return()
endif()
file(GLOB study_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${study_tests})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE vivfarm_study GTest::gtest_main vivfarm_warnings)
  target_compile_options(${name} PRIVATE -ffp-contract=off)
  target_compile_definitions(${name} PRIVATE
    VIVFARM_SHARED_DIR="${VIVFARM_SHARED_DIR}"
    VIVFARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endforeach()
