#include "web/gzip_text.hpp"

#include <zlib.h>

#include <cctype>

namespace vivfarm::web {

std::string gzip_text(std::string_view text) {
  z_stream z{};
  constexpr int kGzipWindow = 15 + 16;  // 2^15 bytes, with the gzip header and trailer
  if (deflateInit2(&z, 6, Z_DEFLATED, kGzipWindow, 8, Z_DEFAULT_STRATEGY) != Z_OK) return {};
  std::string out(deflateBound(&z, static_cast<uLong>(text.size())), '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
  z.avail_in = static_cast<uInt>(text.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  const int done = deflate(&z, Z_FINISH);
  const std::size_t size = z.total_out;
  deflateEnd(&z);
  if (done != Z_STREAM_END) return {};
  out.resize(size);
  return out;
}

bool accepts_gzip(std::string_view accept_encoding) {
  std::size_t at = 0;
  while (at < accept_encoding.size()) {
    std::size_t end = accept_encoding.find(',', at);
    if (end == std::string_view::npos) end = accept_encoding.size();
    std::string_view item = accept_encoding.substr(at, end - at);
    at = end + 1;
    while (!item.empty() && std::isspace(static_cast<unsigned char>(item.front()))) item.remove_prefix(1);
    const std::size_t semicolon = item.find(';');
    std::string_view name = item.substr(0, semicolon);
    while (!name.empty() && std::isspace(static_cast<unsigned char>(name.back()))) name.remove_suffix(1);
    if (name != "gzip") continue;
    if (semicolon == std::string_view::npos) return true;
    std::string_view q = item.substr(semicolon + 1);
    while (!q.empty() && std::isspace(static_cast<unsigned char>(q.front()))) q.remove_prefix(1);
    // q=0, q=0.0, q=0.000: refused; any other weight admits it.
    if (q.rfind("q=0", 0) == 0 && q.find_first_not_of("0.", 2) == std::string_view::npos) return false;
    return true;
  }
  return false;
}

}  // namespace vivfarm::web
