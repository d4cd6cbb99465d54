#include "solver/physics/current_snapshot.hpp"

namespace vivfarm::physics {

CurrentSnapshot::CurrentSnapshot(const current::CurrentField& field) : field_(field) {
  z_ = field.z_levels();
  u_.assign(z_.size(), model::Vec3::Zero());
  if (z_.size() >= 2) {
    const double dz = (z_.back() - z_.front()) / static_cast<double>(z_.size() - 1);
    uniform_ = true;
    for (std::size_t i = 1; i < z_.size(); ++i)
      if (std::abs((z_[i] - z_[i - 1]) - dz) > 1e-9 * std::max(1.0, std::abs(dz))) uniform_ = false;
    inv_dz_ = 1.0 / dz;
  }
  if (z_.size() == 1) {
    // A single level: the same velocity at every depth (two levels 1 m apart).
    const double z0 = z_[0];
    z_ = {z0, z0 + 1.0};
    u_.assign(2, model::Vec3::Zero());
  }
  update(0.0);
}

void CurrentSnapshot::update(double t) {
  // Runge-Kutta stages share times (t + h/2 twice, t + h with the next step's t).
  if (t == t_) return;
  t_ = t;
  const auto& levels = field_.z_levels();
  field_.profile(t, raw_);
  for (std::size_t i = 0; i < levels.size(); ++i) u_[i] = model::Vec3(raw_[i][0], raw_[i][1], raw_[i][2]);
  if (levels.size() == 1) u_[1] = u_[0];
}

}  // namespace vivfarm::physics
