// The whole simulated system: maps (t, state) to d(state)/dt.
// State layout (model.hpp): [positions | velocities | lift phases]
//   line internal nodes: r (3), rdot (3) each
//   free points without slider: r (3), rdot (3)
//   free rods: centre c (3) and axis e (3) | centre velocity (3), angular velocity (3)
//   sliders: s | sdot
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "solver/model/model.hpp"
#include "solver/physics/carried_points.hpp"
#include "solver/physics/line_forces.hpp"
#include "solver/physics/rigid_rod.hpp"
#include "solver/physics/slider_chords.hpp"
#include "solver/physics/slider_frame.hpp"

namespace vivfarm::physics {

using StateVec = Eigen::VectorXd;

struct EvalOptions {
  bool viv_on = true;           // false during IC relaxation
  double drag_scale = 1.0;      // CdScaleIC during relaxation
  double rms_weight = 0;        // 1/n_m: dt / T_rms
  bool advance_memory = false;  // once per accepted step (MoorDyn's form of the mean squares)
  double rms_memory = 0.05;     // s, T_rms (continuous form)
  // The splitting scheme's cable flow: the BNES chords (of sliders and of
  // carried points) carry no tension here, slider offsets s are held, and each
  // carried point rides rigidly on its rod (physics/carried_points.hpp); the
  // chords' own flow is advance_chord_flows.
  bool split_chords = false;
  // Per line: 1 where its axial damping is left out (the damping split's
  // explicit flow, integrate/damping_split.cpp, which applies it implicitly).
  const std::vector<char>* damping_off = nullptr;
};

// y-power sums over cable-line nodes at the last evaluation, W.
struct CablePower {
  double viv = 0;
  double drag = 0;
};

class System {
 public:
  explicit System(const model::Model& model);

  const model::Model& model() const { return model_; }
  StateVec initial_state() const;

  // dxdt = f(t, x). Also records the node accelerations used by the VIV
  // model's next evaluation, and the cable y-power of this evaluation.
  void derivative(double t, const StateVec& x, StateVec& dxdt, const EvalOptions& opt);

  // After derivative(): kinematics and loads of that evaluation.
  const std::vector<LineWork>& lines() const { return line_work_; }
  const std::vector<RodKinematics>& rods() const { return rod_kin_; }
  const std::vector<Vec3>& point_positions() const { return point_r_; }
  CablePower cable_power() const { return power_; }

  // Positions only (no forces), cheap: fills lines()[k].r and point/rod kinematics.
  void kinematics(const StateVec& x);

  // Slider offset s (m) and rate (m/s) of slider k for state x.
  double slider_offset(const StateVec& x, int k) const;

  void reset_viv_memory();
  // The VIV model's previous acceleration of every internal node set to the last
  // evaluation's (MoorDyn v2.7.1 starts the run with those of its relaxation's last one).
  void keep_last_accelerations_for_viv();

  // The BNES chords' own flow over tau seconds: the slider chords
  // (physics/slider_chords.hpp) and the chords of carried points
  // (physics/carried_points.hpp); sub-stepped, rod positions held, with the
  // mass matrices (and carrying forces) of the last derivative() call, which
  // must have been made with split_chords.
  // Returns the sub-steps taken.
  int advance_chord_flows(StateVec& x, double tau);
  // A chord flow needed more than kMaxChordSubsteps in one step and gave up (x went NaN).
  bool chord_substeps_ran_out() const { return chord_substeps_ran_out_; }
  bool has_carried_points() const { return !carried_flows_.empty(); }

 private:
  void unpack(const StateVec& x);
  // The accelerations of rod k and its sliders into dxdt (system_rods.cpp).
  void solve_rod(size_t k, const StateVec& x, StateVec& dxdt, const EvalOptions& opt);

  const model::Model& model_;
  CurrentSnapshot current_;
  std::vector<LineWork> line_work_;
  std::vector<std::vector<VivNodeMemory>> viv_memory_;
  std::vector<RodKinematics> rod_kin_;
  std::vector<RodLoads> rod_loads_;
  std::vector<Vec3> point_r_, point_v_;
  std::vector<Vec3> point_force_;
  std::vector<Mat3> point_mass_;
  std::vector<SliderFrame> slider_frame_;      // of each slider, at the last unpack
  std::vector<std::vector<int>> rod_sliders_;  // sliders on each rod
  std::vector<SliderChord> slider_chords_;
  std::vector<SliderChordFlow> chord_flows_;  // one per rod with sliders
  std::vector<CarriedPointFlow> carried_flows_;
  std::vector<int> carried_of_point_;  // per point: index into carried_flows_, or -1
  std::vector<char> is_split_chord_;   // per line: a slider's or a carried point's chord
  std::vector<Vec3> carried_q_;        // N, the carrying force on each carried point
  std::vector<Mat6> rod_mass_alone_;   // per rod, without carried points (split evaluations)
  bool chord_substeps_ran_out_ = false;
  CablePower power_;
};

}  // namespace vivfarm::physics
