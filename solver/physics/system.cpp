#include "solver/physics/system.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "solver/physics/catenary.hpp"
#include "solver/physics/point_loads.hpp"

namespace vivfarm::physics {

using model::EndRef;

System::System(const model::Model& m) : model_(m), current_(m.current) {
  line_work_.resize(m.lines.size());
  viv_memory_.resize(m.lines.size());
  for (size_t k = 0; k < m.lines.size(); ++k) {
    line_work_[k].resize(m.lines[k].n_segs);
    viv_memory_[k].assign(static_cast<size_t>(std::max(0, m.lines[k].n_segs - 1)), VivNodeMemory{});
  }
  rod_kin_.resize(m.rods.size());
  rod_loads_.resize(m.rods.size());
  rod_sliders_.resize(m.rods.size());
  for (size_t k = 0; k < m.sliders.size(); ++k)
    rod_sliders_[static_cast<size_t>(m.sliders[k].rod)].push_back(static_cast<int>(k));
  point_r_.assign(m.points.size(), Vec3::Zero());
  point_v_.assign(m.points.size(), Vec3::Zero());
  point_force_.assign(m.points.size(), Vec3::Zero());
  point_mass_.assign(m.points.size(), Mat3::Zero());
  slider_frame_.assign(m.sliders.size(), SliderFrame{});
  slider_chords_ = find_slider_chords(m);
  is_split_chord_.assign(m.lines.size(), 0);
  for (const auto& c : slider_chords_) is_split_chord_[static_cast<size_t>(c.line)] = 1;
  for (size_t r = 0; r < m.rods.size(); ++r)
    if (!rod_sliders_[r].empty())
      chord_flows_.emplace_back(m, static_cast<int>(r), rod_sliders_[r], slider_chords_);
  carried_of_point_.assign(m.points.size(), -1);
  for (auto& cp : find_carried_points(m)) {
    carried_of_point_[static_cast<size_t>(cp.point)] = static_cast<int>(carried_flows_.size());
    for (const int j : cp.lines) is_split_chord_[static_cast<size_t>(j)] = 1;
    carried_flows_.emplace_back(m, std::move(cp));
  }
  carried_q_.assign(carried_flows_.size(), Vec3::Zero());
  rod_mass_alone_.assign(m.rods.size(), Mat6::Zero());
}

void System::reset_viv_memory() {
  for (auto& v : viv_memory_)
    for (auto& n : v) n = VivNodeMemory{};
}

void System::keep_last_accelerations_for_viv() {
  for (size_t k = 0; k < viv_memory_.size(); ++k)
    for (size_t i = 0; i < viv_memory_[k].size(); ++i) viv_memory_[k][i].acc_prev = line_work_[k].acc[i + 1];
}

namespace {

// Of the mass per length: a line's weight in water this small is zero to rounding.
constexpr double kNeutralFraction = 1e-9;

// A line whose ends are apart horizontally starts on its elastic catenary, as MoorDyn's
// Line::initialize lays it: the seabed under it when an end rests there (within 1e-5 of
// the depth), the arc lengths accumulated segment by segment; straight (as laid before)
// where the catenary gives up, or where the line's weight in water is zero to rounding (a
// neutrally buoyant line is straight; the catenary's equations divide by that weight).
void lay_on_catenary(const model::LineModel& line, const model::Environment& env, const Vec3& ra,
                     const Vec3& rb, StateVec& x) {
  const int N = line.n_segs;
  const Vec3 span = rb - ra;
  CatenaryInput c;
  c.XF = span.head<2>().norm();
  if (!(c.XF > kCatenarySpan) || N < 2 || !(line.EA > 0)) return;
  c.ZF = span.z();
  c.L = line.unstr_length > 0 ? line.unstr_length : line.seg_length * N;
  c.EA = line.EA;
  const double wet = line.w - env.rho_w * line.area;
  if (!(std::abs(wet) > kNeutralFraction * line.w)) return;
  c.W = wet * env.g;
  for (const Vec3* e : {&ra, &rb})
    if (e->z() <= -env.depth * (1.0 - c.tol)) c.seabed = true;
  std::vector<double> s(static_cast<size_t>(N) + 1, 0.0);
  for (size_t i = 1; i <= static_cast<size_t>(N); ++i) s[i] = s[i - 1] + c.L / N;
  s.back() = c.L;
  const auto p = catenary_profile(c, s);
  if (!p) return;
  const double cx = span.x() / c.XF, cy = span.y() / c.XF;
  for (int i = 1; i < N; ++i) {
    const auto k = static_cast<size_t>(i);
    x.segment<3>(line.state_offset + 3 * (i - 1)) = ra + Vec3(p->X[k] * cx, p->X[k] * cy, p->Z[k]);
  }
}

}  // namespace

StateVec System::initial_state() const {
  const auto& m = model_;
  StateVec x = StateVec::Zero(m.state_size());
  for (const auto& line : m.lines) {
    const auto end_pos = [&](const EndRef& e) -> Vec3 {
      switch (e.kind) {
        case EndRef::Kind::RodA:
          return m.rods[static_cast<size_t>(e.index)].r_a0;
        case EndRef::Kind::RodB:
          return m.rods[static_cast<size_t>(e.index)].r_b0;
        default: {
          const auto& p = m.points[static_cast<size_t>(e.index)];
          if (p.slider >= 0) {
            const auto& s = m.sliders[static_cast<size_t>(p.slider)];
            const auto& rod = m.rods[static_cast<size_t>(s.rod)];
            const Vec3 e_ax = (rod.r_b0 - rod.r_a0).normalized();
            return 0.5 * (rod.r_a0 + rod.r_b0) + s.s0 * slider_frame(s.ref_dir, e_ax).n;
          }
          return p.r0;
        }
      }
    };
    const auto line_end = [&](const EndRef& e) -> Vec3 {
      // MoorDyn v2.7.1 lays a line on a free rod's end B toward A + L B/|B| (the end its
      // Rod::setup quaternion, FromTwoVectors(q0, B), would give), though the rod itself
      // starts on its deck axis: reproduced only for comparisons.
      if (m.moordyn_rod_b_lines && e.kind == EndRef::Kind::RodB) {
        const auto& rod = m.rods[static_cast<size_t>(e.index)];
        if (rod.free && rod.r_b0.norm() > 0) return rod.r_a0 + rod.length * rod.r_b0.normalized();
      }
      return end_pos(e);
    };
    const Vec3 ra = line_end(line.end_a), rb = line_end(line.end_b);
    for (int i = 1; i < line.n_segs; ++i)
      x.segment<3>(line.state_offset + 3 * (i - 1)) = ra + (rb - ra) * (double(i) / line.n_segs);
    lay_on_catenary(line, m.env, ra, rb, x);
    // Lift phases start spread over [0, 2 pi): phi_i(0) = 2 pi i / N.
    for (int i = 1; i < line.n_segs; ++i)
      x[2 * m.n_pos + line.phase_offset + (i - 1)] = 2 * M_PI * i / line.n_segs;
  }
  for (const auto& p : m.points)
    if (p.state_offset >= 0) x.segment<3>(p.state_offset) = p.r0;
  for (const auto& rod : m.rods) {
    if (rod.state_offset < 0) continue;
    x.segment<3>(rod.state_offset) = 0.5 * (rod.r_a0 + rod.r_b0);
    x.segment<3>(rod.state_offset + 3) = (rod.r_b0 - rod.r_a0).normalized();
  }
  for (const auto& s : m.sliders) x[s.state_offset] = s.s0;
  return x;
}

double System::slider_offset(const StateVec& x, int k) const {
  return x[model_.sliders[static_cast<size_t>(k)].state_offset];
}

void System::unpack(const StateVec& x) {
  const auto& m = model_;
  const int nv = m.n_pos;
  for (size_t k = 0; k < m.rods.size(); ++k) {
    const auto& rod = m.rods[k];
    auto& kin = rod_kin_[k];
    kin.half_length = 0.5 * rod.length;
    if (rod.state_offset < 0) {
      kin.c = 0.5 * (rod.r_a0 + rod.r_b0);
      kin.e = (rod.r_b0 - rod.r_a0).normalized();
      kin.v.setZero();
      kin.w.setZero();
    } else {
      kin.c = x.segment<3>(rod.state_offset);
      kin.e = x.segment<3>(rod.state_offset + 3).normalized();
      kin.v = x.segment<3>(nv + rod.state_offset);
      kin.w = x.segment<3>(nv + rod.state_offset + 3);
    }
  }
  for (size_t k = 0; k < m.points.size(); ++k) {
    const auto& p = m.points[k];
    if (p.slider >= 0) {
      const auto& s = m.sliders[static_cast<size_t>(p.slider)];
      const auto& kin = rod_kin_[static_cast<size_t>(s.rod)];
      auto& f = slider_frame_[static_cast<size_t>(p.slider)];
      f = slider_frame(s.ref_dir, kin.e);
      const double sv = x[s.state_offset], sd = x[nv + s.state_offset];
      point_r_[k] = kin.c + sv * f.n;
      point_v_[k] = kin.v + sd * f.n + sv * (f.R * kin.w);
    } else if (p.state_offset >= 0) {
      point_r_[k] = x.segment<3>(p.state_offset);
      point_v_[k] = x.segment<3>(nv + p.state_offset);
    } else {
      point_r_[k] = p.r0;
      point_v_[k].setZero();
    }
  }
  for (size_t k = 0; k < m.lines.size(); ++k) {
    const auto& line = m.lines[k];
    auto& w = line_work_[k];
    const int N = line.n_segs;
    const auto set_end = [&](const EndRef& e, int node, bool is_a) {
      bool clamped = false;
      if (e.on_rod()) {
        const auto& kin = rod_kin_[static_cast<size_t>(e.index)];
        const bool rod_a = e.kind == EndRef::Kind::RodA;
        w.r[node] = rod_a ? kin.end_a() : kin.end_b();
        w.rd[node] = kin.velocity_at(w.r[node]);
        // The line leaves the rod along the rod's outward axis.
        const Vec3 outward = rod_a ? Vec3(-kin.e) : kin.e;
        w.q[node] = is_a ? outward : Vec3(-outward);
        clamped = true;
      } else {
        w.r[node] = point_r_[static_cast<size_t>(e.index)];
        w.rd[node] = point_v_[static_cast<size_t>(e.index)];
      }
      (is_a ? w.clamped_a : w.clamped_b) = clamped;
    };
    set_end(line.end_a, 0, true);
    set_end(line.end_b, N, false);
    for (int i = 1; i < N; ++i) {
      w.r[i] = x.segment<3>(line.state_offset + 3 * (i - 1));
      w.rd[i] = x.segment<3>(nv + line.state_offset + 3 * (i - 1));
    }
  }
}

void System::kinematics(const StateVec& x) { unpack(x); }

void System::derivative(double t, const StateVec& x, StateVec& dxdt, const EvalOptions& opt) {
  const auto& m = model_;
  const int nv = m.n_pos;
  const int nph = 2 * nv;
  dxdt.setZero(x.size());
  unpack(x);

  LineEvalOptions lo;
  lo.t = t;
  lo.viv_on = opt.viv_on;
  lo.drag_scale = opt.drag_scale;
  lo.rms_weight = opt.rms_weight;
  lo.advance_memory = opt.advance_memory;

  current_.update(t);
  power_ = {};
  for (size_t k = 0; k < m.lines.size(); ++k) {
    const auto& line = m.lines[k];
    auto& w = line_work_[k];
    lo.memory_state = m.viv_memory_in_state ? x.data() + m.memory_offset() + 2 * line.phase_offset : nullptr;
    lo.rms_memory = opt.rms_memory;
    lo.axial = !(opt.split_chords && is_split_chord_[k]);
    lo.axial_damping = !(opt.damping_off && (*opt.damping_off)[k]);
    evaluate_line(line, m, current_, x.data() + nph + line.phase_offset, viv_memory_[k], lo, w);
    if (m.viv_memory_in_state) {
      const int off = m.memory_offset() + 2 * line.phase_offset;
      for (int j = 0; j < 2 * (line.n_segs - 1); ++j)
        dxdt[off + j] = (line.viv && opt.viv_on) ? w.memory_rate[static_cast<size_t>(j)] : 0.0;
    }
    const int N = line.n_segs;
    for (int i = 1; i < N; ++i) {
      const Vec3& a = w.acc[i];
      dxdt.segment<3>(line.state_offset + 3 * (i - 1)) = w.rd[i];
      dxdt.segment<3>(nv + line.state_offset + 3 * (i - 1)) = a;
      if (line.viv)
        dxdt[nph + line.phase_offset + (i - 1)] = opt.viv_on ? w.phase_rate[static_cast<size_t>(i - 1)] : 0.0;
    }
    if (line.is_cable) {
      for (int i = 0; i <= N; ++i) {
        power_.viv += w.lift[i].y() * w.rd[i].y();
        power_.drag += w.drag[i].y() * w.rd[i].y();
      }
    }
  }

  // Points: own loads plus the end nodes of every attached line.
  for (size_t k = 0; k < m.points.size(); ++k) {
    const auto own = point_own_loads(m.points[k], m.env, current_, point_r_[k], point_v_[k], opt.drag_scale);
    point_mass_[k] = own.mass;
    point_force_[k] = own.force;
  }
  for (auto& loads : rod_loads_) {
    loads = RodLoads{};
    loads.moordyn_inertia = m.moordyn_rod_inertia;
  }
  for (size_t k = 0; k < m.rods.size(); ++k)
    if (m.rods[k].state_offset >= 0)
      add_rod_own_loads(m.rods[k], m, current_, rod_kin_[k], opt.drag_scale, rod_loads_[k]);

  for (size_t k = 0; k < m.lines.size(); ++k) {
    const auto& line = m.lines[k];
    const auto& w = line_work_[k];
    const auto give_end = [&](const EndRef& e, int node, const Vec3& moment) {
      if (e.on_rod()) {
        const auto rk = static_cast<size_t>(e.index);
        if (m.rods[rk].state_offset < 0) return;
        rod_loads_[rk].add_point_mass(rod_kin_[rk], w.r[node], w.mass[node]);
        rod_loads_[rk].add_force(rod_kin_[rk], w.r[node], w.force[node]);
        if (m.rod_end_moments) rod_loads_[rk].add_moment(moment);
      } else {
        const auto pk = static_cast<size_t>(e.index);
        point_force_[pk] += w.force[node];
        point_mass_[pk] += w.mass[node];
      }
    };
    give_end(line.end_a, 0, w.end_moment_a);
    give_end(line.end_b, line.n_segs, w.end_moment_b);
  }

  for (size_t k = 0; k < m.points.size(); ++k) {
    const auto& p = m.points[k];
    if (p.state_offset < 0 || (opt.split_chords && carried_of_point_[k] >= 0)) continue;
    dxdt.segment<3>(p.state_offset) = point_v_[k];
    dxdt.segment<3>(nv + p.state_offset) = point_mass_[k].inverse() * point_force_[k];
  }

  // In the split cable flow: the rods' own mass matrices, for the chords'
  // flows; then each carried point becomes part of its rod.
  if (opt.split_chords) {
    for (size_t k = 0; k < m.rods.size(); ++k) rod_mass_alone_[k] = rod_loads_[k].mass;
    for (const auto& flow : carried_flows_) {
      const auto& cp = flow.point();
      const auto rk = static_cast<size_t>(cp.rod), pk = static_cast<size_t>(cp.point);
      carry_point(rod_kin_[rk], point_r_[pk], point_mass_[pk], point_force_[pk], rod_loads_[rk]);
    }
  }

  // Free rods, each solved together with the sliders riding on it (system_rods.cpp).
  for (size_t k = 0; k < m.rods.size(); ++k) solve_rod(k, x, dxdt, opt);

  // Carried points move with their rods: a_p = a_c + alpha_perp x rho + w x (w x rho),
  // and q = M_p a_p - f_p is the force the rod exerts on the point to carry it.
  if (opt.split_chords) {
    for (size_t i = 0; i < carried_flows_.size(); ++i) {
      const auto& cp = carried_flows_[i].point();
      const auto& rod = m.rods[static_cast<size_t>(cp.rod)];
      const auto& kin = rod_kin_[static_cast<size_t>(cp.rod)];
      const auto& p = m.points[static_cast<size_t>(cp.point)];
      const auto pk = static_cast<size_t>(cp.point);
      const Vec3 rho = point_r_[pk] - kin.c;
      const Vec3 a_c = dxdt.segment<3>(nv + rod.state_offset),
                 alpha = dxdt.segment<3>(nv + rod.state_offset + 3);
      const Vec3 a_p = a_c + (alpha - alpha.dot(kin.e) * kin.e).cross(rho) + kin.w.cross(kin.w.cross(rho));
      dxdt.segment<3>(p.state_offset) = kin.v + kin.w.cross(rho);
      dxdt.segment<3>(nv + p.state_offset) = a_p;
      carried_q_[i] = point_mass_[pk] * a_p - point_force_[pk];
    }
  }
}

int System::advance_chord_flows(StateVec& x, double tau) {
  int substeps = 0;
  const auto count = [&](int n) {
    if (n < 0)
      chord_substeps_ran_out_ = true;  // the flow left its part of x NaN
    else
      substeps += n;
  };
  for (auto& flow : chord_flows_)
    count(flow.advance(x, tau, rod_mass_alone_[static_cast<size_t>(flow.rod())], point_mass_));
  for (size_t i = 0; i < carried_flows_.size(); ++i) {
    auto& flow = carried_flows_[i];
    const auto& cp = flow.point();
    count(flow.advance(x, tau, rod_mass_alone_[static_cast<size_t>(cp.rod)],
                       point_mass_[static_cast<size_t>(cp.point)], carried_q_[i]));
  }
  return substeps;
}

}  // namespace vivfarm::physics
