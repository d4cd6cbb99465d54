// The live study page: one HTML document with its style sheet, its script and Chart.js
// inlined, built from web/assets/ and web/node_modules/ when vivfarm is built
// (web/embed_page.cmake). It asks for status.json beside it every few seconds.
#pragma once

#include <string_view>

namespace vivfarm::web {

std::string_view live_page_html();

}  // namespace vivfarm::web
