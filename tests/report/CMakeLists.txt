# Report tests: the figures' SVG and PNG, the BNES table and rank correlations as libraries,
# and `vivfarm report` / `vivfarm case series` as real processes on small real studies.
find_package(PkgConfig REQUIRED)
pkg_check_modules(REPORT_TEST_CAIRO REQUIRED IMPORTED_TARGET cairo)
set(report_test_libs vivfarm_report vivfarm_results vivfarm_storage vivfarm_study
  nlohmann_json::nlohmann_json PkgConfig::REPORT_TEST_CAIRO)
vivfarm_add_tests("" ${report_test_libs})

# The report's page in headless Chromium through tests/browser/check_page.mjs (or the file
# $VIVFARM_CHECK_PAGE names): ctest counts it skipped, not passed, where that harness is not.
add_executable(browser_report_check browser_report_check.cpp)
target_link_libraries(browser_report_check PRIVATE ${report_test_libs} GTest::gtest_main vivfarm_warnings)
target_compile_definitions(browser_report_check PRIVATE
  VIVFARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  VIVFARM_SHARED_DIR="${VIVFARM_SHARED_DIR}"
  VIVFARM_BIN="$<TARGET_FILE:vivfarm>")
add_dependencies(browser_report_check vivfarm)
gtest_discover_tests(browser_report_check DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 300 SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
