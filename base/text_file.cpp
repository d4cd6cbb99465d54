#include "base/text_file.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace vivfarm {

std::string not_a_file(std::filesystem::file_type type) {
  using std::filesystem::file_type;
  switch (type) {
    case file_type::directory:
      return "is a folder, not a file";
    case file_type::character:
      return "is a character device (as /dev/null is), not a file";
    case file_type::block:
      return "is a block device, not a file";
    case file_type::fifo:
      return "is a pipe, not a file";
    case file_type::socket:
      return "is a socket, not a file";
    case file_type::regular:
      return "is a file";
    default:
      return "no such file";
  }
}

Expected<std::string> read_text_file(const std::filesystem::path& file, std::string_view what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    // The path as resolved, when the one given was relative to something else.
    const std::filesystem::path full = std::filesystem::absolute(file, ec).lexically_normal();
    const std::string named = file.string() + (full != file ? " (" + full.string() + ")" : "");
    const std::filesystem::file_type type = std::filesystem::status(file, ec).type();
    return Error{std::string(what) + " " + named + ": " + not_a_file(type)};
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
