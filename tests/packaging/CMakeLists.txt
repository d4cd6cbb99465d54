# What the build itself makes, checked: the version header's script (cmake/version.cmake)
# on folders in and out of git, and the install rules (cmake/install.cmake). Added from
# the top-level CMakeLists.txt, beside the rules it checks.
add_test(NAME packaging.version_outside_git
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_version_script.sh ${CMAKE_COMMAND} ${PROJECT_SOURCE_DIR})
# Installs the build into a temporary prefix and runs the installed program.
add_test(NAME packaging.install
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_install.sh ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR} ${PROJECT_VERSION})
