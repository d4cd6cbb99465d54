#include "solver/physics/slider_frame.hpp"

namespace vivfarm::physics {

SliderFrame slider_frame(const Vec3& d, const Vec3& e) {
  SliderFrame f;
  const Vec3 u = d - d.dot(e) * e;
  f.u_norm = u.norm();
  f.n = u / f.u_norm;
  f.P = Mat3::Identity() - f.n * f.n.transpose();
  f.U = -e * e.cross(d).transpose() + d.dot(e) * skew(e);
  f.R = f.P * f.U / f.u_norm;
  return f;
}

}  // namespace vivfarm::physics
