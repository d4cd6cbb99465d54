// `vivfarm simulate DECK`: one run of one MoorDyn deck, metrics on stdout.
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <sstream>

#include "cli/command_registry.hpp"
#include "cli/number_checks.hpp"
#include "cli/output_guard.hpp"
#include "solver/current/current_reader.hpp"
#include "solver/deck/deck_reader.hpp"
#include "solver/output/run_outputs.hpp"
#include "solver/run/simulate.hpp"
#include "storage/study_db.hpp"
#include "study/case_deck.hpp"
#include "study/settings_codec.hpp"

namespace vivfarm::cli {
namespace {

struct SimulateArgs {
  std::string deck;
  std::string current;
  double t_end = 10.0;
  double dt = 0;
  std::string scheme;
  std::vector<double> sensors{-5.0, -10.0, -19.0};
  std::vector<double> window{0.0, 10.0};
  std::vector<std::string> sensors_text, window_text;  // as given (A,B or A B), before list_numbers
  std::string out_dir;
  bool json = false;
  std::string rod_moments = "carried";
  std::string compat = "none";
  std::string db;  // with case_id: re-run one case of a study
  std::int64_t case_id = -1;
  bool t_end_given = false, dt_given = false, scheme_given = false, sensors_given = false,
       window_given = false, rod_moments_given = false;
};

// The deck, current and settings of one stored case, so it re-runs alone.
struct CaseInput {
  deck::Deck deck;
  current::CurrentField current;
  run::RunSettings settings;
  int current_kind = 2;      // the study's Currents kind, 1 or 2
  std::string current_name;  // the file the study read it from
};

Expected<CaseInput> load_case(const std::string& db_path, std::int64_t id) {
  auto db = storage::StudyDb::open_read_only(db_path);
  if (!db) return db.error();
  auto def = db->load_definition();
  if (!def) return def.error();
  auto rec = db->load_case(id);
  if (!rec) return rec.error();
  auto d = study::case_deck(*def, rec->definition);
  if (!d) return d.error();
  const study::CaseCurrent case_current = study::case_current(*def, rec->definition);
  auto cur = current::read_current_text(*case_current.text, def->current_kind, case_current.name);
  if (!cur) return cur.error();
  return CaseInput{std::move(*d), std::move(*cur), study::run_settings(def->settings), def->current_kind,
                   case_current.name};
}

int run_simulate(const SimulateArgs& a) {
  deck::Deck the_deck;
  current::CurrentField field;
  run::RunSettings s;
  if (a.case_id >= 0) {
    if (a.db.empty()) {
      std::cerr << "vivfarm simulate: --case needs --db\n";
      return kExitBadInput;
    }
    auto in = load_case(a.db, a.case_id);
    if (!in) {
      std::cerr << "vivfarm simulate: " << a.db << ": case " << a.case_id << ": " << in.error().message
                << "\n";
      return kExitBadInput;
    }
    the_deck = std::move(in->deck);
    field = std::move(in->current);
    s = in->settings;
    if (!a.current.empty()) {  // the stored case under another current, read as the study reads its own
      auto cur = current::read_current_file(a.current, in->current_kind);
      if (!cur) {
        std::cerr << "vivfarm simulate: " << cur.error().message << "\n";
        return kExitBadInput;
      }
      field = std::move(*cur);
      the_deck.warnings.push_back("case " + std::to_string(a.case_id) + " runs under --current " + a.current +
                                  ", not the study's current (" + in->current_name + ")");
    }
  } else {
    if (a.deck.empty()) {
      std::cerr << "vivfarm simulate: give a DECK, or --db FILE --case ID\n";
      return kExitBadInput;
    }
    auto deck = deck::read_deck_file(a.deck);
    if (!deck) {
      std::cerr << "vivfarm simulate: " << deck.error().message << "\n";
      return kExitBadInput;
    }
    the_deck = std::move(*deck);
    std::filesystem::path cur_path =
        a.current.empty() ? current::default_current_path(the_deck) : std::filesystem::path(a.current);
    if (!cur_path.empty()) {
      const int kind = the_deck.options.Currents == 1 ? 1 : 2;
      auto cur = current::read_current_file(cur_path, kind);
      if (!cur) {
        std::cerr << "vivfarm simulate: " << cur.error().message << "\n";
        return kExitBadInput;
      }
      field = *cur;
      if (!a.current.empty() && the_deck.options.Currents == 0)
        the_deck.warnings.push_back(a.current +
                                    ": the deck's Currents is 0 (no current, to MoorDyn); --current "
                                    "applies this file as a depth- and time-dependent (Currents 2) profile");
    }
    s.t_end = a.t_end;
    s.scheme = a.scheme;
    s.sensor_z = a.sensors;
    s.window_a = a.window[0];
    s.window_b = a.window[1];
  }
  for (const auto& w : the_deck.warnings) spdlog::warn("{}", w);
  if (a.t_end_given) s.t_end = a.t_end;
  if (a.scheme_given) s.scheme = a.scheme;
  if (a.sensors_given) s.sensor_z = a.sensors;
  if (a.window_given) {
    s.window_a = a.window[0];
    s.window_b = a.window[1];
  }
  if (a.dt_given) s.dt = a.dt;
  // Sensors the user chose must measure something; the defaults only warn on a deck they do
  // not fit.
  s.sensors_must_measure = a.sensors_given || a.case_id >= 0;
  s.moordyn_compat = a.compat == "moordyn";
  // --compat moordyn drops the clamped lines' end moments too, unless --rod-moments says otherwise.
  s.rod_end_moments = a.rod_moments_given ? a.rod_moments == "carried" : !s.moordyn_compat;
  if (!a.out_dir.empty()) {  // an I/O failure (exit 1), found before the run rather than after it
    std::error_code ec;
    std::filesystem::create_directories(a.out_dir, ec);
    if (ec) {
      std::cerr << "vivfarm simulate: cannot create output folder " << a.out_dir << ": " << ec.message()
                << "\n";
      return kExitFailure;
    }
    if (access(a.out_dir.c_str(), W_OK | X_OK) != 0) {
      std::cerr << "vivfarm simulate: cannot write into output folder " << a.out_dir << ": "
                << std::strerror(errno) << "\n";
      return kExitFailure;
    }
  }
  // The output files, with the metric time series, opened when the run starts.
  std::unique_ptr<run::StepObserver> files;
  std::vector<run::StepObserver*> observers;
  if (!a.out_dir.empty()) {
    files = output::open_run_outputs(a.out_dir, /*metric_series=*/true);
    observers.push_back(files.get());
  }
  const std::string label = a.case_id >= 0 ? a.db + " case " + std::to_string(a.case_id) : a.deck;
  double next_report = 0;
  if (!a.json && isatty(STDERR_FILENO)) {
    s.progress = [&](double t) {
      if (t >= next_report) {
        std::fprintf(stderr, "\r  t = %6.2f / %.2f s", t, s.t_end);
        next_report = t + s.t_end / 20;
      }
      return true;
    };
  }
  auto res = run::simulate(the_deck, field, s, observers);
  if (s.progress) std::fprintf(stderr, "\n");
  if (!res) {
    // Errors located in the deck already start with its path.
    const std::string& message = res.error().message;
    std::cerr << "vivfarm simulate: " << (message.rfind(label, 0) == 0 ? "" : label + ": ") << message
              << "\n";
    return kExitBadInput;
  }
  const auto& r = *res;
  for (const auto& w : r.notes) spdlog::warn("{}", w);
  for (const auto& w : r.warnings) spdlog::warn("{} (a default sensor; choose others with --sensors)", w);
  if (a.json) {
    nlohmann::json j;
    j["deck"] = label;
    j["status"] = run::to_string(r.status);
    if (r.status == run::RunStatus::Diverged) {
      j["t_diverged"] = r.t_diverged;
      j["reason"] = r.reason;
    }
    j["E_VIV"] = r.E_VIV;
    j["E_drag"] = r.E_drag;
    j["P2P"] = r.P2P;
    nlohmann::json sensors = nlohmann::json::array();
    for (const auto& si : r.sensors)
      sensors.push_back({{"z", si.z_target}, {"z0", si.z0}, {"line", si.line_id}, {"node", si.node}});
    j["sensors"] = sensors;
    j["scheme"] = r.scheme;
    j["scheme_detail"] = r.scheme_detail;
    j["dt"] = r.dt;
    j["steps"] = r.steps;
    j["t_end"] = r.t_end;
    j["window"] = {r.window_a, r.window_b};
    j["wall_s"] = r.wall_s;
    std::vector<std::string> warnings = the_deck.warnings;  // the deck's, then the run's
    warnings.insert(warnings.end(), r.notes.begin(), r.notes.end());
    warnings.insert(warnings.end(), r.warnings.begin(), r.warnings.end());
    j["warnings"] = warnings;
    std::cout << j.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  } else {
    std::printf("status   %s\n", run::to_string(r.status));
    if (r.status == run::RunStatus::Diverged)
      std::printf("diverged at t = %.6g s: %s\n", r.t_diverged, r.reason.c_str());
    std::printf("E_VIV    %.6g J\nE_drag   %.6g J\n", r.E_VIV, r.E_drag);
    for (size_t k = 0; k < r.P2P.size(); ++k)
      std::printf("P2P(%+g m)  %.6g m   (line %d node %d, z0 %.4g m)\n", r.sensors[k].z_target, r.P2P[k],
                  r.sensors[k].line_id, r.sensors[k].node, r.sensors[k].z0);
    std::printf("window   %g to %g s\n", r.window_a, r.window_b);
    std::printf("scheme   %s, dt %.9g s, %lld steps, %.3f s wall\n", r.scheme.c_str(), r.dt,
                static_cast<long long>(r.steps), r.wall_s);
  }
  // The results are printed; output files that could not be written make it a failure.
  for (const auto& e : r.output_errors) std::cerr << "vivfarm simulate: " << e << "\n";
  if (!r.output_errors.empty()) return kExitFailure;
  return r.status == run::RunStatus::Diverged ? kExitDiverged : kExitOk;
}

// A list option takes the words after it up to the next option (CLI11's vector options are
// greedy), so `--sensors -5,-10 DECK` gave it the DECK too. With no DECK given, a last word
// that is not a number list, after at least one that is its own, is the DECK.
void take_deck_from_list(const std::string& option, std::vector<std::string>& words, std::string& deck) {
  std::vector<double> numbers;
  if (!deck.empty() || words.size() < 2 || split_numbers(words.back(), numbers).empty()) return;
  if (const std::string bad = CLI::ExistingFile(words.back()); !bad.empty())
    throw CLI::ValidationError(
        option, "'" + words.back() + "' is neither comma-separated finite numbers nor a DECK (" + bad + ")");
  deck = words.back();
  words.pop_back();
}

// The numbers of a list option's words in order (each word "a,b" or one number); a word that is
// not comma-separated finite numbers is bad input naming the option.
std::vector<double> list_numbers(const std::string& option, const std::vector<std::string>& words) {
  std::vector<double> all, one;
  for (const std::string& w : words) {
    if (const std::string bad = split_numbers(w, one); !bad.empty()) throw CLI::ValidationError(option, bad);
    all.insert(all.end(), one.begin(), one.end());
  }
  return all;
}

const RegisterCommand reg(10, "simulate", [](CLI::App& app, int& exit_code) {
  auto args = std::make_shared<SimulateArgs>();
  auto* cmd =
      app.add_subcommand("simulate", "Run one MoorDyn deck and print the VIV/drag energy and P2P metrics");
  cmd->add_option("deck", args->deck, "MoorDyn v2 input file (.dat)")->check(CLI::ExistingFile);
  auto* db =
      cmd->add_option("--db", args->db, "study database: with --case, re-run one stored case alone (no DECK)")
          ->check(CLI::ExistingFile);
  auto* case_id = cmd->add_option("--case", args->case_id,
                                  "case id in --db (0 = the baseline), run on the study's stored deck and "
                                  "current (or --current); the "
                                  "study's settings apply unless given here")
                      ->transform(case_id_number());
  case_id->needs(db);
  db->needs(case_id);
  auto* deck = cmd->get_option("deck");
  case_id->excludes(deck);
  deck->excludes(case_id);
  cmd->add_option("--current", args->current,
                  "current file (default: current_profile.txt / current_profile_dynamic.txt beside the deck, "
                  "as MoorDyn finds "
                  "it; with --case, the study's stored current, and this file instead runs the case under "
                  "another, read "
                  "as the study's Currents kind)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--t-end", args->t_end, "simulated time, s")
      ->default_val(10.0)
      ->check(positive_number("s"));
  cmd->add_option("--dt", args->dt,
                  "time step, s (default: the deck's dtM, MoorDyn's CFL step when it gives none, or the auto "
                  "scheme's choice); shortened, if need be, "
                  "so that t-end is a whole number of steps")
      ->check(positive_number("s"));
  cmd->add_option(
         "--scheme", args->scheme,
         "time scheme: rk4, rk2 (midpoint), euler (as MoorDyn steps them), heun (two-stage; MoorDyn's VIV "
         "memory), rk4c, lsrk54, lsrk54-split, lsrk54-damp (the "
         "continuous VIV memory; -split sub-steps the BNES chords, -damp applies fixed-ended lines' axial "
         "damping "
         "implicitly), or auto (lsrk54-damp or lsrk54 without BNES, lsrk54-split with BNES sliders or stiff "
         "chord-hung masses, at a step it chooses; the recommended scheme); default: the deck's tScheme")
      ->check(non_empty("a scheme name"));
  cmd->add_option("--sensors", args->sensors_text,
                  "P2P sensing depths at t = 0, m, comma-separated (or apart): each takes the nearest cable "
                  "node; a depth outside the cable or nearest a fixed end is "
                  "refused (with the defaults, a warning)")
      ->type_name("Z1,Z2,...")
      ->default_str("-5,-10,-19");  // words checked in the callback; they may also be given apart (-5 -10)
  cmd->add_option("--window", args->window_text,
                  "P2P time window TA,TB, s, 0 <= TA < TB, TA before t-end (TB is cut at t-end)")
      ->type_name("TA,TB")
      ->default_str("0,10");
  cmd->add_option("--out", args->out_dir,
                  "write MoorDyn-style .out files and the metric time series CSV here");
  cmd->add_option("--rod-moments", args->rod_moments,
                  "carried: clamped lines pass their bending moment to rods (default); moordyn: drop it, as "
                  "MoorDyn v2.7.1 does")
      ->transform(CLI::IsMember({"carried", "moordyn"}, CLI::ignore_case))
      ->default_str("carried");
  cmd->add_option("--compat", args->compat,
                  "none (default): vivfarm's own start and free-rod equations where MoorDyn v2.7.1's are "
                  "wrong or weaker; moordyn: as MoorDyn v2.7.1 runs a deck, for comparisons with it: its "
                  "relaxations (the stationary solver's stopping rule; the dynamic one checked every "
                  "dtIC/100, velocities kept; the CFL step without dtM), lines on a free rod's end B laid "
                  "toward A + L B/|B|, free rods without velocity terms, rk4's VIV mean squares stored on "
                  "its stage clock, and --rod-moments moordyn unless --rod-moments is given")
      ->transform(CLI::IsMember({"none", "moordyn"}, CLI::ignore_case))
      ->default_str("none");
  cmd->add_flag("--json", args->json, "print one JSON object on stdout");
  cmd->footer(
      "Exit codes: 0 ok, 1 the output folder or an output file cannot be created or written (or stdout "
      "fails), 2 bad input, 3 the simulation diverged.");
  cmd->callback([args, cmd, &exit_code] {
    args->t_end_given = cmd->count("--t-end") > 0;
    args->dt_given = cmd->count("--dt") > 0;
    args->scheme_given = cmd->count("--scheme") > 0;
    args->sensors_given = cmd->count("--sensors") > 0;
    args->window_given = cmd->count("--window") > 0;
    args->rod_moments_given = cmd->count("--rod-moments") > 0;
    if (args->deck.empty() && args->case_id < 0) {
      take_deck_from_list("--sensors", args->sensors_text, args->deck);
      take_deck_from_list("--window", args->window_text, args->deck);
    }
    const std::vector<double> sensors = list_numbers("--sensors", args->sensors_text);
    const std::vector<double> window = list_numbers("--window", args->window_text);
    if (args->sensors_given) args->sensors = sensors;
    if (args->window_given) {
      args->window = window;
      if (args->window.size() != 2) {
        std::cerr << "--window: expected two times TA,TB in s, got " << args->window.size() << " number(s)\n";
        exit_code = kExitBadInput;
        return;
      }
    }
    exit_code = run_simulate(*args);
  });
});

}  // namespace
}  // namespace vivfarm::cli
