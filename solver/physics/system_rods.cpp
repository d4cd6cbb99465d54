// System::solve_rod: the accelerations of a rod and the sliders riding on it,
// from the rod's loads (collected in derivative()) and the slider points'.
// Unknowns z = [a_c (3), alpha (3), sddot_1..sddot_k]; a_p = J z + h for each
// slider point (physics/slider_mass.hpp). A fixed rod leaves each slider a
// one-degree-of-freedom oscillator along its n.
#include <Eigen/Dense>

#include "solver/physics/slider_mass.hpp"
#include "solver/physics/system.hpp"

namespace vivfarm::physics {

void System::solve_rod(size_t k, const StateVec& x, StateVec& dxdt, const EvalOptions& opt) {
  const auto& m = model_;
  const int nv = m.n_pos;
  const auto& rod = m.rods[k];
  const auto& kin = rod_kin_[k];
  const auto& sl = rod_sliders_[k];
  const double sdot_scale = opt.split_chords ? 0.0 : 1.0;  // s is held in the split cable flow
  if (rod.state_offset < 0) {
    for (int j : sl) {
      const auto& s = m.sliders[static_cast<size_t>(j)];
      const Vec3& n = slider_frame_[static_cast<size_t>(j)].n;
      const auto pk = static_cast<size_t>(s.point);
      dxdt[s.state_offset] = sdot_scale * x[nv + s.state_offset];
      dxdt[nv + s.state_offset] = n.dot(point_force_[pk]) / n.dot(point_mass_[pk] * n);
    }
    return;
  }
  const auto assemble = [&](auto& A, auto& b) {
    A.setZero();
    b.setZero();
    A.template topLeftCorner<6, 6>() = rod_loads_[k].mass;
    b.template head<6>() = rod_loads_[k].force;
    for (size_t j = 0; j < sl.size(); ++j) {
      const auto& s = m.sliders[static_cast<size_t>(sl[j])];
      const auto pk = static_cast<size_t>(s.point);
      const Vec3 d = s.ref_dir;
      const Vec3& e = kin.e;
      const SliderFrame& fr = slider_frame_[static_cast<size_t>(sl[j])];
      const Vec3& n = fr.n;
      const Mat3& P = fr.P;
      const double un = fr.u_norm;
      const Vec3 edot = kin.w.cross(e);
      const Vec3 udot = fr.U * kin.w;
      const Vec3 ndot = fr.R * kin.w;
      // u'' = U alpha + u''_v (from e'' = alpha x e + w x (w x e)).
      const Vec3 eddot_v = kin.w.cross(edot);
      const Vec3 uddot_v = -d.dot(eddot_v) * e - 2 * d.dot(edot) * edot - d.dot(e) * eddot_v;
      const Vec3 nddot_v = P * uddot_v / un - 2 * ndot * n.dot(udot) / un - n * ndot.dot(udot) / un;
      const double sv = x[s.state_offset], sd = x[nv + s.state_offset];
      // In the split cable flow one sdot ndot of the Coriolis pair belongs to
      // the chords' flow, which moves s (physics/slider_chords.hpp).
      const Vec3 h = (opt.split_chords ? 1.0 : 2.0) * sd * ndot + sv * nddot_v;
      const Mat3& Mp = point_mass_[pk];
      const Mat3 SR = sv * fr.R;
      const int col = 6 + static_cast<int>(j);
      add_slider_mass(A, col, Mp, SR, n);
      add_slider_load(b, col, SR, n, Vec3(point_force_[pk] - Mp * h));
    }
  };
  const auto store = [&](const auto& z) {
    dxdt.segment<3>(rod.state_offset) = kin.v;
    dxdt.segment<3>(rod.state_offset + 3) = kin.w.cross(kin.e);
    dxdt.segment<6>(nv + rod.state_offset) = z.template head<6>();
    for (size_t j = 0; j < sl.size(); ++j) {
      const auto& s = m.sliders[static_cast<size_t>(sl[j])];
      dxdt[s.state_offset] = sdot_scale * x[nv + s.state_offset];
      dxdt[nv + s.state_offset] = z[6 + static_cast<int>(j)];
    }
  };
  // The mass matrix is symmetric positive definite: Cholesky, in fixed sizes
  // for a bare rod and for a rod with one slider (every BNES).
  if (sl.empty()) {
    Mat6 A;
    Vec6 b;
    assemble(A, b);
    store(Vec6(A.llt().solve(b)));
  } else if (sl.size() == 1) {
    Eigen::Matrix<double, 7, 7> A;
    Eigen::Matrix<double, 7, 1> b;
    assemble(A, b);
    store(Eigen::Matrix<double, 7, 1>(A.llt().solve(b)));
  } else {
    const auto nz = static_cast<Eigen::Index>(6 + sl.size());
    Eigen::MatrixXd A(nz, nz);
    Eigen::VectorXd b(nz), z;
    assemble(A, b);
    solve_mass_matrix(A, b, z);
    store(z);
  }
}

}  // namespace vivfarm::physics
