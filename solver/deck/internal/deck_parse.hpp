// Section parsers used by read_deck_text. Each fills its part of the Deck from
// one Section; references between sections are checked afterwards, once every
// section is read, because MoorDyn finds sections wherever they are.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "base/expected.hpp"
#include "solver/deck/deck.hpp"
#include "solver/deck/internal/deck_sections.hpp"

// Assigns the value of an Expected to `target`, or returns its error.
#define DECK_TRY_ASSIGN(target, expr)                   \
  do {                                                  \
    auto deck_try_value = (expr);                       \
    if (!deck_try_value) return deck_try_value.error(); \
    (target) = *deck_try_value;                         \
  } while (0)

namespace vivfarm::deck {

// One data row being read: its fields and where it came from, so that every
// complaint names the file, the line and the offending text.
class Row {
 public:
  Row(const std::string& file, const text::NumberedLine& line);

  const std::vector<std::string>& fields() const { return fields_; }
  std::size_t size() const { return fields_.size(); }
  const std::string& operator[](std::size_t i) const { return fields_[i]; }
  int number() const { return line_; }
  SourceLoc loc() const { return {file_, line_}; }
  std::string text() const { return text_; }

  // Column i (0-based) named `what` as a finite number / integer.
  Expected<double> real(std::size_t i, std::string_view what) const;
  Expected<int> integer(std::size_t i, std::string_view what) const;
  // As real(), and value >= 0 (or > 0 if strictly).
  Expected<double> non_negative(std::size_t i, std::string_view what) const;
  Expected<double> positive(std::size_t i, std::string_view what) const;

  Error expected(std::string_view what, std::string_view got) const;
  Error expected_columns(std::string_view counts, std::string_view layout) const;

 private:
  std::string file_;
  int line_;
  std::string text_;
  std::vector<std::string> fields_;
};

std::vector<Row> data_rows(const Section& section, const std::string& file);

Status parse_line_types(const Section& s, const std::string& file, Deck& deck);
Status parse_rod_types(const Section& s, const std::string& file, Deck& deck);
Status parse_bodies(const Section& s, const std::string& file, Deck& deck);
Status parse_rods(const Section& s, const std::string& file, Deck& deck);
Status parse_points(const Section& s, const std::string& file, Deck& deck);
Status parse_lines(const Section& s, const std::string& file, Deck& deck);
Status parse_sliders(const Section& s, const std::string& file, Deck& deck);
Status parse_options(const Section& s, const std::string& file, Deck& deck);
// Needs lines, rods, points and bodies already read, to check the objects named.
Status parse_outputs(const Section& s, const std::string& file, Deck& deck);

// Without dtM, checks that MoorDyn's CFL step (deck_time_step.hpp) is not 0, refused at the
// OPTIONS row; warns when CFL is given beside dtM (ignored). The deck's dtM is left as given:
// a run takes the CFL step from the deck as it is then (run/step_plan.hpp). Needs lines and
// line types read and checked, and Options::section_at set.
Status check_time_step(Deck& deck);

// Cross-section checks: types, points, rods and bodies referenced exist;
// sliders hold free points on free rods.
Status check_references(const Deck& deck);

// Ids of bodies, rods, points and lines: MoorDyn indexes them by position, so
// they must run 1, 2, 3... in file order. `items` are those already read.
template <class Item>
Status check_next_id(const Row& row, int id, const std::vector<Item>& items, std::string_view what) {
  for (const Item& it : items) {
    if (it.id == id)
      return row.expected("a unique " + std::string(what) + " id (" + std::string(what) + " " +
                              std::to_string(id) + " is already defined at line " +
                              std::to_string(it.loc.line) + ")",
                          row[0]);
  }
  const int next = static_cast<int>(items.size()) + 1;
  if (id != next)
    return row.expected(std::string(what) + " id " + std::to_string(next) +
                            " (ids run 1, 2, 3... in file order, as MoorDyn numbers them)",
                        row[0]);
  return ok_status();
}

}  // namespace vivfarm::deck
