#include "solver/model/model_builder.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>

namespace vivfarm::model {
namespace {

std::string where(const deck::SourceLoc& loc) {
  if (loc.file.empty()) return "deck";
  return loc.file + ":" + std::to_string(loc.line);
}

Vec3 to_vec(const deck::Vec3& a) { return Vec3(a[0], a[1], a[2]); }

bool is_free_point(const deck::Deck& deck, int id) {
  const auto* p = deck.find_point(id);
  return p && p->attachment == deck::Attachment::Free;
}

}  // namespace

bool is_chord(const deck::Deck& deck, const deck::Line& line) {
  if (line.num_segs != 1) return false;
  const auto free_end = [&](const deck::LineEnd& e) {
    return e.kind == deck::LineEnd::Kind::Point && is_free_point(deck, e.id);
  };
  return free_end(line.end_a) || free_end(line.end_b);
}

Expected<Model> build_model(const deck::Deck& deck, const current::CurrentField& current) {
  Model m;
  const auto& o = deck.options;
  m.env.rho_w = o.WtrDnsty;
  m.env.g = o.g;
  m.env.depth = o.WtrDpth;
  m.env.kBot = o.kBot;
  m.env.cBot = o.cBot;
  m.env.mu_friction = o.FrictionCoefficient;
  m.env.fric_damp = o.FricDamp;
  m.env.stat_dyn_fric = o.StatDynFricScale;
  m.current = current;
  if (!(m.env.depth > 0))
    return Error{where({deck.path.string(), 0}) + ": OPTIONS: WtrDpth must be given and positive"};

  std::map<int, int> point_index, rod_index;
  for (const auto& p : deck.points) {
    PointModel pm;
    pm.deck_id = p.id;
    if (p.attachment == deck::Attachment::Free) {
      pm.free = true;
    } else if (p.attachment == deck::Attachment::Body) {
      const deck::Body* body = nullptr;
      for (const auto& b : deck.bodies)
        if (b.id == p.body_id) body = &b;
      if (!body)
        return Error{where(p.loc) + ": point " + std::to_string(p.id) + " is attached to body " +
                     std::to_string(p.body_id) + ", which the deck does not define"};
      // A coupled body has no host program to move it: it is held at its deck pose.
      if (body->attachment != deck::Attachment::Fixed && body->attachment != deck::Attachment::Coupled)
        return Error{where(body->loc) + ": only fixed (or coupled, held) bodies are simulated (body " +
                     std::to_string(body->id) + ")"};
      // Fixed body: rotate the body-frame position by roll, pitch, yaw (deg) and translate.
      const double d2r = std::numbers::pi / 180;
      const auto& ps = body->pose;
      const Eigen::Matrix3d R =
          (Eigen::AngleAxisd(ps[5] * d2r, Vec3::UnitZ()) * Eigen::AngleAxisd(ps[4] * d2r, Vec3::UnitY()) *
           Eigen::AngleAxisd(ps[3] * d2r, Vec3::UnitX()))
              .toRotationMatrix();
      pm.r0 = Vec3(ps[0], ps[1], ps[2]) + R * to_vec(p.pos);
    } else if (p.attachment != deck::Attachment::Fixed && p.attachment != deck::Attachment::Coupled) {
      return Error{where(p.loc) + ": point " + std::to_string(p.id) +
                   ": only Fixed, Free, Coupled (held) and body points are simulated"};
    }
    if (p.attachment != deck::Attachment::Body) pm.r0 = to_vec(p.pos);
    pm.mass = p.mass;
    pm.volume = p.volume;
    pm.CdA = p.CdA;
    pm.Ca = p.Ca;
    point_index[p.id] = static_cast<int>(m.points.size());
    m.points.push_back(pm);
  }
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
    rod_index[r.id] = static_cast<int>(m.rods.size());
    m.rods.push_back(rm);
  }
  for (const auto& s : deck.sliders) {
    auto pi = point_index.find(s.point_id);
    auto ri = rod_index.find(s.rod_id);
    if (pi == point_index.end() || !m.points[static_cast<size_t>(pi->second)].free)
      return Error{where(s.loc) + ": slider " + std::to_string(s.id) + ": point " +
                   std::to_string(s.point_id) + " is not a free point"};
    if (ri == rod_index.end())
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

  int n_pos = 0, n_phase = 0;
  for (const auto& l : deck.lines) {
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
    const auto resolve = [&](const deck::LineEnd& e, EndRef& out) -> Status {
      if (e.kind == deck::LineEnd::Kind::Point) {
        auto it = point_index.find(e.id);
        if (it == point_index.end())
          return Error{where(l.loc) + ": line " + std::to_string(l.id) + " is attached to point " +
                       std::to_string(e.id) + ", which POINTS does not define"};
        out.index = it->second;
        out.kind = m.points[static_cast<size_t>(it->second)].free ? EndRef::Kind::FreePoint
                                                                  : EndRef::Kind::FixedPoint;
      } else {
        auto it = rod_index.find(e.id);
        if (it == rod_index.end())
          return Error{where(l.loc) + ": line " + std::to_string(l.id) + " is attached to rod " +
                       std::to_string(e.id) + ", which RODS does not define"};
        out.index = it->second;
        out.kind = e.kind == deck::LineEnd::Kind::RodA ? EndRef::Kind::RodA : EndRef::Kind::RodB;
      }
      return ok_status();
    };
    if (auto s = resolve(l.end_a, lm.end_a); !s) return s.error();
    if (auto s = resolve(l.end_b, lm.end_b); !s) return s.error();
    lm.state_offset = n_pos;
    n_pos += 3 * (lm.n_segs - 1);
    lm.phase_offset = n_phase;
    n_phase += lm.n_segs - 1;
    m.lines.push_back(lm);
  }
  for (auto& p : m.points)
    if (p.free && p.slider < 0) {
      p.state_offset = n_pos;
      n_pos += 3;
    }
  for (auto& r : m.rods)
    if (r.free) {
      r.state_offset = n_pos;
      n_pos += 6;
    }
  for (auto& s : m.sliders) {
    s.state_offset = n_pos;
    n_pos += 1;
  }
  m.n_pos = n_pos;
  m.n_phase = n_phase;

  // Every free object needs mass, or its acceleration is undefined.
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
  return m;
}

}  // namespace vivfarm::model
