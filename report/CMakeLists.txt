# The report: a study's results drawn as the paper draws them (docs/report.md). It reads the
# study read-only (storage, results), re-runs cases through the solver with the study's
# settings (study, solver), and writes an HTML page, SVG and PNG figures and report.json.
# SVG is written here, mark by mark; the PNGs are that SVG rendered by librsvg on cairo
# (Debian's librsvg2-dev, libcairo2-dev; found by pkg-config, as Debian ships no CMake
# packages for them). Only report/svg_to_png.cpp and report/raster_png.cpp (a spectrum's
# colours as a PNG) include them. The spectra are the analysis library's.
file(GLOB report_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vivfarm_report STATIC ${report_sources})
find_package(PkgConfig REQUIRED)
pkg_check_modules(RSVG REQUIRED IMPORTED_TARGET librsvg-2.0>=2.52 cairo>=1.16)
target_link_libraries(vivfarm_report
  PUBLIC vivfarm_results vivfarm_storage vivfarm_study vivfarm_solver vivfarm_analysis
  PRIVATE PkgConfig::RSVG nlohmann_json::nlohmann_json vivfarm_warnings)
