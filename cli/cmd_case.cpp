// `vivfarm case show --db FILE ID [--deck]`: one case of a study as stored:
// its design values, the overrides that make its deck, its state, and with
// --deck the whole deck it runs. `vivfarm case export --db FILE ID --out DIR`:
// that deck and the study's current as files that run alone.
#include <CLI/CLI.hpp>

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <variant>

#include "base/text_file.hpp"
#include "cli/command_registry.hpp"
#include "cli/number_checks.hpp"
#include "cli/output_guard.hpp"
#include "solver/deck/deck_writer.hpp"
#include "storage/study_db.hpp"
#include "study/case_deck.hpp"

namespace vivfarm::cli {
namespace {

struct CaseShowArgs {
  std::string db;
  std::int64_t id = 0;
  bool deck = false;
};

// Shortest text that reads back to the same double: what re-running a case needs.
std::string exact(double x) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
  return ec == std::errc() ? std::string(buf, end) : std::to_string(x);
}

void print_state(const storage::CaseRecord& record, const std::vector<storage::CaseResult>& results) {
  std::printf("state: %s", storage::to_string(record.state));
  if (record.attempts > 0) std::printf(", %d attempt%s", record.attempts, record.attempts == 1 ? "" : "s");
  if (record.state == storage::CaseState::leased) {
    std::printf(", leased to %s", record.lease_worker.c_str());
  }
  std::printf("\n");
  if (record.state == storage::CaseState::failed || !record.failure_kind.empty()) {
    std::printf("%s: %s: %s\n", record.state == storage::CaseState::failed ? "failed" : "last retry",
                record.failure_kind.c_str(), record.failure_message.c_str());
  }
  for (const auto& r : results) {
    if (r.case_id != record.definition.id) continue;
    std::string p2p;
    for (double p : r.metrics.p2p) {
      p2p += ' ';
      p2p += exact(p);
    }
    std::printf("result: E_VIV %s J, E_drag %s J, P2P%s m (%lld steps of %s s, %s, %.3g s on %s)\n",
                exact(r.metrics.e_viv).c_str(), exact(r.metrics.e_drag).c_str(), p2p.c_str(),
                static_cast<long long>(r.stats.steps), exact(r.stats.dt_s).c_str(), r.stats.scheme.c_str(),
                r.wall_s, r.worker.c_str());
  }
}

// One stored case with its study, or the exit code of why not (the message is printed).
struct StoredCase {
  storage::StudyDb db;
  storage::CaseRecord record;
  study::StudyDefinition def;
  study::CaseDef c;
};

std::variant<StoredCase, int> load_stored_case(const std::string& command, const std::string& path,
                                               std::int64_t id) {
  auto db = storage::StudyDb::open_read_only(path);
  if (!db) {  // not a study database: bad input, as for status and export
    std::cerr << "vivfarm " << command << ": " << db.error().message << "\n";
    return exit_for_open(db.error());
  }
  auto def = db->load_definition();
  if (!def) {
    std::cerr << "vivfarm " << command << ": " << def.error().message << "\n";
    return kExitFailure;
  }
  auto record = db->load_case(id);
  if (!record) {
    std::cerr << "vivfarm " << command << ": " << path << ": " << record.error().message << "\n";
    return kExitBadInput;
  }
  study::CaseDef c = record->definition;
  return StoredCase{std::move(*db), std::move(*record), std::move(*def), std::move(c)};
}

int run_case_show(const CaseShowArgs& a) {
  auto loaded = load_stored_case("case show", a.db, a.id);
  if (const int* code = std::get_if<int>(&loaded)) return *code;
  auto& [db, record, def, c] = std::get<StoredCase>(loaded);
  std::printf("study %s (%s), case %lld: %s\n", def.name.c_str(), a.db.c_str(), static_cast<long long>(c.id),
              c.is_baseline() ? "baseline (the deck without BNES, no overrides)" : "design");
  auto results = db.load_results();
  print_state(record, results ? *results : std::vector<storage::CaseResult>{});

  if (!c.design.empty()) {
    std::printf("design values:\n");
    for (const auto& name : def.variable_names) {
      auto it = c.design.find(name);
      if (it != c.design.end()) std::printf("  %-12s %s\n", name.c_str(), exact(it->second).c_str());
    }
  }
  std::printf("overrides (in order, on the %s deck): %zu\n", c.is_baseline() ? "baseline" : "study",
              c.overrides.size());
  for (const auto& [path, value] : c.overrides) {
    std::printf("  %-36s %s\n", path.c_str(), exact(value).c_str());
  }
  if (a.deck) {
    auto deck = study::case_deck(def, c);
    if (!deck) {
      std::cerr << "vivfarm case show: " << a.db << ": " << deck.error().message << "\n";
      return kExitFailure;
    }
    std::printf("deck:\n");
    std::fflush(stdout);
    std::cout << deck::write_deck(*deck);
  }
  return kExitOk;
}

struct CaseExportArgs {
  std::string db;
  std::int64_t id = 0;
  std::string out_dir;
};

// `text` written whole to `path`, or false with the reason printed.
bool write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) {
    std::cerr << "vivfarm case export: cannot write " << path.string() << "\n";
    return false;
  }
  return true;
}

// A word as a POSIX shell reads it back: as it is when it is plain, else in single quotes.
std::string shell_word(const std::string& word) {
  if (!word.empty() &&
      word.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=./,:@") ==
          std::string::npos)
    return word;
  std::string out = "'";
  for (char ch : word) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

std::string number_list(const double* values, std::size_t n) {
  std::string out;
  for (std::size_t k = 0; k < n; ++k) out += (k ? "," : "") + exact(values[k]);
  return out;
}

int run_case_export(const CaseExportArgs& a) {
  auto loaded = load_stored_case("case export", a.db, a.id);
  if (const int* code = std::get_if<int>(&loaded)) return *code;
  const auto& [db, record, def, c] = std::get<StoredCase>(loaded);
  auto deck = study::case_deck(def, c);
  if (!deck) {
    std::cerr << "vivfarm case export: " << a.db << ": " << deck.error().message << "\n";
    return kExitFailure;
  }
  // The study runs its own current whatever the deck's Currents said (a spec's current_kind):
  // the written deck says that kind, so that it finds the file beside it as the study read it.
  deck->options.Currents = def.current_kind;
  std::error_code ec;
  std::filesystem::create_directories(a.out_dir, ec);
  if (ec) {
    std::cerr << "vivfarm case export: cannot create folder " << a.out_dir << ": " << ec.message() << "\n";
    return kExitFailure;
  }
  // MoorDyn finds the current beside the deck by a fixed name; the deck says which kind.
  const std::filesystem::path dir = a.out_dir;
  const std::filesystem::path deck_file = dir / ("case" + std::to_string(c.id) + ".dat");
  const std::filesystem::path current_file =
      dir / (def.current_kind == 1 ? "current_profile.txt" : "current_profile_dynamic.txt");
  // A file of that name holding something else (the current beside a study's own deck, say)
  // is not replaced: the folder would no longer hold what it held.
  const std::string deck_text = deck::write_deck(*deck);
  const std::string& current_text = *study::case_current(def, c).text;  // its scenario's, in a robust study
  for (const auto& [file, text] :
       {std::pair<const std::filesystem::path&, const std::string&>{deck_file, deck_text},
        {current_file, current_text}}) {
    if (!std::filesystem::exists(file, ec)) continue;
    if (const auto held = read_text_file(file, "file"); !held || *held != text) {
      std::cerr << "vivfarm case export: " << file.string()
                << " exists and holds something else; give --out a folder of its own\n";
      return kExitBadInput;
    }
  }
  if (!write_file(deck_file, deck_text) || !write_file(current_file, current_text)) return kExitFailure;
  const study::StudySettings& s = def.settings;
  // A relative path that begins with '-' would read as an option.
  const std::string deck_word =
      deck_file.string().front() == '-' ? "./" + deck_file.string() : deck_file.string();
  std::string command = "vivfarm simulate " + shell_word(deck_word) + " --t-end " + exact(s.t_end);
  if (!s.scheme.empty()) command += " --scheme " + shell_word(s.scheme);
  if (s.dt) command += " --dt " + exact(*s.dt);
  command += " --sensors " + number_list(s.sensor_z.data(), s.sensor_z.size()) + " --window " +
             number_list(s.window.data(), s.window.size());
  const std::string whose = c.scenario ? "the current of scenario " + std::to_string(*c.scenario)
                                       : std::string("the study's current");
  std::printf("wrote %s and %s (%s)\nrun it as the study does: %s\n", deck_file.string().c_str(),
              current_file.string().c_str(), whose.c_str(), command.c_str());
  return kExitOk;
}

const RegisterCommand reg(25, "case", [](CLI::App& app, int& exit_code) {
  auto* group = app.add_subcommand("case", "Inspect one case of a study");
  group->require_subcommand(1);
  auto args = std::make_shared<CaseShowArgs>();
  auto* show = group->add_subcommand(
      "show", "Print a case's design values and deck overrides (and with --deck its whole deck)");
  show->add_option("--db", args->db, "study database file")->required()->check(CLI::ExistingFile);
  show->add_option("id", args->id, "case id (0 is the baseline)")->required()->transform(case_id_number());
  show->add_flag("--deck", args->deck, "also print the full MoorDyn deck the case runs");
  show->footer(
      "Exit codes: 0 ok, 1 the database's contents cannot be read, 2 not a study database or no such case.");
  show->callback([args, &exit_code] { exit_code = run_case_show(*args); });

  auto exported = std::make_shared<CaseExportArgs>();
  auto* write = group->add_subcommand(
      "export", "Write the deck a case runs and the study's current into a folder, so that it runs alone");
  write->add_option("--db", exported->db, "study database file")->required()->check(CLI::ExistingFile);
  write->add_option("id", exported->id, "case id (0 is the baseline)")
      ->required()
      ->transform(case_id_number());
  write
      ->add_option("--out", exported->out_dir,
                   "folder to write case<ID>.dat and the current file into (created)")
      ->required()
      ->check(non_empty("a folder"));
  write->footer(
      "The current keeps MoorDyn's name (current_profile_dynamic.txt, or current_profile.txt for Currents "
      "1), so the "
      "deck finds it; a file of either name that holds something else is not replaced (exit 2). The deck "
      "keeps vivfarm's SLIDERS section, which "
      "MoorDyn does not read. The command printed runs the case with the study's settings.\n"
      "Exit codes: 0 ok, 1 the database's contents cannot be read or a file cannot be written, 2 not a study "
      "database, "
      "no such case, or a file there holds something else.");
  write->callback([exported, &exit_code] { exit_code = run_case_export(*exported); });
});

}  // namespace
}  // namespace vivfarm::cli
