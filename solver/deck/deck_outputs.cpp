// The OUTPUTS section: channel names, any number per row, as MoorDyn v2 reads
// them (FAIRTEN1, ANCHTEN1, POINT3PX, LINE1N15FX, L1N2PX, ROD1NAPZ, BODY1RX...).
// A channel naming an object that does not exist is an error (MoorDyn would
// index past its lists); a name MoorDyn would drop with a warning is dropped
// with a warning here.
#include <initializer_list>

#include "solver/deck/internal/deck_parse.hpp"
#include "solver/deck/internal/deck_words.hpp"

namespace vivfarm::deck {
namespace {

constexpr std::string_view kQuantities[] = {
    "PX",  "PY",  "PZ",  "RX", "RY",  "RZ",   "VX",   "VY", "VZ", "RVX", "RVY", "RVZ", "AX", "AY", "AZ",
    "RAX", "RAY", "RAZ", "T",  "TEN", "TENA", "TENB", "FX", "FY", "FZ",  "MX",  "MY",  "MZ", "SUB"};

bool is_quantity(std::string_view q) {
  for (std::string_view k : kQuantities)
    if (q == k) return true;
  return false;
}

bool one_of(const std::string& s, std::initializer_list<std::string_view> options) {
  for (std::string_view o : options)
    if (s == o) return true;
  return false;
}

enum class Verdict { Keep, Drop };

// Drops a channel the way MoorDyn does, with the reason as a warning.
Verdict drop(const Row& row, Deck& deck, const std::string& name, std::string_view why) {
  deck.warnings.push_back(
      text::located(row.loc().file, row.number(),
                    "output channel '" + name + "' " + std::string(why) + "; dropped, as MoorDyn drops it"));
  return Verdict::Drop;
}

Expected<Verdict> check_channel(const Row& row, Deck& deck, const std::string& name) {
  const auto runs_opt = word_runs(name);
  if (!runs_opt || runs_opt->size() < 2)
    return drop(row, deck, name, "is not of the form <object><n><quantity>");
  const std::vector<std::string>& runs = *runs_opt;
  const std::string& kind = runs[0];
  const auto id = text::parse_int(runs[1]);
  if (!id) return drop(row, deck, name, "has no object number");

  auto missing = [&](std::string_view what, std::size_t count) -> Error {
    return row.expected("an output channel naming an existing " + std::string(what) + " (there " +
                            (count == 1 ? "is 1" : "are " + std::to_string(count)) + ")",
                        name);
  };
  const Line* line = nullptr;
  for (const Line& l : deck.lines)
    if (l.id == *id) line = &l;
  const Rod* rod = deck.find_rod(*id);

  if (one_of(kind, {"FAIRTEN", "ANCHTEN"})) {
    if (runs.size() != 2) return drop(row, deck, name, "has text after the line number");
    if (line == nullptr) return missing("line", deck.lines.size());
    return Verdict::Keep;
  }
  const bool is_line = one_of(kind, {"L", "LINE"});
  const bool is_rod = one_of(kind, {"R", "ROD"});
  const bool is_point = one_of(kind, {"P", "POINT", "C", "CON"});
  const bool is_body = one_of(kind, {"B", "BODY"});
  if (!(is_line || is_rod || is_point || is_body))
    return drop(row, deck, name, "names no Line, Point, Rod or Body");
  if (is_line && line == nullptr) return missing("line", deck.lines.size());
  if (is_rod && rod == nullptr) return missing("rod", deck.rods.size());
  if (is_point && deck.find_point(*id) == nullptr) return missing("point", deck.points.size());
  if (is_body) {
    bool found = false;
    for (const Body& b : deck.bodies) found = found || b.id == *id;
    if (!found) return missing("body", deck.bodies.size());
  }

  std::string quantity;
  if (runs.size() == 3) {
    quantity = runs[2];
    if ((is_line || is_rod) && (quantity.rfind("NA", 0) == 0 || quantity.rfind("NB", 0) == 0) &&
        is_quantity(quantity.substr(2)))
      quantity = quantity.substr(2);
  } else if (runs.size() == 5 && (is_line || is_rod) && runs[2] == "N") {
    const auto node = text::parse_int(runs[3]);
    const int segs = is_line ? line->num_segs : rod->num_segs;
    if (!node || *node < 0 || *node > segs)
      return row.expected("a node number from 0 to " + std::to_string(segs) + " (" +
                              (is_line ? "line " : "rod ") + std::to_string(*id) + " has " +
                              std::to_string(segs) + " segments)",
                          name);
    quantity = runs[4];
  } else {
    return drop(row, deck, name, "is not of the form <object><n>[N<node>]<quantity>");
  }
  if (!is_quantity(quantity)) return drop(row, deck, name, "has an unknown quantity");
  return Verdict::Keep;
}

}  // namespace

Status parse_outputs(const Section& s, const std::string& file, Deck& deck) {
  for (const Row& row : data_rows(s, file)) {
    for (const std::string& name : row.fields()) {
      if (text::iequals(name, "END")) return ok_status();  // MoorDyn v1's terminator
      Expected<Verdict> v = check_channel(row, deck, name);
      if (!v) return v.error();
      if (*v == Verdict::Keep) deck.outputs.push_back(name);
    }
  }
  return ok_status();
}

}  // namespace vivfarm::deck
