// A rod as a rigid cylinder: centre c, unit axis e = (r_B - r_A)/L, and the
// mass, added mass and loads of its lumped nodes, collected about c.
// Rotation about the rod's own axis carries no load in this model (every
// moment on it is perpendicular to e), so the axis alone describes attitude.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "solver/model/model.hpp"
#include "solver/physics/current_snapshot.hpp"

namespace vivfarm::physics {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using model::Mat3;
using model::Vec3;

struct RodKinematics {
  Vec3 c = Vec3::Zero();   // m, centre
  Vec3 e = Vec3::UnitZ();  // -, unit axis from end A to end B
  Vec3 v = Vec3::Zero();   // m/s, centre velocity
  Vec3 w = Vec3::Zero();   // rad/s, angular velocity
  double half_length = 0;  // m
  Vec3 end_a() const { return c - half_length * e; }
  Vec3 end_b() const { return c + half_length * e; }
  Vec3 velocity_at(const Vec3& p) const { return v + w.cross(p - c); }
};

// Generalised mass and load about the centre: M [a_c; alpha] = F.
struct RodLoads {
  Mat6 mass = Mat6::Zero();        // kg, kg m, kg m^2 blocks
  Vec6 force = Vec6::Zero();       // N, N m; includes the inertial (centripetal) terms
  Vec3 drag_force = Vec3::Zero();  // N, net Morison drag on the rod itself
  // MoorDyn v2.7.1's rod inertia (model::Model::moordyn_rod_inertia): every mass m_i at
  // rho_i from end A also gets m_i w x (w x rho_i), which turns the full equations into
  // MoorDyn's, solved about end A without velocity terms.
  bool moordyn_inertia = false;
  void add_point_mass(const RodKinematics& k, const Vec3& p, const Mat3& m);  // m symmetric
  void add_force(const RodKinematics& k, const Vec3& p, const Vec3& f);
  void add_moment(const Vec3& moment) { force.tail<3>() += moment; }
};

// The rod's own mass, added mass, weight, buoyancy and drag at time t.
void add_rod_own_loads(const model::RodModel& rod, const model::Model& m, const CurrentSnapshot& current,
                       const RodKinematics& k, double drag_scale, RodLoads& loads);

// z = A^-1 b for a generalised mass matrix A (symmetric positive definite) by
// Cholesky; the sizes of a rod alone (6) and of a rod with one slider (7, every
// BNES) use fixed-size storage.
void solve_mass_matrix(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, Eigen::VectorXd& z);

inline Mat3 skew(const Vec3& a) {
  Mat3 s;
  s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return s;
}

}  // namespace vivfarm::physics
