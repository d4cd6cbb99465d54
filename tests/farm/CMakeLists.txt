# Farm tests: every *_test.cpp here is one GoogleTest program. The process
# tests run the built `vivfarm` program, whose path they get at compile time.
file(GLOB farm_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${farm_tests})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE GTest::gtest_main vivfarm_warnings)
  foreach(lib vivfarm_farm vivfarm_coordinator vivfarm_proto vivfarm_storage vivfarm_study)
    if(TARGET ${lib})
      target_link_libraries(${name} PRIVATE ${lib})
    endif()
  endforeach()
  target_compile_definitions(${name} PRIVATE
    VIVFARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VIVFARM_SHARED_DIR="${VIVFARM_SHARED_DIR}")
  if(TARGET vivfarm)
    target_compile_definitions(${name} PRIVATE VIVFARM_BIN="$<TARGET_FILE:vivfarm>")
    add_dependencies(${name} vivfarm)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endforeach()
