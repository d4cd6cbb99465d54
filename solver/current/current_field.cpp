// Interpolation in MoorDyn's current tables. Contracts (the readers check them):
// z and t strictly ascending, u sized z.size() (steady) or t.size() * z.size().
//
// Time wraps with period P = (t_last - t_first) + (t_last - t_before_last): MoorDyn
// resamples the table on a uniform grid and indexes it modulo its length, so
// after the last row the field returns to the first row over one more interval.
#include "solver/current/current_field.hpp"

#include <algorithm>
#include <cmath>

namespace vivfarm::current {
namespace {

struct Bracket {
  std::size_t i0 = 0, i1 = 0;
  double f = 0;  // value = (1 - f) v[i0] + f v[i1]
};

// Linear in x, clamped to the end values outside [xs.front(), xs.back()].
Bracket bracket_clamped(const std::vector<double>& xs, double x) {
  if (xs.size() == 1 || x <= xs.front()) return {0, 0, 0};
  if (x >= xs.back()) return {xs.size() - 1, xs.size() - 1, 0};
  const auto hi = std::upper_bound(xs.begin(), xs.end(), x);
  const std::size_t i1 = static_cast<std::size_t>(hi - xs.begin());
  const std::size_t i0 = i1 - 1;
  return {i0, i1, (x - xs[i0]) / (xs[i1] - xs[i0])};
}

Bracket bracket_periodic(const std::vector<double>& ts, double t) {
  const std::size_t n = ts.size();
  if (n == 1) return {0, 0, 0};
  const double span = ts.back() - ts.front();
  const double last_gap = ts[n - 1] - ts[n - 2];
  const double period = span + last_gap;
  double tau = std::fmod(t - ts.front(), period);
  if (tau < 0) tau += period;
  if (tau >= span) return {n - 1, 0, std::min((tau - span) / last_gap, 1.0)};
  // Search on offsets from the first row, so rows are hit exactly when ts[0] != 0.
  std::size_t lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    if (ts[mid] - ts.front() <= tau)
      lo = mid;
    else
      hi = mid;
  }
  const double a = ts[lo] - ts.front(), b = ts[hi] - ts.front();
  return {lo, hi, (tau - a) / (b - a)};
}

Vec3 mix(const Vec3& a, const Vec3& b, double f) {
  if (f == 0) return a;
  return {a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2])};
}

}  // namespace

CurrentField CurrentField::steady(std::vector<double> z, std::vector<Vec3> u) {
  CurrentField f;
  f.z_ = std::move(z);
  f.u_ = std::move(u);
  return f;
}

CurrentField CurrentField::dynamic(std::vector<double> z, std::vector<double> t, std::vector<Vec3> u) {
  CurrentField f;
  f.z_ = std::move(z);
  f.t_ = std::move(t);
  f.u_ = std::move(u);
  return f;
}

Vec3 CurrentField::velocity(double z, double t) const {
  if (z_.empty()) return {0, 0, 0};
  const Bracket bz = bracket_clamped(z_, z);
  if (t_.empty()) return mix(u_[bz.i0], u_[bz.i1], bz.f);
  const Bracket bt = bracket_periodic(t_, t);
  const std::size_t nz = z_.size();
  const Vec3 at0 = mix(u_[bt.i0 * nz + bz.i0], u_[bt.i0 * nz + bz.i1], bz.f);
  const Vec3 at1 = mix(u_[bt.i1 * nz + bz.i0], u_[bt.i1 * nz + bz.i1], bz.f);
  return mix(at0, at1, bt.f);
}

void CurrentField::profile(double t, std::vector<Vec3>& out) const {
  const std::size_t nz = z_.size();
  out.resize(nz);
  if (t_.empty()) {
    for (std::size_t i = 0; i < nz; ++i) out[i] = u_[i];
    return;
  }
  const Bracket bt = bracket_periodic(t_, t);
  for (std::size_t i = 0; i < nz; ++i) out[i] = mix(u_[bt.i0 * nz + i], u_[bt.i1 * nz + i], bt.f);
}

CurrentField CurrentField::scaled(double factor) const {
  CurrentField f = *this;
  for (Vec3& v : f.u_)
    for (double& c : v) c *= factor;
  return f;
}

}  // namespace vivfarm::current
