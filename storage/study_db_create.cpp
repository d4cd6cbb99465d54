// Creating a study database: validate what is stored, then write it all in
// one transaction.
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <system_error>

#include "storage/internal/schema.hpp"
#include "storage/internal/study_db_impl.hpp"
#include "study/case_json.hpp"
#include "study/robust_plan.hpp"
#include "study/settings_codec.hpp"
#include "study/study_definition.hpp"

namespace vivfarm::storage {
namespace {

using nlohmann::json;

// The definition alone, before any case.
Status validate_definition(const std::string& path, const study::StudyDefinition& definition) {
  auto bad = [&](const std::string& why) { return Error{"study database " + path + ": " + why}; };
  if (definition.current_kind != 1 && definition.current_kind != 2) {
    return bad("current kind must be 1 or 2, got " + std::to_string(definition.current_kind));
  }
  if (definition.settings.sensor_z.empty()) return bad("the settings name no sensor");
  std::set<std::string> names;
  for (const auto& name : definition.variable_names) {
    if (name.empty()) return bad("a design variable has an empty name");
    if (!names.insert(name).second) return bad("design variable \"" + name + "\" is named twice");
  }
  const std::size_t objectives = study::objective_names(definition.settings.sensor_z.size()).size();
  if (!definition.objective_names.empty() && definition.objective_names.size() != objectives) {
    return bad("expected " + std::to_string(objectives) + " objective names, got " +
               std::to_string(definition.objective_names.size()));
  }
  return ok_status();
}

// One case, with what the cases before it showed (`baselines` counts them); ids are checked
// by the caller.
Status validate_case(const std::string& path, const study::StudyDefinition& definition,
                     const study::CaseDef& c, int& baselines) {
  auto bad = [&](const std::string& why) { return Error{"study database " + path + ": " + why}; };
  const std::string where = "case " + std::to_string(c.id);
  if (c.is_baseline() && !definition.robust && ++baselines > 1) return bad(where + " is a second baseline");
  if (!c.is_baseline() && c.deck_ref != study::kDeckRefDesign) {
    return bad(where + ": unknown deck_ref '" + c.deck_ref + "' (baseline or design)");
  }
  const std::size_t scenarios = definition.robust ? definition.robust->scenarios.size() : 0;
  if (definition.robust &&
      (!c.scenario || *c.scenario < 0 || static_cast<std::size_t>(*c.scenario) >= scenarios))
    return bad(where + ": a case of a robust study runs one of its " + std::to_string(scenarios) +
               " scenarios");
  if (!definition.robust && c.scenario) return bad(where + ": a scenario, in a study without [scenarios]");
  return ok_status();
}

Status validate(const std::string& path, const study::StudyDefinition& definition,
                const std::vector<study::CaseDef>& cases) {
  if (auto st = validate_definition(path, definition); !st) return st;
  std::set<std::int64_t> ids;
  int baselines = 0;
  for (const auto& c : cases) {
    if (!ids.insert(c.id).second)
      return Error{"study database " + path + ": case " + std::to_string(c.id) + " appears twice"};
    if (auto st = validate_case(path, definition, c, baselines); !st) return st;
  }
  return ok_status();
}

Status insert_study(sqlite::Connection& connection, const study::StudyDefinition& d) {
  auto stmt = connection.prepare(
      "INSERT INTO study (singleton, spec_text, spec_name, seed, deck_text, baseline_deck_text,"
      " current_text, current_kind, settings_json, variable_names_json, objective_names_json,"
      " created_ms, created_by, robust_json) VALUES (1, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  if (!stmt) return stmt.error();
  const auto objective_names =
      d.objective_names.empty() ? study::objective_names(d.settings.sensor_z.size()) : d.objective_names;
  stmt->bind(1, d.spec_text);
  stmt->bind(2, d.spec_name);
  stmt->bind(3, static_cast<std::int64_t>(d.seed));  // two's-complement bits; read back as uint64
  stmt->bind(4, d.deck_text);
  stmt->bind(5, d.baseline_deck_text);
  stmt->bind(6, d.current_text);
  stmt->bind(7, d.current_kind);
  stmt->bind(8, study::settings_to_json(d.settings));
  stmt->bind(9, json(d.variable_names).dump());
  stmt->bind(10, json(objective_names).dump());
  stmt->bind(11, now_ms());
  stmt->bind(12, std::string_view("vivfarm " VIVFARM_VERSION));
  if (d.robust) {
    stmt->bind(13, study::robust_plan_to_json(*d.robust));
  } else {
    stmt->bind_null(13);
  }
  if (auto st = stmt->run(); !st) return st;
  if (!d.robust) return ok_status();
  auto scenario = connection.prepare(
      "INSERT INTO scenarios (idx, source, source_name, weight, scale, time_shift_s, shear, current_text)"
      " VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
  if (!scenario) return scenario.error();
  for (const study::Scenario& sc : d.robust->scenarios) {
    scenario->bind(1, sc.index);
    scenario->bind(2, sc.source);
    scenario->bind(3, sc.source_name);
    scenario->bind(4, sc.weight);
    scenario->bind(5, sc.perturbation.scale);
    scenario->bind(6, sc.perturbation.time_shift);
    scenario->bind(7, sc.perturbation.shear);
    scenario->bind(8, sc.current_text);
    if (auto st = scenario->run(); !st) return st;
  }
  return ok_status();
}

}  // namespace

Status insert_cases(sqlite::Connection& connection, const std::vector<study::CaseDef>& cases) {
  auto stmt = connection.prepare(
      "INSERT INTO cases (id, is_baseline, design_json, overrides_json, design_id, scenario, round)"
      " VALUES (?, ?, ?, ?, ?, ?, ?)");
  if (!stmt) return stmt.error();
  for (const auto& c : cases) {
    stmt->bind(1, c.id);
    stmt->bind(2, c.is_baseline() ? 1 : 0);
    stmt->bind(3, study::design_to_json(c.design));
    stmt->bind(4, study::overrides_to_json(c.overrides));
    stmt->bind(5, c.design_id);
    if (c.scenario) {
      stmt->bind(6, *c.scenario);
    } else {
      stmt->bind_null(6);
    }
    stmt->bind(7, c.round);
    if (auto st = stmt->run(); !st) return st;
  }
  return ok_status();
}

namespace {

void remove_study_files(const std::string& path) {
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
    std::filesystem::remove(path + suffix, ec);
  }
}

// Writes a new study at `path` (its writer lock held by the caller): the definition, then
// the cases `insert_all` inserts, in one transaction, into a file beside it that replaces
// `path` only once it is complete. A failure leaves `path` as it was.
Status write_study(const std::string& path, const study::StudyDefinition& definition,
                   const std::function<Status(sqlite::Connection&)>& insert_all) {
  std::error_code ec;
  const std::filesystem::path target = std::filesystem::weakly_canonical(path, ec);
  const std::string final_path = ec ? path : target.string();
  const std::string building = final_path + "-creating";
  remove_study_files(building);
  {
    auto connection = sqlite::Connection::open(building, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    if (!connection) return connection.error();
    // WAL is a property of the file: set once here, before any transaction.
    Status written = [&]() -> Status {
      if (auto st = connection->exec("PRAGMA journal_mode = WAL"); !st) return st;
      if (auto st = connection->exec("BEGIN IMMEDIATE"); !st) return st;
      if (auto st = schema::create_tables(*connection); !st) return st;
      if (auto st = insert_study(*connection, definition); !st) return st;
      if (auto st = insert_all(*connection); !st) return st;
      return connection->exec("COMMIT");
    }();
    if (!written) {
      connection->exec("ROLLBACK");
      *connection = sqlite::Connection();
      remove_study_files(building);
      return written.error();
    }
  }  // closed: the last connection checkpoints the WAL into the file and removes it
  // The old study's own WAL must never meet the new file.
  for (const char* suffix : {"-wal", "-shm", "-journal"}) std::filesystem::remove(final_path + suffix, ec);
  std::filesystem::rename(building, final_path, ec);
  if (ec) {
    remove_study_files(building);
    return Error{"study database " + path + ": cannot move the new study into place: " + ec.message()};
  }
  return ok_status();
}

// The lock, the refusal of an existing file without `overwrite`, the write; the lock then
// passes to the writer, so that no other writer can slip in between.
Expected<WriterLock> create_locked(const std::string& path, const study::StudyDefinition& definition,
                                   bool overwrite,
                                   const std::function<Status(sqlite::Connection&)>& insert_all) {
  // The lock first: no writer may be using a file that is about to be replaced.
  auto lock = WriterLock::acquire(path);
  if (!lock) return lock.error();
  std::error_code ec;
  if (!overwrite && std::filesystem::exists(path, ec)) {
    return Error{"study database " + path +
                 ": already exists; refusing to overwrite it (ask for overwrite to replace it)"};
  }
  if (Status written = write_study(path, definition, insert_all); !written) return written.error();
  return std::move(*lock);
}

}  // namespace

Expected<StudyDb> StudyDb::create(const std::string& path, const study::StudyDefinition& definition,
                                  const std::vector<study::CaseDef>& cases, bool overwrite,
                                  WriterOptions options) {
  if (auto st = validate(path, definition, cases); !st) return st.error();
  auto lock = create_locked(path, definition, overwrite,
                            [&](sqlite::Connection& connection) { return insert_cases(connection, cases); });
  if (!lock) return lock.error();
  auto impl = Impl::open_writer(path, std::move(*lock), options);
  if (!impl) return impl.error();
  return StudyDb(std::move(*impl));
}

Expected<StudyDb> StudyDb::create(const std::string& path, const study::StudyDefinition& definition,
                                  const CasePieces& next_piece, bool overwrite, WriterOptions options) {
  if (auto st = validate_definition(path, definition); !st) return st.error();
  auto insert_all = [&](sqlite::Connection& connection) -> Status {
    std::optional<std::int64_t> last_id;
    int baselines = 0;
    for (;;) {
      auto piece = next_piece();
      if (!piece) return piece.error();
      if (piece->empty()) return ok_status();
      for (const study::CaseDef& c : *piece) {
        if (last_id && c.id <= *last_id)
          return Error{"study database " + path + ": case " + std::to_string(c.id) + " comes after case " +
                       std::to_string(*last_id) + "; the cases of a new study come in ascending id"};
        last_id = c.id;
        if (auto st = validate_case(path, definition, c, baselines); !st) return st;
      }
      if (auto st = insert_cases(connection, *piece); !st) return st;
    }
  };
  auto lock = create_locked(path, definition, overwrite, insert_all);
  if (!lock) return lock.error();
  auto impl = Impl::open_writer(path, std::move(*lock), options);
  if (!impl) return impl.error();
  return StudyDb(std::move(*impl));
}

}  // namespace vivfarm::storage
