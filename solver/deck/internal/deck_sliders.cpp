// The vivfarm SLIDERS section: rows `ID Point Rod [RefDir]`.
#include <cmath>

#include "solver/deck/internal/deck_parse.hpp"
#include "solver/deck/internal/deck_sliders.hpp"
#include "solver/deck/internal/deck_words.hpp"

namespace vivfarm::deck {
namespace {

constexpr std::string_view kSliderLayout = "ID Point Rod [RefDir]";
constexpr const char* kRefDirHelp =
    "a slider RefDir: x, y, z, -x, -y, -z or a vector like 0,1,0 (not all zero)";

std::optional<int> rod_reference(std::string_view word) {
  const auto runs = word_runs(word);
  if (!runs || runs->size() != 2) return std::nullopt;
  if (!((*runs)[0].empty() || (*runs)[0] == "R" || (*runs)[0] == "ROD")) return std::nullopt;
  const auto n = text::parse_int((*runs)[1]);
  if (!n || *n < 1) return std::nullopt;
  return n;
}

Expected<Slider> slider(const Row& row) {
  if (row.size() != 3 && row.size() != 4) return row.expected_columns("3 or 4", kSliderLayout);
  Slider s;
  s.loc = row.loc();
  DECK_TRY_ASSIGN(s.id, row.integer(0, "slider id"));
  if (s.id < 1) return row.expected("a slider id >= 1", row[0]);
  const auto p = parse_line_end(row[1]);
  if (!p || p->kind != LineEnd::Kind::Point)
    return row.expected("a point id (3, P3 or Point3) for the slider's Point", row[1]);
  s.point_id = p->id;
  const auto r = rod_reference(row[2]);
  if (!r) return row.expected("a rod id (2, R2 or Rod2) for the slider's Rod", row[2]);
  s.rod_id = *r;
  if (row.size() == 4) {
    const auto d = parse_ref_dir(row[3]);
    if (!d) return row.expected(kRefDirHelp, row[3]);
    s.ref_dir = *d;
  }
  return s;
}

}  // namespace

std::optional<Vec3> parse_ref_dir(std::string_view word) {
  const std::string up = text::upper(word);
  const std::string axis = !up.empty() && (up[0] == '+' || up[0] == '-') ? up.substr(1) : up;
  const double sign = !up.empty() && up[0] == '-' ? -1.0 : 1.0;
  if (axis == "X") return Vec3{sign, 0, 0};
  if (axis == "Y") return Vec3{0, sign, 0};
  if (axis == "Z") return Vec3{0, 0, sign};
  Vec3 d{};
  std::size_t k = 0;
  std::string_view rest = word;
  while (true) {
    const std::size_t comma = rest.find(',');
    const auto v = text::parse_real(rest.substr(0, comma));
    if (!v || k >= 3) return std::nullopt;
    d[k++] = *v;
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  if (k != 3 || (d[0] == 0 && d[1] == 0 && d[2] == 0)) return std::nullopt;
  return d;
}

std::string ref_dir_word(const Vec3& d) {
  for (std::size_t k = 0; k < 3; ++k) {
    const std::size_t j = (k + 1) % 3, m = (k + 2) % 3;
    if (d[j] == 0 && d[m] == 0 && (d[k] == 1 || d[k] == -1))
      return std::string(d[k] < 0 ? "-" : "") + "xyz"[k];
  }
  return text::format_real(d[0]) + "," + text::format_real(d[1]) + "," + text::format_real(d[2]);
}

Status parse_sliders(const Section& s, const std::string& file, Deck& deck) {
  for (const Row& row : data_rows(s, file)) {
    Expected<Slider> sl = slider(row);
    if (!sl) return sl.error();
    for (const Slider& other : deck.sliders) {
      if (other.id == sl->id)
        return row.expected("a unique slider id (slider " + std::to_string(sl->id) +
                                " is already defined at line " + std::to_string(other.loc.line) + ")",
                            row[0]);
      if (other.point_id == sl->point_id)
        return row.expected("a point not held by another slider (slider " + std::to_string(other.id) +
                                " at line " + std::to_string(other.loc.line) + " holds point " +
                                std::to_string(sl->point_id) + ")",
                            row[1]);
    }
    deck.sliders.push_back(std::move(*sl));
  }
  return ok_status();
}

}  // namespace vivfarm::deck
