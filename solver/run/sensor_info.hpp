// Where a P2P sensor of a run measures: the cable node nearest its depth at t = 0.
#pragma once

namespace vivfarm::run {

struct SensorInfo {
  double z_target = 0;  // m, requested depth
  int line_id = 0;      // deck line id
  int node = 0;         // node index in that line, 0 = end A
  double z0 = 0;        // m, node depth at t = 0
};

}  // namespace vivfarm::run
