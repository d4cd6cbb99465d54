# The layout's rules (docs/architecture.md): includes from the one root, private
# headers kept to their room, and no room including one above it.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME architecture.include_rules
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.py ${PROJECT_SOURCE_DIR})
