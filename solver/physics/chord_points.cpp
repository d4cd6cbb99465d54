#include "solver/physics/chord_points.hpp"

#include <algorithm>
#include <cmath>

namespace vivfarm::physics {

using model::EndRef;

std::vector<ChordPoint> find_chord_points(const model::Model& m) {
  std::vector<ChordPoint> out;
  for (size_t k = 0; k < m.points.size(); ++k) {
    const auto& p = m.points[k];
    if (p.state_offset < 0 || p.slider >= 0) continue;
    const double m_eff = p.mass + m.env.rho_w * p.volume * p.Ca;  // kg
    if (!(m_eff > 0)) continue;
    const auto at_point = [&](const EndRef& e) { return e.at_point(static_cast<int>(k)); };
    ChordPoint cp;
    cp.point = static_cast<int>(k);
    bool ok = true;
    int chords = 0;
    double stiffness = 0, damping = 0;  // N/m, N s/m: sums over the chords
    for (size_t j = 0; j < m.lines.size(); ++j) {
      const auto& line = m.lines[j];
      if (!at_point(line.end_a) && !at_point(line.end_b)) continue;
      if (line.n_segs != 1 || line.EI > 0) {
        ok = false;
        break;
      }
      ++chords;
      stiffness += line.EA / line.seg_length;
      damping += std::max(0.0, line.BA) / line.seg_length;
    }
    if (!ok || chords == 0) continue;
    // |lambda| of a spring-damper mass is at most max(omega, c/m).
    cp.rate = std::max(std::sqrt(stiffness / m_eff), damping / m_eff);
    out.push_back(std::move(cp));
  }
  return out;
}

}  // namespace vivfarm::physics
