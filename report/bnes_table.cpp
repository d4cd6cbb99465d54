#include "report/bnes_table.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "study/bnes_layout.hpp"

namespace vivfarm::report {
namespace {

using deck::Vec3;

Vec3 minus(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

// The angle between the chord from a rod end to the mass and the rod's axis, deg: the
// paper's phi0 (its Fig. 3a: y = L tan phi0 with the mass at rest).
double chord_angle_deg(const deck::Rod& rod, const deck::LineEnd& at_rod, const Vec3& mass) {
  const Vec3 end = at_rod.kind == deck::LineEnd::Kind::RodA ? rod.end_a : rod.end_b;
  const Vec3 axis = minus(rod.end_b, rod.end_a);
  const Vec3 chord = minus(mass, end);
  const double la = norm(axis), lc = norm(chord);
  if (la == 0 || lc == 0) return std::nan("");
  const double along = std::abs(dot(axis, chord)) / la;
  const double across = std::sqrt(std::max(0.0, lc * lc - along * along));
  return std::atan2(across, along) * 180.0 / std::numbers::pi;
}

}  // namespace

Expected<std::vector<BnesRow>> bnes_table(const deck::Deck& deck,
                                          const std::optional<std::vector<int>>& explicit_points,
                                          const std::string& deck_name) {
  auto layout = study::find_bnes(deck, explicit_points, deck_name);
  if (!layout) return layout.error();
  std::vector<BnesRow> rows;
  for (const study::BnesDevice& device : layout->devices) {
    const deck::Point* mass = deck.find_point(device.point_id);
    if (!mass) continue;
    BnesRow row;
    row.point_id = device.point_id;
    row.mass_kg = mass->mass;
    row.depth_m = mass->pos[2];
    if (!device.rods.empty())
      if (const deck::Rod* rod = deck.find_rod(*device.rods.begin()))
        row.depth_m = (rod->end_a[2] + rod->end_b[2]) / 2;
    double angle_sum = 0;
    int angles = 0;
    for (int line_id : device.chord_lines) {
      const auto line = std::find_if(deck.lines.begin(), deck.lines.end(),
                                     [&](const deck::Line& l) { return l.id == line_id; });
      if (line == deck.lines.end()) continue;
      if (row.chord_type.empty() && !row.chords_differ) {
        row.chord_type = line->type;
        if (const deck::LineType* type = deck.find_line_type(line->type)) {
          row.ea_n = type->EA;
          row.ba_ns = type->BA;
        }
      } else if (line->type != row.chord_type) {
        row.chords_differ = true;
      }
      const bool mass_at_b =
          line->end_b.kind == deck::LineEnd::Kind::Point && line->end_b.id == device.point_id;
      const deck::LineEnd& at_rod = mass_at_b ? line->end_a : line->end_b;
      if (const deck::Rod* rod = deck.find_rod(at_rod.id)) {
        const double a = chord_angle_deg(*rod, at_rod, mass->pos);
        if (std::isfinite(a)) {
          angle_sum += a;
          ++angles;
        }
      }
    }
    if (row.chords_differ) row.chord_type.clear();
    row.phi0_deg = angles ? angle_sum / angles : std::nan("");
    rows.push_back(row);
  }
  std::stable_sort(rows.begin(), rows.end(),
                   [](const BnesRow& a, const BnesRow& b) { return a.depth_m > b.depth_m; });
  for (std::size_t k = 0; k < rows.size(); ++k) rows[k].number = static_cast<int>(k) + 1;
  return rows;
}

}  // namespace vivfarm::report
