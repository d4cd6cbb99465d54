#include "physics/rigid_rod.hpp"

#include <cmath>
#include <numbers>

namespace vivfarm::physics {

void RodLoads::add_point_mass(const RodKinematics& k, const Vec3& p, const Mat3& m) {
  // A mass matrix m at offset d from the centre: a_p = a_c + alpha x d + w x (w x d).
  const Vec3 d = p - k.c;
  const Mat3 D = skew(d);
  mass.block<3, 3>(0, 0) += m;
  mass.block<3, 3>(0, 3) -= m * D;
  mass.block<3, 3>(3, 0) += D * m;
  mass.block<3, 3>(3, 3) -= D * m * D;
  const Vec3 centripetal = m * k.w.cross(k.w.cross(d));
  force.head<3>() -= centripetal;
  force.tail<3>() -= d.cross(centripetal);
}

void RodLoads::add_force(const RodKinematics& k, const Vec3& p, const Vec3& f) {
  force.head<3>() += f;
  force.tail<3>() += (p - k.c).cross(f);
}

void add_rod_own_loads(const model::RodModel& rod, const model::Model& m, const CurrentSnapshot& current,
                       const RodKinematics& k, double drag_scale, RodLoads& loads) {
  const int N = rod.n_segs;
  const double L = rod.length;
  const double ls = L / N;
  const double A = std::numbers::pi / 4 * rod.d * rod.d;
  const auto& env = m.env;
  const Mat3 Q = k.e * k.e.transpose();
  const Mat3 P = Mat3::Identity() - Q;
  for (int i = 0; i <= N; ++i) {
    const double len = (i == 0 || i == N) ? 0.5 * ls : ls;  // m
    const Vec3 p = k.end_a() + (i * ls) * k.e;
    const double m_i = rod.w * len;
    const double v_i = A * len;
    Mat3 mass = m_i * Mat3::Identity() + env.rho_w * v_i * rod.Ca * P;
    Vec3 f = Vec3(0, 0, -env.g * (m_i - env.rho_w * v_i));
    const Vec3 vrel = current.at(p.z()) - k.velocity_at(p);
    const Vec3 vq = vrel.dot(k.e) * k.e;
    const Vec3 vp = vrel - vq;
    Vec3 drag = (0.5 * env.rho_w * rod.d * len * rod.Cd * drag_scale * vp.norm()) * vp;
    if (i == 0 || i == N) {
      // End faces: axial added mass of a half sphere and axial drag on the disc.
      const double v_end = 2.0 / 3.0 * std::numbers::pi * std::pow(0.5 * rod.d, 3);
      mass += env.rho_w * v_end * rod.CaEnd * Q;
      drag += (0.5 * env.rho_w * A * rod.CdEnd * drag_scale * vq.norm()) * vq;
    }
    f += drag;
    loads.drag_force += drag;
    loads.add_point_mass(k, p, mass);
    loads.add_force(k, p, f);
  }
  // Lumped nodes give a transverse inertia m L^2 (1/12 + 1/(6 N^2)) about the
  // centre and none about the axis; correct both to a solid cylinder's,
  // m (r^2/4 + L^2/12) and m r^2/2 (as MoorDyn does). Spin about the axis is
  // never loaded (every moment is perpendicular to e), but keeps M regular.
  const double mass = rod.w * L, r = 0.5 * rod.d;
  const double I_t = mass * (r * r / 4 - L * L / (6.0 * N * N));
  const double I_a = mass * r * r / 2;
  loads.mass.block<3, 3>(3, 3) += I_t * P + I_a * Q;
}

namespace {
template <int N>
void solve_fixed(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, Eigen::VectorXd& z) {
  const Eigen::Matrix<double, N, N> a = A;
  const Eigen::Matrix<double, N, 1> rhs = b;
  z = a.llt().solve(rhs);
}
}  // namespace

void solve_mass_matrix(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, Eigen::VectorXd& z) {
  if (A.rows() == 6) return solve_fixed<6>(A, b, z);
  if (A.rows() == 7) return solve_fixed<7>(A, b, z);
  z = A.llt().solve(b);
}

}  // namespace vivfarm::physics
