// The current profile frozen at one time: interpolated in t once per
// evaluation, then only in z per node (the inner loop's cheap lookup).
#pragma once

#include <cmath>
#include <vector>

#include "solver/current/current_field.hpp"
#include "solver/model/model.hpp"

namespace vivfarm::physics {

class CurrentSnapshot {
 public:
  explicit CurrentSnapshot(const current::CurrentField& field);

  // Samples the field at every z level at time t (s).
  void update(double t);

  // Velocity at depth z (m), linear between levels, clamped outside: m/s.
  model::Vec3 at(double z) const {
    if (z_.empty()) return model::Vec3::Zero();
    if (z <= z_.front()) return u_.front();
    if (z >= z_.back()) return u_.back();
    std::size_t i;
    if (uniform_) {
      i = static_cast<std::size_t>((z - z_.front()) * inv_dz_);
      if (i >= z_.size() - 1) i = z_.size() - 2;
    } else {
      i = 0;
      while (z_[i + 1] < z) ++i;
    }
    const double f = (z - z_[i]) / (z_[i + 1] - z_[i]);
    return u_[i] + f * (u_[i + 1] - u_[i]);
  }

 private:
  const current::CurrentField& field_;
  std::vector<double> z_;
  std::vector<model::Vec3> u_;
  std::vector<current::Vec3> raw_;
  bool uniform_ = false;
  double inv_dz_ = 0;
  double t_ = std::nan("");  // s, time of the current samples
};

}  // namespace vivfarm::physics
