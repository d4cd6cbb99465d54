#include "solver/deck/deck_override.hpp"

#include <cmath>
#include <optional>
#include <type_traits>

#include "base/text.hpp"
#include "solver/deck/deck_time_step.hpp"
#include "solver/deck/internal/deck_options.hpp"

namespace vivfarm::deck {
namespace {

enum class Check { Any, NonNegative, Positive, Count };

template <class R>
struct Field {
  std::string_view name;
  std::vector<std::string_view> aliases;
  Check check = Check::Any;
  double* (*real)(R&) = nullptr;  // the field, when it is a real number
  int* (*count)(R&) = nullptr;    // the field, when it is a segment count
  bool turns_on_viv = false;
};

template <class R>
std::string field_names(const std::vector<Field<R>>& fields) {
  std::string out;
  for (const Field<R>& f : fields) out += (out.empty() ? "" : ", ") + std::string(f.name);
  return out;
}

template <class R>
const Field<R>* find_field(const std::vector<Field<R>>& fields, std::string_view name) {
  for (const Field<R>& f : fields) {
    if (text::iequals(f.name, name)) return &f;
    for (std::string_view a : f.aliases)
      if (text::iequals(a, name)) return &f;
  }
  return nullptr;
}

const std::vector<Field<LineType>>& line_type_fields() {
  using T = LineType;
  static const std::vector<Field<T>> f = {
      {"diameter", {}, Check::Positive, [](T& t) { return &t.diameter; }},
      {"mass_per_length", {}, Check::NonNegative, [](T& t) { return &t.mass_per_length; }},
      {"EA", {}, Check::Positive, [](T& t) { return &t.EA; }},
      {"BA", {}, Check::Any, [](T& t) { return &t.BA; }},
      {"EI", {}, Check::NonNegative, [](T& t) { return &t.EI; }},
      {"Cd", {}, Check::NonNegative, [](T& t) { return &t.Cd; }},
      {"Ca", {}, Check::NonNegative, [](T& t) { return &t.Ca; }},
      {"CdAx", {}, Check::NonNegative, [](T& t) { return &t.CdAx; }},
      {"CaAx", {}, Check::NonNegative, [](T& t) { return &t.CaAx; }},
      {"Cl", {}, Check::NonNegative, [](T& t) { return &t.Cl; }, nullptr, true},
      {"dF", {}, Check::NonNegative, [](T& t) { return &t.dF; }, nullptr, true},
      {"cF", {}, Check::Positive, [](T& t) { return &t.cF; }, nullptr, true},
  };
  return f;
}

const std::vector<Field<RodType>>& rod_type_fields() {
  using T = RodType;
  static const std::vector<Field<T>> f = {
      {"diameter", {}, Check::NonNegative, [](T& t) { return &t.diameter; }},
      {"mass_per_length", {}, Check::NonNegative, [](T& t) { return &t.mass_per_length; }},
      {"Cd", {}, Check::NonNegative, [](T& t) { return &t.Cd; }},
      {"Ca", {}, Check::NonNegative, [](T& t) { return &t.Ca; }},
      {"CdEnd", {}, Check::NonNegative, [](T& t) { return &t.CdEnd; }},
      {"CaEnd", {}, Check::NonNegative, [](T& t) { return &t.CaEnd; }},
  };
  return f;
}

const std::vector<Field<Point>>& point_fields() {
  using T = Point;
  static const std::vector<Field<T>> f = {
      {"mass", {}, Check::NonNegative, [](T& p) { return &p.mass; }},
      {"volume", {}, Check::NonNegative, [](T& p) { return &p.volume; }},
      {"CdA", {}, Check::NonNegative, [](T& p) { return &p.CdA; }},
      {"Ca", {}, Check::NonNegative, [](T& p) { return &p.Ca; }},
      {"x", {}, Check::Any, [](T& p) { return &p.pos[0]; }},
      {"y", {}, Check::Any, [](T& p) { return &p.pos[1]; }},
      {"z", {}, Check::Any, [](T& p) { return &p.pos[2]; }},
  };
  return f;
}

// Only a Free point moves by its own loads: the mass, volume, drag area and added mass of any
// other point act on nothing, and an override of them would be a design variable without
// effect. Field names compare as find_field compares them (case-insensitive).
bool inert_on(const Point& p, std::string_view field) {
  return p.attachment != Attachment::Free &&
         (text::iequals(field, "mass") || text::iequals(field, "volume") || text::iequals(field, "CdA") ||
          text::iequals(field, "Ca"));
}

std::string attachment_name(Attachment a) {
  switch (a) {
    case Attachment::Fixed:
      return "Fixed";
    case Attachment::Free:
      return "Free";
    case Attachment::Coupled:
      return "Coupled";
    case Attachment::Pinned:
      return "Pinned";
    case Attachment::Body:
      return "on a body";
  }
  return "not Free";
}

const std::vector<Field<Line>>& line_fields() {
  using T = Line;
  static const std::vector<Field<T>> f = {
      {"unstretched_length",
       {"length", "UnstrLen"},
       Check::Positive,
       [](T& l) { return &l.unstretched_length; }},
      {"num_segs", {"NumSegs"}, Check::Count, nullptr, [](T& l) { return &l.num_segs; }},
  };
  return f;
}

const std::vector<Field<Rod>>& rod_fields() {
  using T = Rod;
  static const std::vector<Field<T>> f = {
      {"xa", {}, Check::Any, [](T& r) { return &r.end_a[0]; }},
      {"ya", {}, Check::Any, [](T& r) { return &r.end_a[1]; }},
      {"za", {}, Check::Any, [](T& r) { return &r.end_a[2]; }},
      {"xb", {}, Check::Any, [](T& r) { return &r.end_b[0]; }},
      {"yb", {}, Check::Any, [](T& r) { return &r.end_b[1]; }},
      {"zb", {}, Check::Any, [](T& r) { return &r.end_b[2]; }},
      {"num_segs", {"NumSegs"}, Check::Count, nullptr, [](T& r) { return &r.num_segs; }},
  };
  return f;
}

constexpr std::string_view kPathForms =
    "line_type.<name>.<field>, rod_type.<name>.<field>, point.<id>.<field>, "
    "line.<id>.<field>, rod.<id>.<field> or option.<keyword>";

Error path_error(std::string_view path, const std::string& why) {
  return Error{"override path '" + std::string(path) + "': " + why};
}

std::string check_problem(Check check, double value) {
  switch (check) {
    case Check::Any:
      return "";
    case Check::NonNegative:
      return value >= 0 ? "" : "a value >= 0";
    case Check::Positive:
      return value > 0 ? "" : "a value > 0";
    case Check::Count:
      return value >= 1 && value == std::floor(value) && value <= 1e9 ? "" : "a whole number >= 1";
  }
  return "";
}

// A record located by a path, with the field table that applies to it.
struct Target {
  std::string kind;   // "point"
  std::string key;    // "3", or a type name
  std::string field;  // "mass"
};

std::optional<Target> split_path(std::string_view path) {
  const std::size_t first = path.find('.');
  const std::size_t last = path.rfind('.');
  if (first == std::string_view::npos || last == first || last + 1 >= path.size() || first == 0)
    return std::nullopt;
  return Target{std::string(path.substr(0, first)), std::string(path.substr(first + 1, last - first - 1)),
                std::string(path.substr(last + 1))};
}

// Reads (value == nullptr) or writes one field of record `r`.
template <class R>
Expected<double> access(R& r, const std::vector<Field<R>>& fields, std::string_view path,
                        const std::string& kind, const std::string& field_name, const double* value) {
  const Field<R>* f = find_field(fields, field_name);
  if (f == nullptr)
    return path_error(
        path, "no field '" + field_name + "' on a " + kind + "; the fields are " + field_names(fields));
  if (value == nullptr) return f->real ? *f->real(r) : static_cast<double>(*f->count(r));
  const std::string problem = check_problem(f->check, *value);
  if (!problem.empty()) return path_error(path, "expected " + problem + ", got " + text::format_real(*value));
  if (f->real)
    *f->real(r) = *value;
  else
    *f->count(r) = static_cast<int>(*value);
  if constexpr (std::is_same_v<R, LineType>) {
    if (f->turns_on_viv) r.has_viv = true;
  }
  if constexpr (std::is_same_v<R, Rod>) {
    if (r.end_a == r.end_b) return path_error(path, "rod ends A and B would coincide");
  }
  return *value;
}

template <class Items>
std::string id_list(const Items& items, std::string_view what) {
  if (items.empty()) return "the deck has no " + std::string(what) + "s";
  return std::string(what) + " ids run 1.." + std::to_string(items.size());
}

template <class Items>
std::string name_list(const Items& items) {
  std::string out;
  for (const auto& it : items) out += (out.empty() ? "" : ", ") + it.name;
  return out.empty() ? "none" : out;
}

Expected<double> access_option(Deck& deck, std::string_view path, std::string_view keyword,
                               const double* value) {
  const OptionSpec* spec = find_option(keyword);
  if (spec == nullptr || spec->kind == OptionSpec::Kind::Text) {
    std::string numeric;
    for (const OptionSpec& s : option_table())
      if (s.kind != OptionSpec::Kind::Text) numeric += (numeric.empty() ? "" : ", ") + std::string(s.name);
    return path_error(path, "expected a numeric option keyword (" + numeric + ")");
  }
  if (value == nullptr) return option_number(deck.options, *spec);
  if (Status s = set_option_number(deck.options, *spec, *value); !s)
    return path_error(path, s.error().message);
  return *value;
}

Expected<double> access_path(Deck& deck, std::string_view path, const double* value) {
  if (value != nullptr && !std::isfinite(*value))
    return path_error(path, "expected a finite value, got " + text::format_real(*value));
  if (path.substr(0, 7) == "option.") {
    const std::string_view keyword = path.substr(7);
    if (keyword.empty() || keyword.find('.') != std::string_view::npos)
      return path_error(path, "expected option.<keyword>");
    return access_option(deck, path, keyword, value);
  }
  const std::optional<Target> t = split_path(path);
  if (!t) return path_error(path, "expected one of " + std::string(kPathForms));
  if (t->kind == "line_type" || t->kind == "rod_type") {
    const bool line = t->kind == "line_type";
    if (line) {
      for (LineType& lt : deck.line_types)
        if (lt.name == t->key) return access(lt, line_type_fields(), path, "line type", t->field, value);
      return path_error(path, "no line type '" + t->key + "' (" + name_list(deck.line_types) + ")");
    }
    for (RodType& rt : deck.rod_types)
      if (rt.name == t->key) return access(rt, rod_type_fields(), path, "rod type", t->field, value);
    return path_error(path, "no rod type '" + t->key + "' (" + name_list(deck.rod_types) + ")");
  }
  if (t->kind != "point" && t->kind != "line" && t->kind != "rod")
    return path_error(path, "expected one of " + std::string(kPathForms));
  const auto id = text::parse_int(t->key);
  if (!id) return path_error(path, "expected a whole-number " + t->kind + " id, got '" + t->key + "'");
  if (t->kind == "point") {
    if (Point* p = deck.find_point(*id)) {
      if (value != nullptr && inert_on(*p, t->field))
        return path_error(path, "point " + t->key + " is " + attachment_name(p->attachment) + ", so its " +
                                    t->field + " has no effect (only a Free point's does)");
      return access(*p, point_fields(), path, "point", t->field, value);
    }
    return path_error(path, "no point " + t->key + " (" + id_list(deck.points, "point") + ")");
  }
  if (t->kind == "rod") {
    if (Rod* r = deck.find_rod(*id)) return access(*r, rod_fields(), path, "rod", t->field, value);
    return path_error(path, "no rod " + t->key + " (" + id_list(deck.rods, "rod") + ")");
  }
  for (Line& l : deck.lines)
    if (l.id == *id) return access(l, line_fields(), path, "line", t->field, value);
  return path_error(path, "no line " + t->key + " (" + id_list(deck.lines, "line") + ")");
}

}  // namespace

Status apply_override(Deck& deck, std::string_view path, double value) {
  // Checked on a copy, so a refused override leaves the deck as it was.
  Deck changed = deck;
  Expected<double> r = access_path(changed, path, &value);
  if (!r) return r.error();
  // Without dtM a run steps at the CFL step of the deck as it is: one this override makes 0
  // (a Mass/m of 0) is refused, as the reader refuses it.
  if (changed.options.given.count("dtM") == 0) {
    if (Expected<CflStep> step = cfl_time_step(changed); !step)
      return Error{"override path '" + std::string(path) + "': expected " + step.error().message};
  }
  deck = std::move(changed);
  return ok_status();
}

std::string canonical_path(std::string_view path) {
  const std::string as_given(path);
  if (path.substr(0, 7) == "option.") {
    const OptionSpec* spec = find_option(path.substr(7));
    return spec != nullptr ? "option." + std::string(spec->name) : as_given;
  }
  const std::optional<Target> t = split_path(path);
  if (!t) return as_given;
  const auto field_of = [&](const auto& fields) -> std::optional<std::string> {
    const auto* f = find_field(fields, t->field);
    return f != nullptr ? std::optional<std::string>(std::string(f->name)) : std::nullopt;
  };
  std::optional<std::string> field;
  std::string key = t->key;
  if (t->kind == "line_type") field = field_of(line_type_fields());
  if (t->kind == "rod_type") field = field_of(rod_type_fields());
  if (t->kind == "point" || t->kind == "line" || t->kind == "rod") {
    const auto id = text::parse_int(t->key);
    if (!id) return as_given;
    key = std::to_string(*id);
    field = t->kind == "point"  ? field_of(point_fields())
            : t->kind == "line" ? field_of(line_fields())
                                : field_of(rod_fields());
  }
  return field ? t->kind + "." + key + "." + *field : as_given;
}

Expected<double> read_field(const Deck& deck, std::string_view path) {
  // access_path only reads when given no value.
  return access_path(const_cast<Deck&>(deck), path, nullptr);
}

std::vector<std::string> override_paths(const Deck& deck) {
  std::vector<std::string> out;
  auto add = [&](const std::string& prefix, const auto& fields) {
    for (const auto& f : fields) out.push_back(prefix + std::string(f.name));
  };
  for (const LineType& t : deck.line_types) add("line_type." + t.name + ".", line_type_fields());
  for (const RodType& t : deck.rod_types) add("rod_type." + t.name + ".", rod_type_fields());
  for (const Point& p : deck.points)
    for (const auto& f : point_fields())
      if (!inert_on(p, f.name)) out.push_back("point." + std::to_string(p.id) + "." + std::string(f.name));
  for (const Line& l : deck.lines) add("line." + std::to_string(l.id) + ".", line_fields());
  for (const Rod& r : deck.rods) add("rod." + std::to_string(r.id) + ".", rod_fields());
  for (const OptionSpec& s : option_table())
    if (s.kind != OptionSpec::Kind::Text) out.push_back("option." + std::string(s.name));
  return out;
}

}  // namespace vivfarm::deck
