# The study library: spec files, Latin Hypercube sampling with mass tiling, the
# baseline deck and mass matching, and the per-case deck overrides.
find_package(muparser REQUIRED)
file(GLOB study_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vivfarm_study STATIC ${study_sources})
target_link_libraries(vivfarm_study
  PUBLIC vivfarm_solver
  PRIVATE tomlplusplus::tomlplusplus muparser::muparser nlohmann_json::nlohmann_json
          spdlog::spdlog vivfarm_warnings)
# The sampled ensemble must be the same bits on every machine: no fused multiply-add
# contraction, no value-changing optimisations (docs/study-spec.md, "Reproducibility").
target_compile_options(vivfarm_study PRIVATE -ffp-contract=off -fno-fast-math)
