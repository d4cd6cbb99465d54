// gzip (RFC 1952) of a text, for answers sent already compressed: the HTTP library would
// otherwise pick brotli at its slowest setting, 6 s for a 10,000-design status document here.
#pragma once

#include <string>
#include <string_view>

namespace vivfarm::web {

// zlib's level 6; "" if zlib fails (then the text goes uncompressed).
std::string gzip_text(std::string_view text);

// Whether an Accept-Encoding header admits gzip (and does not refuse it with q=0).
bool accepts_gzip(std::string_view accept_encoding);

}  // namespace vivfarm::web
