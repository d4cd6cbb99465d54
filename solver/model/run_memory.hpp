// Whether a run of a deck fits in memory, estimated from the deck before a model, a system or
// an integrator allocates anything: a deck that asks for the impossible (NumSegs 1e8) is
// refused at its row instead of growing until an allocation fails.
#pragma once

#include <optional>

#include "base/expected.hpp"
#include "solver/deck/deck.hpp"

namespace vivfarm::model {

// More state values than this are refused on any machine: at about 200 bytes of memory
// each (run_memory_bytes) they need 20 GB, and a run of them would take weeks.
inline constexpr double kMaxStateValues = 1e8;
// The share of the machine's physical memory a run may be estimated to need.
inline constexpr double kMemoryShare = 0.5;

// The state values of a model of the deck (Model::state_size(), counted in a double, for
// the auto scheme's form, which has the most) and the bytes a run of it holds at once: its
// state vectors (the integrator's stages, the relaxation's sums, the step's start and
// derivative) and the evaluations' per-node arrays (physics::LineWork, the VIV memory).
struct RunMemory {
  double state_values = 0;
  double bytes = 0;
};
RunMemory run_memory(const deck::Deck& deck);

// Why a run of the deck would not fit (more than kMaxStateValues, or more than kMemoryShare
// of this machine's memory), naming the row of the line or rod with the most segments;
// none when it fits.
std::optional<Error> run_memory_problem(const deck::Deck& deck);

}  // namespace vivfarm::model
