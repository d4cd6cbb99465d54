#include "solver/model/internal/model_parts.hpp"

namespace vivfarm::model {

void lay_out_state(Model& m) {
  for (auto& p : m.points)
    if (p.free && p.slider < 0) {
      p.state_offset = m.n_pos;
      m.n_pos += 3;
    }
  for (auto& r : m.rods)
    if (r.free) {
      r.state_offset = m.n_pos;
      m.n_pos += 6;
    }
  for (auto& s : m.sliders) {
    s.state_offset = m.n_pos;
    m.n_pos += 1;
  }
}

Status check_free_point_masses(const deck::Deck& deck, const Model& m) {
  for (size_t k = 0; k < m.points.size(); ++k) {
    const auto& p = m.points[k];
    if (!p.free) continue;
    double attached_mass = 0;
    for (const auto& l : m.lines)
      for (const auto* e : {&l.end_a, &l.end_b})
        if (e->at_point(static_cast<int>(k))) attached_mass += 0.5 * l.w * l.seg_length;
    if (p.mass + m.env.rho_w * p.volume * p.Ca + attached_mass <= 0)
      return Error{where(deck.points[k].loc) + ": free point " + std::to_string(p.deck_id) +
                   " has no mass (neither its own nor of attached lines)"};
  }
  return ok_status();
}

}  // namespace vivfarm::model
