# Benchmarks: every bench/*_bench.cpp is one program that prints figures (never a test).
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE vivfarm_solver vivfarm_study vivfarm_storage
    vivfarm_results vivfarm_coordinator vivfarm_worker spdlog::spdlog
    nlohmann_json::nlohmann_json CLI11::CLI11 Threads::Threads vivfarm_warnings)
  target_compile_definitions(${name} PRIVATE VIVFARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endforeach()

# The farm's standing fault test in a short form, so that CI runs it: a few dozen cases,
# eight kills (bench/farm_chaos_bench.cpp; the full form is its defaults).
target_compile_definitions(farm_chaos_bench PRIVATE VIVFARM_BINARY_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(farm_chaos_bench vivfarm)
add_test(NAME farm_chaos_short
         COMMAND farm_chaos_bench --designs 30 --kills 8 --t-end 1 --seed 3 --time-limit 240
                 --vivfarm $<TARGET_FILE:vivfarm>)
set_tests_properties(farm_chaos_short PROPERTIES TIMEOUT 300)

# The coordinator's memory on a large study runs the built `vivfarm` (study create, coordinator).
target_compile_definitions(coordinator_memory_bench PRIVATE VIVFARM_BINARY_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(coordinator_memory_bench vivfarm)
