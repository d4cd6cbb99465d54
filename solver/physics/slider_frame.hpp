// A BNES slider's direction on its rod and how it turns with the rod: the mass
// rides at p = c + s n, n = normalize(u), u = d - (d.e) e for the slider's
// reference direction d and the rod's axis e. With e' = w x e, u' = U w and
// n' = R w, where U = -e (e x d)^T + (d.e) [e]x, P = I - n n^T, R = P U / |u|.
#pragma once

#include "solver/physics/rigid_rod.hpp"

namespace vivfarm::physics {

struct SliderFrame {
  Vec3 n = Vec3::UnitY();     // -, the slider's direction
  double u_norm = 1;          // -, |u|
  Mat3 P = Mat3::Identity();  // -, I - n n^T
  Mat3 U = Mat3::Zero();      // u' = U w
  Mat3 R = Mat3::Zero();      // n' = R w
};

SliderFrame slider_frame(const Vec3& d, const Vec3& e);

}  // namespace vivfarm::physics
