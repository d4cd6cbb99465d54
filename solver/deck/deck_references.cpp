// Checks between sections: every type, body, point and rod a row names exists,
// and sliders hold free points on free or fixed rods.
#include <cmath>

#include "solver/deck/internal/deck_parse.hpp"
#include "solver/deck/internal/deck_words.hpp"

namespace vivfarm::deck {
namespace {

Error at(const SourceLoc& loc, std::string_view what, std::string_view got) {
  return text::expected_error(loc.file, loc.line, what, got);
}

template <class Items>
std::string name_list(const Items& items) {
  std::string out;
  for (const auto& it : items) out += (out.empty() ? "" : ", ") + it.name;
  return out.empty() ? "none defined" : out;
}

// "1 rod defined", "0 bodies defined"
std::string count_text(std::size_t n, std::string_view what) {
  std::string word(what);
  if (n != 1) word = word == "body" ? "bodies" : word + "s";
  return std::to_string(n) + " " + word + " defined";
}

bool body_exists(const Deck& deck, int id) {
  for (const Body& b : deck.bodies)
    if (b.id == id) return true;
  return false;
}

Status check_body(const Deck& deck, const SourceLoc& loc, Attachment att, int body_id, Holder holder) {
  const bool needs_body = att == Attachment::Body || (att == Attachment::Pinned && body_id > 0);
  if (needs_body && !body_exists(deck, body_id))
    return at(loc, "a body from BODIES (" + count_text(deck.bodies.size(), "body") + ")",
              attachment_word(holder, att, body_id));
  return ok_status();
}

Status check_line_end(const Deck& deck, const Line& line, const LineEnd& end) {
  const std::string word = line_end_word(end);
  if (end.kind == LineEnd::Kind::Point) {
    if (deck.find_point(end.id) == nullptr)
      return at(line.loc, "a point from POINTS (" + count_text(deck.points.size(), "point") + ")", word);
  } else if (deck.find_rod(end.id) == nullptr) {
    return at(line.loc, "a rod from RODS (" + count_text(deck.rods.size(), "rod") + ")", word);
  }
  return ok_status();
}

Status check_slider(const Deck& deck, const Slider& s) {
  const Point* p = deck.find_point(s.point_id);
  if (p == nullptr)
    return at(s.loc, "a point from POINTS (" + count_text(deck.points.size(), "point") + ")",
              std::to_string(s.point_id));
  if (p->attachment != Attachment::Free)
    return at(s.loc,
              "a Free point for the slider (point " + std::to_string(p->id) + " is " +
                  attachment_word(Holder::Point, p->attachment, p->body_id) + ")",
              std::to_string(s.point_id));
  const Rod* r = deck.find_rod(s.rod_id);
  if (r == nullptr)
    return at(s.loc, "a rod from RODS (" + count_text(deck.rods.size(), "rod") + ")",
              std::to_string(s.rod_id));
  if (r->attachment != Attachment::Free && r->attachment != Attachment::Fixed)
    return at(s.loc,
              "a Free or Fixed rod for the slider (rod " + std::to_string(r->id) + " is " +
                  attachment_word(Holder::Rod, r->attachment, r->body_id) + ")",
              std::to_string(s.rod_id));
  // n = normalize(d - (d.e) e) needs d off the rod axis e.
  Vec3 e{r->end_b[0] - r->end_a[0], r->end_b[1] - r->end_a[1], r->end_b[2] - r->end_a[2]};
  const double le = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
  const Vec3& d = s.ref_dir;
  const double ld = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  const double de = (d[0] * e[0] + d[1] * e[1] + d[2] * e[2]) / le;
  const double off_axis2 = ld * ld - de * de;
  if (!(off_axis2 > 1e-12 * ld * ld))
    return at(s.loc, "a slider RefDir not parallel to rod " + std::to_string(r->id) + "'s axis",
              text::format_real(d[0]) + "," + text::format_real(d[1]) + "," + text::format_real(d[2]));
  return ok_status();
}

}  // namespace

Status check_references(const Deck& deck) {
  for (const Rod& r : deck.rods) {
    if (deck.find_rod_type(r.type) == nullptr)
      return at(r.loc, "a rod type from ROD TYPES (" + name_list(deck.rod_types) + ")", r.type);
    if (Status s = check_body(deck, r.loc, r.attachment, r.body_id, Holder::Rod); !s) return s;
  }
  for (const Point& p : deck.points)
    if (Status s = check_body(deck, p.loc, p.attachment, p.body_id, Holder::Point); !s) return s;
  for (const Line& l : deck.lines) {
    if (deck.find_line_type(l.type) == nullptr)
      return at(l.loc, "a line type from LINE TYPES (" + name_list(deck.line_types) + ")", l.type);
    if (Status s = check_line_end(deck, l, l.end_a); !s) return s;
    if (Status s = check_line_end(deck, l, l.end_b); !s) return s;
  }
  for (const Slider& s : deck.sliders)
    if (Status st = check_slider(deck, s); !st) return st;
  return ok_status();
}

}  // namespace vivfarm::deck
