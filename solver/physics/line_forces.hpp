// Forces on the nodes of one lumped-mass line (MoorDyn v2's line model):
// tension-only axial springs, axial damping on the strain rate, bending from
// the angle between adjacent segments, weight and buoyancy, added mass,
// Morison drag on the relative velocity, seabed contact and friction, and
// Thorsen's cross-flow lift on internal nodes.
#pragma once

#include <vector>

#include "solver/model/model.hpp"
#include "solver/physics/current_snapshot.hpp"
#include "solver/physics/phase_trig.hpp"

namespace vivfarm::physics {

using model::Mat3;
using model::Vec3;

// Per-node running mean squares of Thorsen's synchronisation model. Not part of
// the integrated state: held per line by physics::System and advanced once per
// accepted step (update_lift_phases in line_forces.cpp, LineEvalOptions::advance_memory).
struct VivNodeMemory {
  double ms_yd = 0;              // (m/s)^2, mean square of the cross-flow velocity
  double ms_ydd = 0;             // (m/s^2)^2, mean square of the cross-flow acceleration
  Vec3 acc_prev = Vec3::Zero();  // m/s^2, node acceleration of the previous evaluation
};

// A line node's mass matrix, M = a I + b q q^T (kg) with q the node's tangent.
struct NodeMass {
  double a, b;
};

// Work arrays and results of one line evaluation. Sized once (resize()).
struct LineWork {
  std::vector<Vec3> r, rd;         // m, m/s: node positions and velocities (0..N)
  std::vector<Vec3> q;             // -, node unit tangents (ends may be set by a rod)
  std::vector<Vec3> qs;            // -, segment unit tangents
  std::vector<double> lstr;        // m, stretched segment lengths
  std::vector<Vec3> force;         // N, net force on each node
  std::vector<Vec3> drag;          // N, Morison drag on each node (normal + tangential)
  std::vector<Vec3> lift;          // N, VIV lift on each node (zero at the ends)
  std::vector<double> phase_rate;  // rad/s, d(phi)/dt of internal nodes (1..N-1 -> 0..N-2)
  std::vector<Mat3> mass;          // kg, mass matrices incl. added mass of the END nodes (0, N)
  std::vector<Vec3> acc;           // m/s^2, accelerations of internal nodes (0 and N unused)
  // N, with the axial damping split off: the split-off damping on each node, whose share of
  // the acceleration Thorsen's yddot still sees (it is the node's whole acceleration).
  std::vector<Vec3> damping_force;
  std::vector<Vec3> crossflow;                // -, cross-flow unit vector q x v_p/|v_p| per node
  std::vector<double> vp_mag;                 // m/s, normal relative flow speed per node
  std::vector<double> cos_phase, sin_phase;   // -, of each internal node's lift phase
  std::vector<PhaseTrig> phase_trig;          // per node, the phases' reference sine and cosine
  std::vector<double> memory_rate;            // d(ms_yd, ms_ydd)/dt per internal node, when in the state
  bool clamped_a = false, clamped_b = false;  // end tangent imposed by a rod
  Vec3 end_moment_a = Vec3::Zero(), end_moment_b = Vec3::Zero();  // N m, bending moment on the rod
  void resize(int n_segs);
};

struct LineEvalOptions {
  double t = 0;                          // s
  bool viv_on = true;                    // false during IC relaxation
  double drag_scale = 1.0;               // CdScaleIC during relaxation
  double rms_weight = 0;                 // 1/n_m: weight of the newest sample in the running mean square
  bool advance_memory = false;           // true once per accepted step: store the updated mean squares
  const double* memory_state = nullptr;  // continuous form: (ms_yd, ms_ydd) per internal node
  double rms_memory = 0.05;              // s, T of the continuous form
  bool axial = true;          // false: no axial spring or damping (a slider chord in the split flow)
  bool axial_damping = true;  // false: axial damping left out of force and acc (applied implicitly by
                              // the damping split), but kept in the VIV model's yddot
};

// Fills work.force/drag/lift/mass/phase_rate from work.r, work.rd (and work.q at
// clamped ends) and the lift phases phi[0..N-2] of internal nodes 1..N-1.
void evaluate_line(const model::LineModel& line, const model::Model& m, const CurrentSnapshot& current,
                   const double* phi, std::vector<VivNodeMemory>& memory, const LineEvalOptions& opt,
                   LineWork& work);

// A line node's mass matrix M = a I + b q q^T for a node standing for `len` m of
// the line (its own mass and the added mass: transverse Ca, tangential CaAx), kg.
inline NodeMass node_mass(const model::LineModel& line, double rho_w, double len) {
  const double m_i = line.w * len, v_i = line.area * len;
  return {m_i + rho_w * v_i * line.Ca, rho_w * v_i * (line.CaAx - line.Ca)};
}

// Curvature (1/m) at a node from two unit tangents and the length they span,
// as MoorDyn computes it: 4/length * sqrt((1 - q1.q2)/2).
double curvature(double length, const Vec3& q1, const Vec3& q2);

}  // namespace vivfarm::physics
