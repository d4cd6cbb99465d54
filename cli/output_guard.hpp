// An output a command writes must not be one of the files it reads: `export -o study.db`
// replaced the study with a CSV, and `run --log spec.toml` appended logs to the spec.
#pragma once

#include <CLI/CLI.hpp>

#include <filesystem>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace vivfarm::cli {

// Whether `a` and `b` name one file: the same inode when both exist, else the same path
// once resolved (symbolic links followed, `..` removed).
inline bool same_file(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::error_code ec;
  if (std::filesystem::exists(a, ec) && std::filesystem::exists(b, ec)) {
    const bool same = std::filesystem::equivalent(a, b, ec);
    if (!ec) return same;
  }
  // weakly_canonical leaves a relative path none of which exists relative: absolute first.
  const auto ra = std::filesystem::weakly_canonical(std::filesystem::absolute(a, ec), ec);
  if (ec) return false;
  const auto rb = std::filesystem::weakly_canonical(std::filesystem::absolute(b, ec), ec);
  return !ec && ra == rb;
}

// A study database and the files SQLite and the coordinator keep beside it.
inline std::vector<std::pair<std::string, std::string>> database_files(const std::string& db) {
  return {{db, "the study database"},
          {db + "-wal", "the study database's write-ahead log"},
          {db + "-shm", "the study database's shared-memory file"},
          {db + "-journal", "the study database's journal"},
          {db + ".writer.lock", "the study database's writer lock"}};
}

// The spec and the deck and current files it names.
inline std::vector<std::pair<std::string, std::string>> spec_files(
    const std::string& spec, const std::vector<std::filesystem::path>& named) {
  std::vector<std::pair<std::string, std::string>> out{{spec, "the study spec"}};
  for (std::size_t k = 0; k < named.size(); ++k)
    out.emplace_back(named[k].string(), k == 0 ? "the study's deck" : "the study's current file");
  return out;
}

// "" when `output` is none of `inputs` (path, what it is); else the message for `option`.
inline std::string overwrites_input(const std::string& option, const std::string& output,
                                    const std::vector<std::pair<std::string, std::string>>& inputs) {
  if (output.empty() || output == "-") return {};
  for (const auto& [path, what] : inputs) {
    if (!path.empty() && same_file(output, path))
      return option + " " + output + " is " + what + " (" + path + "); writing it would destroy it";
  }
  return {};
}

// Any text but an empty one (an empty --scheme, --name or folder would quietly mean the default).
inline CLI::Validator non_empty(const std::string& what) {
  return CLI::Validator(
      [what](std::string& text) { return text.empty() ? "expected " + what + ", got ''" : std::string(); },
      what);
}

// A file's name: not empty, not a folder, and not "=NAME" (CLI11 reads `-o=NAME` as the
// short option -o with the value "=NAME"; the long form --output=NAME takes NAME).
inline CLI::Validator file_name(const std::string& what) {
  return CLI::Validator(
      [what](std::string& text) -> std::string {
        if (text.empty()) return non_empty(what)(text);
        if (text.front() == '=') return "'" + text + "' begins with '=': write -o NAME or --output=NAME";
        std::error_code ec;
        if (std::filesystem::is_directory(text, ec)) return text + " is a folder; expected " + what;
        return {};
      },
      what);
}

}  // namespace vivfarm::cli
