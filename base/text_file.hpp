// Whole-file reads: the one way any part of vivfarm reads an input file.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "base/expected.hpp"

namespace vivfarm {

// The file's bytes; the error names the path and why it could not be read.
Expected<std::string> read_text_file(const std::filesystem::path& file, std::string_view what);

// What a path that is not a regular file is, for a message: "no such file", "is a folder,
// not a file", "is a character device (as /dev/null is), not a file", ...
std::string not_a_file(std::filesystem::file_type type);

// not_a_file of what is at `path` now.
inline std::string not_a_file(const std::filesystem::path& path) {
  std::error_code ec;
  return not_a_file(std::filesystem::status(path, ec).type());
}

}  // namespace vivfarm
