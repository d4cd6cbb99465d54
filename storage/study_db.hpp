// The study database: one SQLite file per study, in WAL mode, with one writer
// (the coordinator) and any number of read-only readers (status, export) that
// never block it and are never blocked by it. Schema: docs/storage.md.
//
// Every write returns only after COMMIT: a caller may acknowledge what it
// wrote as soon as the call returns. A StudyDb is one connection; use it from
// one thread at a time. Movable, not copyable.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "base/expected.hpp"
#include "storage/case_update_batch.hpp"
#include "storage/study_records.hpp"

namespace vivfarm::storage {

// The schema version this build writes (PRAGMA user_version). It reads every version
// from 1 up; the writer upgrades an older file when it opens it (docs/storage.md).
inline constexpr int kSchemaVersion = 3;

// How much a committed write survives (docs/storage.md, "Durability").
enum class Durability {
  process_crash,  // synchronous=NORMAL: survives kill -9 of any process; an OS crash may roll back the last
                  // commits
  power_loss,     // synchronous=FULL: fsync at every commit; survives an OS crash or power loss too
};

struct WriterOptions {
  Durability durability = Durability::process_crash;
  int busy_timeout_ms = 5000;  // ms: wait for a checkpointing reader before giving up
};

// One decision of a robust study's race, as recorded when its round ended (the decision
// itself is results::RaceDecision, kept as JSON: storage does not interpret it).
struct RaceRoundRecord {
  int round = 0;               // the round that ended
  std::int64_t scenarios = 0;  // scenarios every design still in the race had then
  std::string decision_json;
  std::int64_t recorded_ms = 0;
};

// A consistent view of the whole study, read in one transaction.
struct StudySnapshot {
  study::StudyDefinition definition;
  std::vector<CaseRecord> cases;             // ascending id
  std::vector<CaseResult> results;           // ascending case id
  std::vector<RaceRoundRecord> race_rounds;  // ascending round; empty without a race
};

// A recorded result, and whether its case is the baseline (the front's reference).
struct StoredResult {
  CaseResult result;
  bool is_baseline = false;
};

class StudyDb {
 public:
  // Creates a new study file holding `definition` and `cases` (all pending) and
  // opens it as the writer. Refuses an existing file unless `overwrite`; with
  // `overwrite` the old file and its -wal/-shm are removed first (refused while
  // another writer holds the study). Everything is written in one transaction.
  // The study is written into "<path>-creating" and moved onto `path` once committed: a
  // create that fails leaves an existing file as it was.
  static Expected<StudyDb> create(const std::string& path, const study::StudyDefinition& definition,
                                  const std::vector<study::CaseDef>& cases, bool overwrite,
                                  WriterOptions options = {});
  // The same, for a study too large to hold whole: the cases come a piece at a time from
  // `next_piece` (empty once all are given), in ascending id across pieces, and each piece
  // is inserted before the next is asked for, in the one transaction. An error the source
  // returns ends the create, as an error of the database does, and is returned as it is.
  using CasePieces = std::function<Expected<std::vector<study::CaseDef>>()>;
  static Expected<StudyDb> create(const std::string& path, const study::StudyDefinition& definition,
                                  const CasePieces& next_piece, bool overwrite, WriterOptions options = {});
  // Opens an existing study as its one writer. Refused when another process
  // already holds it as writer, when the file is not a vivfarm study, or when
  // its schema version is newer than kSchemaVersion; an older one is upgraded
  // to kSchemaVersion first, in one transaction.
  static Expected<StudyDb> open(const std::string& path, WriterOptions options = {});
  // Opens an existing study read-only, of any schema version this build reads;
  // works while a writer is active. A finished study on read-only media (its folder not
  // writable, no -wal beside it) is opened immutable (SQLite's immutable=1).
  static Expected<StudyDb> open_read_only(const std::string& path);

  StudyDb(StudyDb&&) noexcept;
  StudyDb& operator=(StudyDb&&) noexcept;
  ~StudyDb();

  const std::string& path() const;
  bool read_only() const;

  // --- reads (writer or reader) ---
  // The definition as created. Its name, deck_name and current_name are not stored:
  // they are named again (study::name_stored_definition).
  Expected<study::StudyDefinition> load_definition();
  Expected<std::vector<CaseRecord>> load_cases();  // ascending id
  Expected<CaseRecord> load_case(std::int64_t case_id);
  Expected<std::vector<CaseResult>> load_results();  // ascending case id
  Expected<StateCounts> state_counts();
  Expected<StudySnapshot> load_snapshot();
  Expected<std::vector<RaceRoundRecord>> load_race_rounds();  // ascending round

  // --- pages (writer or reader), for a reader that must not hold the whole study ---
  // Each is one indexed read (cases_by_state on (state, id), or a primary key), so a page
  // costs what it holds, however large the study; page on by passing the last id read.
  // Up to `limit` cases in `state` with an id above `after_id`, ascending id. Each stored
  // design is checked against `definition`'s variables, as load_snapshot checks every case.
  Expected<std::vector<CaseRecord>> load_cases_page(CaseState state, std::int64_t after_id, std::size_t limit,
                                                    const study::StudyDefinition& definition);
  // Up to `limit` ids of cases in `state` above `after_id`, ascending.
  Expected<std::vector<std::int64_t>> load_case_ids_page(CaseState state, std::int64_t after_id,
                                                         std::size_t limit);
  // Up to `limit` results of cases with an id above `after_case_id`, ascending case id.
  Expected<std::vector<StoredResult>> load_results_page(std::int64_t after_case_id, std::size_t limit);
  // Up to `limit` cases of any state with an id above `after_id`, ascending id (one range on
  // the primary key), each design checked as load_cases_page checks it.
  Expected<std::vector<CaseRecord>> load_all_cases_page(std::int64_t after_id, std::size_t limit,
                                                        const study::StudyDefinition& definition);
  // The case of that id; nullopt when the study has none.
  Expected<std::optional<CaseRecord>> find_case(std::int64_t case_id);

  // --- writes (writer only; each returns after COMMIT) ---
  // Applies the batch's events in order, in ONE transaction. Results and
  // failures for a case already done or failed are ignored and reported as
  // duplicates: every case gets exactly one recorded outcome.
  Expected<BatchReport> apply(const CaseUpdateBatch& batch);
  // Convenience wrappers over apply().
  Expected<BatchReport> mark_leased(const std::vector<std::int64_t>& case_ids, const std::string& worker,
                                    std::int64_t deadline_ms);
  Expected<BatchReport> release_leases(const std::vector<std::int64_t>& case_ids);
  // On resume: every leased case goes back to pending (no lease survives the
  // coordinator that granted it). Returns how many were reset.
  Expected<std::int64_t> reset_leases();
  // A race's round boundary, in ONE transaction: the decision of the round that ended and
  // the cases of the next (all pending; none when the race ends). Refused when that round
  // is already recorded: a decision is made once.
  Status record_race_round(const RaceRoundRecord& decision, const std::vector<study::CaseDef>& next_cases);

 private:
  struct Impl;
  explicit StudyDb(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace vivfarm::storage
