# The live study page (docs/live-page.md): an HTTP server on Debian's cpp-httplib that a
# coordinator runs beside its ZeroMQ socket, serving one self-refreshing page and the
# study's status as JSON. The page (assets/) and its plotting library (Chart.js, pinned in
# package.json and installed into node_modules/ by scripts/install-deps.sh) are built into
# the binary: the page works offline and needs no files at run time.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPPHTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
find_package(ZLIB REQUIRED)  # gzip of the answers (web/gzip_text.hpp); cpp-httplib's own dependency

set(chartjs ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/chart.js/dist/chart.umd.min.js)
if(NOT EXISTS ${chartjs})
  message(FATAL_ERROR "The live page's plotting library is missing: ${chartjs}. "
                      "Install it with scripts/install-deps.sh (npm ci in web/).")
endif()
# Checked again whenever the build runs: a library removed after configuring fails the build
# with the message above, not with a bare missing-file error.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${chartjs})
set(page_parts ${CMAKE_CURRENT_SOURCE_DIR}/assets/live.html ${CMAKE_CURRENT_SOURCE_DIR}/assets/live.css
               ${CMAKE_CURRENT_SOURCE_DIR}/assets/live.js ${chartjs})
set(page_cpp ${CMAKE_CURRENT_BINARY_DIR}/live_page_generated.cpp)
add_custom_command(
  OUTPUT ${page_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUT=${page_cpp} -DHTML=${CMAKE_CURRENT_SOURCE_DIR}/assets/live.html
          -DCSS=${CMAKE_CURRENT_SOURCE_DIR}/assets/live.css -DJS=${CMAKE_CURRENT_SOURCE_DIR}/assets/live.js
          -DCHARTJS=${chartjs} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_page.cmake
  DEPENDS ${page_parts} ${CMAKE_CURRENT_SOURCE_DIR}/embed_page.cmake
  COMMENT "Embedding the live page and Chart.js"
  VERBATIM)

file(GLOB web_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vivfarm_web STATIC ${web_sources} ${page_cpp})
target_link_libraries(vivfarm_web
  PUBLIC vivfarm_root vivfarm_proto vivfarm_storage
  PRIVATE vivfarm_coordinator vivfarm_results vivfarm_study
          PkgConfig::CPPHTTPLIB ZLIB::ZLIB nlohmann_json::nlohmann_json spdlog::spdlog Threads::Threads vivfarm_warnings)
