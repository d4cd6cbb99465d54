// Water, gravity and seabed: the same for every object of a model.
#pragma once

namespace vivfarm::model {

struct Environment {
  double rho_w = 1025;         // kg/m^3, water density
  double g = 9.81;             // m/s^2
  double depth = 0;            // m, positive; seabed at z = -depth
  double kBot = 3.0e6;         // Pa/m, seabed stiffness per contact area
  double cBot = 3.0e5;         // Pa s/m, seabed damping per contact area
  double mu_friction = 0;      // -, seabed kinetic friction coefficient
  double fric_damp = 200;      // s/m, slope of MoorDyn's saturated-damping friction
  double stat_dyn_fric = 1.0;  // -, static/kinetic friction ratio
};

}  // namespace vivfarm::model
