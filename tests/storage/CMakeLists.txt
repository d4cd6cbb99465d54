# Storage tests: every *_test.cpp here is one GoogleTest program, on real SQLite files.
file(GLOB storage_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${storage_tests})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE vivfarm_storage GTest::gtest_main
    nlohmann_json::nlohmann_json Threads::Threads vivfarm_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endforeach()
# The export command test drives the real `vivfarm` program.
if(TARGET export_command_test AND TARGET vivfarm)
  add_dependencies(export_command_test vivfarm)
  target_compile_definitions(export_command_test PRIVATE VIVFARM_EXE="$<TARGET_FILE:vivfarm>")
endif()
