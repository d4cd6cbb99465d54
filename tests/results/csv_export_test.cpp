// CSV exports checked cell by cell against values inserted into a real study.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "results/csv_export.hpp"
#include "results/study_front.hpp"
#include "tests/storage/csv_reader.hpp"
#include "tests/storage/export_study.hpp"

namespace vivfarm::results {
namespace {

using namespace storage;
using namespace storage::testing;

class CsvExport : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = dir_.file("study.db");
    auto db = StudyDb::create(path_, sample_definition(), sample_cases(6), false);
    ASSERT_TRUE(db) << db.error().message;
    ASSERT_TRUE(fill_export_study(*db));
    writer_.emplace(std::move(*db));  // stays open: exports run beside the writer
  }
  CsvTable export_table(ExportKind kind) {
    const std::string out = dir_.file(kind == ExportKind::pareto ? "pareto.csv" : "results.csv");
    auto rows = export_csv_file(path_, kind, out);
    EXPECT_TRUE(rows) << rows.error().message;
    CsvTable table = parse_csv(read_text(out));
    EXPECT_EQ(static_cast<std::int64_t>(table.rows.size()), rows ? *rows : -1);
    return table;
  }
  static double num(const std::map<std::string, std::string>& row, const std::string& column) {
    auto it = row.find(column);
    EXPECT_NE(it, row.end()) << "no column " << column;
    return it == row.end() ? -1e300 : std::stod(it->second);
  }

  TempDir dir_;
  std::string path_;
  std::optional<StudyDb> writer_;
};

// --deck-fields: a column per field the cases' overrides set, after the variables, holding
// each case's value (study_fixture.hpp: point.3.mass = m1); blank for the baseline, which
// sets none.
TEST_F(CsvExport, DeckFieldsAreTheValuesEachCaseSets) {
  const std::string out = dir_.file("fields.csv");
  auto rows = export_csv_file(path_, ExportKind::results, out, ExportOptions{true});
  ASSERT_TRUE(rows) << rows.error().message;
  const CsvTable t = parse_csv(read_text(out));
  ASSERT_GE(t.header.size(), 11u);
  // case_id and six outcome columns, then the variables and the one field the cases set.
  EXPECT_EQ(std::vector<std::string>(t.header.begin() + 7, t.header.begin() + 11),
            (std::vector<std::string>{"m1", "m2", "EA", "point.3.mass"}));
  ASSERT_FALSE(t.rows.empty());
  for (const auto& row : t.rows) {
    if (row.at("is_baseline") == "1") {
      EXPECT_EQ(row.at("point.3.mass"), "");
    } else {
      EXPECT_EQ(num(row, "point.3.mass"), num(row, "m1")) << row.at("case_id");
    }
  }
  // Without the option the columns are as before.
  EXPECT_EQ(export_table(ExportKind::results).header.size() + 1, t.header.size());
}

TEST_F(CsvExport, ParetoHasTheFrontWithNormalisedMetrics) {
  CsvTable t = export_table(ExportKind::pareto);
  EXPECT_EQ(t.header, (std::vector<std::string>{"case_id", "m1", "m2", "EA", "E_VIV_J", "E_drag_J", "P2P1_m",
                                                "P2P2_m", "P2P3_m", "d_abs_E_drag_pct", "d_abs_E_VIV_pct",
                                                "d_P2P1_pct", "d_P2P2_pct", "d_P2P3_pct", "selected"}));
  ASSERT_EQ(t.rows.size(), 2u);  // front {1, 2} (export_study.hpp)
  const auto& one = t.rows[0];
  const auto& two = t.rows[1];
  EXPECT_EQ(one.at("case_id"), "1");
  EXPECT_EQ(two.at("case_id"), "2");
  for (const auto& row : t.rows) EXPECT_EQ(row.at("#fields"), "15");
  // Design values: m1 = id/10, m2 = 2 id, EA = 1e6 id (study_fixture.hpp).
  EXPECT_EQ(num(one, "m1"), 0.1);
  EXPECT_EQ(num(two, "m2"), 4.0);
  EXPECT_EQ(num(two, "EA"), 2e6);
  // Raw metrics keep their sign.
  EXPECT_EQ(num(one, "E_VIV_J"), -10.0);
  EXPECT_EQ(num(one, "E_drag_J"), 5.0);
  EXPECT_EQ(num(two, "P2P2_m"), 0.2);
  // dK from export_study.hpp.
  EXPECT_DOUBLE_EQ(num(one, "d_abs_E_drag_pct"), -50.0);
  EXPECT_DOUBLE_EQ(num(one, "d_abs_E_VIV_pct"), -50.0);
  EXPECT_DOUBLE_EQ(num(one, "d_P2P1_pct"), -50.0);
  EXPECT_DOUBLE_EQ(num(one, "d_P2P2_pct"), 0.0);
  EXPECT_DOUBLE_EQ(num(one, "d_P2P3_pct"), -50.0);
  EXPECT_DOUBLE_EQ(num(two, "d_abs_E_drag_pct"), -80.0);
  EXPECT_DOUBLE_EQ(num(two, "d_abs_E_VIV_pct"), 50.0);
  EXPECT_DOUBLE_EQ(num(two, "d_P2P1_pct"), 0.0);
  EXPECT_DOUBLE_EQ(num(two, "d_P2P2_pct"), -50.0);
  EXPECT_DOUBLE_EQ(num(two, "d_P2P3_pct"), 0.0);
  EXPECT_EQ(one.at("selected"), "1");
  EXPECT_EQ(two.at("selected"), "0");
}

TEST_F(CsvExport, ResultsHaveEveryOutcomeWithStatusAndFailure) {
  CsvTable t = export_table(ExportKind::results);
  ASSERT_EQ(t.rows.size(), 5u);  // cases 0-4 have outcomes; 5 pending and 6 leased do not
  std::vector<std::string> ids;
  for (const auto& row : t.rows) ids.push_back(row.at("case_id"));
  EXPECT_EQ(ids, (std::vector<std::string>{"0", "1", "2", "3", "4"}));
  const auto& base = t.rows[0];
  EXPECT_EQ(base.at("is_baseline"), "1");
  EXPECT_EQ(base.at("status"), "done");
  EXPECT_EQ(base.at("m1"), "");  // the baseline has no design values
  EXPECT_DOUBLE_EQ(num(base, "d_abs_E_VIV_pct"), 0.0);
  EXPECT_EQ(base.at("on_front"), "0");  // the reference, never a candidate
  const auto& dominated = t.rows[3];
  EXPECT_EQ(dominated.at("on_front"), "0");
  EXPECT_DOUBLE_EQ(num(dominated, "d_abs_E_drag_pct"), -40.0);  // (6 - 10) / 10
  EXPECT_EQ(t.rows[1].at("on_front"), "1");
  EXPECT_EQ(t.rows[1].at("selected"), "1");
  EXPECT_EQ(num(t.rows[2], "steps"), 1002.0);  // sample_result: 1000 + id
  EXPECT_EQ(t.rows[2].at("scheme"), "rk4");
  EXPECT_EQ(t.rows[2].at("worker"), "worker-a");
  const auto& failed = t.rows[4];
  EXPECT_EQ(failed.at("status"), "failed");
  EXPECT_EQ(failed.at("failure_kind"), "diverged");
  EXPECT_EQ(failed.at("failure_message"), kFailureMessage);  // comma and quotes survive
  EXPECT_EQ(num(failed, "failure_t_s"), 2.5);
  EXPECT_EQ(failed.at("attempts"), "1");
  EXPECT_EQ(failed.at("E_VIV_J"), "");
  EXPECT_EQ(failed.at("#fields"), std::to_string(t.header.size()));
}

TEST_F(CsvExport, FrontIsTheBruteForceFrontOfTheResultsExport) {
  // What the farm's end-to-end test will do with the two files.
  CsvTable results = export_table(ExportKind::results);
  CsvTable pareto = export_table(ExportKind::pareto);
  // J from the raw columns: the normalised ones are rounded and could tie.
  const std::vector<std::string> j{"E_drag_J", "E_VIV_J", "P2P1_m", "P2P2_m", "P2P3_m"};
  auto objective = [&](const std::map<std::string, std::string>& row, const std::string& c) {
    return std::abs(num(row, c));  // |E| for the energies; P2P is never negative
  };
  std::vector<std::map<std::string, std::string>> designs;
  for (const auto& r : results.rows) {
    if (r.at("status") == "done" && r.at("is_baseline") == "0") designs.push_back(r);
  }
  std::vector<std::string> front;
  for (const auto& a : designs) {
    bool dominated = false;
    for (const auto& b : designs) {
      bool le = true, lt = false;
      for (const auto& c : j) {
        le = le && objective(b, c) <= objective(a, c);
        lt = lt || objective(b, c) < objective(a, c);
      }
      dominated = dominated || (le && lt);
    }
    if (!dominated) front.push_back(a.at("case_id"));
  }
  std::vector<std::string> exported;
  for (const auto& r : pareto.rows) exported.push_back(r.at("case_id"));
  EXPECT_EQ(exported, front);
  EXPECT_EQ(front, (std::vector<std::string>{"1", "2"}));
}

TEST_F(CsvExport, RebuiltFrontMatchesTheIncrementalOne) {
  auto snapshot = writer_->load_snapshot();
  ASSERT_TRUE(snapshot);
  const std::size_t objectives = snapshot->definition.objective_names.size();
  StudyFront incremental(objectives);
  for (const auto& r : snapshot->results) offer_result(incremental, r, r.case_id == 0);
  StudyFront rebuilt = rebuild_front(snapshot->cases, snapshot->results, objectives);
  EXPECT_EQ(incremental.archive.case_ids(), rebuilt.archive.case_ids());
  EXPECT_EQ(incremental.selected, rebuilt.selected);
  EXPECT_EQ(rebuilt.selected, 1);
}

TEST_F(CsvExport, ErrorsNameTheFiles) {
  auto missing = export_csv_file(dir_.file("absent.db"), ExportKind::pareto, dir_.file("x.csv"));
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("absent.db"), std::string::npos) << missing.error().message;
  const std::string unwritable = dir_.file("no-such-folder/out.csv");
  auto cannot = export_csv_file(path_, ExportKind::pareto, unwritable);
  ASSERT_FALSE(cannot);
  EXPECT_NE(cannot.error().message.find(unwritable), std::string::npos) << cannot.error().message;
}

TEST(CsvExportNoBaseline, NormalisedColumnsStayEmptyUntilTheBaselineIsIn) {
  TempDir dir;
  const std::string path = dir.file("study.db");
  auto db = StudyDb::create(path, sample_definition(), sample_cases(2), false);
  ASSERT_TRUE(db);
  CaseUpdateBatch batch;
  batch.result(sample_result(1, 1.0, 2.0, {0.1, 0.2, 0.3}));
  ASSERT_TRUE(db->apply(batch));
  auto snapshot = db->load_snapshot();
  ASSERT_TRUE(snapshot);
  std::ostringstream out;
  EXPECT_EQ(write_export_csv(*snapshot, ExportKind::pareto, out), 1);
  CsvTable t = parse_csv(out.str());
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0].at("E_VIV_J"), "2");
  EXPECT_EQ(t.rows[0].at("d_abs_E_VIV_pct"), "");
  EXPECT_EQ(t.rows[0].at("selected"), "0");  // no reference, no selection
}

}  // namespace
}  // namespace vivfarm::results
