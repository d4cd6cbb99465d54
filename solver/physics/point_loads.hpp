// A point's own mass (with added mass) and loads: weight, buoyancy and drag on
// its CdA. System::derivative and the chord-point sub-stepper both use it.
#pragma once

#include "solver/model/model.hpp"
#include "solver/physics/current_snapshot.hpp"

namespace vivfarm::physics {

struct PointOwnLoads {
  model::Mat3 mass;   // kg
  model::Vec3 force;  // N
};

inline PointOwnLoads point_own_loads(const model::PointModel& p, const model::Environment& env,
                                     const CurrentSnapshot& current, const model::Vec3& r,
                                     const model::Vec3& v, double drag_scale) {
  PointOwnLoads out;
  out.mass = (p.mass + env.rho_w * p.volume * p.Ca) * model::Mat3::Identity();
  out.force = model::Vec3(0, 0, -env.g * (p.mass - env.rho_w * p.volume));
  if (p.CdA > 0) {
    const model::Vec3 vrel = current.at(r.z()) - v;
    out.force += 0.5 * env.rho_w * p.CdA * drag_scale * vrel.norm() * vrel;
  }
  return out;
}

}  // namespace vivfarm::physics
