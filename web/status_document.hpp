// What the live page shows, as the JSON document `/status.json` serves (docs/live-page.md,
// "status.json"): the running coordinator's own view (counts, rate, ETA, workers alive)
// beside what the study database holds (the performance map, the front, the selected
// design, failures, each worker's last word, a robust study's race). Plain code over a
// snapshot: no socket, no file.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "proto/vivfarm.pb.h"
#include "storage/study_db.hpp"

namespace vivfarm::web {

// What the coordinator said when asked (coordinator/status_client.hpp), or why it did not.
struct CoordinatorReading {
  std::string endpoint;
  std::optional<wire::StatusReply> reply;
  std::string error;  // when there is no reply
};

struct DocumentLimits {
  std::size_t front_rows = 500;  // front members listed, least norm first
  std::size_t failures = 200;    // failed cases listed, latest id first
  std::size_t workers = 64;      // workers listed, last heard first
};

// The document for `snapshot` (read at `now_ms`, ms since the Unix epoch) and `live`.
// `db` names the database in the document.
std::string status_document(const storage::StudySnapshot& snapshot, const CoordinatorReading& live,
                            const std::string& db, std::int64_t now_ms, const DocumentLimits& limits = {});

// The document when the database could not be read: the coordinator's view and the error.
std::string status_document_without_study(const CoordinatorReading& live, const std::string& db,
                                          const std::string& error, std::int64_t now_ms);

}  // namespace vivfarm::web
