// LINE TYPES and ROD TYPES rows.
#include "solver/deck/internal/deck_parse.hpp"

namespace vivfarm::deck {
namespace {

constexpr std::string_view kLineTypeLayout =
    "TypeName Diam Mass/m EA BA/-zeta EI Cd Ca CdAx CaAx [Cl [dF cF]]";
constexpr std::string_view kRodTypeLayout = "TypeName Diam Mass/m Cd Ca CdEnd CaEnd";

template <class Items>
Status check_unique_name(const Row& row, const Items& items, std::string_view what) {
  for (const auto& it : items)
    if (it.name == row[0])
      return row.expected("a unique " + std::string(what) + " name ('" + it.name +
                              "' is already defined at line " + std::to_string(it.loc.line) + ")",
                          row[0]);
  return ok_status();
}

// EA, BA and EI may be curve files or "a|b" in MoorDyn; vivfarm reads constants.
Expected<double> constant(const Row& row, std::size_t i, std::string_view what) {
  if (text::parse_real(row[i])) return row.real(i, what);
  return row.expected(std::string(what) + " as a number (tabulated curves and a|b forms are not supported)",
                      row[i]);
}

Expected<LineType> line_type(const Row& row) {
  const std::size_t n = row.size();
  if (n != 10 && n != 11 && n != 13) {
    if (n == 12)
      return row.expected(
          "10, 11 or 13 columns (" + std::string(kLineTypeLayout) + "); 12 gives dF without cF", row.text());
    return row.expected_columns("10, 11 or 13", kLineTypeLayout);
  }
  LineType t;
  t.name = row[0];
  t.loc = row.loc();
  DECK_TRY_ASSIGN(t.diameter, row.positive(1, "line diameter Diam"));
  DECK_TRY_ASSIGN(t.mass_per_length, row.non_negative(2, "mass per length Mass/m"));
  DECK_TRY_ASSIGN(t.EA, constant(row, 3, "axial stiffness EA"));
  if (!(t.EA > 0)) return row.expected("axial stiffness EA > 0", row[3]);
  DECK_TRY_ASSIGN(t.BA, constant(row, 4, "axial damping BA/-zeta"));
  DECK_TRY_ASSIGN(t.EI, constant(row, 5, "bending stiffness EI"));
  if (t.EI < 0) return row.expected("bending stiffness EI >= 0", row[5]);
  DECK_TRY_ASSIGN(t.Cd, row.non_negative(6, "drag coefficient Cd"));
  DECK_TRY_ASSIGN(t.Ca, row.non_negative(7, "added-mass coefficient Ca"));
  DECK_TRY_ASSIGN(t.CdAx, row.non_negative(8, "axial drag coefficient CdAx"));
  DECK_TRY_ASSIGN(t.CaAx, row.non_negative(9, "axial added-mass coefficient CaAx"));
  if (n >= 11) {
    t.has_viv = true;
    DECK_TRY_ASSIGN(t.Cl, row.non_negative(10, "VIV lift coefficient Cl"));
  }
  if (n == 13) {
    DECK_TRY_ASSIGN(t.dF, row.non_negative(11, "VIV bandwidth dF"));
    DECK_TRY_ASSIGN(t.cF, row.positive(12, "VIV frequency factor cF"));
  }
  return t;
}

Expected<RodType> rod_type(const Row& row) {
  if (row.size() != 7) return row.expected_columns("7", kRodTypeLayout);
  RodType t;
  t.name = row[0];
  t.loc = row.loc();
  DECK_TRY_ASSIGN(t.diameter, row.non_negative(1, "rod diameter Diam"));
  DECK_TRY_ASSIGN(t.mass_per_length, row.non_negative(2, "mass per length Mass/m"));
  DECK_TRY_ASSIGN(t.Cd, row.non_negative(3, "drag coefficient Cd"));
  DECK_TRY_ASSIGN(t.Ca, row.non_negative(4, "added-mass coefficient Ca"));
  DECK_TRY_ASSIGN(t.CdEnd, row.non_negative(5, "end drag coefficient CdEnd"));
  DECK_TRY_ASSIGN(t.CaEnd, row.non_negative(6, "end added-mass coefficient CaEnd"));
  return t;
}

}  // namespace

Status parse_line_types(const Section& s, const std::string& file, Deck& deck) {
  for (const Row& row : data_rows(s, file)) {
    Expected<LineType> t = line_type(row);
    if (!t) return t.error();
    if (Status u = check_unique_name(row, deck.line_types, "line type"); !u) return u;
    deck.line_types.push_back(std::move(*t));
  }
  return ok_status();
}

Status parse_rod_types(const Section& s, const std::string& file, Deck& deck) {
  for (const Row& row : data_rows(s, file)) {
    Expected<RodType> t = rod_type(row);
    if (!t) return t.error();
    if (Status u = check_unique_name(row, deck.rod_types, "rod type"); !u) return u;
    deck.rod_types.push_back(std::move(*t));
  }
  return ok_status();
}

}  // namespace vivfarm::deck
