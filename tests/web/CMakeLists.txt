# The live page: its address, its status document and its server as libraries over a real
# study database and real sockets, and the page itself in headless Chromium beside a real
# coordinator and workers (tests/browser/check_page.mjs).
find_package(ZLIB REQUIRED)
vivfarm_add_tests("" vivfarm_web vivfarm_storage vivfarm_results vivfarm_study PkgConfig::CPPHTTPLIB ZLIB::ZLIB
  nlohmann_json::nlohmann_json)
