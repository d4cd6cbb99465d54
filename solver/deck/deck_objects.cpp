// BODIES, RODS, POINTS and LINES rows. References to other sections are
// resolved later (check_references), since sections may come in any order.
#include <cmath>

#include "solver/deck/internal/deck_parse.hpp"
#include "solver/deck/internal/deck_words.hpp"

namespace vivfarm::deck {
namespace {

constexpr std::string_view kBodyLayout = "ID Attachment X0 Y0 Z0 r0 p0 y0 Mass CG I Volume CdA Ca";
constexpr std::string_view kRodLayout = "ID RodType Attachment Xa Ya Za Xb Yb Zb NumSegs RodOutputs";
constexpr std::string_view kPointLayout = "ID Attachment X Y Z Mass Volume CdA Ca";
constexpr std::string_view kPointForceLayout = "ID Attachment X Y Z Mass Volume FX FY FZ CdA Ca";
constexpr std::string_view kLineLayout = "ID LineType AttachA AttachB UnstrLen NumSegs Outputs";

// A body column of "a|b|c" values; `counts` lists the accepted counts.
Expected<std::vector<double>> bar_values(const Row& row, std::size_t i, std::string_view what,
                                         const std::vector<std::size_t>& counts, bool non_negative) {
  std::vector<double> values;
  std::string_view field = row[i];
  std::string count_list;
  for (std::size_t c : counts) count_list += (count_list.empty() ? "" : " or ") + std::to_string(c);
  const std::string want = std::string(what) + " as " + count_list + " numbers separated by '|'" +
                           (non_negative ? ", each >= 0" : "");
  while (true) {
    const std::size_t bar = field.find('|');
    const auto v = text::parse_real(field.substr(0, bar));
    if (!v || (non_negative && *v < 0)) return row.expected(want, row[i]);
    values.push_back(*v);
    if (bar == std::string_view::npos) break;
    field.remove_prefix(bar + 1);
  }
  for (std::size_t c : counts)
    if (values.size() == c) return values;
  return row.expected(want, row[i]);
}

Expected<Body> body(const Row& row) {
  if (row.size() != 14) return row.expected_columns("14", kBodyLayout);
  Body b;
  b.loc = row.loc();
  DECK_TRY_ASSIGN(b.id, row.integer(0, "body id"));
  const auto att = parse_body_attachment(row[1]);
  if (!att) return row.expected(kBodyAttachmentHelp, row[1]);
  b.attachment = att->attachment;
  for (std::size_t k = 0; k < 6; ++k)
    DECK_TRY_ASSIGN(b.pose[k], row.real(2 + k, "body pose (x y z roll pitch yaw)"));
  DECK_TRY_ASSIGN(b.mass, row.non_negative(8, "body mass"));
  std::vector<double> v;
  DECK_TRY_ASSIGN(v, bar_values(row, 9, "centre of gravity CG", {1, 3}, false));
  b.cg = v.size() == 1 ? Vec3{0, 0, v[0]} : Vec3{v[0], v[1], v[2]};
  DECK_TRY_ASSIGN(v, bar_values(row, 10, "inertia I", {1, 3}, true));
  b.inertia = v.size() == 1 ? Vec3{v[0], v[0], v[0]} : Vec3{v[0], v[1], v[2]};
  DECK_TRY_ASSIGN(b.volume, row.non_negative(11, "body volume"));
  // MoorDyn's 2- and 6-value forms add rotational drag, which vivfarm does not model.
  DECK_TRY_ASSIGN(v, bar_values(row, 12, "drag area CdA", {1, 2, 3, 6}, true));
  b.CdA = v.size() <= 2 ? Vec3{v[0], v[0], v[0]} : Vec3{v[0], v[1], v[2]};
  DECK_TRY_ASSIGN(v, bar_values(row, 13, "added-mass coefficient Ca", {1, 3}, true));
  b.Ca = v.size() == 1 ? Vec3{v[0], v[0], v[0]} : Vec3{v[0], v[1], v[2]};
  return b;
}

Expected<Rod> rod(const Row& row) {
  if (row.size() != 11) return row.expected_columns("11", kRodLayout);
  Rod r;
  r.loc = row.loc();
  DECK_TRY_ASSIGN(r.id, row.integer(0, "rod id"));
  r.type = row[1];
  const auto att = parse_rod_attachment(row[2]);
  if (!att) return row.expected(kRodAttachmentHelp, row[2]);
  r.attachment = att->attachment;
  r.body_id = att->body_id;
  for (std::size_t k = 0; k < 3; ++k) {
    DECK_TRY_ASSIGN(r.end_a[k], row.real(3 + k, "rod end A coordinate (Xa Ya Za)"));
    DECK_TRY_ASSIGN(r.end_b[k], row.real(6 + k, "rod end B coordinate (Xb Yb Zb)"));
  }
  DECK_TRY_ASSIGN(r.num_segs, row.integer(9, "rod NumSegs"));
  if (r.num_segs < 1) return row.expected("rod NumSegs >= 1", row[9]);
  if (r.end_a == r.end_b) return row.expected("rod ends A and B at different positions", row.text());
  r.outputs = row[10];
  return r;
}

Expected<Point> point(const Row& row) {
  const std::size_t n = row.size();
  if (n != 9 && n != 12)
    return row.expected_columns("9 or 12",
                                std::string(kPointLayout) + ", or " + std::string(kPointForceLayout));
  Point p;
  p.loc = row.loc();
  DECK_TRY_ASSIGN(p.id, row.integer(0, "point id"));
  const auto att = parse_point_attachment(row[1]);
  if (!att) return row.expected(kPointAttachmentHelp, row[1]);
  p.attachment = att->attachment;
  p.body_id = att->body_id;
  for (std::size_t k = 0; k < 3; ++k) DECK_TRY_ASSIGN(p.pos[k], row.real(2 + k, "point X Y Z"));
  DECK_TRY_ASSIGN(p.mass, row.non_negative(5, "point mass"));
  DECK_TRY_ASSIGN(p.volume, row.non_negative(6, "point volume"));
  std::size_t coeffs = 7;
  if (n == 12) {
    for (std::size_t k = 7; k < 10; ++k) {
      double f = 0;
      DECK_TRY_ASSIGN(f, row.real(k, "point external force FX FY FZ"));
      if (f != 0) return row.expected("zero point external forces FX FY FZ (vivfarm applies none)", row[k]);
    }
    coeffs = 10;
  }
  DECK_TRY_ASSIGN(p.CdA, row.non_negative(coeffs, "point drag area CdA"));
  DECK_TRY_ASSIGN(p.Ca, row.non_negative(coeffs + 1, "point added-mass coefficient Ca"));
  return p;
}

constexpr const char* kLineEndHelp = "a line end: a point id (3, P3, Point3, C3) or a rod end (R1A, R1B)";

Expected<Line> line(const Row& row) {
  if (row.size() != 7) return row.expected_columns("7", kLineLayout);
  Line l;
  l.loc = row.loc();
  DECK_TRY_ASSIGN(l.id, row.integer(0, "line id"));
  l.type = row[1];
  const auto a = parse_line_end(row[2]);
  if (!a) return row.expected(std::string(kLineEndHelp) + " for AttachA", row[2]);
  const auto b = parse_line_end(row[3]);
  if (!b) return row.expected(std::string(kLineEndHelp) + " for AttachB", row[3]);
  if (a->kind == b->kind && a->id == b->id) return row.expected("AttachB different from AttachA", row[3]);
  l.end_a = *a;
  l.end_b = *b;
  DECK_TRY_ASSIGN(l.unstretched_length, row.positive(4, "unstretched length UnstrLen"));
  DECK_TRY_ASSIGN(l.num_segs, row.integer(5, "line NumSegs"));
  if (l.num_segs < 1) return row.expected("line NumSegs >= 1", row[5]);
  l.outputs = row[6];
  return l;
}

template <class Item, class Parse>
Status parse_objects(const Section& s, const std::string& file, std::vector<Item>& items,
                     std::string_view what, Parse parse) {
  for (const Row& row : data_rows(s, file)) {
    Expected<Item> item = parse(row);
    if (!item) return item.error();
    if (Status ids = check_next_id(row, item->id, items, what); !ids) return ids;
    items.push_back(std::move(*item));
  }
  return ok_status();
}

}  // namespace

Status parse_bodies(const Section& s, const std::string& file, Deck& deck) {
  return parse_objects(s, file, deck.bodies, "body", body);
}
Status parse_rods(const Section& s, const std::string& file, Deck& deck) {
  return parse_objects(s, file, deck.rods, "rod", rod);
}
Status parse_points(const Section& s, const std::string& file, Deck& deck) {
  return parse_objects(s, file, deck.points, "point", point);
}
Status parse_lines(const Section& s, const std::string& file, Deck& deck) {
  return parse_objects(s, file, deck.lines, "line", line);
}

}  // namespace vivfarm::deck
