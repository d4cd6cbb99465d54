// Seconds (and step counts) as the run's messages print them: nine significant digits.
#pragma once

#include <cstdio>
#include <string>

namespace vivfarm::run {

inline std::string seconds(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace vivfarm::run
