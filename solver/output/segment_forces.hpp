// The per-segment quantities MoorDyn writes for a line (its T_j, C_j, strain
// and strain rate), from the kinematics of the line's last evaluation:
// segment j (0..N-1) joins nodes j and j+1.
#pragma once

#include "solver/model/model.hpp"
#include "solver/physics/line_forces.hpp"

namespace vivfarm::output {

// N, the axial spring force EA (l_s - l) / l along the segment; zero when slack.
model::Vec3 segment_spring_force(const model::LineModel& line, const physics::LineWork& w, int j);
// N, the axial damping force BA (dl_s/dt) / l along the segment.
model::Vec3 segment_damping_force(const model::LineModel& line, const physics::LineWork& w, int j);
double segment_strain(const model::LineModel& line, const physics::LineWork& w, int j);       // -
double segment_strain_rate(const model::LineModel& line, const physics::LineWork& w, int j);  // 1/s

// N, MoorDyn's node tension: |net force| at an end node, and at an internal
// node the mean of the two adjacent segments' spring plus damping forces.
double node_tension(const model::LineModel& line, const physics::LineWork& w, int node);

}  // namespace vivfarm::output
