// Splitting a MoorDyn v2 deck into its sections. A section starts at a line
// holding "---" and one of the section names (case-insensitive, as MoorDyn's
// findStartOfSection matches them); table sections then have two header rows
// (column names, units) that are skipped. Lines before the first section are
// front matter; the deck ends with a dashed line naming no section.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "base/expected.hpp"
#include "base/text.hpp"

namespace vivfarm::deck {

enum class SectionKind { LineTypes, RodTypes, Bodies, Rods, Points, Lines, Sliders, Options, Outputs };

struct Section {
  SectionKind kind = SectionKind::LineTypes;
  int line = 0;                          // the section's dashed line
  std::vector<text::NumberedLine> rows;  // data rows, blank ones dropped
};

struct SectionedDeck {
  std::string title;              // second line of the file, "" if that is a section line
  std::vector<Section> sections;  // in file order, each kind at most once
};

Expected<SectionedDeck> split_sections(const std::vector<text::NumberedLine>& lines, const std::string& file);

// Canonical section name, as the writer spells it ("LINE TYPES").
std::string_view section_name(SectionKind kind);

}  // namespace vivfarm::deck
