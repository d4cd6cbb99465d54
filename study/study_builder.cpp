#include "study/study_builder.hpp"

#include <iterator>
#include <map>
#include <random>
#include <set>

#include "base/text.hpp"
#include "base/text_file.hpp"
#include "solver/current/current_reader.hpp"
#include "solver/deck/deck_override.hpp"
#include "solver/deck/deck_reader.hpp"
#include "solver/deck/deck_writer.hpp"
#include "solver/run/simulate.hpp"
#include "solver/run/step_plan.hpp"
#include "study/baseline_deck.hpp"
#include "study/case_deck.hpp"
#include "study/case_stream.hpp"
#include "study/derived_fields.hpp"
#include "study/internal/spec_targets.hpp"
#include "study/latin_hypercube.hpp"
#include "study/robust_plan.hpp"
#include "study/settings_codec.hpp"
#include "study/spec_reader.hpp"

namespace vivfarm::study {

namespace {

using spec_detail::apply_at_lines;
using spec_detail::fixed_overrides;
using spec_detail::target_lines;
using spec_detail::where;

// Every target must name a field the deck has; mass matching owns the cable's masses.
Status check_targets(const StudySpec& spec, const deck::Deck& deck, const BnesLayout& layout,
                     const std::string& deck_name) {
  auto check = [&](const std::string& target, const SpecLoc& loc, const char* what) -> Status {
    auto field = deck::read_field(deck, target);
    // Writing the deck's own value back finds what only a write refuses (a fixed point's mass).
    deck::Deck copy = deck;
    Status writable = field ? deck::apply_override(copy, target, *field) : Status(field.error());
    if (!writable) {
      return Error{loc.where() + ": " + what + " target '" + target + "' in deck " + deck_name + ": " +
                   writable.error().message};
    }
    return ok_status();
  };
  // The deck's dtM (or, without one, the CFL that derives it) is the step only when the run's
  // step plan reads it; otherwise (auto, a [simulation] dt) it sets just the relaxation step,
  // and a design over it varies nothing the run measures. Beside a dtM, CFL is ignored
  // altogether (as MoorDyn ignores it). (A [[fixed]] one, for the relaxation, stays.)
  const bool own_step = !run::steps_at_deck_step(deck, run_settings(spec.settings));
  // A dtM from the deck, or from the spec itself (a fixed, variable or derived option.dtM).
  bool dtM_given = deck.options.given.count("dtM") > 0;
  for (const auto& v : spec.variables) dtM_given = dtM_given || v.target == "option.dtM";
  for (const auto& d : spec.derived) dtM_given = dtM_given || d.target == "option.dtM";
  for (const auto& f : spec.fixed) dtM_given = dtM_given || f.target == "option.dtM";
  auto steps_the_run = [&](const std::string& target, const SpecLoc& loc, const char* what) -> Status {
    const bool cfl = target == "option.CFL";
    if (target != "option.dtM" && !cfl) return ok_status();
    if (cfl && dtM_given)
      return Error{
          loc.where() + ": " + what + " target '" + target + "': the case decks give dtM (deck " + deck_name +
          " or the spec), and beside it CFL sets nothing under any scheme (as in MoorDyn); vary option.dtM "
          "instead"};
    if (!own_step) return ok_status();
    const std::string step = spec.settings.dt
                                 ? "[simulation] dt = " + text::format_real(*spec.settings.dt) + " s"
                                 : "the auto scheme's own step";
    return Error{loc.where() + ": " + what + " target '" + target + "': the study steps at " + step +
                 ", so the deck's " + (cfl ? "CFL" : "dtM") +
                 " sets only the relaxation step; to vary the step, "
                 "give [simulation] a scheme other than auto and no dt"};
  };
  for (const auto& v : spec.variables) {
    if (auto s = check(v.target, v.loc, "[[variable]]"); !s) return s;
    if (auto s = steps_the_run(v.target, v.loc, "[[variable]]"); !s) return s;
  }
  for (const auto& d : spec.derived) {
    if (auto s = check(d.target, d.loc, "[[derived]]"); !s) return s;
    if (auto s = steps_the_run(d.target, d.loc, "[[derived]]"); !s) return s;
  }
  for (const auto& f : spec.fixed) {
    if (auto s = check(f.target, f.loc, "[[fixed]]"); !s) return s;
  }
  if (!spec.mass_matching) return ok_status();
  std::set<std::string> owned;
  for (const auto& name : layout.cable_line_types) owned.insert(line_type_mass_path(name));
  for (const auto& rod : deck.rods) owned.insert(rod_type_mass_path(rod.type));
  auto claim = [&](const std::string& target, const SpecLoc& loc) -> Status {
    if (owned.count(target)) {
      return Error{loc.where() + ": target '" + target +
                   "' is the cable's mass per length, which mass_matching sets; "
                   "turn mass_matching off to set it yourself"};
    }
    return ok_status();
  };
  for (const auto& v : spec.variables) {
    if (auto s = claim(v.target, v.loc); !s) return s;
  }
  for (const auto& d : spec.derived) {
    if (auto s = claim(d.target, d.loc); !s) return s;
  }
  for (const auto& f : spec.fixed) {
    if (auto s = claim(f.target, f.loc); !s) return s;
  }
  return ok_status();
}

std::filesystem::path current_path(const StudySpec& spec, const std::filesystem::path& spec_dir,
                                   const std::filesystem::path& deck_path, int kind) {
  if (!spec.current.empty()) return (spec_dir / spec.current).lexically_normal();
  // MoorDyn's fixed names, in the deck's folder.
  return deck_path.parent_path() / (kind == 1 ? "current_profile.txt" : "current_profile_dynamic.txt");
}

}  // namespace

Expected<StudyDefinition> define_study(const StudySpec& spec, const std::filesystem::path& spec_dir,
                                       std::uint64_t seed, std::vector<std::string>* notes) {
  const std::filesystem::path deck_path = (spec_dir / spec.deck).lexically_normal();
  auto deck_text = read_text_file(deck_path, "deck");
  if (!deck_text) return Error{where(spec, spec.deck_loc) + ": deck: " + deck_text.error().message};
  auto deck = deck::read_deck_text(*deck_text, deck_path.string());
  if (!deck) return deck.error();

  const int kind = spec.current_kind.value_or(deck->options.Currents);
  if (kind != 1 && kind != 2) {
    return Error{where(spec, spec.current_loc) + ": deck " + deck_path.string() + " has Currents " +
                 std::to_string(deck->options.Currents) +
                 "; a study needs a current: Currents 1 or 2 in the deck, or current_kind "
                 "in the spec"};
  }
  const std::filesystem::path cur_path = current_path(spec, spec_dir, deck_path, kind);
  auto current_text = read_text_file(cur_path, "current file");
  if (!current_text)
    return Error{where(spec, spec.current_loc) + ": current: " + current_text.error().message};
  auto field = current::read_current_text(*current_text, kind, cur_path.string());
  if (!field) return Error{where(spec, spec.current_loc) + ": current: " + field.error().message};

  auto layout = find_bnes(*deck, spec.bnes_points, deck_path.string());
  if (!layout)
    return Error{(spec.bnes_points ? where(spec, spec.bnes_loc) + ": bnes: " : std::string()) +
                 layout.error().message};
  if (auto checked = check_targets(spec, *deck, *layout, deck_path.string()); !checked) {
    return checked.error();
  }

  deck::Deck with_fixed = *deck;
  if (Status applied =
          apply_at_lines(spec, target_lines(spec), with_fixed, fixed_overrides(spec), "[[fixed]]");
      !applied)
    return applied.error();
  const std::string baseline_text = deck::write_deck(make_baseline_deck(with_fixed, *layout));
  // The stored text is what the baseline case runs: it must read back.
  if (auto reread = deck::read_deck_text(baseline_text, deck_path.string() + " (baseline)"); !reread) {
    return Error{"baseline deck derived from " + deck_path.string() +
                 " does not read back: " + reread.error().message};
  } else {
    // A sensor that measures nothing would fail every case at run time: refuse it here.
    const run::RunSettings settings = run_settings(spec.settings);
    for (const auto& [d, which] : {std::pair<const deck::Deck&, const char*>{with_fixed, "study deck"},
                                   std::pair<const deck::Deck&, const char*>{*reread, "baseline deck"}}) {
      std::vector<std::string> start;
      auto problems = run::sensor_problems(d, *field, settings, notes != nullptr ? &start : nullptr);
      if (notes != nullptr)
        for (const std::string& note : start) notes->push_back(std::string(which) + ": " + note);
      if (!problems) return Error{spec.source + ": " + which + ": " + problems.error().message};
      if (!problems->empty())
        return Error{where(spec, spec.sensors_loc) + ": [metrics] sensors_z: " + problems->front() +
                     " (in the " + which + ")"};
    }
  }

  StudyDefinition def;
  def.name = spec.name;
  def.spec_text = spec.text;
  def.spec_name = spec.source;
  def.seed = seed;
  def.deck_text = std::move(*deck_text);
  def.deck_name = deck_path.string();
  def.baseline_deck_text = baseline_text;
  def.current_text = std::move(*current_text);
  def.current_name = cur_path.string();
  def.current_kind = kind;
  def.settings = spec.settings;
  for (const auto& v : spec.variables) def.variable_names.push_back(v.name);
  def.objective_names = objective_names(spec.settings.sensor_z.size());
  return def;
}

Expected<std::vector<CaseDef>> build_ensemble(const StudySpec& spec, const StudyDefinition& def) {
  StudyDefinition plain = def;
  plain.robust.reset();
  auto stream = CaseStream::open(spec, plain);
  if (!stream) return stream.error();
  std::vector<CaseDef> cases;
  cases.reserve(static_cast<std::size_t>(stream->total()));
  for (;;) {
    auto piece = stream->next(kCasePiece);
    if (!piece) return piece.error();
    if (piece->empty()) return cases;
    std::move(piece->begin(), piece->end(), std::back_inserter(cases));
  }
}

std::vector<std::filesystem::path> missing_inputs(const std::filesystem::path& spec_file) {
  std::vector<std::filesystem::path> missing;
  auto spec = read_study_spec(spec_file);
  if (!spec) return missing;
  const std::filesystem::path dir = spec_file.parent_path();
  const std::filesystem::path deck_path = (dir / spec->deck).lexically_normal();
  std::error_code ec;
  if (!std::filesystem::exists(deck_path, ec)) {
    missing.push_back(deck_path);
    return missing;  // the current's default name depends on the deck's Currents
  }
  if (!spec->current.empty()) {
    if (const auto cur = current_path(*spec, dir, deck_path, 0); !std::filesystem::exists(cur, ec))
      missing.push_back(cur);
    return missing;
  }
  auto deck_text = read_text_file(deck_path, "deck");
  auto deck = deck_text ? deck::read_deck_text(*deck_text, deck_path.string())
                        : Expected<deck::Deck>(deck_text.error());
  if (!deck) return missing;
  const int kind = spec->current_kind.value_or(deck->options.Currents);
  if (kind != 1 && kind != 2) return missing;
  if (const auto cur = current_path(*spec, dir, deck_path, kind); !std::filesystem::exists(cur, ec))
    missing.push_back(cur);
  return missing;
}

std::vector<std::filesystem::path> changed_inputs(const std::filesystem::path& spec_file,
                                                  const std::string& deck_text,
                                                  const std::string& current_text, int current_kind) {
  std::vector<std::filesystem::path> changed;
  auto spec = read_study_spec(spec_file);
  if (!spec) return changed;
  const std::filesystem::path dir = spec_file.parent_path();
  const std::filesystem::path deck_path = (dir / spec->deck).lexically_normal();
  const auto differs = [&](const std::filesystem::path& path, const std::string& stored) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) return;
    auto text = read_text_file(path, "file");
    if (!text || *text != stored) changed.push_back(path);
  };
  differs(deck_path, deck_text);
  differs(current_path(*spec, dir, deck_path, current_kind), current_text);
  return changed;
}

std::vector<std::filesystem::path> spec_input_files(const std::filesystem::path& spec_file) {
  auto spec = read_study_spec(spec_file);
  if (!spec) return {};
  const std::filesystem::path spec_dir = spec_file.parent_path();
  const std::filesystem::path deck_path = (spec_dir / spec->deck).lexically_normal();
  std::vector<std::filesystem::path> files{deck_path};
  int kind = spec->current_kind.value_or(0);
  if (kind == 0 && spec->current.empty()) {
    auto text = read_text_file(deck_path, "deck");
    auto deck = text ? deck::read_deck_text(*text, deck_path.string()) : Expected<deck::Deck>(text.error());
    if (!deck) return files;
    kind = deck->options.Currents;
  }
  files.push_back(current_path(*spec, spec_dir, deck_path, kind));
  return files;
}

Expected<StudyPlan> plan_study(const std::filesystem::path& spec_file,
                               std::optional<std::uint64_t> seed_if_unset) {
  auto spec = read_study_spec(spec_file);
  if (!spec) return spec.error();
  StudyFacts facts;
  std::uint64_t seed = 0;
  if (spec->seed) {
    seed = *spec->seed;
  } else if (seed_if_unset) {
    seed = *seed_if_unset;
  } else {
    std::random_device device;
    seed = ((static_cast<std::uint64_t>(device()) << 32) ^ device()) >> 1;
    facts.seed_drawn = true;
  }
  std::vector<std::string> start_notes;  // what each case's run would warn of its start
  auto def = define_study(*spec, spec_file.parent_path(), seed, &start_notes);
  if (!def) return def.error();
  if (spec->scenarios) {
    auto plan = plan_robust(*spec, spec_file.parent_path(), *def);
    if (!plan) return plan.error();
    def->robust = std::move(*plan);
  }
  auto cases = CaseStream::open(*spec, *def);
  if (!cases) return cases.error();

  auto deck = deck::read_deck_text(def->deck_text, def->deck_name);
  if (!deck) return deck.error();
  auto baseline = deck::read_deck_text(def->baseline_deck_text, def->deck_name + " (baseline)");
  if (!baseline) return baseline.error();
  auto layout = find_bnes(*deck, spec->bnes_points, def->deck_name);
  if (!layout) return layout.error();
  if (auto applied = apply_at_lines(*spec, target_lines(*spec), *deck, fixed_overrides(*spec), "[[fixed]]");
      !applied) {
    return applied.error();
  }
  // After the fixed overrides, so that a step they derive again is quoted as run.
  facts.deck_warnings = deck->warnings;
  facts.deck_warnings.insert(facts.deck_warnings.end(), start_notes.begin(), start_notes.end());
  auto deck_mass = mass_budget(*deck, *layout, def->deck_name);
  if (!deck_mass) return deck_mass.error();
  auto baseline_mass = mass_budget(*baseline, BnesLayout{}, def->deck_name + " (baseline)");
  if (!baseline_mass) return baseline_mass.error();

  facts.bnes = std::move(*layout);
  facts.deck_mass = *deck_mass;
  facts.baseline_mass = *baseline_mass;
  facts.mass_matching = spec->mass_matching;
  return StudyPlan{std::move(*def), std::move(facts), std::move(*cases)};
}

Expected<Study> create_study(const std::filesystem::path& spec_file,
                             std::optional<std::uint64_t> seed_if_unset) {
  auto plan = plan_study(spec_file, seed_if_unset);
  if (!plan) return plan.error();
  Study study;
  study.cases.reserve(static_cast<std::size_t>(plan->cases.total()));
  for (;;) {
    auto piece = plan->cases.next(kCasePiece);
    if (!piece) return piece.error();
    if (piece->empty()) break;
    std::move(piece->begin(), piece->end(), std::back_inserter(study.cases));
  }
  study.definition = std::move(plan->definition);
  study.facts = std::move(plan->facts);
  return study;
}

}  // namespace vivfarm::study
