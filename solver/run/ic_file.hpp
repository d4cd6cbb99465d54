// MoorDyn's fileIC: a whole-system state saved by MoorDyn-C v2 (MoorDyn_SaveState, or
// MoorPy's moorpy_ic), loaded over the start geometry before the relaxation, as MoorDyn
// loads it (after its objects' initialize(), whatever the relaxation, TmaxIC 0 included).
//
// Layout (MoorDyn v2.7.1's IO.cpp MakeFile/LoadFile and its state serialisation):
//   "MoorDyn" (7 bytes), major and minor version (1 byte each; files of 2.4 on are read);
//   n, a uint64: the number of 8-byte words that follow; then the words:
//   the number of instances, then per instance rows, cols and rows x cols values, row
//   major, each an IEEE 754 binary64 bit pattern; every word little endian.
// Instances in the order MoorDyn adds them to its integrator: every body (1 x 13), every
// rod (1 x 13: end A, quaternion x y z w, velocity of end A, angular velocity), every
// point (1 x 6: r, v), every line ((N-1) x 6, or x 7 with the lift phase when Cl > 0:
// each internal node's r, v [, phase]). Only free objects take their rows; the others
// stay where the deck holds them.
#pragma once

#include <filesystem>

#include "base/expected.hpp"
#include "solver/deck/deck.hpp"
#include "solver/model/model.hpp"
#include "solver/physics/system.hpp"

namespace vivfarm::run {

// Overwrites the free objects' part of x (positions, velocities, lift phases) with the
// file's. Errors name the file and what does not fit the deck (instance count, a block's
// shape, with the object), or why it is not a MoorDyn state file.
Status load_ic_file(const std::filesystem::path& path, const deck::Deck& deck, const model::Model& m,
                    physics::StateVec& x);

}  // namespace vivfarm::run
