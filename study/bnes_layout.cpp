#include "study/bnes_layout.hpp"

namespace vivfarm::study {
namespace {

using deck::LineEnd;

bool attaches_to_point(const LineEnd& end, int point_id) {
  return end.kind == LineEnd::Kind::Point && end.id == point_id;
}

bool is_rod_end(const LineEnd& end) {
  return end.kind == LineEnd::Kind::RodA || end.kind == LineEnd::Kind::RodB;
}

// Why `point` is not a BNES mass, or "" when it is; fills `device` when it is.
std::string bnes_shape(const deck::Deck& deck, const deck::Point& point, BnesDevice& device) {
  if (point.attachment != deck::Attachment::Free) return "it is not a Free point";
  device = BnesDevice{};
  device.point_id = point.id;
  for (const deck::Line& line : deck.lines) {
    const bool at_a = attaches_to_point(line.end_a, point.id);
    const bool at_b = attaches_to_point(line.end_b, point.id);
    if (!at_a && !at_b) continue;
    const LineEnd& other = at_a ? line.end_b : line.end_a;
    if (at_a && at_b) return "line " + std::to_string(line.id) + " has both ends on it";
    if (line.num_segs != 1) {
      return "line " + std::to_string(line.id) + " has " + std::to_string(line.num_segs) +
             " segments (a chord has 1)";
    }
    if (!is_rod_end(other)) {
      return "line " + std::to_string(line.id) + " does not end at a rod end (R<n>A/R<n>B)";
    }
    device.chord_lines.push_back(line.id);
    device.rods.insert(other.id);
  }
  if (device.chord_lines.empty()) return "no line attaches to it";
  for (const deck::Slider& slider : deck.sliders) {
    if (slider.point_id == point.id) device.sliders.push_back(slider.id);
  }
  return "";
}

}  // namespace

Expected<BnesLayout> find_bnes(const deck::Deck& deck, const std::optional<std::vector<int>>& explicit_points,
                               const std::string& deck_name) {
  BnesLayout layout;
  if (explicit_points) {
    std::set<int> wanted(explicit_points->begin(), explicit_points->end());
    for (int id : wanted) {
      if (!deck.find_point(id)) {
        return Error{deck_name + ": bnes point " + std::to_string(id) + ": no such point"};
      }
    }
    for (const deck::Point& point : deck.points) {
      if (!wanted.count(point.id)) continue;
      BnesDevice device;
      std::string why = bnes_shape(deck, point, device);
      if (!why.empty()) {
        return Error{deck_name + ": bnes point " + std::to_string(point.id) + " is not a BNES mass: " + why};
      }
      layout.devices.push_back(std::move(device));
    }
  } else {
    for (const deck::Point& point : deck.points) {
      BnesDevice device;
      if (bnes_shape(deck, point, device).empty()) layout.devices.push_back(std::move(device));
    }
  }
  for (const BnesDevice& device : layout.devices) {
    layout.points.insert(device.point_id);
    layout.chord_lines.insert(device.chord_lines.begin(), device.chord_lines.end());
    layout.sliders.insert(device.sliders.begin(), device.sliders.end());
  }
  for (const deck::Line& line : deck.lines) {
    if (!layout.is_chord(line.id)) layout.cable_line_types.insert(line.type);
  }
  for (const deck::Line& line : deck.lines) {
    if (layout.is_chord(line.id) && !layout.cable_line_types.count(line.type)) {
      layout.chord_line_types.insert(line.type);
    }
  }
  return layout;
}

}  // namespace vivfarm::study
