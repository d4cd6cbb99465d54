#include "solver/physics/line_forces.hpp"

#include <cmath>
#include <numbers>

namespace vivfarm::physics {

void LineWork::resize(int n) {
  const auto nodes = static_cast<size_t>(n + 1);
  r.assign(nodes, Vec3::Zero());
  rd.assign(nodes, Vec3::Zero());
  q.assign(nodes, Vec3::UnitZ());
  qs.assign(static_cast<size_t>(n), Vec3::UnitZ());
  lstr.assign(static_cast<size_t>(n), 0.0);
  force.assign(nodes, Vec3::Zero());
  drag.assign(nodes, Vec3::Zero());
  lift.assign(nodes, Vec3::Zero());
  phase_rate.assign(static_cast<size_t>(n > 1 ? n - 1 : 0), 0.0);
  mass.assign(nodes, Mat3::Zero());
  acc.assign(nodes, Vec3::Zero());
  damping_force.assign(nodes, Vec3::Zero());
  crossflow.assign(nodes, Vec3::Zero());
  vp_mag.assign(nodes, 0.0);
  cos_phase.assign(nodes, 1.0);
  sin_phase.assign(nodes, 0.0);
  phase_trig.assign(nodes, PhaseTrig{});
  memory_rate.assign(static_cast<size_t>(n > 1 ? 2 * (n - 1) : 0), 0.0);
}

double curvature(double length, const Vec3& q1, const Vec3& q2) {
  const double c = q1.dot(q2);
  if (c >= 1.0) return 0.0;
  return 4.0 / length * std::sqrt(0.5 * (1.0 - c));
}

namespace {

constexpr double kPi = std::numbers::pi;

// Bending: the moment EI*kappa at a node becomes a force couple on its
// neighbours, perpendicular to each adjacent segment, in the bending plane.
void add_bending(const model::LineModel& line, LineWork& w) {
  const int N = line.n_segs;
  const double EI = line.EI;
  const Vec3* const q = w.q.data();
  const Vec3* const qs = w.qs.data();
  const double* const lstr = w.lstr.data();
  Vec3* const force = w.force.data();
  w.end_moment_a.setZero();
  w.end_moment_b.setZero();
  for (int i = 0; i <= N; ++i) {
    double kappa;
    Vec3 p;
    if (i == 0) {
      if (!w.clamped_a) continue;
      kappa = curvature(lstr[0], q[0], qs[0]);
      p = q[0].cross(qs[0]);
    } else if (i == N) {
      if (!w.clamped_b) continue;
      kappa = curvature(lstr[N - 1], qs[N - 1], q[N]);
      p = qs[N - 1].cross(q[N]);
    } else {
      kappa = curvature(lstr[i - 1] + lstr[i], qs[i - 1], qs[i]);
      p = qs[i - 1].cross(qs[i]);
    }
    const double pn = p.norm();
    if (kappa == 0.0 || pn == 0.0) continue;
    p *= 1.0 / pn;
    const double M = kappa * EI;  // N m
    if (i > 0) {
      const Vec3 f = qs[i - 1].cross(p) * (M / lstr[i - 1]);
      force[i - 1] += f;
      force[i] -= f;
    }
    if (i < N) {
      const Vec3 f = qs[i].cross(p) * (M / lstr[i]);
      force[i + 1] += f;
      force[i] -= f;
    }
    if (i == 0) w.end_moment_a = p * M;
    if (i == N) w.end_moment_b = -p * M;
  }
}

}  // namespace

// Thorsen's synchronisation: the lift phase runs at the vortex-shedding
// frequency, pulled towards the phase of the node's cross-flow motion
// phi_y = atan2(-ydd/rms(ydd), yd/rms(yd)). Two forms of the running mean squares:
// MoorDyn's (stored once per step, with the previous evaluation's acceleration)
// and the continuous one (d ms/dt = (y^2 - ms)/T as state, this evaluation's acceleration).
// inv_ma is 1 / a of the internal nodes' mass matrix a I + b q q^T.
void update_lift_phases(const model::LineModel& line, std::vector<VivNodeMemory>& memory,
                        const LineEvalOptions& opt, bool split_damping, double inv_ma, LineWork& w) {
  const int N = line.n_segs;
  const double inv_T = 1.0 / opt.rms_memory;
  const double rate_scale = 2 * kPi / line.d;
  const Vec3* const rd = w.rd.data();
  const Vec3* const acc = w.acc.data();
  const Vec3* const crossflow = w.crossflow.data();
  const double* const vp = w.vp_mag.data();
  const double* const cos_phase = w.cos_phase.data();
  const double* const sin_phase = w.sin_phase.data();
  double* const phase_rate = w.phase_rate.data();
  double* const memory_rate = w.memory_rate.data();
  for (int i = 1; i < N; ++i) {
    const auto k = static_cast<size_t>(i - 1);
    VivNodeMemory& mem = memory[k];
    const Vec3& c = crossflow[i];
    const double yd = rd[i].dot(c);
    double ydd, ms_yd, ms_ydd;
    if (opt.memory_state) {
      // With the damping split off, its share of the acceleration along c: c is
      // normal to the tangent q, so (M^-1 F_d).c = F_d.c / a (M = a I + b q q^T).
      ydd = split_damping ? acc[i].dot(c) + inv_ma * w.damping_force[i].dot(c) : acc[i].dot(c);
      ms_yd = opt.memory_state[2 * k];
      ms_ydd = opt.memory_state[2 * k + 1];
      memory_rate[2 * k] = (yd * yd - ms_yd) * inv_T;
      memory_rate[2 * k + 1] = (ydd * ydd - ms_ydd) * inv_T;
    } else {
      ydd = mem.acc_prev.dot(c);
      const double a = opt.rms_weight;
      ms_yd = (1 - a) * mem.ms_yd + a * yd * yd;
      ms_ydd = (1 - a) * mem.ms_ydd + a * ydd * ydd;
      if (opt.advance_memory) {
        mem.ms_yd = ms_yd;
        mem.ms_ydd = ms_ydd;
      }
      mem.acc_prev = acc[i];
    }
    if (vp[i] <= 0) {
      phase_rate[k] = 0;
      continue;
    }
    // Only the sine and cosine of phi_y are needed.
    double X = yd, Y = -ydd;
    if (ms_yd > 0.0 && ms_ydd > 0.0) {
      X = yd / std::sqrt(ms_yd);
      Y = -ydd / std::sqrt(ms_ydd);
    }
    const double R = std::sqrt(X * X + Y * Y);
    const double inv_R = R > 0 ? 1.0 / R : 0.0;
    const double sin_py = Y * inv_R, cos_py = R > 0 ? X * inv_R : 1.0;
    const double sin_diff = sin_py * cos_phase[i] - cos_py * sin_phase[i];  // sin(phi_y - phi)
    phase_rate[k] = rate_scale * (line.cF + line.dF * sin_diff) * vp[i];
  }
}

void evaluate_line(const model::LineModel& line, const model::Model& m, const CurrentSnapshot& current,
                   const double* phi, std::vector<VivNodeMemory>& memory, const LineEvalOptions& opt,
                   LineWork& w) {
  const int N = line.n_segs;
  const auto& env = m.env;
  const double l = line.seg_length;
  const bool has_ei = line.EI > 0;
  // Raw views of the work arrays: stores through them cannot alias the vectors' own pointers.
  const Vec3* const r = w.r.data();
  const Vec3* const rd = w.rd.data();
  Vec3* const q = w.q.data();
  Vec3* const qs = w.qs.data();
  double* const lstr = w.lstr.data();
  Vec3* const force = w.force.data();

  for (int i = 1; i < N; ++i) {
    const Vec3 t = r[i + 1] - r[i - 1];
    q[i] = t * (1.0 / t.norm());
  }
  if (!w.clamped_a || !has_ei) q[0] = (r[1] - r[0]).normalized();
  if (!w.clamped_b || !has_ei) q[N] = (r[N] - r[N - 1]).normalized();

  for (int i = 0; i <= N; ++i) force[i].setZero();

  const bool split_damping = opt.axial && !opt.axial_damping && line.viv && opt.viv_on;
  if (split_damping)
    for (int i = 0; i <= N; ++i) w.damping_force[i].setZero();
  // Axial spring (tension only) and damping on the strain rate, per segment.
  const double EA_l = opt.axial ? line.EA / l : 0.0;
  const double BA_l = opt.axial && opt.axial_damping ? line.BA / l : 0.0;
  for (int i = 0; i < N; ++i) {
    const Vec3 dr = r[i + 1] - r[i];
    const double ls = dr.norm();
    lstr[i] = ls;
    qs[i] = dr * (1.0 / ls);
    const double ldot = qs[i].dot(rd[i + 1] - rd[i]);  // m/s
    double T = ls > l ? EA_l * (ls - l) : 0.0;
    T += BA_l * ldot;
    const Vec3 f = T * qs[i];
    force[i] += f;
    force[i + 1] -= f;
    if (split_damping) {
      const Vec3 fd = (line.BA / l * ldot) * qs[i];
      w.damping_force[i] += fd;
      w.damping_force[i + 1] -= fd;
    }
  }

  if (has_ei) add_bending(line, w);

  const double A = line.area;
  const double rho_w = env.rho_w;
  const double seabed = -env.depth;
  const double Cd = line.Cd * opt.drag_scale;
  const double CdAx_pi = line.CdAx * opt.drag_scale * kPi;
  const bool viv = line.viv && opt.viv_on;
  Vec3* const drag = w.drag.data();
  Vec3* const lift = w.lift.data();
  if (viv) {
    // The lift phases' sine and cosine in one pass (physics/phase_trig.hpp), so
    // that the node loop below has no calls in it.
    double* const cph = w.cos_phase.data();
    double* const sph = w.sin_phase.data();
    PhaseTrig* const trig = w.phase_trig.data();
    for (int i = 1; i < N; ++i) trig[i].eval(phi[i - 1], sph[i], cph[i]);
  }
  for (int i = 0; i <= N; ++i) {
    // A node stands for half of each adjacent segment; all fully submerged.
    const double len = (i == 0 || i == N) ? 0.5 * l : l;  // m
    const double m_i = line.w * len;                      // kg
    const double v_i = A * len;                           // m^3
    const Vec3 qi = q[i];
    if (i == 0 || i == N) {
      // End nodes hand their mass to the point or rod they hang on.
      const NodeMass nm = node_mass(line, rho_w, len);
      w.mass[i] = nm.a * Mat3::Identity() + nm.b * (qi * qi.transpose());
    }

    Vec3 F = force[i];
    F.z() -= env.g * (m_i - rho_w * v_i);

    const Vec3 ri = r[i], rdi = rd[i];
    const Vec3 vrel = current.at(ri.z()) - rdi;
    const double vql = vrel.dot(qi);
    const Vec3 vq = vql * qi;
    const Vec3 vp = vrel - vq;
    const double vp_mag = vp.norm();
    const double half_rho_d_len = 0.5 * rho_w * line.d * len;
    const Vec3 Fd = half_rho_d_len * (Cd * vp_mag * vp + CdAx_pi * std::abs(vql) * vq);
    drag[i] = Fd;
    F += Fd;

    lift[i].setZero();
    if (viv && i > 0 && i < N) {
      w.vp_mag[i] = vp_mag;
      if (vp_mag > 0) {
        const Vec3 qxvp = qi.cross(vp);
        w.crossflow[i] = qxvp * (1.0 / vp_mag);
        const double c = w.cos_phase[i];
        const Vec3 L = (half_rho_d_len * line.Cl * vp_mag * c) * qxvp;
        lift[i] = L;
        F += L;
      } else {
        w.crossflow[i].setZero();
      }
    }

    if (ri.z() < seabed) {
      const double fz = ((seabed - ri.z()) * env.kBot - rdi.z() * env.cBot) * line.d * len;
      F.z() += fz;
      if (env.mu_friction > 0) {
        const double v_h = std::hypot(rdi.x(), rdi.y());
        if (v_h > 0) {
          const double f_max = std::abs(fz) * env.mu_friction;
          double f = v_h * env.mu_friction * env.fric_damp;
          if (f > env.stat_dyn_fric * f_max) f = f_max;
          F.x() -= f * rdi.x() / v_h;
          F.y() -= f * rdi.y() / v_h;
        }
      }
    }
    force[i] = F;
  }

  // Internal nodes: a = M^-1 F with M = a I + b q q^T, inverted in closed form.
  {
    const NodeMass nm = node_mass(line, rho_w, l);
    const double ratio = nm.b / (nm.a + nm.b), inv_ma = 1.0 / nm.a;
    Vec3* const acc = w.acc.data();
    for (int i = 1; i < N; ++i) acc[i] = (force[i] - ratio * q[i].dot(force[i]) * q[i]) * inv_ma;
    if (viv) update_lift_phases(line, memory, opt, split_damping, inv_ma, w);
  }
}

}  // namespace vivfarm::physics
