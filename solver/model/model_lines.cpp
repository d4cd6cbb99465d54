#include <cmath>
#include <numbers>

#include "solver/model/internal/model_parts.hpp"
#include "solver/model/model_builder.hpp"

namespace vivfarm::model {
namespace {

// What one end of line `l` is fastened to, by its index in the model.
Status resolve_end(const deck::Line& l, const deck::LineEnd& e, const Model& m, const DeckIndex& index,
                   EndRef& out) {
  if (e.kind == deck::LineEnd::Kind::Point) {
    auto it = index.point.find(e.id);
    if (it == index.point.end())
      return Error{where(l.loc) + ": line " + std::to_string(l.id) + " is attached to point " +
                   std::to_string(e.id) + ", which POINTS does not define"};
    out.index = it->second;
    out.kind =
        m.points[static_cast<size_t>(it->second)].free ? EndRef::Kind::FreePoint : EndRef::Kind::FixedPoint;
  } else {
    auto it = index.rod.find(e.id);
    if (it == index.rod.end())
      return Error{where(l.loc) + ": line " + std::to_string(l.id) + " is attached to rod " +
                   std::to_string(e.id) + ", which RODS does not define"};
    out.index = it->second;
    out.kind = e.kind == deck::LineEnd::Kind::RodA ? EndRef::Kind::RodA : EndRef::Kind::RodB;
  }
  return ok_status();
}

// A line's properties from its type; refuses a type the deck lacks and a line without
// segments, length, or mass on its internal nodes.
Expected<LineModel> line_of(const deck::Deck& deck, const deck::Line& l) {
  LineModel lm;
  lm.deck_id = l.id;
  const auto* type = deck.find_line_type(l.type);
  if (!type)
    return Error{where(l.loc) + ": line " + std::to_string(l.id) + " uses line type '" + l.type +
                 "', which LINE TYPES does not define"};
  if (l.num_segs < 1)
    return Error{where(l.loc) + ": line " + std::to_string(l.id) + ": NumSegs must be at least 1"};
  if (!(l.unstretched_length > 0))
    return Error{where(l.loc) + ": line " + std::to_string(l.id) + ": UnstrLen must be positive"};
  lm.n_segs = l.num_segs;
  lm.seg_length = l.unstretched_length / l.num_segs;
  lm.unstr_length = l.unstretched_length;
  lm.d = type->diameter;
  lm.area = std::numbers::pi / 4 * lm.d * lm.d;
  lm.w = type->mass_per_length;
  lm.EA = type->EA;
  // BA < 0: a damping ratio of the segment's critical damping (MoorDyn's rule).
  lm.BA = type->BA < 0 ? -type->BA * lm.seg_length * std::sqrt(type->EA * type->mass_per_length) : type->BA;
  lm.EI = type->EI;
  lm.Cd = type->Cd;
  lm.Ca = type->Ca;
  lm.CdAx = type->CdAx;
  lm.CaAx = type->CaAx;
  lm.viv = type->has_viv && type->Cl > 0;
  lm.Cl = type->Cl;
  lm.dF = type->dF;
  lm.cF = type->cF;
  lm.outputs = l.outputs;
  lm.is_cable = !is_chord(deck, l);
  if (lm.n_segs > 1 && lm.w <= 0)
    return Error{where(l.loc) + ": line " + std::to_string(l.id) +
                 " has internal nodes but no mass (Mass/m must be > 0 when NumSegs > 1)"};
  return lm;
}

}  // namespace

Status add_lines(const deck::Deck& deck, Model& m, const DeckIndex& index) {
  int n_pos = 0, n_phase = 0;
  for (const auto& l : deck.lines) {
    auto lm = line_of(deck, l);
    if (!lm) return lm.error();
    if (Status s = resolve_end(l, l.end_a, m, index, lm->end_a); !s) return s;
    if (Status s = resolve_end(l, l.end_b, m, index, lm->end_b); !s) return s;
    lm->state_offset = n_pos;
    n_pos += 3 * (lm->n_segs - 1);
    lm->phase_offset = n_phase;
    n_phase += lm->n_segs - 1;
    m.lines.push_back(std::move(*lm));
  }
  m.n_pos = n_pos;
  m.n_phase = n_phase;
  return ok_status();
}

}  // namespace vivfarm::model
