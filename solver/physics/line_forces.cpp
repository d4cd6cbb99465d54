#include "physics/line_forces.hpp"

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
  crossflow.assign(nodes, Vec3::Zero());
  vp_mag.assign(nodes, 0.0);
  cos_phase.assign(nodes, 1.0);
  sin_phase.assign(nodes, 0.0);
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
  w.end_moment_a.setZero();
  w.end_moment_b.setZero();
  for (int i = 0; i <= N; ++i) {
    double kappa;
    Vec3 p;
    if (i == 0) {
      if (!w.clamped_a) continue;
      kappa = curvature(w.lstr[0], w.q[0], w.qs[0]);
      p = w.q[0].cross(w.qs[0]);
    } else if (i == N) {
      if (!w.clamped_b) continue;
      kappa = curvature(w.lstr[N - 1], w.qs[N - 1], w.q[N]);
      p = w.qs[N - 1].cross(w.q[N]);
    } else {
      kappa = curvature(w.lstr[i - 1] + w.lstr[i], w.qs[i - 1], w.qs[i]);
      p = w.qs[i - 1].cross(w.qs[i]);
    }
    const double pn = p.norm();
    if (kappa == 0.0 || pn == 0.0) continue;
    p /= pn;
    const double M = kappa * EI;  // N m
    if (i > 0) {
      const Vec3 f = w.qs[i - 1].cross(p) * (M / w.lstr[i - 1]);
      w.force[i - 1] += f;
      w.force[i] -= f;
    }
    if (i < N) {
      const Vec3 f = w.qs[i].cross(p) * (M / w.lstr[i]);
      w.force[i + 1] += f;
      w.force[i] -= f;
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
void update_lift_phases(const model::LineModel& line, const double* phi, std::vector<VivNodeMemory>& memory,
                        const LineEvalOptions& opt, LineWork& w) {
  const int N = line.n_segs;
  for (int i = 1; i < N; ++i) {
    const auto k = static_cast<size_t>(i - 1);
    VivNodeMemory& mem = memory[k];
    const Vec3& c = w.crossflow[i];
    const double yd = w.rd[i].dot(c);
    double ydd, ms_yd, ms_ydd;
    if (opt.memory_state) {
      ydd = w.acc[i].dot(c);
      ms_yd = opt.memory_state[2 * k];
      ms_ydd = opt.memory_state[2 * k + 1];
      w.memory_rate[2 * k] = (yd * yd - ms_yd) / opt.rms_memory;
      w.memory_rate[2 * k + 1] = (ydd * ydd - ms_ydd) / opt.rms_memory;
    } else {
      ydd = mem.acc_prev.dot(c);
      const double a = opt.rms_weight;
      ms_yd = (1 - a) * mem.ms_yd + a * yd * yd;
      ms_ydd = (1 - a) * mem.ms_ydd + a * ydd * ydd;
      if (opt.advance_memory) {
        mem.ms_yd = ms_yd;
        mem.ms_ydd = ms_ydd;
      }
      mem.acc_prev = w.acc[i];
    }
    if (w.vp_mag[i] <= 0) {
      w.phase_rate[k] = 0;
      continue;
    }
    // Only the sine and cosine of phi_y are needed.
    double X = yd, Y = -ydd;
    if (ms_yd > 0.0 && ms_ydd > 0.0) {
      X = yd / std::sqrt(ms_yd);
      Y = -ydd / std::sqrt(ms_ydd);
    }
    const double R = std::sqrt(X * X + Y * Y);
    const double sin_py = R > 0 ? Y / R : 0.0, cos_py = R > 0 ? X / R : 1.0;
    const double sin_diff = sin_py * w.cos_phase[i] - cos_py * w.sin_phase[i];  // sin(phi_y - phi)
    w.phase_rate[k] = 2 * kPi * (line.cF + line.dF * sin_diff) * w.vp_mag[i] / line.d;
  }
}

void evaluate_line(const model::LineModel& line, const model::Model& m, const CurrentSnapshot& current,
                   const double* phi,
                   std::vector<VivNodeMemory>& memory, const LineEvalOptions& opt,
                   LineWork& w) {
  const int N = line.n_segs;
  const auto& env = m.env;
  const double l = line.seg_length;
  const bool has_ei = line.EI > 0;

  for (int i = 1; i < N; ++i) w.q[i] = (w.r[i + 1] - w.r[i - 1]).normalized();
  if (!w.clamped_a || !has_ei) w.q[0] = (w.r[1] - w.r[0]).normalized();
  if (!w.clamped_b || !has_ei) w.q[N] = (w.r[N] - w.r[N - 1]).normalized();

  for (int i = 0; i <= N; ++i) w.force[i].setZero();

  // Axial spring (tension only) and damping on the strain rate, per segment.
  for (int i = 0; i < N; ++i) {
    const Vec3 dr = w.r[i + 1] - w.r[i];
    const double ls = dr.norm();
    w.lstr[i] = ls;
    w.qs[i] = dr / ls;
    const double ldot = w.qs[i].dot(w.rd[i + 1] - w.rd[i]);  // m/s
    double T = ls > l ? line.EA * (ls - l) / l : 0.0;
    T += line.BA * ldot / l;
    const Vec3 f = T * w.qs[i];
    w.force[i] += f;
    w.force[i + 1] -= f;
  }

  if (has_ei) add_bending(line, w);

  const double A = line.area;
  const double rho_w = env.rho_w;
  const double seabed = -env.depth;
  const double Cd = line.Cd * opt.drag_scale;
  const double CdAx = line.CdAx * opt.drag_scale;
  const bool viv = line.viv && opt.viv_on;
  for (int i = 0; i <= N; ++i) {
    // A node stands for half of each adjacent segment; all fully submerged.
    const double len = (i == 0 || i == N) ? 0.5 * l : l;  // m
    const double m_i = line.w * len;                      // kg
    const double v_i = A * len;                           // m^3
    const Vec3& q = w.q[i];
    // M = a I + b q q^T: transverse added mass Ca, tangential CaAx.
    if (i == 0 || i == N) {
      // End nodes hand their mass to the point or rod they hang on.
      const double ma = m_i + rho_w * v_i * line.Ca;
      const double mb = rho_w * v_i * (line.CaAx - line.Ca);
      w.mass[i] = ma * Mat3::Identity() + mb * (q * q.transpose());
    }

    Vec3& F = w.force[i];
    F.z() -= env.g * (m_i - rho_w * v_i);

    const Vec3 vrel = current.at(w.r[i].z()) - w.rd[i];
    const double vql = vrel.dot(q);
    const Vec3 vq = vql * q;
    const Vec3 vp = vrel - vq;
    const double vp_mag = vp.norm();
    const double half_rho_d_len = 0.5 * rho_w * line.d * len;
    w.drag[i] = half_rho_d_len * (Cd * vp_mag * vp + CdAx * kPi * std::abs(vql) * vq);
    F += w.drag[i];

    w.lift[i].setZero();
    if (viv && i > 0 && i < N) {
      w.vp_mag[i] = vp_mag;
      w.crossflow[i] = vp_mag > 0 ? Vec3(q.cross(vp) / vp_mag) : Vec3::Zero();
      if (vp_mag > 0) {
        w.cos_phase[i] = std::cos(phi[i - 1]);
        w.sin_phase[i] = std::sin(phi[i - 1]);
        w.lift[i] = (half_rho_d_len * line.Cl * vp_mag * w.cos_phase[i]) * q.cross(vp);
        F += w.lift[i];
      }
    }

    if (w.r[i].z() < seabed) {
      const double fz = ((seabed - w.r[i].z()) * env.kBot - w.rd[i].z() * env.cBot) * line.d * len;
      F.z() += fz;
      if (env.mu_friction > 0) {
        const double v_h = std::hypot(w.rd[i].x(), w.rd[i].y());
        if (v_h > 0) {
          const double f_max = std::abs(fz) * env.mu_friction;
          double f = v_h * env.mu_friction * env.fric_damp;
          if (f > env.stat_dyn_fric * f_max) f = f_max;
          F.x() -= f * w.rd[i].x() / v_h;
          F.y() -= f * w.rd[i].y() / v_h;
        }
      }
    }
  }

  // Internal nodes: a = M^-1 F with M = a I + b q q^T, inverted in closed form.
  for (int i = 1; i < N; ++i) {
    const double len = l;
    const double m_i = line.w * len, v_i = A * len;
    const double ma = m_i + rho_w * v_i * line.Ca;
    const double mb = rho_w * v_i * (line.CaAx - line.Ca);
    const Vec3& q = w.q[i];
    const Vec3& F = w.force[i];
    w.acc[i] = (F - (mb / (ma + mb)) * q.dot(F) * q) / ma;
  }
  if (viv) update_lift_phases(line, phi, memory, opt, w);
}

}  // namespace vivfarm::physics
