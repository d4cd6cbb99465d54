// Whole-file reads: the one way any part of vivfarm reads an input file.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "base/expected.hpp"

namespace vivfarm {

// The file's bytes; the error names the path and why it could not be read.
Expected<std::string> read_text_file(const std::filesystem::path& file, std::string_view what);

}  // namespace vivfarm
