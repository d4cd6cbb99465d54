// Reading a study spec file (TOML; format in docs/study-spec.md, complete
// example in examples/studies/p1.toml). Errors name the file, the line and the
// key. Only the spec itself is checked here; whether its targets exist in the
// deck is checked when the study is built (study_builder.hpp).
#pragma once

#include <filesystem>
#include <string_view>

#include "base/expected.hpp"
#include "study/study_spec.hpp"

namespace vivfarm::study {

// Parses spec text; `source` names it in messages (usually the file path).
Expected<StudySpec> parse_study_spec(std::string_view text, std::string_view source);

// Reads and parses a spec file.
Expected<StudySpec> read_study_spec(const std::filesystem::path& file);

}  // namespace vivfarm::study
