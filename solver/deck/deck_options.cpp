#include "solver/deck/internal/deck_options.hpp"

#include <cmath>

#include "base/text.hpp"

namespace vivfarm::deck {
namespace {

using Kind = OptionSpec::Kind;

OptionSpec real(std::string_view name, std::vector<std::string_view> aliases, double Options::*field,
                double min, bool exclusive, std::string_view meaning) {
  OptionSpec s;
  s.name = name;
  s.aliases = std::move(aliases);
  s.kind = Kind::Real;
  s.real = field;
  s.min = min;
  s.min_exclusive = exclusive;
  s.meaning = meaning;
  return s;
}

OptionSpec integer(std::string_view name, std::vector<std::string_view> aliases, int Options::*field,
                   std::vector<int> allowed, std::string_view meaning) {
  OptionSpec s;
  s.name = name;
  s.aliases = std::move(aliases);
  s.kind = Kind::Integer;
  s.integer = field;
  s.has_min = false;
  s.allowed = std::move(allowed);
  s.meaning = meaning;
  return s;
}

std::vector<OptionSpec> make_table() {
  std::vector<OptionSpec> t;
  t.push_back(integer("writeLog", {}, &Options::writeLog, {}, "log verbosity"));
  OptionSpec scheme;
  scheme.name = "tScheme";
  scheme.kind = Kind::Text;
  scheme.text = &Options::tScheme;
  scheme.has_min = false;
  scheme.meaning = "time integration scheme";
  t.push_back(scheme);
  // "DT" is MoorDyn v1's name for dtM, still accepted by v2.
  t.push_back(real("dtM", {"DT"}, &Options::dtM, 0, true, "time step"));
  t.push_back(real("CFL", {}, &Options::CFL, 0, true, "Courant factor for the time step"));
  t.push_back(real("WtrDpth", {"depth", "WaterDepth"}, &Options::WtrDpth, 0, false, "water depth"));
  t.push_back(real("WtrDnsty", {"rho", "rhoW", "rho_w"}, &Options::WtrDnsty, 0, false, "water density"));
  t.push_back(real("g", {"gravity"}, &Options::g, 0, false, "gravity"));
  t.push_back(integer("Currents", {}, &Options::Currents, {0, 1, 2},
                      "current mode (0 none, 1 steady profile, 2 dynamic profile)"));
  t.push_back(real("kBot", {"kb"}, &Options::kBot, 0, false, "seabed stiffness"));
  t.push_back(real("cBot", {"cb"}, &Options::cBot, 0, false, "seabed damping"));
  t.push_back(real("CdScaleIC", {"ICDfac"}, &Options::CdScaleIC, 0, true, "drag scale during IC relaxation"));
  t.push_back(
      integer("ICgenDynamic", {"GenDynamicIC"}, &Options::ICgenDynamic, {0, 1}, "dynamic relaxation switch"));
  t.push_back(real("dtIC", {"ICdt"}, &Options::dtIC, 0, true, "IC convergence period"));
  t.push_back(real("TmaxIC", {"ICTmax"}, &Options::TmaxIC, 0, false, "IC relaxation time"));
  t.push_back(real("threshIC", {"ICthresh"}, &Options::threshIC, 0, true, "IC convergence threshold"));
  t.push_back(real("dtOut", {}, &Options::dtOut, 0, false, "output period"));
  OptionSpec file_ic;
  file_ic.name = "fileIC";
  file_ic.aliases = {"ICfile"};
  file_ic.kind = Kind::Text;
  file_ic.text = &Options::fileIC;
  file_ic.has_min = false;
  file_ic.meaning = "saved state to start from";
  t.push_back(file_ic);
  // MoorDyn-F calls the friction damping CV and the static/kinetic ratio MC.
  t.push_back(real("FrictionCoefficient", {}, &Options::FrictionCoefficient, 0, false,
                   "seabed friction coefficient"));
  t.push_back(real("FricDamp", {"CV"}, &Options::FricDamp, 0, false, "friction damping"));
  t.push_back(real("StatDynFricScale", {"MC"}, &Options::StatDynFricScale, 0, false,
                   "static/kinetic friction ratio"));
  return t;
}

const std::vector<OptionSpec>& table() {
  static const std::vector<OptionSpec> t = make_table();
  return t;
}

struct IgnoredOption {
  std::string_view keyword;
  std::string_view reason;
};

constexpr IgnoredOption kIgnored[] = {
    {"dtWave", "there are no waves"},
    {"waveKin_rampT", "there are no waves"},
    {"UnifyCurrentGrid", "there are no waves"},
    {"WriteUnits", "output files always carry a units row"},
    {"disableOutput", "console output is not MoorDyn's"},
    {"disableOutTime", "console output is not MoorDyn's"},
    {"inertialF", "there are no coupled bodies"},
    {"inertialF_rampT", "there are no coupled bodies"},
    {"OutSwitch", "outputs are chosen by the caller"},
    {"Echo", "the input is not echoed"},
};

}  // namespace

std::span<const OptionSpec> option_table() { return table(); }

const OptionSpec* find_option(std::string_view keyword) {
  for (const OptionSpec& spec : table()) {
    if (text::iequals(keyword, spec.name)) return &spec;
    for (std::string_view alias : spec.aliases)
      if (text::iequals(keyword, alias)) return &spec;
  }
  return nullptr;
}

std::string option_value_problem(const OptionSpec& spec, double value) {
  if (!std::isfinite(value)) return "a finite number";
  if (spec.kind == Kind::Text) return "text, not a number";
  if (spec.kind == Kind::Integer) {
    if (value != std::floor(value)) return "an integer";
    if (!spec.allowed.empty()) {
      bool ok = false;
      std::string list;
      for (int a : spec.allowed) {
        ok = ok || value == a;
        list += (list.empty() ? "" : ", ") + std::to_string(a);
      }
      if (!ok) return "one of " + list;
    }
    return "";
  }
  if (spec.has_min) {
    if (spec.min_exclusive ? !(value > spec.min) : !(value >= spec.min))
      return std::string(spec.min_exclusive ? "a value > " : "a value >= ") + text::format_real(spec.min);
  }
  return "";
}

double option_number(const Options& options, const OptionSpec& spec) {
  if (spec.kind == Kind::Real) return options.*spec.real;
  if (spec.kind == Kind::Integer) return options.*spec.integer;
  return 0;
}

Status set_option_number(Options& options, const OptionSpec& spec, double value) {
  if (spec.kind == Kind::Text)
    return Error{"option " + std::string(spec.name) + " (" + std::string(spec.meaning) +
                 ") is text, not a number"};
  const std::string problem = option_value_problem(spec, value);
  if (!problem.empty())
    return Error{"option " + std::string(spec.name) + " (" + std::string(spec.meaning) + ") must be " +
                 problem + ", got " + text::format_real(value)};
  if (spec.kind == Kind::Real)
    options.*spec.real = value;
  else
    options.*spec.integer = static_cast<int>(value);
  options.given[std::string(spec.name)] = option_text(options, spec);
  return ok_status();
}

std::string option_text(const Options& options, const OptionSpec& spec) {
  switch (spec.kind) {
    case Kind::Real:
      return text::format_real(options.*spec.real);
    case Kind::Integer:
      return std::to_string(options.*spec.integer);
    case Kind::Text:
      return options.*spec.text;
  }
  return "";
}

std::string_view ignored_option_reason(std::string_view keyword) {
  for (const IgnoredOption& o : kIgnored)
    if (text::iequals(keyword, o.keyword)) return o.reason;
  return {};
}

}  // namespace vivfarm::deck
