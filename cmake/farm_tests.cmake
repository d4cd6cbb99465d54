# farm_tests: the test programs of tests/farm, tests/launch and tests/cli (the coordinator,
# the workers, the supervisor and the `vivfarm` processes they start), labelled `farm`.
# The tsan stage of scripts/test.sh builds this target and runs that label alone
# (`ctest --preset tsan`). A folder missing here fails the configure.
add_custom_target(farm_tests)
foreach(dir tests/farm tests/launch tests/cli)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  add_dependencies(farm_tests ${targets})
  set_property(DIRECTORY ${dir} APPEND PROPERTY LABELS farm)
endforeach()
