// Designs that blow up: some BNES masses are so light that the chords'
// stiffness makes RK4 at 1e-4 s unstable. Each such case is recorded failed
// (diverged, with its time) after failing the same way twice, the others are
// done, and the study completes. What diverges is decided by the solver run
// directly on each case's deck, not by the farm.
#include <gtest/gtest.h>

#include "solver/current/current_reader.hpp"
#include "solver/run/simulate.hpp"
#include "study/case_deck.hpp"
#include "study/settings_codec.hpp"
#include "tests/farm/farm_processes.hpp"
#include "tests/farm/farm_study.hpp"

namespace vivfarm::farm_test {
namespace {

TEST(DivergingDesignProcess, RecordedFailedWithItsTimeAndTheStudyCompletes) {
  TempDir dir;
  TestStudyOptions options;
  options.n_designs = 16;
  options.t_end = 0.02;
  options.scheme = "rk4";
  options.dt = 1e-4;
  options.m1_min = 1e-5;  // kg: the lightest masses make the chord springs too stiff for dt
  options.m1_log = true;
  const fs::path spec = write_test_spec(dir.path(), options);
  const fs::path db = dir.path() / "study.db";
  ChildProcess run({"run", spec.string(), "--db", db.string(), "--workers", "2"}, dir.path() / "run.log");
  auto code = run.wait_for(std::chrono::seconds(240));
  ASSERT_TRUE(code.has_value()) << run.log_text();
  ASSERT_EQ(*code, 0) << run.log_text();

  const storage::StudySnapshot study = read_study(db);
  const study::StudyDefinition* definition = &study.definition;
  auto current = current::read_current_text(definition->current_text, definition->current_kind, "current");
  ASSERT_TRUE(current) << current.error().message;
  const run::RunSettings settings = study::run_settings(definition->settings);
  std::set<std::int64_t> with_result;
  for (const auto& r : study.results) with_result.insert(r.case_id);

  int diverged = 0;
  for (const storage::CaseRecord& record : study.cases) {
    const std::int64_t id = record.definition.id;
    auto deck = study::case_deck(*definition, record.definition);
    ASSERT_TRUE(deck) << deck.error().message;
    auto direct = run::simulate(*deck, *current, settings);
    ASSERT_TRUE(direct) << direct.error().message;
    if (direct->status == run::RunStatus::Diverged) {
      ++diverged;
      EXPECT_EQ(record.state, storage::CaseState::failed) << "case " << id;
      EXPECT_EQ(record.failure_kind, "diverged") << "case " << id;
      EXPECT_EQ(record.failure_t_s, direct->t_diverged) << "case " << id;
      EXPECT_EQ(record.attempts, 2) << "case " << id << ": failed the same way twice";
      EXPECT_EQ(with_result.count(id), 0u) << "case " << id;
    } else {
      EXPECT_EQ(record.state, storage::CaseState::done) << "case " << id;
      EXPECT_EQ(with_result.count(id), 1u) << "case " << id;
    }
  }
  // The sampled masses reach down to 1e-5 kg: some designs must blow up,
  // and the baseline (no BNES) must not.
  EXPECT_GT(diverged, 0);
  EXPECT_EQ(study.cases[0].state, storage::CaseState::done);
  EXPECT_NE(run.log_text().find("failed (diverged)"), std::string::npos) << run.log_text();
}

}  // namespace
}  // namespace vivfarm::farm_test
