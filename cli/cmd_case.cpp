// `vivfarm case show --db FILE ID [--deck]`: one case of a study as stored:
// its design values, the overrides that make its deck, its state, and with
// --deck the whole deck it runs.
#include <CLI/CLI.hpp>

#include <charconv>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "command_registry.hpp"
#include "number_checks.hpp"
#include "deck/deck_writer.hpp"
#include "storage/study_db.hpp"
#include "study/case_deck.hpp"
#include "study/storage_adapter.hpp"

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

void print_state(const storage::CaseRecord& record,
                 const std::vector<storage::CaseResult>& results) {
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
    std::printf("result: E_VIV %s J, E_drag %s J, P2P %s %s %s m (%lld steps of %s s, %s, %.3g s "
                "on %s)\n",
                exact(r.metrics.e_viv).c_str(), exact(r.metrics.e_drag).c_str(),
                exact(r.metrics.p2p[0]).c_str(), exact(r.metrics.p2p[1]).c_str(),
                exact(r.metrics.p2p[2]).c_str(), static_cast<long long>(r.stats.steps),
                exact(r.stats.dt_s).c_str(), r.stats.scheme.c_str(), r.wall_s, r.worker.c_str());
  }
}

int run_case_show(const CaseShowArgs& a) {
  auto db = storage::StudyDb::open_read_only(a.db);
  if (!db) {  // not a study database: bad input, as for status and export
    std::cerr << "vivfarm case show: " << db.error().message << "\n";
    return kExitBadInput;
  }
  auto stored_def = db->load_definition();
  if (!stored_def) {
    std::cerr << "vivfarm case show: " << stored_def.error().message << "\n";
    return kExitFailure;
  }
  auto record = db->load_case(a.id);
  if (!record) {
    std::cerr << "vivfarm case show: " << a.db << ": " << record.error().message << "\n";
    return kExitBadInput;
  }
  auto def = study::from_storage(*stored_def);
  auto c = def ? study::from_storage(record->definition) : Expected<study::CaseDef>(def.error());
  if (!c) {
    std::cerr << "vivfarm case show: " << a.db << ": " << c.error().message << "\n";
    return kExitFailure;
  }
  std::printf("study %s (%s), case %lld: %s\n", def->name.c_str(), a.db.c_str(),
              static_cast<long long>(c->id),
              c->is_baseline() ? "baseline (the deck without BNES, no overrides)" : "design");
  auto results = db->load_results();
  print_state(*record, results ? *results : std::vector<storage::CaseResult>{});

  if (!c->design.empty()) {
    std::printf("design values:\n");
    for (const auto& name : def->variable_names) {
      auto it = c->design.find(name);
      if (it != c->design.end()) std::printf("  %-12s %s\n", name.c_str(), exact(it->second).c_str());
    }
  }
  std::printf("overrides (in order, on the %s deck): %zu\n",
              c->is_baseline() ? "baseline" : "study", c->overrides.size());
  for (const auto& [path, value] : c->overrides) {
    std::printf("  %-36s %s\n", path.c_str(), exact(value).c_str());
  }
  if (a.deck) {
    auto deck = study::case_deck(*def, *c);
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

const RegisterCommand reg(25, "case", [](CLI::App& app, int& exit_code) {
  auto* group = app.add_subcommand("case", "Inspect one case of a study");
  group->require_subcommand(1);
  auto args = std::make_shared<CaseShowArgs>();
  auto* show = group->add_subcommand(
      "show", "Print a case's design values and deck overrides (and with --deck its whole deck)");
  show->add_option("--db", args->db, "study database file")->required()->check(CLI::ExistingFile);
  show->add_option("id", args->id, "case id (0 is the baseline)")->required()->check(non_negative_number(""));
  show->add_flag("--deck", args->deck, "also print the full MoorDyn deck the case runs");
  show->footer("Exit codes: 0 ok, 1 the database's contents cannot be read, 2 not a study database or no such case.");
  show->callback([args, &exit_code] { exit_code = run_case_show(*args); });
});

}  // namespace
}  // namespace vivfarm::cli
