#include "study/mass_budget.hpp"

#include <cmath>
#include <set>
#include <sstream>

namespace vivfarm::study {

std::string line_type_mass_path(const std::string& type_name) {
  return "line_type." + type_name + ".mass_per_length";
}

std::string rod_type_mass_path(const std::string& type_name) {
  return "rod_type." + type_name + ".mass_per_length";
}

namespace {

double rod_length(const deck::Rod& rod) {
  const double dx = rod.end_b[0] - rod.end_a[0];
  const double dy = rod.end_b[1] - rod.end_a[1];
  const double dz = rod.end_b[2] - rod.end_a[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);  // m
}

}  // namespace

Expected<MassBudget> mass_budget(const deck::Deck& deck, const BnesLayout& layout,
                                 const std::string& deck_name) {
  MassBudget budget;
  for (const deck::Line& line : deck.lines) {
    const deck::LineType* type = deck.find_line_type(line.type);
    if (!type) {
      return Error{deck_name + ": line " + std::to_string(line.id) + ": unknown line type '" + line.type +
                   "'"};
    }
    const double mass = type->mass_per_length * line.unstretched_length;  // kg
    (layout.is_chord(line.id) ? budget.chords : budget.cable_lines) += mass;
  }
  for (const deck::Rod& rod : deck.rods) {
    const deck::RodType* type = deck.find_rod_type(rod.type);
    if (!type) {
      return Error{deck_name + ": rod " + std::to_string(rod.id) + ": unknown rod type '" + rod.type + "'"};
    }
    budget.rods += type->mass_per_length * rod_length(rod);
  }
  for (const deck::Point& point : deck.points) {
    if (point.attachment != deck::Attachment::Free) continue;
    (layout.points.count(point.id) ? budget.bnes_masses : budget.other_points) += point.mass;
  }
  return budget;
}

Expected<MassMatch> match_mass(const deck::Deck& design, const BnesLayout& layout, double baseline_total,
                               const std::string& context) {
  for (const deck::Line& line : design.lines) {
    if (layout.is_chord(line.id) && layout.cable_line_types.count(line.type)) {
      return Error{context + ": mass matching: chord line " + std::to_string(line.id) +
                   " uses the cable's line type '" + line.type +
                   "'; give the chords a line type of their own"};
    }
  }
  auto budget = mass_budget(design, layout, context);
  if (!budget) return budget.error();
  const double rest = budget->bnes_masses + budget->chords + budget->other_points;  // kg
  const double factor = (baseline_total - rest) / budget->cable();
  if (!(budget->cable() > 0) || !(factor > 0) || !std::isfinite(factor)) {
    std::ostringstream msg;
    msg.precision(10);
    msg << context << ": mass matching impossible: the cable weighs " << budget->cable()
        << " kg and the BNES with the other masses " << rest << " kg against a baseline of " << baseline_total
        << " kg (factor " << factor << ")";
    return Error{msg.str()};
  }
  MassMatch match;
  match.factor = factor;
  for (const deck::LineType& type : design.line_types) {
    if (layout.cable_line_types.count(type.name)) {
      match.overrides.emplace_back(line_type_mass_path(type.name), factor * type.mass_per_length);
    }
  }
  std::set<std::string> rod_types;
  for (const deck::Rod& rod : design.rods) rod_types.insert(rod.type);
  for (const deck::RodType& type : design.rod_types) {
    if (rod_types.count(type.name)) {
      match.overrides.emplace_back(rod_type_mass_path(type.name), factor * type.mass_per_length);
    }
  }
  return match;
}

}  // namespace vivfarm::study
