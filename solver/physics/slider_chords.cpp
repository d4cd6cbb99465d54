#include "physics/slider_chords.hpp"

#include <algorithm>
#include <cmath>

#include "physics/system.hpp"

namespace vivfarm::physics {

using model::EndRef;

std::vector<SliderChord> find_slider_chords(const model::Model& m) {
  std::vector<SliderChord> out;
  for (size_t k = 0; k < m.lines.size(); ++k) {
    const auto& line = m.lines[k];
    if (line.n_segs != 1) continue;
    for (size_t j = 0; j < m.sliders.size(); ++j) {
      const auto& s = m.sliders[j];
      const auto is_point = [&](const EndRef& e) {
        return (e.kind == EndRef::Kind::FreePoint || e.kind == EndRef::Kind::FixedPoint) && e.index == s.point;
      };
      const auto is_rod = [&](const EndRef& e) { return e.on_rod() && e.index == s.rod; };
      SliderChord c;
      c.line = static_cast<int>(k);
      c.slider = static_cast<int>(j);
      if (is_point(line.end_a) && is_rod(line.end_b)) {
        c.point_at_a = true;
        c.rod_end_a = line.end_b.kind == EndRef::Kind::RodA;
      } else if (is_point(line.end_b) && is_rod(line.end_a)) {
        c.point_at_a = false;
        c.rod_end_a = line.end_a.kind == EndRef::Kind::RodA;
      } else {
        continue;
      }
      out.push_back(c);
    }
  }
  return out;
}

namespace {

// One rod and the sliders on it, with the rod's position and axis held.
// Unknowns y = [v (3), w (3) (free rods only) | s_1..s_k | sdot_1..sdot_k].
struct Group {
  bool free = false;
  Vec3 c, e;
  double half_length = 0;
  int nr = 0;                       // 6 for a free rod, else 0
  std::vector<int> sliders;         // indices into Model::sliders
  std::vector<Vec3> n;              // slider directions
  std::vector<Mat3> rot_map;        // R = P U / |u|: ndot = R w, and s R maps w to the point's velocity
  std::vector<Mat3> point_mass;     // kg, each slider point's mass matrix (added mass included)
  Mat6 rod_mass = Mat6::Zero();     // kg, kg m, kg m^2: the rod's with its attached line ends
  std::vector<std::vector<const SliderChord*>> chords;  // per slider
};

// The generalised mass of [rod | s] at the sliders' offsets in y.
void generalised_mass(const Group& g, const Eigen::VectorXd& y, Eigen::MatrixXd& A) {
  const int k = static_cast<int>(g.sliders.size());
  const int nz = g.nr + k;
  A.setZero(nz, nz);
  if (!g.free) {
    for (int j = 0; j < k; ++j) {
      const Vec3& n = g.n[static_cast<size_t>(j)];
      A(j, j) = n.dot(g.point_mass[static_cast<size_t>(j)] * n);
    }
    return;
  }
  A.topLeftCorner<6, 6>() = g.rod_mass;
  for (int j = 0; j < k; ++j) {
    Eigen::Matrix<double, 3, Eigen::Dynamic> J = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, nz);
    J.leftCols<3>() = Mat3::Identity();
    J.block<3, 3>(0, 3) = y[g.nr + j] * g.rot_map[static_cast<size_t>(j)];
    J.col(g.nr + j) = g.n[static_cast<size_t>(j)];
    A += J.transpose() * g.point_mass[static_cast<size_t>(j)] * J;
  }
}

// d y / dt of the chord flow: A(s) z'' = Q_chords - J^T M_p sdot R w, where
// the last term is the half of the Coriolis pair 2 sdot ndot that comes with
// moving s (the cable flow keeps the other, physics/system.cpp), so that each
// flow alone conserves the rod and mass's linear momentum.
class ChordFlow {
 public:
  ChordFlow(const model::Model& m, const Group& g) : m_(m), g_(g) {}

  void rate(const Eigen::VectorXd& y, Eigen::VectorXd& dy) {
    const Group& g = g_;
    const int k = static_cast<int>(g.sliders.size());
    const int nz = g.nr + k;
    Q_.setZero(nz);
    const Vec3 v = g.free ? Vec3(y.head<3>()) : Vec3::Zero();
    const Vec3 w = g.free ? Vec3(y.segment<3>(3)) : Vec3::Zero();
    for (int j = 0; j < k; ++j) {
      const double s = y[g.nr + j], sd = y[g.nr + k + j];
      const Vec3& n = g.n[static_cast<size_t>(j)];
      const Mat3& R = g.rot_map[static_cast<size_t>(j)];
      const Vec3 p = g.c + s * n;
      const Vec3 vp = v + sd * n + s * (R * w);
      Vec3 f_mass = Vec3::Zero();  // on the mass: the chords' forces, less M_p sdot R w
      for (const SliderChord* ch : g.chords[static_cast<size_t>(j)]) {
        const auto& line = m_.lines[static_cast<size_t>(ch->line)];
        const Vec3 arm = (ch->rod_end_a ? -g.half_length : g.half_length) * g.e;
        const Vec3 d = p - (g.c + arm);
        const double ls = d.norm();
        const Vec3 q = d / ls;
        const double ldot = q.dot(vp - (v + w.cross(arm)));
        const Vec3 f = -chord_tension(line, ls, ldot) * q;  // on the mass; -f on the rod end
        f_mass += f;
        if (g.free) Q_.head<3>() -= f, Q_.segment<3>(3) -= arm.cross(f);
      }
      if (g.free) f_mass -= g.point_mass[static_cast<size_t>(j)] * (sd * (R * w));
      if (g.free) Q_.head<3>() += f_mass, Q_.segment<3>(3) += s * R.transpose() * f_mass;
      Q_[g.nr + j] += n.dot(f_mass);
    }
    generalised_mass(g, y, A_);
    ldlt_.compute(A_);
    z_ = ldlt_.solve(Q_);
    dy.resize(y.size());
    if (g.free) dy.head<6>() = z_.head<6>();
    for (int j = 0; j < k; ++j) {
      dy[g.nr + j] = y[g.nr + k + j];
      dy[g.nr + k + j] = z_[g.nr + j];
    }
  }

  // One classical RK4 step of h from y.
  void step(const Eigen::VectorXd& y, double h, Eigen::VectorXd& out) {
    rate(y, k1_);
    rate(y + 0.5 * h * k1_, k2_);
    rate(y + 0.5 * h * k2_, k3_);
    rate(y + h * k3_, k4_);
    out = y + (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
  }

 private:
  const model::Model& m_;
  const Group& g_;
  Eigen::VectorXd Q_, z_, k1_, k2_, k3_, k4_;
  Eigen::MatrixXd A_;
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
};

// Fastest rate of the flow over the next tau seconds: each slider's offset
// bounded by |s| + |sdot| tau, the chords' tangent stiffness and damping along
// n there, over the slider's generalised mass.
double flow_bound(const model::Model& m, const Group& g, const Eigen::VectorXd& y, double tau) {
  const int k = static_cast<int>(g.sliders.size());
  Eigen::MatrixXd A;
  generalised_mass(g, y, A);
  const Eigen::MatrixXd Ainv = A.inverse();
  double rate = 0;
  for (int j = 0; j < k; ++j) {
    const double reach = std::abs(y[g.nr + j]) + std::abs(y[g.nr + k + j]) * tau;
    const Vec3& n = g.n[static_cast<size_t>(j)];
    const double inv_mass = Ainv(g.nr + j, g.nr + j);
    for (const double s : {reach, -reach}) {
      double stiff = 0, damp = 0;  // N/m, N s/m along n
      for (const SliderChord* ch : g.chords[static_cast<size_t>(j)]) {
        const auto& line = m.lines[static_cast<size_t>(ch->line)];
        const double l = line.seg_length;
        const Vec3 d = s * n - (ch->rod_end_a ? -g.half_length : g.half_length) * g.e;
        const double ls = d.norm();
        const double cn = n.dot(d) / ls;
        damp += std::abs(line.BA) / l * cn * cn;
        if (ls > l) stiff += line.EA / l * cn * cn + line.EA * (ls - l) / l / ls * (1 - cn * cn);
      }
      rate = std::max({rate, std::sqrt(stiff * inv_mass), damp * inv_mass});
    }
  }
  return rate;
}

// Sub-steps of RK4 per unit of rate * tau: |h omega| <= 0.25 keeps its phase
// error per step below (h omega)^4 / 120 = 3e-5 on the contact's oscillation.
constexpr double kSubstepRate = 0.25;

// Which chords are stretched (+1), slack (-1), or within rounding of their
// natural length (0). The chords' force has a kink there; a sub-step that
// crosses it is cut to end on it, so that every sub-step integrates a smooth law.
void chord_sides(const model::Model& m, const Group& g, const Eigen::VectorXd& y, std::vector<int>& sides) {
  sides.clear();
  const int k = static_cast<int>(g.sliders.size());
  for (int j = 0; j < k; ++j)
    for (const SliderChord* ch : g.chords[static_cast<size_t>(j)]) {
      const double l = m.lines[static_cast<size_t>(ch->line)].seg_length;
      const Vec3 d = y[g.nr + j] * g.n[static_cast<size_t>(j)] - (ch->rod_end_a ? -g.half_length : g.half_length) * g.e;
      const double gap = d.norm() - l;
      sides.push_back(std::abs(gap) < 1e-14 * l ? 0 : (gap > 0 ? 1 : -1));
    }
}

bool crossed(const std::vector<int>& a, const std::vector<int>& b) {
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i] != 0 && b[i] != 0 && a[i] != b[i]) return true;
  return false;
}


}  // namespace

int System::advance_slider_chords(StateVec& x, double tau) {
  const auto& m = model_;
  const int nv = m.n_pos;
  int substeps = 0;
  for (size_t r = 0; r < m.rods.size(); ++r) {
    const auto& sl = rod_sliders_[r];
    if (sl.empty()) continue;
    const auto& rod = m.rods[r];
    Group g;
    g.free = rod.state_offset >= 0;
    g.nr = g.free ? 6 : 0;
    g.half_length = 0.5 * rod.length;
    if (g.free) {
      g.c = x.segment<3>(rod.state_offset);
      g.e = x.segment<3>(rod.state_offset + 3).normalized();
    } else {
      g.c = 0.5 * (rod.r_a0 + rod.r_b0);
      g.e = (rod.r_b0 - rod.r_a0).normalized();
    }
    const int k = static_cast<int>(sl.size());
    if (g.free) g.rod_mass = rod_loads_[r].mass;
    g.sliders = sl;
    g.chords.resize(sl.size());
    for (const int j : sl) {
      const auto& s = m.sliders[static_cast<size_t>(j)];
      const Vec3 u = s.ref_dir - s.ref_dir.dot(g.e) * g.e;
      const double un = u.norm();
      const Vec3 n = u / un;
      const Mat3 P = Mat3::Identity() - n * n.transpose();
      const Mat3 U = -g.e * g.e.cross(s.ref_dir).transpose() + s.ref_dir.dot(g.e) * skew(g.e);
      g.n.push_back(n);
      g.rot_map.push_back(P * U / un);
      g.point_mass.push_back(point_mass_[static_cast<size_t>(s.point)]);
    }
    for (const auto& ch : slider_chords_)
      for (size_t j = 0; j < sl.size(); ++j)
        if (sl[j] == ch.slider) g.chords[j].push_back(&ch);

    Eigen::VectorXd y(g.nr + 2 * k);
    if (g.free) y.head<6>() = x.segment<6>(nv + rod.state_offset);
    for (int j = 0; j < k; ++j) {
      const auto& s = m.sliders[static_cast<size_t>(sl[static_cast<size_t>(j)])];
      y[g.nr + j] = x[s.state_offset];
      y[g.nr + k + j] = x[nv + s.state_offset];
    }
    const int n_sub = std::max(1, static_cast<int>(std::ceil(flow_bound(m, g, y, tau) * tau / kSubstepRate)));
    const double h_max = tau / n_sub;
    ChordFlow rk4(m, g);
    Eigen::VectorXd y1, y_mid;
    std::vector<int> side0, side1;
    double left = tau;
    while (left > 1e-12 * tau) {
      double h = std::min(h_max, left);
      if (left - h < 1e-9 * tau) h = left;
      rk4.step(y, h, y1);
      chord_sides(m, g, y, side0);
      chord_sides(m, g, y1, side1);
      if (crossed(side0, side1)) {
        // Bisect for the sub-step that ends just past the first kink.
        double lo = 0, hi = h;
        for (int it = 0; it < 50; ++it) {
          const double mid = 0.5 * (lo + hi);
          rk4.step(y, mid, y_mid);
          chord_sides(m, g, y_mid, side1);
          (crossed(side0, side1) ? hi : lo) = mid;
        }
        h = hi;
        rk4.step(y, h, y1);
      }
      y = y1;
      left -= h;
      ++substeps;
    }
    if (g.free) x.segment<6>(nv + rod.state_offset) = y.head<6>();
    for (int j = 0; j < k; ++j) {
      const auto& s = m.sliders[static_cast<size_t>(sl[static_cast<size_t>(j)])];
      x[s.state_offset] = y[g.nr + j];
      x[nv + s.state_offset] = y[g.nr + k + j];
    }
  }
  return substeps;
}

}  // namespace vivfarm::physics
