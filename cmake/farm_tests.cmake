# farm_tests: the test programs of tests/farm and tests/launch (the coordinator, the
# workers and the real processes), labelled `farm`. The tsan stage of scripts/test.sh
# builds this target and runs that label alone (`ctest --preset tsan`).
add_custom_target(farm_tests)
get_property(vivfarm_test_dirs DIRECTORY tests PROPERTY SUBDIRECTORIES)
foreach(dir tests/farm tests/launch)
  if(${PROJECT_SOURCE_DIR}/${dir} IN_LIST vivfarm_test_dirs)
    get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
    if(targets)
      add_dependencies(farm_tests ${targets})
    endif()
    set_property(DIRECTORY ${dir} APPEND PROPERTY LABELS farm)
  endif()
endforeach()
