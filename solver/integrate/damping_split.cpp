// "lsrk54-damp": Strang splitting of the lines' axial damping from everything
// else. The damping (T = BA/l * ldot along each segment) is what limits the
// bare cable's explicit step: its fastest modes are real, at BA mu / (l m).
// Here it is applied, with the positions held, as the linear flow
// M v' = -C v over half a step on each side of an lsrk54 step of the rest,
// solved with the trapezoidal rule (a block-tridiagonal solve per line).
// Only lines whose both ends are fixed are split; the others keep their
// damping in the explicit flow.
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

#include "integrate/damping_split.hpp"
#include "integrate/low_storage_rk.hpp"

namespace vivfarm::integrate {

using physics::StateVec;
using model::Mat3;
using model::Vec3;

namespace {

bool end_is_fixed(const model::Model& m, const model::EndRef& e) {
  if (e.on_rod()) return m.rods[static_cast<size_t>(e.index)].state_offset < 0;
  return m.points[static_cast<size_t>(e.index)].state_offset < 0;
}

class Lsrk54Damp final : public Stepper {
 public:
  explicit Lsrk54Damp(StepSettings s) : Stepper(s) {}
  std::string name() const override { return "lsrk54-damp"; }

  void step(physics::System& sys, double t, StateVec& x) override {
    const auto& m = sys.model();
    if (split_.empty()) split_ = damping_split_lines(m);
    const double h = settings_.dt;
    damp(sys, x, 0.5 * h);
    auto first = eval_options(true), later = eval_options(false);
    first.damping_off = &split_;
    later.damping_off = &split_;
    start_power_ = lsrk54_stages(sys, t, h, x, first, later, f_, dy_);
    damp(sys, x, 0.5 * h);
    normalize_rod_axes(m, x);
  }

 private:
  // v <- (M + tau/2 C)^-1 (M - tau/2 C) v on each split line, positions held.
  void damp(physics::System& sys, StateVec& x, double tau) {
    const auto& m = sys.model();
    sys.kinematics(x);
    const int nv = m.n_pos;
    for (size_t k = 0; k < m.lines.size(); ++k) {
      if (!split_[k]) continue;
      const auto& line = m.lines[k];
      const auto& w = sys.lines()[k];
      const int N = line.n_segs, n = N - 1;  // internal nodes 1..N-1
      const double c = line.BA / line.seg_length;
      const double m_i = line.w * line.seg_length, v_i = line.area * line.seg_length;
      const double ma = m_i + m.env.rho_w * v_i * line.Ca, mb = m.env.rho_w * v_i * (line.CaAx - line.Ca);
      qs_.resize(static_cast<size_t>(N));
      for (int s = 0; s < N; ++s) qs_[static_cast<size_t>(s)] = (w.r[s + 1] - w.r[s]).normalized();
      // Block rows i = 0..n-1 (node i+1): diag D_i, off-diagonal E_i = -c P_{i+1} to node i+2,
      // with P_s = qs_s qs_s^T; C v at node j: c (P_{j-1} (v_j - v_{j-1}) - P_j (v_{j+1} - v_j)).
      diag_.resize(static_cast<size_t>(n));
      rhs_.resize(static_cast<size_t>(n));
      vel_.resize(static_cast<size_t>(n));
      for (int i = 0; i < n; ++i) vel_[static_cast<size_t>(i)] = x.segment<3>(nv + line.state_offset + 3 * i);
      const auto P = [&](int s) -> Mat3 { return qs_[static_cast<size_t>(s)] * qs_[static_cast<size_t>(s)].transpose(); };
      for (int i = 0; i < n; ++i) {
        const int j = i + 1;  // node index
        const Vec3 q = (w.r[j + 1] - w.r[j - 1]).normalized();
        const Mat3 M = ma * Mat3::Identity() + mb * (q * q.transpose());
        const Mat3 Pa = P(j - 1), Pb = P(j);
        const Vec3& vj = vel_[static_cast<size_t>(i)];
        const Vec3 vm = i > 0 ? vel_[static_cast<size_t>(i - 1)] : Vec3::Zero();
        const Vec3 vp = i < n - 1 ? vel_[static_cast<size_t>(i + 1)] : Vec3::Zero();
        const Vec3 Cv = c * (Pa * (vj - vm) - Pb * (vp - vj));
        rhs_[static_cast<size_t>(i)] = M * vj - 0.5 * tau * Cv;
        diag_[static_cast<size_t>(i)] = M + 0.5 * tau * c * (Pa + Pb);
      }
      // Block Thomas: the off-diagonal between rows i and i+1 is -0.5 tau c P_{i+1} (symmetric).
      for (int i = 1; i < n; ++i) {
        const Mat3 E = -0.5 * tau * c * P(i);
        const Mat3 L = E * diag_[static_cast<size_t>(i - 1)].inverse();
        diag_[static_cast<size_t>(i)] -= L * E;
        rhs_[static_cast<size_t>(i)] -= L * rhs_[static_cast<size_t>(i - 1)];
      }
      vel_[static_cast<size_t>(n - 1)] = diag_[static_cast<size_t>(n - 1)].inverse() * rhs_[static_cast<size_t>(n - 1)];
      for (int i = n - 2; i >= 0; --i) {
        const Mat3 E = -0.5 * tau * c * P(i + 1);
        vel_[static_cast<size_t>(i)] =
            diag_[static_cast<size_t>(i)].inverse() * (rhs_[static_cast<size_t>(i)] - E * vel_[static_cast<size_t>(i + 1)]);
      }
      for (int i = 0; i < n; ++i) x.segment<3>(nv + line.state_offset + 3 * i) = vel_[static_cast<size_t>(i)];
    }
  }

  std::vector<char> split_;
  std::vector<Vec3> qs_, rhs_, vel_;
  std::vector<Mat3> diag_;
  StateVec f_, dy_;
};

}  // namespace

std::unique_ptr<Stepper> make_lsrk54_damp(StepSettings s) { return std::make_unique<Lsrk54Damp>(s); }

std::vector<char> damping_split_lines(const model::Model& m) {
  std::vector<char> split(m.lines.size(), 0);
  for (size_t k = 0; k < m.lines.size(); ++k) {
    const auto& line = m.lines[k];
    split[k] = line.BA != 0 && line.n_segs > 1 && end_is_fixed(m, line.end_a) && end_is_fixed(m, line.end_b);
  }
  return split;
}

double axial_mode_bound(const model::Model& m) {
  double bound = 0;
  for (const auto& line : m.lines) {
    const double l = line.seg_length;
    const double m_ax = (line.w + m.env.rho_w * line.area * line.CaAx) * l;
    if (line.EA > 0 && m_ax > 0) bound = std::max(bound, 2 * std::sqrt(line.EA / (l * m_ax)));
  }
  return bound;
}

}  // namespace vivfarm::integrate
