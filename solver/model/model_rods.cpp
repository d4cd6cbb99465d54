#include "solver/model/internal/model_parts.hpp"

namespace vivfarm::model {

Status add_rods(const deck::Deck& deck, Model& m, DeckIndex& index) {
  for (const auto& r : deck.rods) {
    RodModel rm;
    rm.deck_id = r.id;
    if (r.attachment == deck::Attachment::Free)
      rm.free = true;
    else if (r.attachment != deck::Attachment::Fixed && r.attachment != deck::Attachment::Coupled)
      return Error{where(r.loc) + ": rod " + std::to_string(r.id) +
                   ": only Fixed, Free and Coupled (held) rods are simulated"};
    const auto* type = deck.find_rod_type(r.type);
    if (!type)
      return Error{where(r.loc) + ": rod " + std::to_string(r.id) + " uses rod type '" + r.type +
                   "', which ROD TYPES does not define"};
    rm.r_a0 = to_vec(r.end_a);
    rm.r_b0 = to_vec(r.end_b);
    rm.length = (rm.r_b0 - rm.r_a0).norm();
    if (!(rm.length > 0)) return Error{where(r.loc) + ": rod " + std::to_string(r.id) + " has zero length"};
    rm.n_segs = r.num_segs;
    rm.d = type->diameter;
    rm.w = type->mass_per_length;
    rm.Cd = type->Cd;
    rm.Ca = type->Ca;
    rm.CdEnd = type->CdEnd;
    rm.CaEnd = type->CaEnd;
    rm.outputs = r.outputs;
    index.rod[r.id] = static_cast<int>(m.rods.size());
    m.rods.push_back(rm);
  }
  return ok_status();
}

Status add_sliders(const deck::Deck& deck, Model& m, const DeckIndex& index) {
  for (const auto& s : deck.sliders) {
    auto pi = index.point.find(s.point_id);
    auto ri = index.rod.find(s.rod_id);
    if (pi == index.point.end() || !m.points[static_cast<size_t>(pi->second)].free)
      return Error{where(s.loc) + ": slider " + std::to_string(s.id) + ": point " +
                   std::to_string(s.point_id) + " is not a free point"};
    if (ri == index.rod.end())
      return Error{where(s.loc) + ": slider " + std::to_string(s.id) + ": rod " + std::to_string(s.rod_id) +
                   " is not defined"};
    auto& pm = m.points[static_cast<size_t>(pi->second)];
    if (pm.slider >= 0)
      return Error{where(s.loc) + ": point " + std::to_string(s.point_id) + " already rides on a slider"};
    SliderModel sm;
    sm.deck_id = s.id;
    sm.point = pi->second;
    sm.rod = ri->second;
    sm.ref_dir = to_vec(s.ref_dir);
    const auto& rod = m.rods[static_cast<size_t>(sm.rod)];
    const Vec3 e = (rod.r_b0 - rod.r_a0) / rod.length;
    const Vec3 u = sm.ref_dir - sm.ref_dir.dot(e) * e;
    if (u.norm() < 1e-9 * sm.ref_dir.norm() || sm.ref_dir.norm() == 0)
      return Error{where(s.loc) + ": slider " + std::to_string(s.id) +
                   ": reference direction is parallel to rod " + std::to_string(s.rod_id)};
    const Vec3 n = u.normalized();
    // The mass starts where the deck puts it, projected onto the slider.
    sm.s0 = (pm.r0 - 0.5 * (rod.r_a0 + rod.r_b0)).dot(n);
    pm.slider = static_cast<int>(m.sliders.size());
    m.sliders.push_back(sm);
  }
  return ok_status();
}

}  // namespace vivfarm::model
