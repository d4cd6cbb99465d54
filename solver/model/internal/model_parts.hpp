// The steps of build_model (model_builder.cpp), one kind of deck object each, in the order
// it runs them. Each appends its objects to the Model, in deck order, and refuses a record
// naming its deck row.
#pragma once

#include <map>
#include <string>

#include "base/expected.hpp"
#include "solver/deck/deck.hpp"
#include "solver/model/model.hpp"

namespace vivfarm::model {

// Deck ids to indices into Model::points and Model::rods.
struct DeckIndex {
  std::map<int, int> point, rod;
};

// "file:line" of a deck record ("deck" for one made in code).
std::string where(const deck::SourceLoc& loc);
inline Vec3 to_vec(const deck::Vec3& a) { return Vec3(a[0], a[1], a[2]); }

// Water, seabed and friction from OPTIONS; WtrDpth must be given.
Status set_environment(const deck::Deck& deck, Model& m);
// Points: free, fixed or coupled (held where the deck puts them), or on a fixed body.
Status add_points(const deck::Deck& deck, Model& m, DeckIndex& index);
// Rods: free, fixed or coupled (held), with their rod types.
Status add_rods(const deck::Deck& deck, Model& m, DeckIndex& index);
// Sliders: a free point on a rod, along a direction not parallel to it. Needs points and rods.
Status add_sliders(const deck::Deck& deck, Model& m, const DeckIndex& index);
// Lines with their line types and ends. Their internal nodes' positions and lift phases come
// first in the state, line by line; sets n_pos and n_phase to what they take.
Status add_lines(const deck::Deck& deck, Model& m, const DeckIndex& index);
// The rest of the state after the lines': free points without a slider (3 each), free rods
// (6), sliders (1), in that order; n_pos grows by what they take.
void lay_out_state(Model& m);
// Every free point needs mass (its own, added, or half of each attached segment's), or its
// acceleration is undefined.
Status check_free_point_masses(const deck::Deck& deck, const Model& m);

}  // namespace vivfarm::model
