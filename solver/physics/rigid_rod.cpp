#include "solver/physics/rigid_rod.hpp"

#include <cmath>
#include <numbers>

namespace vivfarm::physics {

void RodLoads::add_point_mass(const RodKinematics& k, const Vec3& p, const Mat3& m) {
  // A mass matrix m at offset d from the centre: a_p = a_c + alpha x d + w x (w x d).
  // With m symmetric and D = [d]x skew, D m = -(m D)^T and D m D = -(m D)^T D.
  const Vec3 d = p - k.c;
  const Mat3 D = skew(d);
  const Mat3 mD = m * D;
  mass.block<3, 3>(0, 0) += m;
  mass.block<3, 3>(0, 3) -= mD;
  mass.block<3, 3>(3, 0) -= mD.transpose();
  mass.block<3, 3>(3, 3) += mD.transpose() * D;
  const Vec3 centripetal = m * k.w.cross(k.w.cross(d));
  force.head<3>() -= centripetal;
  force.tail<3>() -= d.cross(centripetal);
  if (moordyn_inertia) add_force(k, p, Vec3(m * k.w.cross(k.w.cross(Vec3(p - k.end_a())))));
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
  const double v_end = 2.0 / 3.0 * std::numbers::pi * (0.125 * rod.d * rod.d * rod.d);  // m^3, half sphere
  // The nodes lie on the axis, d_i = s_i e, and each node's mass is
  // m_i I + c_i P + c'_i Q; with E = [e]x, P E = E P = E, Q E = E Q = 0 and E E = -P,
  // so the nodes' sum about the centre is
  //   M_cc = sum(m_i) I + sum(c_i) P + sum(c'_i) Q,  M_ca = -M_ac = -S1 E,  M_aa = S2 P,
  // with S1 = sum a_i s_i, S2 = sum a_i s_i^2 and a_i = m_i + c_i the transverse mass.
  double sum_m = 0, sum_cp = 0, sum_cq = 0, s1 = 0, s2 = 0;
  const Vec3 w_x_e = k.w.cross(k.e);
  const Vec3 w_x_w_x_e = k.w.cross(w_x_e);
  for (int i = 0; i <= N; ++i) {
    const double len = (i == 0 || i == N) ? 0.5 * ls : ls;  // m
    const double s = -0.5 * L + i * ls;                     // m, along e from the centre
    const Vec3 p = k.c + s * k.e;
    const double m_i = rod.w * len;
    const double v_i = A * len;
    const double c_p = env.rho_w * v_i * rod.Ca;
    const double c_q = (i == 0 || i == N) ? env.rho_w * v_end * rod.CaEnd : 0.0;
    Vec3 f = Vec3(0, 0, -env.g * (m_i - env.rho_w * v_i));
    const Vec3 vrel = current.at(p.z()) - (k.v + s * w_x_e);
    const Vec3 vq = vrel.dot(k.e) * k.e;
    const Vec3 vp = vrel - vq;
    Vec3 drag = (0.5 * env.rho_w * rod.d * len * rod.Cd * drag_scale * vp.norm()) * vp;
    // End faces: axial added mass of a half sphere (c_q) and axial drag on the disc.
    if (i == 0 || i == N) drag += (0.5 * env.rho_w * A * rod.CdEnd * drag_scale * vq.norm()) * vq;
    f += drag;
    loads.drag_force += drag;
    // The node's centripetal load, its mass matrix times w x (w x d) with d = s e.
    const Vec3 cw = s * (m_i * w_x_w_x_e + c_p * (P * w_x_w_x_e) + c_q * (Q * w_x_w_x_e));
    f -= cw;
    if (loads.moordyn_inertia) {
      const Vec3 wwr = k.w.cross(k.w.cross(Vec3((s + 0.5 * L) * k.e)));
      f += m_i * wwr + c_p * (P * wwr) + c_q * (Q * wwr);
    }
    sum_m += m_i;
    sum_cp += c_p;
    sum_cq += c_q;
    s1 += (m_i + c_p) * s;
    s2 += (m_i + c_p) * s * s;
    loads.add_force(k, p, f);
  }
  const Mat3 E = skew(k.e);
  loads.mass.block<3, 3>(0, 0) += sum_m * Mat3::Identity() + sum_cp * P + sum_cq * Q;
  loads.mass.block<3, 3>(0, 3) -= s1 * E;
  loads.mass.block<3, 3>(3, 0) += s1 * E;
  loads.mass.block<3, 3>(3, 3) += s2 * P;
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
