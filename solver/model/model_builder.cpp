#include "solver/model/model_builder.hpp"

#include "solver/model/internal/model_parts.hpp"
#include "solver/model/run_memory.hpp"

namespace vivfarm::model {

std::string where(const deck::SourceLoc& loc) {
  if (loc.file.empty()) return "deck";
  return loc.file + ":" + std::to_string(loc.line);
}

Status set_environment(const deck::Deck& deck, Model& m) {
  const auto& o = deck.options;
  m.env.rho_w = o.WtrDnsty;
  m.env.g = o.g;
  m.env.depth = o.WtrDpth;
  m.env.kBot = o.kBot;
  m.env.cBot = o.cBot;
  m.env.mu_friction = o.FrictionCoefficient;
  m.env.fric_damp = o.FricDamp;
  m.env.stat_dyn_fric = o.StatDynFricScale;
  if (!(m.env.depth > 0))
    return Error{where({deck.path.string(), 0}) + ": OPTIONS: WtrDpth must be given and positive"};
  return ok_status();
}

bool is_chord(const deck::Deck& deck, const deck::Line& line) {
  if (line.num_segs != 1) return false;
  const auto free_end = [&](const deck::LineEnd& e) {
    if (e.kind != deck::LineEnd::Kind::Point) return false;
    const deck::Point* p = deck.find_point(e.id);
    return p != nullptr && p->attachment == deck::Attachment::Free;
  };
  return free_end(line.end_a) || free_end(line.end_b);
}

Expected<Model> build_model(const deck::Deck& deck, const current::CurrentField& current) {
  if (auto too_big = run_memory_problem(deck)) return *too_big;
  Model m;
  m.current = current;
  if (Status s = set_environment(deck, m); !s) return s.error();
  DeckIndex index;
  if (Status s = add_points(deck, m, index); !s) return s.error();
  if (Status s = add_rods(deck, m, index); !s) return s.error();
  if (Status s = add_sliders(deck, m, index); !s) return s.error();
  if (Status s = add_lines(deck, m, index); !s) return s.error();
  lay_out_state(m);
  if (Status s = check_free_point_masses(deck, m); !s) return s.error();
  return m;
}

}  // namespace vivfarm::model
