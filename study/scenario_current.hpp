// A current file perturbed for one scenario of a robust study: the same table, every
// velocity scaled by the scenario's factor and depth tilt, and (for a dynamic current) its
// time axis shifted. The text is written in shortest round-trip form, so reading it back
// gives exactly the values computed here, on every machine (compiled with
// -ffp-contract=off, as the rest of the study library).
#pragma once

#include <string>
#include <string_view>

#include "base/expected.hpp"

namespace vivfarm::study {

struct CurrentPerturbation {
  double scale = 1.0;     // every velocity times this
  double shear = 0.0;     // and times 1 + shear (z - z_mid) / (z_top - z_bottom)
  double time_shift = 0;  // s: the scenario's u(z, t) is the file's u(z, t - shift), clamped to its rows
  bool identity() const { return scale == 1.0 && shear == 0.0 && time_shift == 0.0; }
};

// The perturbed text of a MoorDyn current file of `kind` (1 steady, 2 dynamic). The
// identity gives the text unchanged; a time shift of a steady profile is refused.
// `note` goes into the file's first (ignored) header line, saying what the scenario is.
Expected<std::string> perturbed_current(std::string_view text, int kind, const std::string& name,
                                        const CurrentPerturbation& p, const std::string& note);

}  // namespace vivfarm::study
