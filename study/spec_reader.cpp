#include "study/spec_reader.hpp"

#include <toml++/toml.h>

#include <cctype>
#include <charconv>
#include <map>
#include <set>
#include <sstream>

#include "base/text_file.hpp"
#include "solver/deck/deck_override.hpp"
#include "solver/integrate/stepper.hpp"
#include "study/derived_fields.hpp"
#include "study/internal/scenario_reader.hpp"
#include "study/internal/spec_table.hpp"

namespace vivfarm::study {

std::string SpecLoc::where() const { return line > 0 ? file + ":" + std::to_string(line) : file; }

namespace {

using spec_detail::read_scenarios;
using spec_detail::SpecError;
using spec_detail::SpecTable;

bool is_identifier(const std::string& name) {
  if (name.empty() || !(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_')) {
    return false;
  }
  for (char c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  return true;
}

// A study's name is printed in every summary and log line and stored with the study: one
// short line of text. Longer names are refused, and shown cut.
constexpr std::size_t kMaxStudyName = 200;  // bytes

// The length of the well-formed UTF-8 sequence at `at` (RFC 3629: no overlong forms, no
// surrogates, nothing past U+10FFFF), or 0.
std::size_t utf8_sequence(const std::string& s, std::size_t at) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char b = byte(at);
  if (b < 0x80) return 1;
  std::size_t n = b >= 0xc2 && b <= 0xdf ? 2 : b >= 0xe0 && b <= 0xef ? 3 : b >= 0xf0 && b <= 0xf4 ? 4 : 0;
  if (n == 0 || at + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k)
    if ((byte(at + k) & 0xc0) != 0x80) return 0;
  const unsigned char b1 = byte(at + 1);
  if ((b == 0xe0 && b1 < 0xa0) || (b == 0xed && b1 > 0x9f) || (b == 0xf0 && b1 < 0x90) ||
      (b == 0xf4 && b1 > 0x8f))
    return 0;
  return n;
}

// Why `name` cannot be a study's name, or "".
std::string name_problem(const std::string& name) {
  if (name.empty()) return "must not be empty";
  if (name.size() > kMaxStudyName) {
    std::size_t cut = 0;  // the first 40 bytes, not splitting a character
    while (cut < name.size() && cut < 40) {
      const std::size_t n = utf8_sequence(name, cut);
      if (n == 0 || static_cast<unsigned char>(name[cut]) < 0x20) break;
      cut += n;
    }
    return "must be at most " + std::to_string(kMaxStudyName) + " bytes; it has " +
           std::to_string(name.size()) + " ('" + name.substr(0, cut) + "...')";
  }
  for (std::size_t at = 0; at < name.size();) {
    const unsigned char b = static_cast<unsigned char>(name[at]);
    if (b < 0x20 || b == 0x7f)
      return "must be one line of printable text; byte " + std::to_string(at + 1) + " is control character " +
             std::to_string(b) + (b == 0 ? " (NUL, \\u0000)" : "");
    const std::size_t n = utf8_sequence(name, at);
    if (n == 0) return "must be UTF-8 text; byte " + std::to_string(at + 1) + " is not";
    at += n;
  }
  return "";
}

const toml::table& element_table(const toml::node& node, const std::string& source, const char* what) {
  const toml::table* table = node.as_table();
  if (!table) {
    throw SpecError{source + ":" + std::to_string(node.source().begin.line) + ": " + what +
                    " must be tables ([[" + what + "]])"};
  }
  return *table;
}

void read_settings(SpecTable& top, StudySpec& spec, const std::string& source) {
  StudySettings& s = spec.settings;
  if (const toml::table* sim = top.subtable("simulation")) {
    SpecTable t(*sim, source, "[simulation]");
    s.t_end = t.number("t_end", 10.0);
    if (!(s.t_end > 0)) t.fail("t_end", "must be > 0 s");
    if (t.has("dt")) {
      s.dt = t.number("dt");
      if (!(*s.dt > 0) || *s.dt > s.t_end) t.fail("dt", "must be > 0 s and at most t_end");
    }
    s.scheme = t.string("scheme", std::string("auto"));
    if (!integrate::is_known_scheme(s.scheme))
      t.fail("scheme",
             "unknown time scheme '" + s.scheme + "' (supported: " + integrate::kKnownSchemes + ")");
    t.reject_unknown_keys();
  }
  s.window = {0.0, std::min(10.0, s.t_end)};
  if (const toml::table* metrics = top.subtable("metrics")) {
    SpecTable t(*metrics, source, "[metrics]");
    s.sensor_z = t.number_list("sensors_z", 1, s.sensor_z);
    spec.sensors_loc = {source, t.line_of("sensors_z")};
    auto w = t.numbers("window", 2, {s.window[0], s.window[1]});
    if (!(w[0] >= 0 && w[0] < w[1] && w[1] <= s.t_end)) {
      char t_end[32];  // the shortest text that reads back to t_end
      const auto written = std::to_chars(t_end, t_end + sizeof t_end, s.t_end);
      t.fail("window",
             "must be [t_a, t_b] with 0 <= t_a < t_b <= t_end (" + std::string(t_end, written.ptr) + " s)");
    }
    s.window = {w[0], w[1]};
    t.reject_unknown_keys();
  }
}

void read_sampling(SpecTable& top, StudySpec& spec, const std::string& source) {
  const toml::table* sampling = top.subtable("sampling");
  if (!sampling) top.fail("sampling", "missing (required): [sampling] with n_designs");
  SpecTable t(*sampling, source, "[sampling]");
  std::int64_t n = t.integer("n_designs");
  // Building a study keeps every case in memory (about 3.6 kB each, 1 s per 10,000 here):
  // a million is minutes and gigabytes; the paper's studies have 10,000.
  if (n < 1 || n > 1'000'000) t.fail("n_designs", "must be between 1 and 1e6");
  spec.n_designs = static_cast<int>(n);
  std::string method = t.string("method", std::string("lhs"));
  if (method != "lhs") t.fail("method", "only \"lhs\" (Latin Hypercube) is supported");
  if (const toml::table* tiles = t.subtable("tiles")) {
    SpecTable tt(*tiles, source, "[sampling.tiles]");
    for (auto&& [key, node] : *tiles) {
      std::string group(key.str());
      std::int64_t count = tt.integer(group);
      if (count < 1 || count > n) {
        tt.fail(group, "distinct tuples must be between 1 and n_designs (" + std::to_string(n) + ")");
      }
      spec.tiles[group] = static_cast<int>(count);
      spec.tile_locs[group] = {source, tt.line_of(group)};
    }
  }
  t.reject_unknown_keys();
}

void read_variables(SpecTable& top, StudySpec& spec, const std::string& source) {
  const toml::array* vars = top.array("variable");
  if (!vars || vars->empty()) top.fail("variable", "missing (required): at least one [[variable]]");
  std::set<std::string> names;
  int index = 0;
  for (const toml::node& node : *vars) {
    ++index;
    SpecTable t(element_table(node, source, "variable"), source, "[[variable]] #" + std::to_string(index));
    DesignVariable v;
    v.loc = t.loc();
    v.name = t.string("name");
    if (!is_identifier(v.name)) {
      t.fail("name", "'" + v.name + "' must be an identifier (letters, digits, _)");
    }
    if (!names.insert(v.name).second) t.fail("name", "'" + v.name + "' is used twice");
    v.target = deck::canonical_path(t.string("target"));  // one spelling per field
    v.min = t.number("min");
    v.max = t.number("max");
    if (!(v.min < v.max)) t.fail("max", "must be greater than min");
    std::string scale = t.string("scale", std::string("linear"));
    if (scale == "linear") {
      v.scale = Scale::Linear;
    } else if (scale == "log10") {
      v.scale = Scale::Log10;
      if (!(v.min > 0)) t.fail("min", "must be > 0 for scale \"log10\"");
    } else {
      t.fail("scale", "expected \"linear\" or \"log10\", got \"" + scale + "\"");
    }
    v.group = t.string("group", std::string());
    t.reject_unknown_keys();
    spec.variables.push_back(std::move(v));
  }
}

void read_derived_and_fixed(SpecTable& top, StudySpec& spec, const std::string& source) {
  if (const toml::array* derived = top.array("derived")) {
    int index = 0;
    for (const toml::node& node : *derived) {
      ++index;
      SpecTable t(element_table(node, source, "derived"), source, "[[derived]] #" + std::to_string(index));
      DerivedField d;
      d.loc = t.loc();
      d.target = deck::canonical_path(t.string("target"));  // one spelling per field
      d.expr = t.string("expr");
      t.reject_unknown_keys();
      spec.derived.push_back(std::move(d));
    }
  }
  if (const toml::array* fixed = top.array("fixed")) {
    int index = 0;
    for (const toml::node& node : *fixed) {
      ++index;
      SpecTable t(element_table(node, source, "fixed"), source, "[[fixed]] #" + std::to_string(index));
      FixedField f;
      f.loc = t.loc();
      f.target = deck::canonical_path(t.string("target"));  // one spelling per field
      f.value = t.number("value");
      t.reject_unknown_keys();
      spec.fixed.push_back(std::move(f));
    }
  }
}

// Cross-checks that need the whole spec: one writer per deck field, tiles used.
void check_consistency(const StudySpec& spec, const std::string& source) {
  std::map<std::string, SpecLoc> writers;
  auto claim = [&](const std::string& target, const SpecLoc& loc) {
    if (target.empty()) throw SpecError{loc.where() + ": target must not be empty"};
    auto [it, fresh] = writers.emplace(target, loc);
    if (!fresh) {
      throw SpecError{loc.where() + ": target '" + target + "' is already set at " + it->second.where() +
                      "; a deck field has one writer"};
    }
  };
  for (const auto& v : spec.variables) claim(v.target, v.loc);
  for (const auto& d : spec.derived) claim(d.target, d.loc);
  for (const auto& f : spec.fixed) claim(f.target, f.loc);
  for (const auto& [group, count] : spec.tiles) {
    bool used = false;
    for (const auto& v : spec.variables) used = used || v.group == group;
    if (!used) {
      const auto at = spec.tile_locs.find(group);
      throw SpecError{(at != spec.tile_locs.end() ? at->second.where() : source) +
                      ": [sampling.tiles] group '" + group + "' is not the group of any [[variable]]"};
    }
  }
}

}  // namespace

Expected<StudySpec> parse_study_spec(std::string_view text, std::string_view source_view) {
  std::string source(source_view);
  toml::table root;
  try {
    root = toml::parse(text, source_view);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << source << ":" << e.source().begin.line << ":" << e.source().begin.column
        << ": TOML syntax: " << e.description();
    return Error{msg.str()};
  }
  StudySpec spec;
  spec.source = source;
  spec.text = std::string(text);
  try {
    SpecTable top(root, source, "");
    spec.name = top.string("name");
    if (const std::string why = name_problem(spec.name); !why.empty()) top.fail("name", why);
    if (top.has("seed")) {
      std::int64_t seed = top.integer("seed");
      if (seed < 0) top.fail("seed", "must be >= 0");
      spec.seed = static_cast<std::uint64_t>(seed);
    }
    spec.deck = top.string("deck");
    spec.deck_loc = {source, top.line_of("deck")};
    spec.current = top.string("current", std::string());
    if (top.has("current") && spec.current.empty())
      top.fail("current", "expected a file path (leave the key out for the file beside the deck)");
    spec.current_loc = {source, top.line_of(top.has("current")        ? "current"
                                            : top.has("current_kind") ? "current_kind"
                                                                      : "deck")};
    if (top.has("current_kind")) {
      std::int64_t kind = top.integer("current_kind");
      if (kind != 1 && kind != 2) top.fail("current_kind", "expected 1 (steady) or 2 (dynamic)");
      spec.current_kind = static_cast<int>(kind);
    }
    spec.mass_matching = top.boolean("mass_matching", false);
    if (const toml::array* bnes = top.array("bnes")) {
      std::vector<int> ids;
      for (const toml::node& node : *bnes) {
        auto id = node.value_exact<std::int64_t>();
        if (!id || *id < 1) top.fail("bnes", "expected an array of point ids (integers >= 1)");
        ids.push_back(static_cast<int>(*id));
      }
      spec.bnes_points = std::move(ids);
      spec.bnes_loc = {source, top.line_of("bnes")};
    }
    read_settings(top, spec, source);
    read_sampling(top, spec, source);
    read_variables(top, spec, source);
    read_derived_and_fixed(top, spec, source);
    read_scenarios(top, spec, source);
    top.reject_unknown_keys();
    check_consistency(spec, source);
  } catch (const SpecError& e) {
    return Error{e.message};
  }
  std::vector<std::string> names;
  for (const auto& v : spec.variables) names.push_back(v.name);
  auto evaluator = DerivedEvaluator::compile(spec.derived, names);
  if (!evaluator) return evaluator.error();
  return spec;
}

Expected<StudySpec> read_study_spec(const std::filesystem::path& file) {
  auto text = read_text_file(file, "study spec");
  if (!text) return text.error();
  return parse_study_spec(*text, file.string());
}

}  // namespace vivfarm::study
