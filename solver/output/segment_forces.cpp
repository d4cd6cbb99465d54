#include "solver/output/segment_forces.hpp"

namespace vivfarm::output {
namespace {

std::size_t at(int j) { return static_cast<std::size_t>(j); }

}  // namespace

double segment_strain(const model::LineModel& line, const physics::LineWork& w, int j) {
  return w.lstr[at(j)] / line.seg_length - 1.0;
}

double segment_strain_rate(const model::LineModel& line, const physics::LineWork& w, int j) {
  return w.qs[at(j)].dot(w.rd[at(j + 1)] - w.rd[at(j)]) / line.seg_length;
}

model::Vec3 segment_spring_force(const model::LineModel& line, const physics::LineWork& w, int j) {
  const double strain = segment_strain(line, w, j);
  return strain > 0 ? model::Vec3(line.EA * strain * w.qs[at(j)]) : model::Vec3::Zero();
}

model::Vec3 segment_damping_force(const model::LineModel& line, const physics::LineWork& w, int j) {
  return line.BA * segment_strain_rate(line, w, j) * w.qs[at(j)];
}

double node_tension(const model::LineModel& line, const physics::LineWork& w, int node) {
  if (node == 0 || node == line.n_segs) return w.force[at(node)].norm();
  const model::Vec3 sum = segment_spring_force(line, w, node) + segment_damping_force(line, w, node) +
                          segment_spring_force(line, w, node - 1) + segment_damping_force(line, w, node - 1);
  return 0.5 * sum.norm();
}

}  // namespace vivfarm::output
