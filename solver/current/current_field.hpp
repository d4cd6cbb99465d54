// A current field U(z, t) read from MoorDyn's current files.
//   Currents 1 (current_profile.txt): steady, depth dependent.
//   Currents 2 (current_profile_dynamic.txt): depth and time dependent.
// Linear in z (clamped outside the table) and, for the dynamic field, in t,
// with the time axis wrapping periodically after the last row as MoorDyn does.
#pragma once

#include <array>
#include <vector>

namespace vivfarm::current {

using Vec3 = std::array<double, 3>;

class CurrentField {
 public:
  CurrentField() = default;  // still water

  // Steady profile: one velocity per z level. z ascending, m; u in m/s.
  static CurrentField steady(std::vector<double> z, std::vector<Vec3> u);
  // Dynamic grid: u[it * z.size() + iz]. z and t ascending; t in s.
  static CurrentField dynamic(std::vector<double> z, std::vector<double> t, std::vector<Vec3> u);

  bool is_still() const { return z_.empty(); }
  bool is_dynamic() const { return !t_.empty(); }

  // Fluid velocity at depth z (m, up) and time t (s), m/s.
  Vec3 velocity(double z, double t) const;

  // Velocities at every z level at time t (one time bracket for all levels), m/s.
  void profile(double t, std::vector<Vec3>& out) const;

  // The same field with every velocity multiplied by factor (sensitivity studies).
  CurrentField scaled(double factor) const;

  const std::vector<double>& z_levels() const { return z_; }
  const std::vector<double>& times() const { return t_; }

 private:
  std::vector<double> z_;
  std::vector<double> t_;
  std::vector<Vec3> u_;
};

}  // namespace vivfarm::current
