#include "solver/output/main_channels.hpp"

#include <optional>
#include <vector>

#include "solver/deck/internal/deck_words.hpp"
#include "solver/output/segment_forces.hpp"

namespace vivfarm::output {
namespace {

using model::Vec3;
using physics::StateVec;
using physics::System;

constexpr const char* kSupported =
    "supported: FAIRTEN<n>, ANCHTEN<n>, L<n>N<m>{PX,PY,PZ,VX,VY,VZ,FX,FY,FZ,T}, L<n>{TENA,TENB}, "
    "POINT<n>{PX,PY,PZ,VX,VY,VZ} (and FX,FY,FZ,T on a point that is not Free), "
    "ROD<n>[N<m>]{PX,PY,PZ,VX,VY,VZ}; "
    "see docs/outputs.md";

// What a channel reads: a component (axis 0..2) of position, velocity or net
// force, or a tension magnitude (at the named node, or at end A / end B).
struct Quantity {
  enum class Kind { Position, Velocity, Force, Tension, TensionA, TensionB };
  Kind kind = Kind::Position;
  int axis = 0;
};

std::optional<Quantity> parse_quantity(const std::string& q) {
  using K = Quantity::Kind;
  if (q.size() == 2 && q[1] >= 'X' && q[1] <= 'Z') {
    const int axis = q[1] - 'X';
    if (q[0] == 'P') return Quantity{K::Position, axis};
    if (q[0] == 'V') return Quantity{K::Velocity, axis};
    if (q[0] == 'F') return Quantity{K::Force, axis};
  }
  if (q == "T" || q == "TEN") return Quantity{K::Tension, 0};
  if (q == "TENA") return Quantity{K::TensionA, 0};
  if (q == "TENB") return Quantity{K::TensionB, 0};
  return std::nullopt;
}

std::string unit_of(const Quantity& q) {
  switch (q.kind) {
    case Quantity::Kind::Position:
      return "m";
    case Quantity::Kind::Velocity:
      return "m/s";
    default:
      return "N";
  }
}

// A channel's object, node and quantity after MoorDyn's letter/digit split.
struct ChannelWords {
  std::string object;       // FAIRTEN, ANCHTEN, L, LINE, POINT, ROD, ...
  int id = 0;               // deck id of the object
  std::optional<int> node;  // N<m>, NA (0) or NB (-1: the last node)
  std::string quantity;
};

std::optional<ChannelWords> split_channel(const std::string& name) {
  const auto runs = deck::word_runs(name);
  if (!runs || runs->size() < 2) return std::nullopt;
  ChannelWords w;
  w.object = (*runs)[0];
  try {
    w.id = std::stoi((*runs)[1]);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (runs->size() == 3) {
    w.quantity = (*runs)[2];
    const bool node_prefix =
        w.quantity.size() > 2 && (w.quantity.rfind("NA", 0) == 0 || w.quantity.rfind("NB", 0) == 0);
    if (node_prefix && parse_quantity(w.quantity.substr(2))) {
      w.node = w.quantity[1] == 'A' ? 0 : -1;
      w.quantity = w.quantity.substr(2);
    }
  } else if (runs->size() == 5 && (*runs)[2] == "N") {
    try {
      w.node = std::stoi((*runs)[3]);
    } catch (const std::exception&) {
      return std::nullopt;
    }
    w.quantity = (*runs)[4];
  } else if (runs->size() != 2) {
    return std::nullopt;
  }
  return w;
}

template <class Items>
int index_of_deck_id(const Items& items, int id) {
  for (std::size_t k = 0; k < items.size(); ++k)
    if (items[k].deck_id == id) return static_cast<int>(k);
  return -1;
}

class Resolver {
 public:
  Resolver(const deck::Deck& deck, const model::Model& model) : deck_(deck), model_(model) {}

  Expected<MainChannel> resolve(const std::string& name) const {
    const auto words = split_channel(name);
    if (!words) return unsupported(name, "is not of the form <object><n>[N<node>]<quantity>");
    const std::string& obj = words->object;
    if (obj == "FAIRTEN" || obj == "ANCHTEN") {
      const int li = index_of_deck_id(model_.lines, words->id);
      if (li < 0 || !words->quantity.empty()) return unsupported(name, "names no line of the deck");
      const bool end_b = obj == "FAIRTEN";
      return line_channel(name, li, end_b ? -1 : 0, Quantity{Quantity::Kind::Tension, 0});
    }
    const auto q = parse_quantity(words->quantity);
    if (obj == "L" || obj == "LINE") {
      const int li = index_of_deck_id(model_.lines, words->id);
      if (li < 0) return unsupported(name, "names no line of the deck");
      if (!q) return unsupported(name, "asks for a line quantity the writer does not compute");
      if (q->kind == Quantity::Kind::TensionA)
        return line_channel(name, li, 0, Quantity{Quantity::Kind::Tension, 0});
      if (q->kind == Quantity::Kind::TensionB)
        return line_channel(name, li, -1, Quantity{Quantity::Kind::Tension, 0});
      if (!words->node) return unsupported(name, "names no node of the line (L<n>N<m><quantity>)");
      const int n_segs = model_.lines[static_cast<std::size_t>(li)].n_segs;
      if (*words->node > n_segs) return unsupported(name, "names a node past the line's last node");
      return line_channel(name, li, *words->node, *q);
    }
    if (obj == "P" || obj == "POINT" || obj == "C" || obj == "CON") {
      const int pi = index_of_deck_id(model_.points, words->id);
      if (pi < 0) return unsupported(name, "names no point of the deck");
      if (!q || words->node || q->kind == Quantity::Kind::TensionA || q->kind == Quantity::Kind::TensionB)
        return unsupported(
            name, "asks for a point quantity the writer does not compute (PX..PZ, VX..VZ; FX..FZ, T)");
      if (q->kind == Quantity::Kind::Force || q->kind == Quantity::Kind::Tension)
        return point_force_channel(name, pi, *q);
      return point_channel(name, pi, *q);
    }
    if (obj == "R" || obj == "ROD") {
      const int ri = index_of_deck_id(model_.rods, words->id);
      if (ri < 0) return unsupported(name, "names no rod of the deck");
      if (!q || (q->kind != Quantity::Kind::Position && q->kind != Quantity::Kind::Velocity))
        return unsupported(name, "asks for a rod quantity the writer does not compute (only PX..PZ, VX..VZ)");
      const int n_segs = model_.rods[static_cast<std::size_t>(ri)].n_segs;
      int node = words->node.value_or(0);
      if (node == -1) node = n_segs;
      if (node > n_segs) return unsupported(name, "names a node past the rod's last node");
      return rod_channel(name, ri, node, *q);
    }
    return unsupported(name, "names an object the writer has no outputs for (bodies are fixed)");
  }

 private:
  Error unsupported(const std::string& name, const std::string& why) const {
    const std::string where = deck_.path.empty() ? "the deck's OUTPUTS" : "OUTPUTS of " + deck_.path.string();
    return Error{"output channel '" + name + "' in " + where + " " + why + " (" + kSupported + ")"};
  }

  // node -1 stands for the line's last node.
  MainChannel line_channel(const std::string& name, int li, int node, Quantity q) const {
    const auto k = static_cast<std::size_t>(li);
    const int i = node < 0 ? model_.lines[k].n_segs : node;
    const auto ii = static_cast<std::size_t>(i);
    MainChannel c{name, unit_of(q), {}};
    switch (q.kind) {
      case Quantity::Kind::Position:
        c.read = [k, ii, a = q.axis](double, const System& s, const StateVec&) {
          return s.lines()[k].r[ii][a];
        };
        break;
      case Quantity::Kind::Velocity:
        c.read = [k, ii, a = q.axis](double, const System& s, const StateVec&) {
          return s.lines()[k].rd[ii][a];
        };
        break;
      case Quantity::Kind::Force:
        c.read = [k, ii, a = q.axis](double, const System& s, const StateVec&) {
          return s.lines()[k].force[ii][a];
        };
        break;
      default:
        c.read = [k, i](double, const System& s, const StateVec&) {
          return node_tension(s.model().lines[k], s.lines()[k], i);
        };
        break;
    }
    return c;
  }

  Expected<MainChannel> point_channel(const std::string& name, int pi, Quantity q) const {
    const auto k = static_cast<std::size_t>(pi);
    MainChannel c{name, unit_of(q), {}};
    if (q.kind == Quantity::Kind::Position) {
      c.read = [k, a = q.axis](double, const System& s, const StateVec&) {
        return s.point_positions()[k][a];
      };
      return c;
    }
    auto velocity = point_velocity_reader(model_, pi);
    if (!velocity) return unsupported(name, "cannot be written: " + velocity.error().message);
    c.read = [v = std::move(*velocity), a = q.axis](double, const System& s, const StateVec& x) {
      return v(s, x)[a];
    };
    return c;
  }

  // A point's net force as MoorDyn sums a Coupled point's: the net force on every line end node
  // at the point (what the lines put on it) plus its own weight and buoyancy. MoorDyn v2.7.1
  // writes 0 for a Fixed point (it never computes fixed objects: its issue #331); here it is
  // the anchor load. A held point's drag is left out, so one with a drag area is refused; a
  // Free point's own equation is the System's (not exposed).
  Expected<MainChannel> point_force_channel(const std::string& name, int pi, Quantity q) const {
    const auto& p = model_.points[static_cast<std::size_t>(pi)];
    if (p.free)
      return unsupported(name, "asks for the net force of a Free point, which the writer does not compute");
    if (p.CdA > 0)
      return unsupported(
          name,
          "asks for the net force of a point with a drag area (CdA > 0), which the writer does not compute");
    std::vector<std::pair<std::size_t, std::size_t>> ends;  // (line, node)
    for (std::size_t l = 0; l < model_.lines.size(); ++l) {
      const auto& line = model_.lines[l];
      if (line.end_a.at_point(pi)) ends.emplace_back(l, 0);
      if (line.end_b.at_point(pi)) ends.emplace_back(l, static_cast<std::size_t>(line.n_segs));
    }
    const Vec3 own(0, 0, (model_.env.rho_w * p.volume - p.mass) * model_.env.g);
    const bool magnitude = q.kind == Quantity::Kind::Tension;
    MainChannel c{name, "N", {}};
    c.read = [ends, own, magnitude, a = q.axis](double, const System& s, const StateVec&) {
      Vec3 f = own;
      for (const auto& [l, node] : ends) f += s.lines()[l].force[node];
      return magnitude ? f.norm() : f[a];
    };
    return c;
  }

  MainChannel rod_channel(const std::string& name, int ri, int node, Quantity q) const {
    const auto k = static_cast<std::size_t>(ri);
    const double frac = static_cast<double>(node) / model_.rods[k].n_segs;
    MainChannel c{name, unit_of(q), {}};
    const bool velocity = q.kind == Quantity::Kind::Velocity;
    c.read = [k, frac, velocity, a = q.axis](double, const System& s, const StateVec&) {
      const auto& kin = s.rods()[k];
      const Vec3 p = kin.end_a() + frac * (kin.end_b() - kin.end_a());
      return velocity ? kin.velocity_at(p)[a] : p[a];
    };
    return c;
  }

  const deck::Deck& deck_;
  const model::Model& model_;
};

}  // namespace

Expected<PointVelocityReader> point_velocity_reader(const model::Model& model, int point) {
  for (std::size_t l = 0; l < model.lines.size(); ++l) {
    const auto& line = model.lines[l];
    for (const bool at_b : {false, true}) {
      const model::EndRef& e = at_b ? line.end_b : line.end_a;
      if (e.on_rod() || e.index != point) continue;
      const auto node = static_cast<std::size_t>(at_b ? line.n_segs : 0);
      return PointVelocityReader(
          [l, node](const System& s, const StateVec&) { return s.lines()[l].rd[node]; });
    }
  }
  const auto& p = model.points[static_cast<std::size_t>(point)];
  if (!p.free) return PointVelocityReader([](const System&, const StateVec&) { return Vec3(Vec3::Zero()); });
  if (p.state_offset >= 0) {
    const int off = model.n_pos + p.state_offset;
    return PointVelocityReader([off](const System&, const StateVec& x) { return Vec3(x.segment<3>(off)); });
  }
  return Error{"point " + std::to_string(p.deck_id) +
               " slides on a rod and no line hangs on it; the System does not expose its velocity"};
}

Expected<std::vector<MainChannel>> resolve_main_channels(const deck::Deck& deck, const model::Model& model) {
  const Resolver resolver(deck, model);
  std::vector<MainChannel> out;
  for (const std::string& name : deck.outputs) {
    auto c = resolver.resolve(name);
    if (!c) return c.error();
    out.push_back(std::move(*c));
  }
  return out;
}

}  // namespace vivfarm::output
