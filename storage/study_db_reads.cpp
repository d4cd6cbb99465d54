// Reading a study: the definition, the cases, the results. A snapshot reads
// everything inside one transaction, so it is consistent even while the
// writer commits (WAL gives each read transaction a fixed view).
#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>

#include "storage/internal/case_rows.hpp"
#include "storage/internal/study_db_impl.hpp"
#include "study/case_json.hpp"
#include "study/robust_plan.hpp"
#include "study/settings_codec.hpp"

namespace vivfarm::storage {
namespace {

using nlohmann::json;

Expected<std::vector<std::string>> string_list(const std::string& path, const char* column,
                                               const std::string& text) {
  json parsed = json::parse(text, nullptr, false);
  std::vector<std::string> out;
  bool ok = parsed.is_array();
  if (ok) {
    for (const auto& item : parsed) {
      if (!item.is_string()) {
        ok = false;
        break;
      }
      out.push_back(item.get<std::string>());
    }
  }
  if (!ok) return Error{"study database " + path + ": study." + column + " is not a JSON list of names"};
  return out;
}

Expected<CaseState> parse_state(const std::string& path, std::int64_t id, const std::string& text) {
  for (CaseState s : {CaseState::pending, CaseState::leased, CaseState::done, CaseState::failed}) {
    if (text == to_string(s)) return s;
  }
  return Error{"study database " + path + ": case " + std::to_string(id) + " has unknown state \"" + text +
               "\""};
}

Expected<std::vector<study::Scenario>> load_scenarios(sqlite::Connection& db) {
  auto stmt = db.prepare(
      "SELECT idx, source, source_name, weight, scale, time_shift_s, shear, current_text FROM scenarios"
      " ORDER BY idx");
  if (!stmt) return stmt.error();
  std::vector<study::Scenario> out;
  for (;;) {
    auto rc = stmt->step();
    if (!rc) return rc.error();
    if (*rc != SQLITE_ROW) break;
    study::Scenario s;
    s.index = stmt->column_int64(0);
    s.source = static_cast<int>(stmt->column_int64(1));
    s.source_name = stmt->column_text(2);
    s.weight = stmt->column_double(3);
    s.perturbation.scale = stmt->column_double(4);
    s.perturbation.time_shift = stmt->column_double(5);
    s.perturbation.shear = stmt->column_double(6);
    s.current_text = stmt->column_text(7);
    out.push_back(std::move(s));
  }
  return out;
}

// The P2P of a result: a JSON array (version 2 on), where null is a NaN the run gave.
Expected<std::vector<double>> p2p_values(const std::string& path, std::int64_t case_id,
                                         const std::string& text) {
  const json parsed = json::parse(text, nullptr, false);
  std::vector<double> out;
  bool ok = parsed.is_array() && !parsed.empty();
  for (const auto& v : parsed) {
    if (v.is_number()) {
      out.push_back(v.get<double>());
    } else if (v.is_null()) {
      out.push_back(std::numeric_limits<double>::quiet_NaN());
    } else {
      ok = false;
    }
  }
  if (!ok) {
    return Error{"study database " + path + ": the result of case " + std::to_string(case_id) +
                 " has a P2P that is not a JSON list of numbers"};
  }
  return out;
}

}  // namespace

namespace rows {

// The case columns of a schema version: a robust study's design, scenario and round from
// version 3 on (before it, every case is its own design).
std::string case_select(int version) {
  return std::string(
             "SELECT id, is_baseline, design_json, overrides_json, state, lease_worker,"
             " lease_deadline_ms, attempts, failure_kind, failure_message, failure_t_s, failure_worker") +
         (version >= 3 ? ", design_id, scenario, round" : ", id, NULL, 0") + " FROM cases";
}

// A design names exactly the study's variables (the baseline, none): a stored design that
// names others was written by something else, and reading it would leave its values blank.
Status check_design(const std::string& path, const study::StudyDefinition& d, const CaseRecord& c) {
  const study::CaseDef& def = c.definition;
  bool matches = def.design.size() == (def.is_baseline() ? 0 : d.variable_names.size());
  for (std::size_t v = 0; matches && !def.is_baseline() && v < d.variable_names.size(); ++v)
    matches = def.design.count(d.variable_names[v]) == 1;
  if (matches) return ok_status();
  std::string named, expected;
  for (const auto& [name, value] : def.design) named += (named.empty() ? "" : ", ") + name;
  for (const auto& name : d.variable_names) expected += (expected.empty() ? "" : ", ") + name;
  return Error{"study database " + path + ": case " + std::to_string(def.id) + ": its stored design names {" +
               named + "}, but the study's " +
               (def.is_baseline() ? "baseline has no design values" : "variables are {" + expected + "}") +
               " (the file was changed by something other than vivfarm)"};
}

Expected<CaseRecord> read_case(const std::string& path, const sqlite::Statement& row) {
  CaseRecord c;
  c.definition.id = row.column_int64(0);
  const std::string where = "study database " + path + ": case " + std::to_string(c.definition.id) + ": ";
  c.definition.deck_ref = row.column_int64(1) != 0 ? study::kDeckRefBaseline : study::kDeckRefDesign;
  auto design = study::design_from_json(row.column_text(2));
  if (!design) return Error{where + design.error().message};
  c.definition.design = std::move(*design);
  auto overrides = study::overrides_from_json(row.column_text(3));
  if (!overrides) return Error{where + overrides.error().message};
  c.definition.overrides = std::move(*overrides);
  auto state = parse_state(path, c.definition.id, row.column_text(4));
  if (!state) return state.error();
  c.state = *state;
  c.lease_worker = row.column_text(5);
  c.lease_deadline_ms = row.column_int64(6);
  c.attempts = static_cast<int>(row.column_int64(7));
  c.failure_kind = row.column_text(8);
  c.failure_message = row.column_text(9);
  c.failure_t_s = row.column_double(10);
  c.failure_worker = row.column_text(11);
  c.definition.design_id = row.column_int64(12);
  if (!row.column_is_null(13)) c.definition.scenario = row.column_int64(13);
  c.definition.round = static_cast<int>(row.column_int64(14));
  return c;
}

// Columns: case_id, e_viv, e_drag, then the P2P (p2p1, p2p2, p2p3 in version 1; p2p_json
// from version 2), then steps, dt_s, scheme, wall_s, worker, recorded_ms.
Expected<CaseResult> read_result(const std::string& path, const sqlite::Statement& row, int version) {
  CaseResult r;
  r.case_id = row.column_int64(0);
  r.metrics.e_viv = row.column_double(1);
  r.metrics.e_drag = row.column_double(2);
  int next = 3;
  if (version == 1) {
    for (; next < 6; ++next) r.metrics.p2p.push_back(row.column_double(next));
  } else {
    auto p2p = p2p_values(path, r.case_id, row.column_text(next++));
    if (!p2p) return p2p.error();
    r.metrics.p2p = std::move(*p2p);
  }
  r.stats.steps = row.column_int64(next);
  r.stats.dt_s = row.column_double(next + 1);
  r.stats.scheme = row.column_text(next + 2);
  r.wall_s = row.column_double(next + 3);
  r.worker = row.column_text(next + 4);
  r.recorded_ms = row.column_int64(next + 5);
  return r;
}

}  // namespace rows

namespace reads {

Expected<study::StudyDefinition> load_definition(sqlite::Connection& db, int version) {
  auto stmt =
      db.prepare(std::string("SELECT spec_text, spec_name, seed, deck_text, baseline_deck_text, current_text,"
                             " current_kind, settings_json, variable_names_json, objective_names_json") +
                 (version >= 3 ? ", robust_json" : ", NULL") + " FROM study");
  if (!stmt) return stmt.error();
  auto rc = stmt->step();
  if (!rc) return rc.error();
  if (*rc != SQLITE_ROW) return Error{"study database " + db.path() + ": holds no study definition"};
  study::StudyDefinition d;
  d.spec_text = stmt->column_text(0);
  d.spec_name = stmt->column_text(1);
  d.seed = static_cast<std::uint64_t>(stmt->column_int64(2));
  d.deck_text = stmt->column_text(3);
  d.baseline_deck_text = stmt->column_text(4);
  d.current_text = stmt->column_text(5);
  d.current_kind = static_cast<int>(stmt->column_int64(6));
  auto settings = study::settings_from_json(stmt->column_text(7));
  if (!settings) return Error{"study database " + db.path() + ": stored " + settings.error().message};
  d.settings = std::move(*settings);
  auto variables = string_list(db.path(), "variable_names_json", stmt->column_text(8));
  if (!variables) return variables.error();
  d.variable_names = std::move(*variables);
  auto objectives = string_list(db.path(), "objective_names_json", stmt->column_text(9));
  if (!objectives) return objectives.error();
  d.objective_names =
      objectives->empty() ? study::objective_names(d.settings.sensor_z.size()) : std::move(*objectives);
  if (!stmt->column_is_null(10)) {
    auto plan = study::robust_plan_from_json(stmt->column_text(10));
    if (!plan) return Error{"study database " + db.path() + ": stored " + plan.error().message};
    auto scenarios = load_scenarios(db);
    if (!scenarios) return scenarios.error();
    plan->scenarios = std::move(*scenarios);
    d.robust = std::move(*plan);
  }
  study::name_stored_definition(d);
  return d;
}

Expected<std::vector<CaseRecord>> load_cases(sqlite::Connection& db, int version) {
  auto stmt = db.prepare(rows::case_select(version) + " ORDER BY id");
  if (!stmt) return stmt.error();
  std::vector<CaseRecord> cases;
  for (;;) {
    auto rc = stmt->step();
    if (!rc) return rc.error();
    if (*rc != SQLITE_ROW) break;
    auto c = rows::read_case(db.path(), *stmt);
    if (!c) return c.error();
    cases.push_back(std::move(*c));
  }
  return cases;
}

Expected<std::vector<CaseResult>> load_results(sqlite::Connection& db, int version) {
  auto stmt = db.prepare(std::string("SELECT case_id, e_viv, e_drag, ") +
                         (version == 1 ? "p2p1, p2p2, p2p3" : "p2p_json") +
                         ", steps, dt_s, scheme, wall_s, worker, recorded_ms FROM results ORDER BY case_id");
  if (!stmt) return stmt.error();
  std::vector<CaseResult> results;
  for (;;) {
    auto rc = stmt->step();
    if (!rc) return rc.error();
    if (*rc != SQLITE_ROW) break;
    auto r = rows::read_result(db.path(), *stmt, version);
    if (!r) return r.error();
    results.push_back(std::move(*r));
  }
  return results;
}

Expected<std::vector<RaceRoundRecord>> load_race_rounds(sqlite::Connection& db, int version) {
  std::vector<RaceRoundRecord> out;
  if (version < 3) return out;
  auto stmt =
      db.prepare("SELECT round, scenarios, decision_json, recorded_ms FROM race_rounds ORDER BY round");
  if (!stmt) return stmt.error();
  for (;;) {
    auto rc = stmt->step();
    if (!rc) return rc.error();
    if (*rc != SQLITE_ROW) break;
    RaceRoundRecord r;
    r.round = static_cast<int>(stmt->column_int64(0));
    r.scenarios = stmt->column_int64(1);
    r.decision_json = stmt->column_text(2);
    r.recorded_ms = stmt->column_int64(3);
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace reads

namespace {

// Runs `body` inside one read transaction.
template <class T, class Body>
Expected<T> in_read_transaction(sqlite::Connection& db, Body body) {
  if (auto st = db.exec("BEGIN"); !st) return st.error();
  Expected<T> out = body();
  // A read transaction has nothing to keep; ending it lets checkpoints proceed.
  sqlite3_exec(db.handle(), "COMMIT", nullptr, nullptr, nullptr);
  return out;
}

}  // namespace

Expected<study::StudyDefinition> StudyDb::load_definition() {
  return reads::load_definition(impl_->connection, impl_->schema_version);
}

Expected<std::vector<RaceRoundRecord>> StudyDb::load_race_rounds() {
  return reads::load_race_rounds(impl_->connection, impl_->schema_version);
}

Expected<std::vector<CaseRecord>> StudyDb::load_cases() {
  return reads::load_cases(impl_->connection, impl_->schema_version);
}

Expected<std::vector<CaseResult>> StudyDb::load_results() {
  return reads::load_results(impl_->connection, impl_->schema_version);
}

Expected<CaseRecord> StudyDb::load_case(std::int64_t case_id) {
  auto stmt = impl_->connection.prepare(rows::case_select(impl_->schema_version) + " WHERE id = ?");
  if (!stmt) return stmt.error();
  stmt->bind(1, case_id);
  auto rc = stmt->step();
  if (!rc) return rc.error();
  if (*rc != SQLITE_ROW) {
    return Error{"study database " + impl_->path + ": no case " + std::to_string(case_id)};
  }
  return rows::read_case(impl_->path, *stmt);
}

Expected<StateCounts> StudyDb::state_counts() {
  auto stmt = impl_->connection.prepare("SELECT state, COUNT(*) FROM cases GROUP BY state");
  if (!stmt) return stmt.error();
  StateCounts counts;
  for (;;) {
    auto rc = stmt->step();
    if (!rc) return rc.error();
    if (*rc != SQLITE_ROW) break;
    std::string state = stmt->column_text(0);
    std::int64_t n = stmt->column_int64(1);
    if (state == "pending")
      counts.pending = n;
    else if (state == "leased")
      counts.leased = n;
    else if (state == "done")
      counts.done = n;
    else if (state == "failed")
      counts.failed = n;
  }
  return counts;
}

Expected<StudySnapshot> StudyDb::load_snapshot() {
  return in_read_transaction<StudySnapshot>(impl_->connection, [&]() -> Expected<StudySnapshot> {
    StudySnapshot snapshot;
    auto definition = reads::load_definition(impl_->connection, impl_->schema_version);
    if (!definition) return definition.error();
    snapshot.definition = std::move(*definition);
    auto cases = reads::load_cases(impl_->connection, impl_->schema_version);
    if (!cases) return cases.error();
    for (const CaseRecord& c : *cases)
      if (auto st = rows::check_design(impl_->path, snapshot.definition, c); !st) return st.error();
    snapshot.cases = std::move(*cases);
    auto results = reads::load_results(impl_->connection, impl_->schema_version);
    if (!results) return results.error();
    snapshot.results = std::move(*results);
    auto rounds = reads::load_race_rounds(impl_->connection, impl_->schema_version);
    if (!rounds) return rounds.error();
    snapshot.race_rounds = std::move(*rounds);
    return snapshot;
  });
}

}  // namespace vivfarm::storage
