// deck_difference: what the writer must preserve, compared field by field.
#include <sstream>

#include "base/text.hpp"
#include "solver/deck/deck_writer.hpp"
#include "solver/deck/internal/deck_options.hpp"
#include "solver/deck/internal/deck_words.hpp"

namespace vivfarm::deck {
namespace {

std::string show(double v) { return text::format_real(v); }
std::string show(int v) { return std::to_string(v); }
std::string show(bool v) { return v ? "true" : "false"; }
std::string show(const std::string& v) { return "'" + v + "'"; }
std::string show(Attachment a) { return attachment_word(Holder::Rod, a, 0); }
std::string show(const Vec3& v) { return show(v[0]) + "," + show(v[1]) + "," + show(v[2]); }
std::string show(const std::array<double, 6>& v) {
  std::string s;
  for (double x : v) {
    if (!s.empty()) s += ',';
    s += show(x);
  }
  return s;
}
std::string show(const LineEnd& e) { return line_end_word(e); }

bool same(const LineEnd& a, const LineEnd& b) { return a.kind == b.kind && a.id == b.id; }
template <class T>
bool same(const T& a, const T& b) {
  return a == b;
}

// Collects the first difference; later comparisons are skipped once one is found.
class Diff {
 public:
  template <class T>
  void field(const std::string& where, const char* name, const T& a, const T& b) {
    if (!found_.empty() || same(a, b)) return;
    found_ = where + "." + name + ": " + show(a) + " vs " + show(b);
  }
  template <class Items, class Compare>
  void list(const char* name, const Items& a, const Items& b, Compare compare) {
    if (!found_.empty()) return;
    if (a.size() != b.size()) {
      found_ = std::string(name) + ": " + std::to_string(a.size()) + " vs " + std::to_string(b.size()) +
               " entries";
      return;
    }
    for (std::size_t i = 0; i < a.size() && found_.empty(); ++i)
      compare(std::string(name) + "[" + std::to_string(i) + "]", a[i], b[i]);
  }
  void note(std::string what) {
    if (found_.empty()) found_ = std::move(what);
  }
  const std::string& result() const { return found_; }

 private:
  std::string found_;
};

#define DECK_FIELD(f) d.field(w, #f, a.f, b.f)

// Given in the deck, or set away from MoorDyn's default (the writer then writes it).
bool sets(const Options& o, const OptionSpec& spec) {
  static const Options defaults;
  return o.given.count(std::string(spec.name)) > 0 || option_text(o, spec) != option_text(defaults, spec);
}

void compare_options(Diff& d, const Options& a, const Options& b) {
  for (const OptionSpec& spec : option_table()) {
    if (spec.kind == OptionSpec::Kind::Text)
      d.field("options", spec.name.data(), option_text(a, spec), option_text(b, spec));
    else
      d.field("options", spec.name.data(), option_number(a, spec), option_number(b, spec));
    d.field("options.given", spec.name.data(), sets(a, spec), sets(b, spec));
  }
}

}  // namespace

std::string deck_difference(const Deck& a_deck, const Deck& b_deck) {
  Diff d;
  d.field("deck", "title", a_deck.title, b_deck.title);
  d.list("line_types", a_deck.line_types, b_deck.line_types,
         [&](const std::string& w, const LineType& a, const LineType& b) {
           DECK_FIELD(name);
           DECK_FIELD(diameter);
           DECK_FIELD(mass_per_length);
           DECK_FIELD(EA);
           DECK_FIELD(BA);
           DECK_FIELD(EI);
           DECK_FIELD(Cd);
           DECK_FIELD(Ca);
           DECK_FIELD(CdAx);
           DECK_FIELD(CaAx);
           DECK_FIELD(has_viv);
           DECK_FIELD(Cl);
           DECK_FIELD(dF);
           DECK_FIELD(cF);
         });
  d.list("rod_types", a_deck.rod_types, b_deck.rod_types,
         [&](const std::string& w, const RodType& a, const RodType& b) {
           DECK_FIELD(name);
           DECK_FIELD(diameter);
           DECK_FIELD(mass_per_length);
           DECK_FIELD(Cd);
           DECK_FIELD(Ca);
           DECK_FIELD(CdEnd);
           DECK_FIELD(CaEnd);
         });
  d.list("bodies", a_deck.bodies, b_deck.bodies, [&](const std::string& w, const Body& a, const Body& b) {
    DECK_FIELD(id);
    DECK_FIELD(attachment);
    DECK_FIELD(pose);
    DECK_FIELD(mass);
    DECK_FIELD(cg);
    DECK_FIELD(inertia);
    DECK_FIELD(volume);
    DECK_FIELD(CdA);
    DECK_FIELD(Ca);
  });
  d.list("rods", a_deck.rods, b_deck.rods, [&](const std::string& w, const Rod& a, const Rod& b) {
    DECK_FIELD(id);
    DECK_FIELD(type);
    DECK_FIELD(attachment);
    DECK_FIELD(body_id);
    DECK_FIELD(end_a);
    DECK_FIELD(end_b);
    DECK_FIELD(num_segs);
    DECK_FIELD(outputs);
  });
  d.list("points", a_deck.points, b_deck.points, [&](const std::string& w, const Point& a, const Point& b) {
    DECK_FIELD(id);
    DECK_FIELD(attachment);
    DECK_FIELD(body_id);
    DECK_FIELD(pos);
    DECK_FIELD(mass);
    DECK_FIELD(volume);
    DECK_FIELD(CdA);
    DECK_FIELD(Ca);
  });
  d.list("lines", a_deck.lines, b_deck.lines, [&](const std::string& w, const Line& a, const Line& b) {
    DECK_FIELD(id);
    DECK_FIELD(type);
    DECK_FIELD(end_a);
    DECK_FIELD(end_b);
    DECK_FIELD(unstretched_length);
    DECK_FIELD(num_segs);
    DECK_FIELD(outputs);
  });
  d.list("sliders", a_deck.sliders, b_deck.sliders,
         [&](const std::string& w, const Slider& a, const Slider& b) {
           DECK_FIELD(id);
           DECK_FIELD(point_id);
           DECK_FIELD(rod_id);
           DECK_FIELD(ref_dir);
         });
  compare_options(d, a_deck.options, b_deck.options);
  d.list("outputs", a_deck.outputs, b_deck.outputs,
         [&](const std::string& w, const std::string& a, const std::string& b) { d.field(w, "name", a, b); });
  return d.result();
}

#undef DECK_FIELD

}  // namespace vivfarm::deck
