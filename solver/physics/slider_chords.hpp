// The BNES chords of a slider, as a flow of their own. A slider's mass and its
// rod exchange the chords' tension along the slider's direction n, and with
// chord EA up to 1e10 N the hardening contact outside the dead band rings at
// up to about 1e4 rad/s: a few steps of the cable per contact. The splitting
// scheme (integrate/slider_split.cpp) steps everything else with the cable and
// this flow in sub-steps that resolve the contact:
//   s' = sdot,  A(s) [rod (v, w) | sdot]' = Q_chords(s, sdot, v, w) - J^T M_p sdot R w,
// with the rod's position and axis held, and the rod's and the points' mass
// matrices of the last evaluation (physics/system.cpp). Q's translational part
// is the chords' force on the mass plus its reaction on the rod's ends, zero
// by construction; the last term is the half of the Coriolis pair 2 sdot ndot
// that comes with moving s (the cable flow keeps the other), so that each flow
// alone conserves the pair's linear momentum.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "solver/model/model.hpp"
#include "solver/physics/rigid_rod.hpp"

namespace vivfarm::physics {

// A one-segment line from a slider's point to an end of the slider's own rod.
struct SliderChord {
  int line = 0;            // index into Model::lines
  int slider = 0;          // index into Model::sliders
  bool rod_end_a = false;  // the other end is the rod's end A (else B)
};

// Every slider chord of the model, in line order.
std::vector<SliderChord> find_slider_chords(const model::Model& m);

// Tension of a chord at stretched length ls (m) and rate ldot (m/s), N:
// tension-only spring EA (ls - l)/l and damping BA ldot / l (as the line model).
inline double chord_tension(const model::LineModel& line, double ls, double ldot) {
  const double l = line.seg_length;
  return (ls > l ? line.EA * (ls - l) / l : 0.0) + line.BA * ldot / l;
}

// The chords' flow of one rod and the sliders on it. Unknowns
// y = [v (3), w (3) (free rods only) | s_1..s_k | sdot_1..sdot_k].
class SliderChordFlow {
 public:
  SliderChordFlow(const model::Model& m, int rod, std::vector<int> sliders,
                  const std::vector<SliderChord>& chords);

  // Advances the rod's velocities and the sliders' s, sdot in x over tau
  // seconds, with the rod's mass (free rods) and each point's mass matrix.
  // Returns the sub-steps taken.
  int advance(Eigen::VectorXd& x, double tau, const Mat6& rod_mass, const std::vector<Mat3>& point_mass);
  int rod() const { return rod_; }

 private:
  struct Link {
    int line;    // index into Model::lines
    int slot;    // index into sliders_
    double arm;  // m, signed distance of the rod end from the centre along e
  };
  void setup(const Eigen::VectorXd& x, const Mat6& rod_mass, const std::vector<Mat3>& point_mass);
  void mass_matrix(const Eigen::VectorXd& y);
  void rate(const Eigen::VectorXd& y, Eigen::VectorXd& dy);
  void rk4(const Eigen::VectorXd& y, double h, Eigen::VectorXd& out);
  double bound(const Eigen::VectorXd& y, double tau);
  void solve_one(double s, Eigen::VectorXd& z) const;
  void stretches(const Eigen::VectorXd& y, std::vector<double>& out) const;

  const model::Model& m_;
  int rod_ = 0;
  bool free_ = false;
  bool one_on_free_ = false;  // one slider on a free rod: solve_one instead of the 7x7
  int nr_ = 0;                // 6 for a free rod, else 0
  std::vector<int> sliders_;  // indices into Model::sliders
  std::vector<Link> links_;
  // Per advance(): the rod's frozen attitude and the masses.
  Vec3 c_, e_;
  std::vector<Vec3> n_;
  std::vector<Mat3> R_;   // P U / |u|: ndot = R w
  std::vector<Mat3> Mp_;  // kg, point mass matrices
  Mat6 rod_mass_ = Mat6::Zero();
  // One slider on a free rod: K^-1, G0..G2 and M_p^-1 (setup, solve_one).
  Mat6 kinv_ = Mat6::Zero();
  Mat3 g0_ = Mat3::Zero(), g1_ = Mat3::Zero(), g2_ = Mat3::Zero(), mp_inv_ = Mat3::Zero();
  bool elimination_ready_ = false;  // kinv_ .. mp_inv_ hold for rod_mass_, e_ and Mp_[0]
  // Work storage, sized once.
  Eigen::VectorXd y_, y1_, ymid_, tmp_, k1_, k2_, k3_, k4_, Q_, z_;
  Eigen::MatrixXd A_;
  std::vector<Vec3> f_;
  std::vector<double> stretch0_, stretch1_;  // the chords' stretches
};

}  // namespace vivfarm::physics
