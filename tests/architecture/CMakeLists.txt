# The layout's rules (docs/architecture.md): includes from the one root, private
# headers kept to their room, and no room including one above it.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME architecture.include_rules
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.py ${PROJECT_SOURCE_DIR})
# Every tracked C++ file as .clang-format lays it out (clang-format --dry-run -Werror).
find_program(CLANG_FORMAT_EXECUTABLE clang-format)
add_test(NAME architecture.format
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_format.sh ${PROJECT_SOURCE_DIR} ${CLANG_FORMAT_EXECUTABLE})
