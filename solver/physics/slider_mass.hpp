// One slider's point in a free rod's generalised mass and load. With the
// unknowns z = [a_c (3), alpha (3), sddot_1..sddot_k] the point's acceleration
// is a_p = J z + h, J = [I, s R, n] with n in the slider's own column; the point
// adds J^T M_p J to the mass matrix and J^T g to the load (g = f_p - M_p h).
#pragma once

#include <Eigen/Dense>

#include "solver/model/model.hpp"

namespace vivfarm::physics {

// A is the (6 + k) square mass matrix, col the slider's column (6 + j), SR = s R.
template <class MatA>
void add_slider_mass(MatA& A, int col, const model::Mat3& M, const model::Mat3& SR, const model::Vec3& n) {
  const model::Mat3 MSR = M * SR;
  const model::Vec3 Mn = M * n;
  const model::Vec3 SRtMn = SR.transpose() * Mn;
  A.template block<3, 3>(0, 0) += M;
  A.template block<3, 3>(0, 3) += MSR;
  A.template block<3, 3>(3, 0) += MSR.transpose();
  A.template block<3, 3>(3, 3) += SR.transpose() * MSR;
  A.template block<3, 1>(0, col) += Mn;
  A.template block<1, 3>(col, 0) += Mn.transpose();
  A.template block<3, 1>(3, col) += SRtMn;
  A.template block<1, 3>(col, 3) += SRtMn.transpose();
  A(col, col) += n.dot(Mn);
}

// b is the (6 + k) load: J^T g.
template <class VecB>
void add_slider_load(VecB& b, int col, const model::Mat3& SR, const model::Vec3& n, const model::Vec3& g) {
  b.template head<3>() += g;
  b.template segment<3>(3) += SR.transpose() * g;
  b[col] += n.dot(g);
}

}  // namespace vivfarm::physics
