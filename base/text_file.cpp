#include "base/text_file.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace vivfarm {

Expected<std::string> read_text_file(const std::filesystem::path& file, std::string_view what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    // The path as resolved, when the one given was relative to something else.
    const std::filesystem::path full = std::filesystem::absolute(file, ec).lexically_normal();
    const std::string named = file.string() + (full != file ? " (" + full.string() + ")" : "");
    return Error{std::string(what) + " " + named +
                 (std::filesystem::is_directory(file, ec) ? ": is a folder, not a file" : ": no such file")};
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    return Error{std::string(what) + " " + file.string() + ": cannot open: " + std::strerror(errno)};
  }
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) return Error{std::string(what) + " " + file.string() + ": read failed"};
  return bytes.str();
}

}  // namespace vivfarm
