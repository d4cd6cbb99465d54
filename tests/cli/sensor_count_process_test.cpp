// A study measures P2P at as many sensors as its spec names, not three: the count
// travels from the spec through the database, the workers and the front to the export.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <set>
#include <string>
#include <vector>

#include "tests/farm/child_process.hpp"
#include "tests/farm/csv_table.hpp"
#include "tests/farm/farm_checks.hpp"
#include "tests/farm/farm_processes.hpp"
#include "tests/farm/farm_study.hpp"

namespace vivfarm::farm_test {
namespace {

constexpr auto kRunBound = std::chrono::seconds(240);

class SensorCount : public ::testing::TestWithParam<std::vector<double>> {};

TEST_P(SensorCount, EveryLayerCarriesOneP2PPerSensor) {
  const std::vector<double> sensors = GetParam();
  const std::size_t n = sensors.size();
  TempDir dir;
  TestStudyOptions options;
  options.n_designs = 4;
  options.sensors_z = sensors;
  const fs::path spec = write_test_spec(dir.path(), options);
  const fs::path db = dir.path() / "study.db";
  ChildProcess run({"run", spec.string(), "--db", db.string(), "--workers", "1"}, dir.path() / "run.log");
  auto code = run.wait_for(kRunBound);
  ASSERT_TRUE(code.has_value()) << run.log_text();
  ASSERT_EQ(*code, 0) << run.log_text();

  const storage::StudySnapshot study = read_study(db);
  EXPECT_EQ(study.definition.settings.sensor_z, sensors);
  EXPECT_EQ(study.definition.objective_names.size(), 2 + n);
  EXPECT_EQ(study.definition.objective_names.back(), "P2P" + std::to_string(n));
  ASSERT_EQ(study.results.size(), 5u);
  for (const auto& r : study.results) EXPECT_EQ(r.metrics.p2p.size(), n) << "case " << r.case_id;

  // The stored P2P of a design is what `simulate` gives for that case alone.
  const fs::path out = dir.path() / "case2.json";
  ASSERT_EQ(std::system((std::string(VIVFARM_BIN) + " simulate --db " + db.string() + " --case 2 --json > " +
                         out.string() + " 2> " + (dir.path() / "case2.err").string())
                            .c_str()),
            0)
      << file_text(dir.path() / "case2.err");
  const auto alone = nlohmann::json::parse(file_text(out));
  ASSERT_EQ(alone.at("P2P").size(), n);
  for (std::size_t k = 0; k < n; ++k)
    EXPECT_EQ(alone.at("P2P")[k].get<double>(), study.results[2].metrics.p2p[k]);

  // The export has a raw and a normalised column per sensor, and its front is the
  // brute-force front over all 2 + n objectives.
  const fs::path front_csv = dir.path() / "front.csv";
  ASSERT_EQ(run_vivfarm({"export", "pareto", "--db", db.string(), "-o", front_csv.string()},
                        dir.path() / "export.log", kRunBound),
            0);
  const CsvTable front = read_csv(front_csv);
  for (std::size_t k = 1; k <= n; ++k) {
    const std::string p = "P2P" + std::to_string(k);
    EXPECT_NE(std::find(front.header.begin(), front.header.end(), p + "_m"), front.header.end()) << p;
    EXPECT_NE(std::find(front.header.begin(), front.header.end(), "d_" + p + "_pct"), front.header.end())
        << p;
  }
  EXPECT_EQ(std::find(front.header.begin(), front.header.end(), "P2P" + std::to_string(n + 1) + "_m"),
            front.header.end());
  std::set<std::int64_t> exported;
  for (const auto& row : front.rows) exported.insert(std::stoll(row.at("case_id")));
  EXPECT_EQ(exported, brute_force_front(study.cases, study.results));
}

// One sensor, and five (the paper's three and two more between them).
INSTANTIATE_TEST_SUITE_P(Sensors, SensorCount,
                         ::testing::Values(std::vector<double>{-10.0},
                                           std::vector<double>{-5.0, -7.5, -10.0, -15.0, -19.0}));

}  // namespace
}  // namespace vivfarm::farm_test
