#include "solver/deck/internal/deck_sections.hpp"

#include <optional>

namespace vivfarm::deck {
namespace {

struct SectionAlias {
  SectionKind kind;
  std::string_view phrase;  // upper case, matched as a substring of the dashed line
};

// Ordered so that no phrase is found inside a line meant for an earlier one.
constexpr SectionAlias kAliases[] = {
    {SectionKind::LineTypes, "LINE DICTIONARY"},
    {SectionKind::LineTypes, "LINE TYPES"},
    {SectionKind::RodTypes, "ROD DICTIONARY"},
    {SectionKind::RodTypes, "ROD TYPES"},
    {SectionKind::Bodies, "BODIES"},
    {SectionKind::Bodies, "BODY LIST"},
    {SectionKind::Bodies, "BODY PROPERTIES"},
    {SectionKind::Points, "POINTS"},
    {SectionKind::Points, "POINT LIST"},
    {SectionKind::Points, "POINT PROPERTIES"},
    {SectionKind::Points, "CONNECTION PROPERTIES"},
    {SectionKind::Points, "NODE PROPERTIES"},
    {SectionKind::Rods, "RODS"},
    {SectionKind::Rods, "ROD LIST"},
    {SectionKind::Rods, "ROD PROPERTIES"},
    {SectionKind::Lines, "LINES"},
    {SectionKind::Lines, "LINE LIST"},
    {SectionKind::Lines, "LINE PROPERTIES"},
    {SectionKind::Sliders, "SLIDERS"},
    {SectionKind::Options, "OPTIONS"},
    {SectionKind::Outputs, "OUTPUT"},
};

// MoorDyn sections this solver cannot honour; reading past them would change
// what the deck means.
constexpr std::string_view kUnsupported[] = {"FAILURE", "CONTROL", "EXTERNAL LOADS", "SYROPE IC"};

constexpr std::string_view kKnownList =
    "LINE TYPES, ROD TYPES, BODIES, RODS, POINTS, LINES, SLIDERS, OPTIONS, OUTPUTS";

bool is_dashed(std::string_view row) { return row.find("---") != std::string_view::npos; }

std::optional<SectionKind> section_of(std::string_view row) {
  const std::string up = text::upper(row);
  for (const SectionAlias& a : kAliases)
    if (up.find(a.phrase) != std::string::npos) return a.kind;
  return std::nullopt;
}

std::string_view unsupported_of(std::string_view row) {
  const std::string up = text::upper(row);
  for (std::string_view name : kUnsupported)
    if (up.find(name) != std::string::npos) return name;
  return {};
}

bool has_header_rows(SectionKind kind) {
  return kind != SectionKind::Options && kind != SectionKind::Outputs;
}

bool only_blank_after(const std::vector<text::NumberedLine>& lines, std::size_t i) {
  for (std::size_t j = i + 1; j < lines.size(); ++j)
    if (!text::is_blank(lines[j].text)) return false;
  return true;
}

}  // namespace

std::string_view section_name(SectionKind kind) {
  switch (kind) {
    case SectionKind::LineTypes:
      return "LINE TYPES";
    case SectionKind::RodTypes:
      return "ROD TYPES";
    case SectionKind::Bodies:
      return "BODIES";
    case SectionKind::Rods:
      return "RODS";
    case SectionKind::Points:
      return "POINTS";
    case SectionKind::Lines:
      return "LINES";
    case SectionKind::Sliders:
      return "SLIDERS";
    case SectionKind::Options:
      return "OPTIONS";
    case SectionKind::Outputs:
      return "OUTPUTS";
  }
  return "";
}

Expected<SectionedDeck> split_sections(const std::vector<text::NumberedLine>& lines,
                                       const std::string& file) {
  SectionedDeck out;
  if (lines.size() >= 2 && !is_dashed(lines[1].text)) out.title = text::trim(lines[1].text);

  std::size_t current = 0;  // index into out.sections; meaningful once one exists
  bool closed = false;
  int skip_headers = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const text::NumberedLine& row = lines[i];
    if (is_dashed(row.text)) {
      if (skip_headers > 0)
        return text::expected_error(file, row.number,
                                    "two header rows (column names, units) after the " +
                                        std::string(section_name(out.sections[current].kind)) + " line",
                                    text::trim(row.text));
      if (const std::optional<SectionKind> kind = section_of(row.text)) {
        for (const Section& s : out.sections) {
          if (s.kind == *kind)
            return text::expected_error(file, row.number,
                                        "one " + std::string(section_name(*kind)) +
                                            " section (the first is at line " + std::to_string(s.line) + ")",
                                        text::trim(row.text));
        }
        out.sections.push_back(Section{*kind, row.number, {}});
        current = out.sections.size() - 1;
        skip_headers = has_header_rows(*kind) ? 2 : 0;
        continue;
      }
      if (out.sections.empty()) continue;  // a dashed line in the front matter
      if (const std::string_view name = unsupported_of(row.text); !name.empty())
        return text::located_error(
            file, row.number, "the MoorDyn " + std::string(name) + " section is not supported by vivfarm");
      if (only_blank_after(lines, i)) {
        closed = true;
        break;
      }
      return text::expected_error(file, row.number,
                                  "a section line naming one of " + std::string(kKnownList) +
                                      ", or the closing dashed line at the end of the deck",
                                  text::trim(row.text));
    }
    if (out.sections.empty()) continue;  // front matter
    if (skip_headers > 0) {
      --skip_headers;
      continue;
    }
    if (!text::is_blank(row.text)) out.sections[current].rows.push_back(row);
  }
  if (out.sections.empty())
    return text::located_error(
        file, 0,
        "expected MoorDyn sections (a dashed line naming one of " + std::string(kKnownList) + "), got none");
  if (skip_headers > 0)
    return text::located_error(file, static_cast<int>(lines.size()),
                               "expected two header rows after the " +
                                   std::string(section_name(out.sections[current].kind)) +
                                   " line, got the end of the file");
  if (!closed)
    return text::located_error(file, static_cast<int>(lines.size()),
                               "expected the closing dashed line after the last section (" +
                                   std::string(section_name(out.sections[current].kind)) +
                                   "), got the end of the file");
  return out;
}

}  // namespace vivfarm::deck
