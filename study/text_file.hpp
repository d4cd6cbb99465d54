// Whole-file reads for the spec, deck and current files a study is built from.
#pragma once

#include <filesystem>
#include <string>

#include "common/expected.hpp"

namespace vivfarm::study {

// The file's bytes; the error names the path and why it could not be read.
Expected<std::string> read_text_file(const std::filesystem::path& file, const char* what);

}  // namespace vivfarm::study
