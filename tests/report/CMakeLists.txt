# Report tests: the figures' SVG and PNG, the BNES table and rank correlations as libraries,
# and `vivfarm report` / `vivfarm case series` as real processes on small real studies
# (their pages also in headless Chromium, through tests/browser/check_page.mjs).
find_package(PkgConfig REQUIRED)
pkg_check_modules(REPORT_TEST_CAIRO REQUIRED IMPORTED_TARGET cairo)
vivfarm_add_tests("" vivfarm_report vivfarm_results vivfarm_storage vivfarm_study
  nlohmann_json::nlohmann_json PkgConfig::REPORT_TEST_CAIRO)
