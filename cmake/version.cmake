# The version in one place: project(vivfarm VERSION ...) in the top-level CMakeLists.txt.
# The target vivfarm_version carries it to the code that needs it:
# - "base/version.hpp", generated into <build>/generated/ at every build: the version and
#   the source's git revision (`git describe --always --dirty`, "unknown" outside git),
#   rewritten only when they change, so a new commit recompiles only its includers;
# - the compile definition VIVFARM_VERSION ("0.1.0"), for code that needs a string literal
#   (storage/ stamps it into the databases it creates).
set(vivfarm_generated_dir ${PROJECT_BINARY_DIR}/generated)
add_custom_target(vivfarm_version_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DTEMPLATE=${CMAKE_CURRENT_LIST_DIR}/version.hpp.in
          -DOUTPUT=${vivfarm_generated_dir}/base/version.hpp
          -P ${CMAKE_CURRENT_LIST_DIR}/write_version.cmake
  BYPRODUCTS ${vivfarm_generated_dir}/base/version.hpp
  VERBATIM)

add_library(vivfarm_version INTERFACE)
target_include_directories(vivfarm_version INTERFACE ${vivfarm_generated_dir})
target_compile_definitions(vivfarm_version INTERFACE VIVFARM_VERSION="${PROJECT_VERSION}")
add_dependencies(vivfarm_version vivfarm_version_header)
