#include "study/spec_reader.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <set>
#include <sstream>

#include "study/derived_fields.hpp"
#include "study/text_file.hpp"

namespace vivfarm::study {

std::string SpecLoc::where() const {
  return line > 0 ? file + ":" + std::to_string(line) : file;
}

namespace {

// Thrown inside this file only, caught in parse_study_spec.
struct SpecError {
  std::string message;
};

// One TOML table of the spec, with the keys it may hold; reads typed values and
// names the file, line and key when something is wrong.
class SpecTable {
 public:
  SpecTable(const toml::table& table, std::string source, std::string context)
      : table_(table), source_(std::move(source)), context_(std::move(context)) {}

  int line() const { return static_cast<int>(table_.source().begin.line); }
  SpecLoc loc() const { return {source_, line()}; }

  int line_of(std::string_view key) const {
    const toml::node* node = table_.get(key);
    return node ? static_cast<int>(node->source().begin.line) : line();
  }

  [[noreturn]] void fail(std::string_view key, const std::string& why) const {
    std::ostringstream msg;
    msg << source_ << ":" << line_of(key) << ": " << context_;
    if (!key.empty()) msg << (context_.empty() ? "" : " ") << "key '" << key << "'";
    msg << ": " << why;
    throw SpecError{msg.str()};
  }

  bool has(std::string_view key) {
    allowed_.insert(std::string(key));
    return table_.contains(key);
  }

  std::string string(std::string_view key, std::optional<std::string> fallback = {}) {
    if (!has(key)) return require(key, fallback);
    auto v = table_.get(key)->value_exact<std::string>();
    if (!v) fail(key, "expected a string");
    return *v;
  }

  double number(std::string_view key, std::optional<double> fallback = {}) {
    if (!has(key)) return require(key, fallback);
    return as_number(*table_.get(key), key);
  }

  std::int64_t integer(std::string_view key, std::optional<std::int64_t> fallback = {}) {
    if (!has(key)) return require(key, fallback);
    auto v = table_.get(key)->value_exact<std::int64_t>();
    if (!v) fail(key, "expected an integer");
    return *v;
  }

  bool boolean(std::string_view key, bool fallback) {
    if (!has(key)) return fallback;
    auto v = table_.get(key)->value_exact<bool>();
    if (!v) fail(key, "expected true or false");
    return *v;
  }

  std::vector<double> numbers(std::string_view key, std::size_t count,
                              std::vector<double> fallback) {
    if (!has(key)) return fallback;
    const toml::array* array = table_.get(key)->as_array();
    if (!array || array->size() != count) {
      fail(key, "expected an array of " + std::to_string(count) + " numbers");
    }
    std::vector<double> out;
    for (const toml::node& node : *array) out.push_back(as_number(node, key));
    return out;
  }

  const toml::table* subtable(std::string_view key) {
    if (!has(key)) return nullptr;
    const toml::table* sub = table_.get(key)->as_table();
    if (!sub) fail(key, "expected a table");
    return sub;
  }

  const toml::array* array(std::string_view key) {
    if (!has(key)) return nullptr;
    const toml::array* arr = table_.get(key)->as_array();
    if (!arr) fail(key, "expected an array");
    return arr;
  }

  // Every key must have been asked for: a misspelt key is an error, not a silent default.
  void reject_unknown_keys() const {
    for (auto&& [key, node] : table_) {
      if (!allowed_.count(std::string(key.str()))) {
        std::ostringstream msg;
        msg << source_ << ":" << key.source().begin.line << ": " << context_
            << (context_.empty() ? "" : " ") << "unknown key '" << key.str() << "'";
        throw SpecError{msg.str()};
      }
    }
  }

 private:
  template <class T>
  T require(std::string_view key, const std::optional<T>& fallback) const {
    if (!fallback) fail(key, "missing (required)");
    return *fallback;
  }

  double as_number(const toml::node& node, std::string_view key) const {
    if (auto d = node.value_exact<double>()) {
      if (!std::isfinite(*d)) fail(key, "expected a finite number");
      return *d;
    }
    if (auto i = node.value_exact<std::int64_t>()) return static_cast<double>(*i);
    fail(key, "expected a number");
  }

  const toml::table& table_;
  std::string source_;
  std::string context_;
  std::set<std::string> allowed_;
};

bool is_identifier(const std::string& name) {
  if (name.empty() || !(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_')) {
    return false;
  }
  for (char c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  return true;
}

const toml::table& element_table(const toml::node& node, const std::string& source,
                                 const char* what) {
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
    if (s.scheme.empty()) t.fail("scheme", "must not be empty");
    t.reject_unknown_keys();
  }
  s.window = {0.0, std::min(10.0, s.t_end)};
  if (const toml::table* metrics = top.subtable("metrics")) {
    SpecTable t(*metrics, source, "[metrics]");
    auto z = t.numbers("sensors_z", 3, {s.sensor_z.begin(), s.sensor_z.end()});
    for (int i = 0; i < 3; ++i) s.sensor_z[i] = z[i];
    auto w = t.numbers("window", 2, {s.window[0], s.window[1]});
    if (!(w[0] >= 0 && w[0] < w[1] && w[1] <= s.t_end)) {
      t.fail("window", "must be [t_a, t_b] with 0 <= t_a < t_b <= t_end (" +
                           std::to_string(s.t_end) + " s)");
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
  if (n < 1 || n > 100'000'000) t.fail("n_designs", "must be between 1 and 1e8");
  spec.n_designs = static_cast<int>(n);
  std::string method = t.string("method", std::string("lhs"));
  if (method != "lhs") t.fail("method", "only \"lhs\" (Latin Hypercube) is supported");
  if (const toml::table* tiles = t.subtable("tiles")) {
    SpecTable tt(*tiles, source, "[sampling.tiles]");
    for (auto&& [key, node] : *tiles) {
      std::string group(key.str());
      std::int64_t count = tt.integer(group);
      if (count < 1 || count > n) {
        tt.fail(group, "distinct tuples must be between 1 and n_designs (" +
                           std::to_string(n) + ")");
      }
      spec.tiles[group] = static_cast<int>(count);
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
    SpecTable t(element_table(node, source, "variable"), source,
                "[[variable]] #" + std::to_string(index));
    DesignVariable v;
    v.loc = t.loc();
    v.name = t.string("name");
    if (!is_identifier(v.name)) {
      t.fail("name", "'" + v.name + "' must be an identifier (letters, digits, _)");
    }
    if (!names.insert(v.name).second) t.fail("name", "'" + v.name + "' is used twice");
    v.target = t.string("target");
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
      SpecTable t(element_table(node, source, "derived"), source,
                  "[[derived]] #" + std::to_string(index));
      DerivedField d;
      d.loc = t.loc();
      d.target = t.string("target");
      d.expr = t.string("expr");
      t.reject_unknown_keys();
      spec.derived.push_back(std::move(d));
    }
  }
  if (const toml::array* fixed = top.array("fixed")) {
    int index = 0;
    for (const toml::node& node : *fixed) {
      ++index;
      SpecTable t(element_table(node, source, "fixed"), source,
                  "[[fixed]] #" + std::to_string(index));
      FixedField f;
      f.loc = t.loc();
      f.target = t.string("target");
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
      throw SpecError{loc.where() + ": target '" + target + "' is already set at " +
                      it->second.where() + "; a deck field has one writer"};
    }
  };
  for (const auto& v : spec.variables) claim(v.target, v.loc);
  for (const auto& d : spec.derived) claim(d.target, d.loc);
  for (const auto& f : spec.fixed) claim(f.target, f.loc);
  for (const auto& [group, count] : spec.tiles) {
    bool used = false;
    for (const auto& v : spec.variables) used = used || v.group == group;
    if (!used) {
      throw SpecError{source + ": [sampling.tiles] group '" + group +
                      "' is not the group of any [[variable]]"};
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
    if (spec.name.empty()) top.fail("name", "must not be empty");
    if (top.has("seed")) {
      std::int64_t seed = top.integer("seed");
      if (seed < 0) top.fail("seed", "must be >= 0");
      spec.seed = static_cast<std::uint64_t>(seed);
    }
    spec.deck = top.string("deck");
    spec.current = top.string("current", std::string());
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
    }
    read_settings(top, spec, source);
    read_sampling(top, spec, source);
    read_variables(top, spec, source);
    read_derived_and_fixed(top, spec, source);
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
