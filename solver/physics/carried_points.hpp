// BNES masses on chords without a slider (MoorDyn's model: a free point hung
// by one-segment lines from the two ends of one free rod), as a flow of their
// own. Taut at EA up to 1e10 N, a chord holds its 3-5 kg mass against the rod at
// ~1e5 rad/s, thirty times the cable's step rate. Splitting the chords' force off
// alone fails there: the cable flow would hand the chord's steady load (the
// mass's weight, the cable's pull on the rod) to the chords' flow as one
// velocity kick per step, and the stiff tension-only chord answers every kick
// with a bounce once the step exceeds half its period.
//
// The split of the splitting scheme (integrate/slider_split.cpp) is instead:
//   cable flow: the mass is carried rigidly by its rod (its inertia and loads
//     are the rod's; p' = v_c + w x rho, v_p' = a_c + alpha_perp x rho +
//     w x (w x rho), rho = p - c), chords slack. The force q = M_p v_p' - f_p
//     the rod then exerts on the mass is recorded;
//   chords' flow: the rod's position and axis held; the mass moves at its
//     velocity relative to the carrying rod, p' = v_p - v_c - w x rho, under its
//     chords' tension and -q, the rod under the chords' reactions and the
//     reaction of q (+q, moment P_perp (rho x q)).
// The two flows add up to the full equations for any q; with q the carrying
// force, the chords' flow holds the chord's steady load as a steady tension.
// Each flow conserves the pair's linear momentum (q is internal to rod + mass).
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "solver/model/model.hpp"
#include "solver/physics/rigid_rod.hpp"

namespace vivfarm::physics {

// A free point with mass (no slider, no other lines) whose lines are
// one-segment chords without bending from the ends of one free rod.
struct CarriedPoint {
  int point = 0;             // index into Model::points
  int rod = 0;               // index into Model::rods
  std::vector<int> lines;    // indices into Model::lines
  std::vector<double> arms;  // m, signed distance of each chord's rod end from the centre along e
};

std::vector<CarriedPoint> find_carried_points(const model::Model& m);

// Adds a point of mass matrix M_p and load f at p, carried by the rod, to the
// rod's loads: a_p = a_c + alpha_perp x rho + w x (w x rho), rho = p - c, with
// alpha_perp the part of alpha across the axis. The rod's spin about its own
// axis carries no load in this model (physics/rigid_rod.hpp), and a point
// carried in spin would load it; across the axis the coupling is rigid.
void carry_point(const RodKinematics& k, const Vec3& p, const Mat3& M_p, const Vec3& f, RodLoads& loads);

// The chords' flow of one carried point. Unknowns y = [v_c, w, p, v_p].
class CarriedPointFlow {
 public:
  CarriedPointFlow(const model::Model& m, CarriedPoint cp);

  // Advances the rod's velocities and the point's position and velocity in x
  // over tau seconds, with the rod's own mass matrix (without the point), the
  // point's mass matrix and the carrying force q of the last evaluation.
  // Returns the sub-steps taken.
  int advance(Eigen::VectorXd& x, double tau, const Mat6& rod_mass, const Mat3& point_mass, const Vec3& q);
  const CarriedPoint& point() const { return cp_; }

 private:
  using Vec12 = Eigen::Matrix<double, 12, 1>;
  void rate(const Vec12& y, Vec12& dy) const;
  void rk4(const Vec12& y, double h, Vec12& out) const;
  double bound(const Vec12& y, double tau) const;
  void stretches(const Vec12& y, std::vector<double>& out) const;

  const model::Model& m_;
  CarriedPoint cp_;
  // Per advance(): the rod's held position and the masses.
  Vec3 c_, e_, q_;
  Mat6 rod_inv_ = Mat6::Identity();  // 1/kg, 1/(kg m), 1/(kg m^2) blocks
  Mat3 point_inv_ = Mat3::Identity();
  std::vector<Mat3> end_mobility_;           // 1/kg, the rod's at each chord's end
  double max_mobility_ = 0;                  // 1/kg, the pair's largest
  std::vector<double> stretch0_, stretch1_;  // the chords' stretches
};

}  // namespace vivfarm::physics
