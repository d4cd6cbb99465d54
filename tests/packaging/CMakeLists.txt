# What the build itself makes, checked: the version header's script (cmake/version.cmake)
# on folders in and out of git. Added from the top-level CMakeLists.txt, beside the rules
# it checks.
add_test(NAME packaging.version_outside_git
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_version_script.sh ${CMAKE_COMMAND} ${PROJECT_SOURCE_DIR})
