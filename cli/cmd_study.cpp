// `vivfarm study create SPEC --db FILE [--force]`: samples a study from its
// spec file and stores it, with every case pending, in a new study database.
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <string>

#include "cli/command_registry.hpp"
#include "cli/output_guard.hpp"
#include "storage/study_db.hpp"
#include "study/study_builder.hpp"

namespace vivfarm::cli {
namespace {

struct StudyCreateArgs {
  std::string spec;
  std::string db;
  bool force = false;
};

std::string join_ids(const std::set<int>& ids) {
  std::string out;
  for (int id : ids) out += (out.empty() ? "" : ", ") + std::to_string(id);
  return out.empty() ? "none" : out;
}

int run_study_create(const StudyCreateArgs& a) {
  if (const std::string why =
          overwrites_input("--db", a.db, spec_files(a.spec, study::spec_input_files(a.spec)));
      !why.empty()) {
    std::cerr << "vivfarm study create: " << why << "\n";
    return kExitBadInput;
  }
  std::error_code ec;
  if (!a.force && std::filesystem::exists(a.db, ec)) {
    std::cerr << "vivfarm study create: " << a.db
              << " exists; it may hold a study with results. Use --force to replace it, or "
                 "`vivfarm run` to resume it.\n";
    return kExitBadInput;
  }
  // Planned, then built and stored a piece at a time: a study of 10^6 designs is never held
  // whole (docs/storage.md, "Creating a large study").
  auto study = study::plan_study(a.spec);
  if (!study) {
    std::cerr << "vivfarm study create: " << study.error().message << "\n";
    return kExitBadInput;
  }
  for (const auto& w : study->facts.deck_warnings) spdlog::warn("{}", w);
  const study::StudyDefinition& def = study->definition;
  const std::size_t total = static_cast<std::size_t>(study->cases.total());
  bool spec_failed = false;  // a case the spec cannot make, found while the cases are written
  auto db = storage::StudyDb::create(
      a.db, def,
      [&]() -> Expected<std::vector<study::CaseDef>> {
        auto piece = study->cases.next(study::kCasePiece);
        spec_failed = !piece;
        return piece;
      },
      a.force);
  if (!db) {
    std::cerr << "vivfarm study create: " << db.error().message << "\n";
    return spec_failed ? kExitBadInput : kExitFailure;
  }
  const auto& facts = study->facts;
  const std::size_t designs = total - 1;
  if (def.robust) {
    const std::int64_t first = def.robust->first_round_scenarios();
    const std::size_t robust_designs = total / static_cast<std::size_t>(first) - 1;
    std::printf("study %s: %zu cases (baseline + %zu designs, %lld scenarios each%s), seed %llu%s\n",
                def.name.c_str(), total, robust_designs, static_cast<long long>(first),
                def.robust->race ? " in the race's first round" : "",
                static_cast<unsigned long long>(def.seed),
                facts.seed_drawn ? " (drawn: the spec gives none)" : "");
    std::printf("  scenarios %zu drawn (%lld current%s; scenario seed %llu)%s\n",
                def.robust->scenarios.size(), static_cast<long long>(def.robust->scenarios_per_block),
                def.robust->scenarios_per_block == 1 ? "" : "s, taking turns",
                static_cast<unsigned long long>(def.robust->scenario_seed),
                def.robust->race ? (", the race runs " + std::to_string(def.robust->race->min_scenarios) +
                                    " to " + std::to_string(def.robust->race->max_scenarios) + " per design")
                                       .c_str()
                                 : "");
  } else {
    std::printf("study %s: %zu cases (baseline + %zu designs), seed %llu%s\n", def.name.c_str(), total,
                designs, static_cast<unsigned long long>(def.seed),
                facts.seed_drawn ? " (drawn: the spec gives none)" : "");
  }
  std::printf("  deck     %s\n  current  %s (Currents %d)\n", def.deck_name.c_str(), def.current_name.c_str(),
              def.current_kind);
  std::printf("  BNES     points %s; baseline without them weighs %.6g kg\n",
              join_ids(facts.bnes.points).c_str(), facts.baseline_mass.total());
  std::printf("  mass     %s\n",
              facts.mass_matching
                  ? "matched: every design weighs what the baseline weighs (mass_matching)"
                  : "not matched: a design weighs the baseline plus its BNES masses and chords "
                    "(mass_matching = true matches it, as the paper does)");
  std::string sensors;
  for (double z : def.settings.sensor_z) {
    char text[32];
    std::snprintf(text, sizeof text, " %g", z);
    sensors += text;
  }
  std::printf("  run      t_end %g s, scheme %s, sensors%s m, window [%g, %g] s\n", def.settings.t_end,
              def.settings.scheme.c_str(), sensors.c_str(), def.settings.window[0], def.settings.window[1]);
  std::printf("  stored in %s\n", a.db.c_str());
  spdlog::debug("study {}: deck mass {} kg, cable {} kg, BNES {} kg, chords {} kg", def.name,
                facts.deck_mass.total(), facts.deck_mass.cable(), facts.deck_mass.bnes_masses,
                facts.deck_mass.chords);
  return kExitOk;
}

const RegisterCommand reg(20, "study", [](CLI::App& app, int& exit_code) {
  auto* study = app.add_subcommand("study", "Create a study (a design ensemble) from a spec file");
  study->require_subcommand(1);
  auto args = std::make_shared<StudyCreateArgs>();
  auto* create = study->add_subcommand(
      "create", "Sample the designs of SPEC and store the study, every case pending, in --db");
  create->add_option("spec", args->spec, "study spec file (TOML; docs/study-spec.md)")
      ->required()
      ->check(CLI::ExistingFile);
  create->add_option("--db", args->db, "study database file to create")
      ->required()
      ->check(file_name("a database file name"));
  create->add_flag("--force", args->force, "replace an existing database (its results are lost)");
  create->footer(
      "Exit codes: 0 created, 1 the database could not be written, 2 bad spec, "
      "deck or current, or --db exists without --force.");
  create->callback([args, &exit_code] { exit_code = run_study_create(*args); });
});

}  // namespace
}  // namespace vivfarm::cli
