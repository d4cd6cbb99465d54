#include "solver/physics/slider_chords.hpp"

#include <algorithm>
#include <cmath>

#include "solver/physics/kinked_substeps.hpp"
#include "solver/physics/slider_frame.hpp"
#include "solver/physics/slider_mass.hpp"

namespace vivfarm::physics {

using model::EndRef;

std::vector<SliderChord> find_slider_chords(const model::Model& m) {
  std::vector<SliderChord> out;
  for (size_t k = 0; k < m.lines.size(); ++k) {
    const auto& line = m.lines[k];
    if (line.n_segs != 1) continue;
    for (size_t j = 0; j < m.sliders.size(); ++j) {
      const auto& s = m.sliders[j];
      const auto is_point = [&](const EndRef& e) { return e.at_point(s.point); };
      const auto is_rod = [&](const EndRef& e) { return e.on_rod() && e.index == s.rod; };
      SliderChord c;
      c.line = static_cast<int>(k);
      c.slider = static_cast<int>(j);
      if (is_point(line.end_a) && is_rod(line.end_b)) {
        c.rod_end_a = line.end_b.kind == EndRef::Kind::RodA;
      } else if (is_point(line.end_b) && is_rod(line.end_a)) {
        c.rod_end_a = line.end_a.kind == EndRef::Kind::RodA;
      } else {
        continue;
      }
      out.push_back(c);
    }
  }
  return out;
}

SliderChordFlow::SliderChordFlow(const model::Model& m, int rod, std::vector<int> sliders,
                                 const std::vector<SliderChord>& chords)
    : m_(m), rod_(rod), sliders_(std::move(sliders)) {
  const auto& r = m.rods[static_cast<size_t>(rod)];
  free_ = r.state_offset >= 0;
  one_on_free_ = free_ && sliders_.size() == 1;
  nr_ = free_ ? 6 : 0;
  for (const auto& ch : chords) {
    const auto at = std::find(sliders_.begin(), sliders_.end(), ch.slider);
    if (at == sliders_.end()) continue;
    links_.push_back(
        {ch.line, static_cast<int>(at - sliders_.begin()), (ch.rod_end_a ? -0.5 : 0.5) * r.length});
  }
  const size_t k = sliders_.size();
  const auto nz = static_cast<Eigen::Index>(nr_ + static_cast<int>(k));
  const auto ny = static_cast<Eigen::Index>(nr_ + 2 * static_cast<int>(k));
  for (auto* v : {&y_, &y1_, &ymid_, &tmp_, &k1_, &k2_, &k3_, &k4_}) v->setZero(ny);
  Q_.setZero(nz);
  z_.setZero(nz);
  A_.setZero(nz, nz);
  n_.resize(k);
  R_.resize(k);
  Mp_.resize(k);
  f_.resize(k);
}

void SliderChordFlow::setup(const Eigen::VectorXd& x, const Mat6& rod_mass,
                            const std::vector<Mat3>& point_mass) {
  const auto& rod = m_.rods[static_cast<size_t>(rod_)];
  const int nv = m_.n_pos;
  // A step's closing half and the next step's opening half see the same rod
  // mass, axis and point mass (the flow moves neither the rod's axis nor the
  // cable flow's masses), so the elimination below is made once for both.
  bool same = elimination_ready_;
  if (free_) {
    c_ = x.segment<3>(rod.state_offset);
    const Vec3 e = x.segment<3>(rod.state_offset + 3).normalized();
    same = same && e == e_ && rod_mass == rod_mass_;
    e_ = e;
    rod_mass_ = rod_mass;
    y_.head<6>() = x.segment<6>(nv + rod.state_offset);
  } else {
    c_ = 0.5 * (rod.r_a0 + rod.r_b0);
    e_ = (rod.r_b0 - rod.r_a0).normalized();
  }
  const int k = static_cast<int>(sliders_.size());
  for (int j = 0; j < k; ++j) {
    const auto js = static_cast<size_t>(j);
    const auto& s = m_.sliders[static_cast<size_t>(sliders_[js])];
    if (!same) {
      const SliderFrame f = slider_frame(s.ref_dir, e_);
      n_[js] = f.n;
      R_[js] = f.R;
    }
    const Mat3& Mp = point_mass[static_cast<size_t>(s.point)];
    same = same && Mp == Mp_[js];
    Mp_[js] = Mp;
    y_[nr_ + j] = x[s.state_offset];
    y_[nr_ + k + j] = x[nv + s.state_offset];
  }
  if (one_on_free_ && !same) {
    // One slider on a free rod (every BNES): A(s) z = Q by elimination through
    // the point, with the rod's inverse mass matrix K^-1 once per advance.
    // With J_r = [I, s R] the rod's columns of J and f = M_p a_p the point's
    // load: z_r = K^-1 (Q_r - J_r^T f), f = T (b + n sddot), b = J_r K^-1 Q_r,
    // T = (M_p^-1 + G(s))^-1, G(s) = J_r K^-1 J_r^T = G0 + s G1 + s^2 G2, and
    // sddot = (Q_s - n.T b) / (n.T n) from n.f = Q_s.
    const Eigen::LLT<Mat6> llt(rod_mass_);
    for (int c = 0; c < 6; ++c) kinv_.col(c) = llt.solve(Vec6::Unit(c));
    const Mat3& R = R_[0];
    g0_ = kinv_.topLeftCorner<3, 3>();
    g1_ = R * kinv_.bottomLeftCorner<3, 3>() + kinv_.topRightCorner<3, 3>() * R.transpose();
    g2_ = R * kinv_.bottomRightCorner<3, 3>() * R.transpose();
    mp_inv_ = Mp_[0].inverse();
  }
  elimination_ready_ = true;
}

// The fast path's solve for one slider on a free rod (setup); Q as rate()'s.
void SliderChordFlow::solve_one(double s, Eigen::VectorXd& z) const {
  const Vec6 Qr = Q_.head<6>();
  const Vec6 y = kinv_ * Qr;
  const Mat3 SR = s * R_[0];
  const Vec3 b = y.head<3>() + SR * y.tail<3>();
  const Mat3 T = (mp_inv_ + g0_ + s * g1_ + (s * s) * g2_).inverse();
  const Vec3& n = n_[0];
  const Vec3 Tn = T * n;
  const double sddot = (Q_[6] - Tn.dot(b)) / n.dot(Tn);
  const Vec3 f = T * b + sddot * Tn;
  Vec6 r = Qr;
  r.head<3>() -= f;
  r.tail<3>() -= SR.transpose() * f;
  z.head<6>() = kinv_ * r;
  z[6] = sddot;
}

// A(s) = M_rod + sum_j J_j^T M_p J_j with J_j = [I, s_j R_j, n_j (column of s_j)].
void SliderChordFlow::mass_matrix(const Eigen::VectorXd& y) {
  const int k = static_cast<int>(sliders_.size());
  A_.setZero();
  if (!free_) {
    for (int j = 0; j < k; ++j)
      A_(j, j) = n_[static_cast<size_t>(j)].dot(Mp_[static_cast<size_t>(j)] * n_[static_cast<size_t>(j)]);
    return;
  }
  A_.topLeftCorner<6, 6>() = rod_mass_;
  for (int j = 0; j < k; ++j) {
    const auto js = static_cast<size_t>(j);
    add_slider_mass(A_, 6 + j, Mp_[js], y[nr_ + j] * R_[js], n_[js]);
  }
}

void SliderChordFlow::rate(const Eigen::VectorXd& y, Eigen::VectorXd& dy) {
  const int k = static_cast<int>(sliders_.size());
  Q_.setZero();
  const Vec3 w = free_ ? Vec3(y.segment<3>(3)) : Vec3::Zero();
  for (auto& f : f_) f.setZero();
  for (const auto& l : links_) {
    const auto js = static_cast<size_t>(l.slot);
    const double s = y[nr_ + l.slot], sd = y[nr_ + k + l.slot];
    const Vec3 arm = l.arm * e_;
    const Vec3 d = s * n_[js] - arm;  // from the rod's end to the mass
    const double ls = d.norm();
    const Vec3 q = d / ls;
    const Vec3 rel = sd * n_[js] + s * (R_[js] * w) - w.cross(arm);
    const Vec3 f = -chord_tension(m_.lines[static_cast<size_t>(l.line)], ls, q.dot(rel)) * q;  // on the mass
    f_[js] += f;
    if (free_) {  // -f on the rod's end
      Q_.head<3>() -= f;
      Q_.segment<3>(3) -= arm.cross(f);
    }
  }
  for (int j = 0; j < k; ++j) {
    const auto js = static_cast<size_t>(j);
    Vec3 f = f_[js];
    if (free_) {
      f -= Mp_[js] * (y[nr_ + k + j] * (R_[js] * w));
      Q_.head<3>() += f;
      Q_.segment<3>(3) += y[nr_ + j] * (R_[js].transpose() * f);
    }
    Q_[nr_ + j] += n_[js].dot(f);
  }
  if (one_on_free_) {
    solve_one(y[nr_], z_);
  } else {
    mass_matrix(y);
    solve_mass_matrix(A_, Q_, z_);
  }
  if (free_) dy.head<6>() = z_.head<6>();
  for (int j = 0; j < k; ++j) {
    dy[nr_ + j] = y[nr_ + k + j];
    dy[nr_ + k + j] = z_[nr_ + j];
  }
}

void SliderChordFlow::rk4(const Eigen::VectorXd& y, double h, Eigen::VectorXd& out) {
  rate(y, k1_);
  tmp_ = y + 0.5 * h * k1_;
  rate(tmp_, k2_);
  tmp_ = y + 0.5 * h * k2_;
  rate(tmp_, k3_);
  tmp_ = y + h * k3_;
  rate(tmp_, k4_);
  out = y + (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
}

// Fastest rate of the flow over the next tau seconds: each slider's offset
// bounded by |s| + |sdot| tau, the chords' tangent stiffness and damping along
// n there, over the slider's generalised mass.
double SliderChordFlow::bound(const Eigen::VectorXd& y, double tau) {
  const int k = static_cast<int>(sliders_.size());
  if (!one_on_free_) mass_matrix(y);
  double rate = 0;
  for (int j = 0; j < k; ++j) {
    const auto js = static_cast<size_t>(j);
    Q_.setZero();
    Q_[nr_ + j] = 1;
    if (one_on_free_) {
      solve_one(y[nr_], z_);
    } else {
      solve_mass_matrix(A_, Q_, z_);
    }
    const double inv_mass = z_[nr_ + j];  // 1/kg: the slider's own entry of A^-1
    const double reach = std::abs(y[nr_ + j]) + std::abs(y[nr_ + k + j]) * tau;
    for (const double s : {reach, -reach}) {
      double stiff = 0, damp = 0;  // N/m, N s/m along n
      for (const auto& l : links_) {
        if (l.slot != j) continue;
        const auto& line = m_.lines[static_cast<size_t>(l.line)];
        const double lu = line.seg_length;
        const Vec3 d = s * n_[js] - l.arm * e_;
        const double ls = d.norm();
        const double cn = n_[js].dot(d) / ls;
        damp += std::abs(line.BA) / lu * cn * cn;
        if (ls > lu) stiff += line.EA / lu * cn * cn + line.EA * (ls - lu) / lu / ls * (1 - cn * cn);
      }
      rate = std::max({rate, std::sqrt(stiff * inv_mass), damp * inv_mass});
    }
  }
  return rate;
}

// Each chord's relative stretch (l_s - l) / l. The chords' force has a kink at
// zero; a sub-step that crosses it is cut to end on it (physics/kinked_substeps.hpp),
// so that every sub-step integrates a smooth law.
void SliderChordFlow::stretches(const Eigen::VectorXd& y, std::vector<double>& out) const {
  out.clear();
  for (const auto& l : links_) {
    const double lu = m_.lines[static_cast<size_t>(l.line)].seg_length;
    out.push_back(((y[nr_ + l.slot] * n_[static_cast<size_t>(l.slot)] - l.arm * e_).norm() - lu) / lu);
  }
}

int SliderChordFlow::advance(Eigen::VectorXd& x, double tau, const Mat6& rod_mass,
                             const std::vector<Mat3>& point_mass) {
  setup(x, rod_mass, point_mass);
  const int n_sub = chord_substeps_for(bound(y_, tau) * tau);
  // The bound covers the whole of tau (it reaches as far as the slider can go).
  const int substeps = kinked_substeps(
      y_, y1_, ymid_, tau, tau / n_sub,
      [this](const Eigen::VectorXd& y, double h, Eigen::VectorXd& out) { rk4(y, h, out); },
      [this](const Eigen::VectorXd& y, std::vector<double>& out) { stretches(y, out); },
      [](const Eigen::VectorXd&, double, double h_max) { return h_max; }, stretch0_, stretch1_);
  const auto& rod = m_.rods[static_cast<size_t>(rod_)];
  const int nv = m_.n_pos;
  const int k = static_cast<int>(sliders_.size());
  if (free_) x.segment<6>(nv + rod.state_offset) = y_.head<6>();
  for (int j = 0; j < k; ++j) {
    const auto& s = m_.sliders[static_cast<size_t>(sliders_[static_cast<size_t>(j)])];
    x[s.state_offset] = y_[nr_ + j];
    x[nv + s.state_offset] = y_[nr_ + k + j];
  }
  return substeps;
}

}  // namespace vivfarm::physics
