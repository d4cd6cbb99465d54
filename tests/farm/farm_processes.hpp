// A coordinator process on a study database, and reads of that database
// from the test (read-only, as `vivfarm status` does, beside the writer).
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "storage/study_db.hpp"
#include "tests/farm/child_process.hpp"

namespace vivfarm::farm_test {

constexpr auto kListenBound = std::chrono::seconds(30);

// Starts `vivfarm coordinator` on `db` at `bind` and waits until it listens;
// returns the endpoint it bound ("" if it did not come up in time).
inline std::string start_coordinator(ChildProcess& child, const std::filesystem::path& db,
                                     const std::string& bind, const std::filesystem::path& log,
                                     bool exit_when_done = true, const std::vector<std::string>& more = {}) {
  const std::filesystem::path endpoint_file = db.string() + ".test-endpoint";
  std::error_code ignored;
  std::filesystem::remove(endpoint_file, ignored);
  std::vector<std::string> args{"coordinator",         "--db", db.string(), "--bind", bind, "--endpoint-file",
                                endpoint_file.string()};
  if (exit_when_done) args.push_back("--exit-when-done");
  args.insert(args.end(), more.begin(), more.end());
  child.start(args, log);
  std::string endpoint;
  EXPECT_TRUE(wait_for(
      "the coordinator on " + db.string() + " to write its endpoint or end",
      [&] {
        std::ifstream in(endpoint_file);
        std::getline(in, endpoint);
        return !endpoint.empty() || !child.running();
      },
      kListenBound));
  return endpoint;
}

// What the database holds now, read-only; fails the test if it cannot be read.
inline storage::StudySnapshot read_study(const std::filesystem::path& db) {
  auto reader = storage::StudyDb::open_read_only(db.string());
  EXPECT_TRUE(reader) << reader.error().message;
  if (!reader) return {};
  auto snapshot = reader->load_snapshot();
  EXPECT_TRUE(snapshot) << snapshot.error().message;
  return snapshot ? std::move(*snapshot) : storage::StudySnapshot{};
}

}  // namespace vivfarm::farm_test
