#include "solver/physics/carried_points.hpp"

#include <algorithm>
#include <cmath>

#include "solver/physics/chord_points.hpp"
#include "solver/physics/kinked_substeps.hpp"
#include "solver/physics/slider_chords.hpp"

namespace vivfarm::physics {

using model::EndRef;

std::vector<CarriedPoint> find_carried_points(const model::Model& m) {
  // Among the masses on chords (free, no slider, with mass, every line a
  // one-segment chord without bending), those whose chords all go to the ends
  // of one free rod.
  std::vector<CarriedPoint> out;
  for (const auto& chord_point : find_chord_points(m)) {
    CarriedPoint cp;
    cp.point = chord_point.point;
    cp.rod = -1;
    bool ok = true;
    for (size_t j = 0; j < m.lines.size() && ok; ++j) {
      const auto& line = m.lines[j];
      const bool a = line.end_a.at_point(cp.point), b = line.end_b.at_point(cp.point);
      if (!a && !b) continue;
      const EndRef& other = a ? line.end_b : line.end_a;
      ok = !(a && b) && other.on_rod() && m.rods[static_cast<size_t>(other.index)].state_offset >= 0 &&
           (cp.rod < 0 || cp.rod == other.index);
      if (!ok) break;
      cp.rod = other.index;
      cp.lines.push_back(static_cast<int>(j));
      const double half = 0.5 * m.rods[static_cast<size_t>(other.index)].length;
      cp.arms.push_back(other.kind == EndRef::Kind::RodA ? -half : half);
    }
    if (ok) out.push_back(std::move(cp));
  }
  return out;
}

void carry_point(const RodKinematics& k, const Vec3& p, const Mat3& M_p, const Vec3& f, RodLoads& loads) {
  // J = [I, -[rho]x P_perp]: M += J^T M_p J, F += J^T (f - M_p w x (w x rho)).
  const Vec3 rho = p - k.c;
  const Mat3 P = Mat3::Identity() - k.e * k.e.transpose();
  const Mat3 DP = skew(rho) * P;
  loads.mass.block<3, 3>(0, 0) += M_p;
  loads.mass.block<3, 3>(0, 3) -= M_p * DP;
  loads.mass.block<3, 3>(3, 0) -= DP.transpose() * M_p;
  loads.mass.block<3, 3>(3, 3) += DP.transpose() * M_p * DP;
  const Vec3 g = f - M_p * k.w.cross(k.w.cross(rho));
  loads.force.head<3>() += g;
  loads.force.tail<3>() -= DP.transpose() * g;
}

CarriedPointFlow::CarriedPointFlow(const model::Model& m, CarriedPoint cp)
    : m_(m), cp_(std::move(cp)), end_mobility_(cp_.lines.size(), Mat3::Zero()) {}

void CarriedPointFlow::rate(const Vec12& y, Vec12& dy) const {
  const Vec3 vc = y.segment<3>(0), w = y.segment<3>(3), p = y.segment<3>(6), vp = y.segment<3>(9);
  const Vec3 rho = p - c_;
  Vec3 f_point = -q_;
  Vec6 f_rod;
  f_rod.head<3>() = q_;
  f_rod.tail<3>() = rho.cross(q_);
  f_rod.tail<3>() -= f_rod.tail<3>().dot(e_) * e_;
  for (size_t j = 0; j < cp_.lines.size(); ++j) {
    const Vec3 arm = cp_.arms[j] * e_;
    const Vec3 d = p - c_ - arm;  // from the rod's end to the point
    const double ls = d.norm();
    const Vec3 qh = d / ls;
    const double ldot = qh.dot(vp - vc - w.cross(arm));
    const Vec3 f =
        -chord_tension(m_.lines[static_cast<size_t>(cp_.lines[j])], ls, ldot) * qh;  // on the point
    f_point += f;
    f_rod.head<3>() -= f;
    f_rod.tail<3>() -= arm.cross(f);
  }
  dy.segment<6>(0) = rod_inv_ * f_rod;
  dy.segment<3>(6) = vp - vc - w.cross(rho);
  dy.segment<3>(9) = point_inv_ * f_point;
}

void CarriedPointFlow::rk4(const Vec12& y, double h, Vec12& out) const {
  Vec12 k1, k2, k3, k4;
  rate(y, k1);
  rate(y + 0.5 * h * k1, k2);
  rate(y + 0.5 * h * k2, k3);
  rate(y + h * k3, k4);
  out = y + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

// Fastest rate over the next tau seconds. Every chord adds its damping |BA|/l
// (it acts taut or slack) and one that may be taut (its length, plus the
// relative speed times tau, plus the drift under -q, reaching its natural
// length) its axial stiffness EA/l, each over the pair's reduced mass along the chord,
// 1/m = q^T (M_p^-1 + G_end) q, with G_end the rod's mobility at the chord's end.
// omega^2 <= the sum of k_j / m_j over the chords (the trace of the product).
double CarriedPointFlow::bound(const Vec12& y, double tau) const {
  const Vec3 vc = y.segment<3>(0), w = y.segment<3>(3), p = y.segment<3>(6), vp = y.segment<3>(9);
  const double drift = 0.5 * q_.norm() * max_mobility_ * tau * tau;
  double omega2 = 0, damp = 0;
  for (size_t j = 0; j < cp_.lines.size(); ++j) {
    const auto& line = m_.lines[static_cast<size_t>(cp_.lines[j])];
    const Vec3 arm = cp_.arms[j] * e_;
    const Vec3 d = p - c_ - arm;
    const double ls = d.norm();
    const Vec3 qh = d / ls;
    const double inv_mass = qh.dot((point_inv_ + end_mobility_[j]) * qh);  // 1/kg
    damp += std::abs(line.BA) / line.seg_length * inv_mass;                // taut or slack, as the line model
    if (ls + (vp - vc - w.cross(arm)).norm() * tau + drift >= line.seg_length)
      omega2 += line.EA / line.seg_length * inv_mass;
  }
  return std::max(std::sqrt(omega2), damp);
}

// Which chords are stretched (+1), slack (-1) or within rounding of their
// natural length (0); a sub-step that crosses a kink is cut to end on it.
void CarriedPointFlow::stretches(const Vec12& y, std::vector<double>& out) const {
  out.clear();
  for (size_t j = 0; j < cp_.lines.size(); ++j) {
    const double lu = m_.lines[static_cast<size_t>(cp_.lines[j])].seg_length;
    out.push_back(((y.segment<3>(6) - c_ - cp_.arms[j] * e_).norm() - lu) / lu);
  }
}

int CarriedPointFlow::advance(Eigen::VectorXd& x, double tau, const Mat6& rod_mass, const Mat3& point_mass,
                              const Vec3& q) {
  const auto& rod = m_.rods[static_cast<size_t>(cp_.rod)];
  const auto& pt = m_.points[static_cast<size_t>(cp_.point)];
  const int nv = m_.n_pos;
  c_ = x.segment<3>(rod.state_offset);
  e_ = x.segment<3>(rod.state_offset + 3).normalized();
  q_ = q;
  // The held rod's inverse mass matrix, once per advance: the sub-steps then
  // apply it as a product (a Cholesky solve per evaluation took half the flow's time).
  rod_inv_ = Eigen::LLT<Mat6>(rod_mass).solve(Mat6::Identity());
  point_inv_ = point_mass.inverse();
  // The rod's mobility at each chord's end, and the largest of the pair's, 1/kg.
  const Eigen::SelfAdjointEigenSolver<Mat3> pe(point_inv_, Eigen::EigenvaluesOnly);
  max_mobility_ = 0;
  for (size_t j = 0; j < cp_.arms.size(); ++j) {
    Eigen::Matrix<double, 6, 3> G;
    G.topRows<3>() = Mat3::Identity();
    G.bottomRows<3>() = skew(cp_.arms[j] * e_);
    const Mat3 mob = G.transpose() * rod_inv_ * G;
    end_mobility_[j] = 0.5 * (mob + mob.transpose());
    const Eigen::SelfAdjointEigenSolver<Mat3> re(end_mobility_[j], Eigen::EigenvaluesOnly);
    max_mobility_ = std::max(max_mobility_, pe.eigenvalues().maxCoeff() + re.eigenvalues().maxCoeff());
  }

  Vec12 y, y1, ymid;
  y.segment<6>(0) = x.segment<6>(nv + rod.state_offset);
  y.segment<3>(6) = x.segment<3>(pt.state_offset);
  y.segment<3>(9) = x.segment<3>(nv + pt.state_offset);
  const auto sub_step = [&](const Vec12& at, double span) {
    return span / chord_substeps_for(bound(at, span) * span);
  };
  // A chord that has just gone taut or slack changes the bound.
  const int substeps = kinked_substeps(
      y, y1, ymid, tau, sub_step(y, tau), [this](const Vec12& at, double h, Vec12& out) { rk4(at, h, out); },
      [this](const Vec12& at, std::vector<double>& out) { stretches(at, out); },
      [&](const Vec12& at, double left, double) { return sub_step(at, left); }, stretch0_, stretch1_);
  x.segment<6>(nv + rod.state_offset) = y.segment<6>(0);
  x.segment<3>(pt.state_offset) = y.segment<3>(6);
  x.segment<3>(nv + pt.state_offset) = y.segment<3>(9);
  return substeps;
}

}  // namespace vivfarm::physics
