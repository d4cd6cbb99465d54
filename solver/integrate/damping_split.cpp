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
#include <array>
#include <cmath>

#include "solver/integrate/damping_split.hpp"
#include "solver/integrate/low_storage_rk.hpp"
#include "solver/physics/line_forces.hpp"

namespace vivfarm::integrate {

using model::Mat3;
using model::Vec3;
using physics::StateVec;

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
  // C couples neighbours through each segment's projector P_s = e_s e_s^T (rank
  // one), so the block-tridiagonal elimination needs only scalars e^T D^-1 e.
  void damp(physics::System& sys, StateVec& x, double tau) {
    const auto& m = sys.model();
    if (ends_.empty()) {
      sys.kinematics(x);  // the fixed ends' positions, which never change
      ends_.resize(m.lines.size());
      factors_.resize(m.lines.size());
      for (size_t k = 0; k < m.lines.size(); ++k) {
        const auto& w = sys.lines()[k];
        ends_[k] = {w.r.front(), w.r.back()};
      }
    }
    const int nv = m.n_pos;
    for (size_t k = 0; k < m.lines.size(); ++k) {
      if (!split_[k]) continue;
      const auto& line = m.lines[k];
      const int N = line.n_segs, n = N - 1;  // internal nodes 1..N-1 are rows 0..n-1
      const double alpha = 0.5 * tau * line.BA / line.seg_length;
      Factor& f = factors_[k];
      // A step's closing half and the next step's opening half see the same positions
      // and tau: the elimination is made once for both.
      if (!f.holds(x, line.state_offset, n, tau)) factor(m, line, k, x, tau, alpha);
      rhs_.resize(static_cast<size_t>(n));
      vel_.resize(static_cast<size_t>(n + 2));  // with the fixed ends' zero velocity at 0 and n+1
      vel_[0].setZero();
      vel_[static_cast<size_t>(n + 1)].setZero();
      for (int j = 1; j < N; ++j)
        vel_[static_cast<size_t>(j)] = x.segment<3>(nv + line.state_offset + 3 * (j - 1));
      // Segment s's strain rate e_s . (v_{s+1} - v_s); C v at node j = c (e_{j-1} g_{j-1} - e_j g_j).
      for (int j = 1; j < N; ++j) {
        const auto js = static_cast<size_t>(j);
        const Vec3& ea = f.e[js - 1];
        const Vec3& eb = f.e[js];
        const double ga = ea.dot(vel_[js] - vel_[js - 1]), gb = eb.dot(vel_[js + 1] - vel_[js]);
        rhs_[js - 1] = f.M[js - 1] * vel_[js] - alpha * (ea * ga - eb * gb);
        if (j > 1) rhs_[js - 1] += (alpha * f.y[js - 1].dot(rhs_[js - 2])) * ea;
      }
      // Back substitution: v_j = D_j^-1 (rhs_j + alpha e_j (e_j . v_{j+1})).
      vel_[static_cast<size_t>(n)] = f.dinv[static_cast<size_t>(n - 1)] * rhs_[static_cast<size_t>(n - 1)];
      for (int j = n - 1; j >= 1; --j) {
        const auto js = static_cast<size_t>(j);
        const Vec3& eb = f.e[js];
        vel_[js] = f.dinv[js - 1] * (rhs_[js - 1] + (alpha * eb.dot(vel_[js + 1])) * eb);
      }
      for (int j = 1; j < N; ++j)
        x.segment<3>(nv + line.state_offset + 3 * (j - 1)) = vel_[static_cast<size_t>(j)];
    }
  }

  // The elimination of (M + tau/2 C) for one line at the positions in x: each row's mass
  // matrix M, the eliminated rows' inverses, and y_j = D_{j-1}^-1 e_{j-1}, which couples
  // row j to the row before it (-alpha e e^T on both sides of the diagonal).
  struct Factor {
    std::vector<Vec3> r, e, y;
    std::vector<Mat3> M, dinv;
    double tau = -1;
    bool holds(const StateVec& x, int offset, int n, double t) const {
      if (t != tau || static_cast<int>(r.size()) != n + 2) return false;
      for (int j = 1; j <= n; ++j)
        if (r[static_cast<size_t>(j)] != x.segment<3>(offset + 3 * (j - 1))) return false;
      return true;
    }
  };

  void factor(const model::Model& m, const model::LineModel& line, size_t k, const StateVec& x, double tau,
              double alpha) {
    const int N = line.n_segs, n = N - 1;
    const physics::NodeMass nm = physics::node_mass(line, m.env.rho_w, line.seg_length);
    Factor& f = factors_[k];
    f.tau = tau;
    f.r.resize(static_cast<size_t>(N + 1));
    f.e.resize(static_cast<size_t>(N));
    f.y.resize(static_cast<size_t>(n));
    f.M.resize(static_cast<size_t>(n));
    f.dinv.resize(static_cast<size_t>(n));
    f.r[0] = ends_[k][0];
    f.r[static_cast<size_t>(N)] = ends_[k][1];
    for (int j = 1; j < N; ++j) f.r[static_cast<size_t>(j)] = x.segment<3>(line.state_offset + 3 * (j - 1));
    for (int s = 0; s < N; ++s)
      f.e[static_cast<size_t>(s)] =
          (f.r[static_cast<size_t>(s) + 1] - f.r[static_cast<size_t>(s)]).normalized();
    for (int j = 1; j < N; ++j) {
      const auto js = static_cast<size_t>(j);
      const Vec3& ea = f.e[js - 1];
      const Vec3& eb = f.e[js];
      const Vec3 q = (f.r[js + 1] - f.r[js - 1]).normalized();
      f.M[js - 1] = nm.a * Mat3::Identity() + nm.b * (q * q.transpose());
      Mat3 D = f.M[js - 1] + alpha * (ea * ea.transpose() + eb * eb.transpose());
      if (j > 1) {
        f.y[js - 1] = f.dinv[js - 2] * ea;
        D -= (alpha * alpha * ea.dot(f.y[js - 1])) * (ea * ea.transpose());
      }
      f.dinv[js - 1] = D.inverse();
    }
  }

  std::vector<char> split_;
  std::vector<std::array<Vec3, 2>> ends_;  // per line: the fixed end nodes' positions
  std::vector<Factor> factors_;            // per line
  std::vector<Vec3> rhs_, vel_;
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
