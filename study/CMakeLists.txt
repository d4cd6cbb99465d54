# The study library: spec files, Latin Hypercube sampling with mass tiling, the
# baseline deck and mass matching, and the per-case deck overrides.
# Builds once the solver's deck reader, writer and override paths exist.
foreach(needed "deck_reader.hpp:read_deck_text" "deck_writer.hpp:write_deck"
               "deck_override.hpp:apply_override" "deck_override.hpp:read_field")
  string(REPLACE ":" ";" needed "${needed}")
  list(GET needed 0 header)
  list(GET needed 1 function)
  set(header ${PROJECT_SOURCE_DIR}/solver/deck/${header})
  set(text "")
  if(EXISTS ${header})
    file(READ ${header} text)
  endif()
  string(FIND "${text}" "${function}" found)
  if(found EQUAL -1)
    message(STATUS "vivfarm_study: waiting for ${function} in ${header}; not built")
    return()
  endif()
endforeach()
find_package(muparser REQUIRED)
file(GLOB study_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vivfarm_study STATIC ${study_sources})
# Includes read "study/<file>.hpp".
target_include_directories(vivfarm_study PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vivfarm_study
  PUBLIC vivfarm_solver
  PRIVATE tomlplusplus::tomlplusplus muparser::muparser nlohmann_json::nlohmann_json
          spdlog::spdlog vivfarm_warnings)
# The sampled ensemble must be the same bits on every machine: no fused multiply-add
# contraction, no value-changing optimisations (docs/study-spec.md, "Reproducibility").
target_compile_options(vivfarm_study PRIVATE -ffp-contract=off -fno-fast-math)
