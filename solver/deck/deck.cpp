#include "solver/deck/deck.hpp"

#include <algorithm>

namespace vivfarm::deck {
namespace {
template <class Vec, class Pred>
auto* find_in(Vec& items, Pred pred) {
  auto it = std::find_if(items.begin(), items.end(), pred);
  return it == items.end() ? nullptr : &*it;
}
}  // namespace

const LineType* Deck::find_line_type(const std::string& name) const {
  return find_in(line_types, [&](const LineType& t) { return t.name == name; });
}
LineType* Deck::find_line_type(const std::string& name) {
  return find_in(line_types, [&](const LineType& t) { return t.name == name; });
}
const RodType* Deck::find_rod_type(const std::string& name) const {
  return find_in(rod_types, [&](const RodType& t) { return t.name == name; });
}
const Point* Deck::find_point(int id) const {
  return find_in(points, [&](const Point& p) { return p.id == id; });
}
Point* Deck::find_point(int id) {
  return find_in(points, [&](const Point& p) { return p.id == id; });
}
const Rod* Deck::find_rod(int id) const {
  return find_in(rods, [&](const Rod& r) { return r.id == id; });
}
Rod* Deck::find_rod(int id) {
  return find_in(rods, [&](const Rod& r) { return r.id == id; });
}

std::string Deck::option_row(const std::string& keyword) const {
  const auto at = options.given_at.find(keyword);
  return at == options.given_at.end() ? path.string()
                                      : at->second.file + ":" + std::to_string(at->second.line);
}

}  // namespace vivfarm::deck
