// The sine and cosine of a lift phase, evaluated many times per step at
// phases that move little between evaluations (a stage moves a node's phase by
// about h * 2 pi St U / D, 0.01-0.03 rad at the cable's step). Each node keeps
// the sine and cosine at a reference phase phi_r, from sincos, and takes
// phi = phi_r + d by the angle-addition formulas with Taylor series for sin d
// and cos d; past |d| > kMaxOffset the reference moves to phi.
#pragma once

#include <cmath>

namespace vivfarm::physics {

class PhaseTrig {
 public:
  // |d| at most this (rad): the series below are then exact to 1e-20 (first
  // omitted terms d^14 / 14! = 4.3e-20 and d^15 / 15! = 7.1e-22).
  static constexpr double kMaxOffset = 0.25;

  void eval(double phi, double& s, double& c) {
    const double d = phi - ref_;
    if (!(std::abs(d) <= kMaxOffset)) {
      ref_ = phi;
      ::sincos(phi, &s_ref_, &c_ref_);
      s = s_ref_;
      c = c_ref_;
      return;
    }
    const double d2 = d * d;
    // cos d = sum (-1)^k d^2k / (2k)!, k = 0..6; sin d = d sum (-1)^k d^2k / (2k+1)!, k = 0..6,
    // nested: the factors are 1 / ((2k - 1) 2k) and 1 / (2k (2k + 1)).
    const double cd =
        1 - d2 * (1.0 / 2) *
                (1 - d2 * (1.0 / 12) *
                         (1 - d2 * (1.0 / 30) *
                                  (1 - d2 * (1.0 / 56) * (1 - d2 * (1.0 / 90) * (1 - d2 * (1.0 / 132))))));
    const double sd =
        d *
        (1 - d2 * (1.0 / 6) *
                 (1 - d2 * (1.0 / 20) *
                          (1 - d2 * (1.0 / 42) *
                                   (1 - d2 * (1.0 / 72) * (1 - d2 * (1.0 / 110) * (1 - d2 * (1.0 / 156)))))));
    s = s_ref_ * cd + c_ref_ * sd;
    c = c_ref_ * cd - s_ref_ * sd;
  }

 private:
  double ref_ = std::nan("");  // rad; NaN: no reference yet
  double s_ref_ = 0, c_ref_ = 1;
};

}  // namespace vivfarm::physics
