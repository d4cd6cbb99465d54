// Builds the immutable Model from a deck and a current field, checking every
// reference. Errors name the deck file and line of the offending record.
#pragma once

#include "base/expected.hpp"
#include "solver/current/current_field.hpp"
#include "solver/deck/deck.hpp"
#include "solver/model/model.hpp"

namespace vivfarm::model {

Expected<Model> build_model(const deck::Deck& deck, const current::CurrentField& current);

// A line is a BNES chord (not part of the cable's metrics) when it has one
// segment and one end on a free point that is not itself a cable end.
bool is_chord(const deck::Deck& deck, const deck::Line& line);

}  // namespace vivfarm::model
