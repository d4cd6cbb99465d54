// Named numeric fields of a Deck, for study overrides and derived fields.
//   line_type.<name>.<field>  diameter mass_per_length EA BA EI Cd Ca CdAx CaAx Cl dF cF
//   rod_type.<name>.<field>   diameter mass_per_length Cd Ca CdEnd CaEnd
//   point.<id>.<field>        mass volume CdA Ca x y z
//   line.<id>.<field>         unstretched_length (also length, UnstrLen), num_segs
//   rod.<id>.<field>          xa ya za xb yb zb num_segs
//   option.<keyword>          any numeric OPTIONS keyword, MoorDyn aliases accepted
// Field names match case-insensitively; type names and ids exactly. Values
// are checked as the reader checks the deck (EA > 0, num_segs a whole number
// >= 1, Currents 0/1/2...). Setting Cl, dF or cF turns a line type's VIV on.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "base/expected.hpp"
#include "solver/deck/deck.hpp"

namespace vivfarm::deck {

Status apply_override(Deck& deck, std::string_view path, double value);

// The one spelling of a path: the field's own name (any case or alias matches it), an id
// as a plain integer (point.03 is point.3), an option by its canonical keyword; so that two
// spellings of one field compare equal. Unchanged when the path does not parse.
std::string canonical_path(std::string_view path);
Expected<double> read_field(const Deck& deck, std::string_view path);

// Every path the deck has, in deck order (for listings and tests).
std::vector<std::string> override_paths(const Deck& deck);

}  // namespace vivfarm::deck
