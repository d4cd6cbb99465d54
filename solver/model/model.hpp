// The immutable description of a simulated system, built once from a deck
// (model_builder.hpp). Many runs can share one Model; everything that changes
// in time lives in the integrator's state vector, laid out as Model::state_size()
// below says (the offsets set by model_lines.cpp and model_state.cpp).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "solver/current/current_field.hpp"
#include "solver/model/environment.hpp"

namespace vivfarm::model {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// What a line end is fastened to.
struct EndRef {
  enum class Kind { FixedPoint, FreePoint, RodA, RodB };
  Kind kind = Kind::FixedPoint;
  int index = 0;  // into Model::points or Model::rods
  bool on_rod() const { return kind == Kind::RodA || kind == Kind::RodB; }
  bool at_point(int point) const { return !on_rod() && index == point; }
};

struct LineModel {
  int deck_id = 0;
  int n_segs = 1;                             // N; nodes 0..N, internal nodes 1..N-1 are state
  double seg_length = 0;                      // m, unstretched segment length l
  double unstr_length = 0;                    // m, unstretched length L as given (N l to rounding)
  double d = 0;                               // m, diameter
  double area = 0;                            // m^2, pi d^2 / 4
  double w = 0;                               // kg/m, mass per length
  double EA = 0;                              // N
  double BA = 0;                              // N s, resolved (a negative deck value already turned into N s)
  double EI = 0;                              // N m^2
  double Cd = 0, Ca = 0, CdAx = 0, CaAx = 0;  // -
  bool viv = false;                           // Cl > 0
  double Cl = 0, dF = 0, cF = 0;              // -, Thorsen's model
  EndRef end_a, end_b;
  bool is_cable = true;  // counts in the metrics (false for BNES chords)
  std::string outputs;   // MoorDyn line output flags
  int state_offset = 0;  // first scalar of this line's internal-node positions
  int phase_offset = 0;  // first scalar of this line's lift phases (internal nodes)
};

struct PointModel {
  int deck_id = 0;
  bool free = false;
  Vec3 r0 = Vec3::Zero();  // m, initial (fixed: permanent) position
  double mass = 0;         // kg
  double volume = 0;       // m^3
  double CdA = 0;          // m^2
  double Ca = 0;           // -
  int slider = -1;         // index into Model::sliders when the point slides on a rod
  int state_offset = -1;   // free points without a slider: position in the state
};

struct RodModel {
  int deck_id = 0;
  bool free = false;
  Vec3 r_a0 = Vec3::Zero(), r_b0 = Vec3::Zero();  // m, initial end positions
  double length = 0;                              // m
  int n_segs = 1;
  double d = 0;                                 // m
  double w = 0;                                 // kg/m, mass per length
  double Cd = 0, Ca = 0, CdEnd = 0, CaEnd = 0;  // -
  std::string outputs;
  int state_offset = -1;  // free rods: 6 position-like scalars, then 6 velocity-like
};

// A BNES mass constrained to the rod-local transverse direction n.
struct SliderModel {
  int deck_id = 0;
  int point = 0;          // index into Model::points
  int rod = 0;            // index into Model::rods
  Vec3 ref_dir{0, 1, 0};  // d, global reference direction
  double s0 = 0;          // m, initial offset along n from the rod centre
  int state_offset = -1;  // s, then sdot in the velocity block
};

struct Model {
  Environment env;
  current::CurrentField current;
  std::vector<LineModel> lines;
  std::vector<PointModel> points;
  std::vector<RodModel> rods;
  std::vector<SliderModel> sliders;
  // A clamped line's bending moment reaches the rod it hangs on (Newton's
  // third law; conserves angular momentum and energy). MoorDyn v2.7.1 drops it:
  // false reproduces MoorDyn for comparisons (docs/solver-model.md).
  bool rod_end_moments = true;
  // MoorDyn v2.7.1's start of a line on a free rod's end B: laid toward A + L B/|B| (its
  // Rod::setup quaternion's end) while the rod starts on its deck axis. For comparisons;
  // by default such a line is laid toward the rod's end B.
  bool moordyn_rod_b_lines = false;
  // MoorDyn v2.7.1's free-rod inertia: solved about end A with no velocity terms (no
  // centripetal force of the rod's masses, no gyroscopic moment). For comparisons; by
  // default the rod has its full rigid-body equations.
  bool moordyn_rod_inertia = false;
  // Thorsen's running mean squares as integrated state (the continuous form,
  // d ms/dt = (y^2 - ms)/T_rms) instead of MoorDyn's once-per-step update.
  bool viv_memory_in_state = false;
  int n_pos = 0;    // position-like scalars in the state
  int n_phase = 0;  // lift-phase scalars in the state
  // State vector = [positions (n_pos) | velocities (n_pos) | lift phases (n_phase)
  //                 | mean squares (2 n_phase, only when viv_memory_in_state)].
  int memory_offset() const { return 2 * n_pos + n_phase; }
  int state_size() const { return 2 * n_pos + n_phase * (viv_memory_in_state ? 3 : 1); }
};

}  // namespace vivfarm::model
