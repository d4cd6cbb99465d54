// The BNES chords of a slider, as a flow of their own. A slider's mass and its
// rod exchange the chords' tension along the slider's direction n, and with
// chord EA up to 1e10 N the hardening contact outside the dead band rings at
// up to about 1e4 rad/s: a few steps of the cable per contact. The splitting
// scheme (integrate/slider_split.hpp) steps everything else with the cable and
// this flow in sub-steps that resolve the contact:
//   s' = sdot,  [rod (v, w) | sdot]' = A^-1 Q_chords(s, sdot, v, w),
// with the rod's position and axis held, and A the rod + sliders' generalised
// mass matrix of the last evaluation (physics/system.cpp). Q's translational
// part is the chords' force on the mass plus its reaction on the rod ends, zero
// by construction, so the flow conserves the pair's linear momentum.
#pragma once

#include <vector>

#include "model/model.hpp"

namespace vivfarm::physics {

// A one-segment line from a slider's point to an end of the slider's own rod.
struct SliderChord {
  int line = 0;          // index into Model::lines
  int slider = 0;        // index into Model::sliders
  bool point_at_a = false;  // the line's end A is the slider's point (else end B)
  bool rod_end_a = false;   // the other end is the rod's end A (else B)
};

// Every slider chord of the model, in line order.
std::vector<SliderChord> find_slider_chords(const model::Model& m);

// Tension of a chord at stretched length ls (m) and rate ldot (m/s), N:
// tension-only spring EA (ls - l)/l and damping BA ldot / l (as the line model).
inline double chord_tension(const model::LineModel& line, double ls, double ldot) {
  const double l = line.seg_length;
  return (ls > l ? line.EA * (ls - l) / l : 0.0) + line.BA * ldot / l;
}

}  // namespace vivfarm::physics
