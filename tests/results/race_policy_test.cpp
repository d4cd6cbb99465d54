// The race on synthetic designs whose true objectives are known: samples are the true
// vector times (1 + spread * noise), the noise of scenario k shared in part by every design
// and the baseline (common random numbers) and in part each design's own, as the chaotic
// runs are. Each trial races the designs to the end with its own seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "results/pareto_archive.hpp"
#include "results/race_policy.hpp"

namespace vivfarm::results {
namespace {

constexpr std::size_t kObjectives = 5;

struct SyntheticStudy {
  std::vector<std::vector<double>> truth;  // [design][objective]; design 0 is the baseline
  double spread = 0.2;                     // relative noise of one run
  double shared = 0.3;                     // share of the noise common to all designs of a scenario
  std::vector<double> spreads;             // [design]: its own spread, when not `spread`
};

// Runs the race as a coordinator would: each round runs the new scenarios of every design
// still in it (and of the baseline), then decides. Returns the last decision.
struct RaceRun {
  RaceDecision last;
  std::int64_t cases = 0;
  std::map<std::int64_t, int> stopped_after_round;  // design -> round after which it stopped
};

RaceRun run_race(const SyntheticStudy& s, const RaceSettings& settings, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const std::size_t designs = s.truth.size() - 1;
  std::vector<RaceDesign> race(designs);
  for (std::size_t d = 0; d < designs; ++d) race[d].id = static_cast<std::int64_t>(d + 1);
  std::vector<ScenarioSample> baseline;
  RaceRun out;
  std::int64_t have = 0, want = settings.min_scenarios;
  for (int round = 0;; ++round) {
    for (std::int64_t k = have; k < want; ++k) {
      std::vector<double> common(kObjectives);
      for (double& c : common) c = normal(rng);
      const auto sample = [&](std::size_t design) {
        ScenarioSample x;
        x.scenario = k;
        const double spread = design < s.spreads.size() ? s.spreads[design] : s.spread;
        for (std::size_t j = 0; j < kObjectives; ++j) {
          const double e = std::sqrt(s.shared) * common[j] + std::sqrt(1 - s.shared) * normal(rng);
          x.objectives.push_back(s.truth[design][j] * std::max(0.01, 1.0 + spread * e));
        }
        return x;
      };
      baseline.push_back(sample(0));
      ++out.cases;
      for (std::size_t d = 0; d < designs; ++d) {
        if (!race[d].alive) continue;
        race[d].samples.push_back(sample(d + 1));
        ++out.cases;
      }
    }
    RaceState state;
    state.round = round;
    state.scenarios = want;
    state.designs = race;
    state.baseline = baseline;
    state.cases_spent = out.cases;
    out.last = decide_round(state, settings);
    for (std::int64_t id : out.last.stopped) {
      race[static_cast<std::size_t>(id - 1)].alive = false;
      out.stopped_after_round.emplace(id, round);
    }
    if (out.last.ending != RaceEnding::running) return out;
    have = want;
    want = out.last.next_scenarios;
  }
}

double true_norm(const SyntheticStudy& s, std::size_t d) { return scaled_norm(s.truth[d], s.truth[0]); }

// 30 designs: one best (every objective 0.6 of the baseline's), six close to it (within
// 2-12 % in norm) and the rest clearly worse (1.0-1.6 of the baseline).
SyntheticStudy thirty_designs() {
  SyntheticStudy s;
  s.truth.push_back(std::vector<double>(kObjectives, 1.0));
  s.truth.push_back(std::vector<double>(kObjectives, 0.6));
  for (int i = 1; i <= 6; ++i) s.truth.push_back(std::vector<double>(kObjectives, 0.6 * (1 + 0.02 * i)));
  for (int i = 0; i < 23; ++i) s.truth.push_back(std::vector<double>(kObjectives, 1.0 + 0.6 * i / 22.0));
  return s;
}

TEST(RacePolicy, KeepsTheTrueBestWithTheStatedConfidence) {
  const SyntheticStudy s = thirty_designs();
  RaceSettings settings;
  settings.min_scenarios = 4;
  settings.max_scenarios = 32;
  settings.confidence = 0.95;
  settings.bootstrap_replicates = 200;
  // The race drops the best (design 1) with probability at most 1 - 0.95 per study. Over
  // 300 seeded trials, a Binomial(300, 0.05) count exceeds 25 with probability 0.1 %.
  const int trials = 300;
  int dropped = 0;
  for (int trial = 0; trial < trials; ++trial) {
    settings.seed = static_cast<std::uint64_t>(trial);
    const RaceRun run = run_race(s, settings, 1000 + static_cast<std::uint64_t>(trial));
    dropped += run.stopped_after_round.count(1) ? 1 : 0;
  }
  EXPECT_LE(dropped, 25) << dropped << " of " << trials << " trials dropped the best design";
}

TEST(RacePolicy, DropsClearlyWorseDesignsEarly) {
  const SyntheticStudy s = thirty_designs();
  RaceSettings settings;
  settings.min_scenarios = 4;
  settings.max_scenarios = 32;
  settings.bootstrap_replicates = 200;
  // Designs 8.. are at least 1.0 of the baseline, 67 % worse than the best in norm, with a
  // 20 % spread per run: after 8 scenarios (the second round) they are gone in almost every
  // trial. The seven designs within 12 % of each other cannot be told apart at that spread
  // before the maximum (with the baseline, 8 x 32 = 256 cases, 26 % of the fixed maximum
  // of 31 x 32 = 992); with the first round of the others the race must stay under 40 %.
  int trials = 50, late = 0, worse = 0;
  std::int64_t cases = 0;
  for (int trial = 0; trial < trials; ++trial) {
    settings.seed = static_cast<std::uint64_t>(trial);
    const RaceRun run = run_race(s, settings, 5000 + static_cast<std::uint64_t>(trial));
    cases += run.cases;
    for (std::int64_t id = 8; id <= 30; ++id) {
      ++worse;
      auto it = run.stopped_after_round.find(id);
      if (it == run.stopped_after_round.end() || it->second > 1) ++late;
    }
  }
  EXPECT_LE(late, worse / 20) << late << " of " << worse << " clearly worse designs stayed past round 1";
  EXPECT_LT(cases / trials, 31 * 32 * 4 / 10) << "mean cases per race " << cases / trials;
}

// The case a chaotic study makes: the best design is also the noisiest (a BNES that snaps
// through in some currents and not in others), so after a few scenarios it is often the
// leader, and every difference to it has its spread. 20 designs: the best at 0.55 of the
// baseline with a 50 % spread per run, a steady one at 0.7 with 5 %, and 18 steady ones at
// the baseline's 1.0 with 5 %. A steady design at 1.0 is 0.67 worse in norm than the steady
// one at 0.7 (sqrt(5) * 0.3), with a paired standard error of about 0.025 after 4 scenarios:
// the rival at 0.7 stops it in round 0, whether or not the noisy best leads.
SyntheticStudy a_noisy_best() {
  SyntheticStudy s;
  s.truth.push_back(std::vector<double>(kObjectives, 1.0));
  s.truth.push_back(std::vector<double>(kObjectives, 0.55));
  s.truth.push_back(std::vector<double>(kObjectives, 0.7));
  for (int i = 0; i < 18; ++i) s.truth.push_back(std::vector<double>(kObjectives, 1.0));
  s.spreads.assign(s.truth.size(), 0.05);
  s.spreads[1] = 0.5;
  return s;
}

TEST(RacePolicy, ASteadyRivalStopsDesignsWhenTheNoisyBestLeads) {
  const SyntheticStudy s = a_noisy_best();
  RaceSettings settings;
  settings.bootstrap_replicates = 200;
  // The best is dropped with probability at most 1 - 0.95 per race; over 300 seeded trials
  // a Binomial(300, 0.05) count exceeds 25 with probability 0.1 %.
  const int trials = 300;
  int dropped = 0, late = 0, worse = 0;
  for (int trial = 0; trial < trials; ++trial) {
    settings.seed = static_cast<std::uint64_t>(trial);
    const RaceRun run = run_race(s, settings, 9000 + static_cast<std::uint64_t>(trial));
    dropped += run.stopped_after_round.count(1) ? 1 : 0;
    for (std::int64_t id = 3; id <= 20; ++id) {
      ++worse;
      auto it = run.stopped_after_round.find(id);
      if (it == run.stopped_after_round.end() || it->second > 0) ++late;
    }
  }
  EXPECT_LE(dropped, 25) << dropped << " of " << trials << " trials dropped the best design";
  // The paired bound against the steady rival at 0.7 is about 27 standard errors from zero:
  // every such design should stop in round 0 (allow 1 % for the trials in which the steady
  // rival itself has not been measured well).
  EXPECT_LE(late, worse / 100) << late << " of " << worse << " designs at 1.0 stayed past round 0";
}

// The least favourable case for the error of a race: every design as good as the best, so
// that any stop of design 1 is an error. Design 1 scatters by 50 % per run, the 29 others by
// 5 % to 40 %: every rival is tested against it, and it must not be stopped more often than
// 1 - confidence. (A variance pooled over the pairs, an empirical-Bayes prior as limma's
// moderated t, stopped it in 22 of these 300 trials, 7.3 %; each pair's own variance, 9.)
TEST(RacePolicy, ANoisyDesignAmongEqualsIsKeptWithTheStatedConfidence) {
  SyntheticStudy s;
  s.truth.push_back(std::vector<double>(kObjectives, 1.0));
  for (int i = 0; i < 30; ++i) s.truth.push_back(std::vector<double>(kObjectives, 0.6));
  s.spreads.push_back(0.05);
  s.spreads.push_back(0.5);
  for (int i = 0; i < 29; ++i) s.spreads.push_back(0.05 + 0.35 * i / 28.0);
  RaceSettings settings;
  settings.bootstrap_replicates = 200;
  settings.max_scenarios = 16;
  // Over 300 seeded trials a Binomial(300, 0.05) count exceeds 25 with probability 0.1 %.
  const int trials = 300;
  int dropped = 0;
  for (int trial = 0; trial < trials; ++trial) {
    settings.seed = static_cast<std::uint64_t>(trial);
    const RaceRun run = run_race(s, settings, 13000 + static_cast<std::uint64_t>(trial));
    dropped += run.stopped_after_round.count(1) ? 1 : 0;
  }
  EXPECT_LE(dropped, 25) << dropped << " of " << trials << " trials stopped design 1";
}

TEST(RacePolicy, SelectsTheLeastNormAndSaysHowSure) {
  SyntheticStudy s;
  s.truth = {std::vector<double>(kObjectives, 1.0), std::vector<double>(kObjectives, 0.5),
             std::vector<double>(kObjectives, 1.5)};
  s.spread = 0.05;
  RaceSettings settings;
  settings.seed = 3;
  const RaceRun run = run_race(s, settings, 42);
  ASSERT_TRUE(run.last.selected.has_value());
  EXPECT_EQ(*run.last.selected, 1);
  EXPECT_TRUE(run.last.resolved);
  EXPECT_EQ(run.last.ending, RaceEnding::resolved);
  EXPECT_GE(run.last.p_best, settings.confidence);
  EXPECT_EQ(run.last.continuing, (std::vector<std::int64_t>{1}));
  ASSERT_EQ(run.last.standings.size(), 2u);
  EXPECT_NEAR(run.last.standings[0].norm, true_norm(s, 1), 0.05 * true_norm(s, 1));
}

TEST(RacePolicy, TwoEqualDesignsResolveByTheTolerance) {
  // Two designs equal in truth, with a 0.1 % spread: they can never be told apart, but
  // the interval of their difference soon lies inside 1 % of the norm.
  SyntheticStudy s;
  s.truth = {std::vector<double>(kObjectives, 1.0), std::vector<double>(kObjectives, 0.7),
             std::vector<double>(kObjectives, 0.7)};
  s.spread = 0.001;
  RaceSettings settings;
  settings.tolerance = 0.01;
  const RaceRun run = run_race(s, settings, 7);
  EXPECT_TRUE(run.last.resolved);
  EXPECT_EQ(run.last.ending, RaceEnding::resolved);
  EXPECT_EQ(run.last.continuing.size(), 2u);
  EXPECT_LT(run.last.p_best, settings.confidence);  // resolved by the tolerance, not by p_best
}

TEST(RacePolicy, StopsAtTheMaximumOrTheBudget) {
  SyntheticStudy s;
  s.truth = {std::vector<double>(kObjectives, 1.0), std::vector<double>(kObjectives, 0.7),
             std::vector<double>(kObjectives, 0.7)};
  s.spread = 0.3;
  RaceSettings settings;
  settings.tolerance = 1e-6;
  settings.max_scenarios = 16;
  RaceRun run = run_race(s, settings, 9);
  EXPECT_EQ(run.last.ending, RaceEnding::max_reached);
  EXPECT_EQ(run.cases, 3 * 16);  // two designs and the baseline, 4 + 4 + 8 scenarios each
  settings.budget = 30;          // 12 after round 0, 24 after round 1, 48 would not fit
  run = run_race(s, settings, 9);
  EXPECT_EQ(run.last.ending, RaceEnding::budget_spent);
  EXPECT_EQ(run.cases, 24);
}

TEST(RacePolicy, TheDecisionDoesNotDependOnTheOrderSamplesArrived) {
  const SyntheticStudy s = thirty_designs();
  RaceSettings settings;
  settings.bootstrap_replicates = 300;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal;
  RaceState state;
  state.scenarios = 8;
  for (std::int64_t k = 0; k < 8; ++k) {
    ScenarioSample b;
    b.scenario = k;
    for (double v : s.truth[0]) b.objectives.push_back(v * (1 + 0.2 * normal(rng)));
    state.baseline.push_back(b);
  }
  for (std::size_t d = 1; d < s.truth.size(); ++d) {
    RaceDesign design;
    design.id = static_cast<std::int64_t>(d);
    for (std::int64_t k = 0; k < 8; ++k) {
      ScenarioSample x;
      x.scenario = k;
      for (double v : s.truth[d]) x.objectives.push_back(v * (1 + 0.2 * normal(rng)));
      design.samples.push_back(x);
    }
    state.designs.push_back(design);
  }
  const RaceDecision first = decide_round(state, settings);
  RaceState shuffled = state;
  for (auto& d : shuffled.designs) std::shuffle(d.samples.begin(), d.samples.end(), rng);
  std::shuffle(shuffled.baseline.begin(), shuffled.baseline.end(), rng);
  const RaceDecision second = decide_round(shuffled, settings);
  EXPECT_EQ(first.stopped, second.stopped);
  EXPECT_EQ(first.selected, second.selected);
  EXPECT_EQ(first.p_best, second.p_best);
  ASSERT_EQ(first.standings.size(), second.standings.size());
  for (std::size_t i = 0; i < first.standings.size(); ++i)
    EXPECT_EQ(first.standings[i].norm, second.standings[i].norm) << i;
}

TEST(RacePolicy, AFailedDesignLeavesTheRace) {
  SyntheticStudy s;
  s.truth = {std::vector<double>(kObjectives, 1.0), std::vector<double>(kObjectives, 0.5),
             std::vector<double>(kObjectives, 0.9)};
  RaceState state;
  state.scenarios = 4;
  for (std::int64_t k = 0; k < 4; ++k) {
    state.baseline.push_back({k, 1.0, s.truth[0]});
  }
  for (std::int64_t d : {1, 2}) {
    RaceDesign design;
    design.id = d;
    design.failed = d == 1;
    for (std::int64_t k = 0; k < 4; ++k)
      design.samples.push_back({k, 1.0, s.truth[static_cast<std::size_t>(d)]});
    state.designs.push_back(design);
  }
  const RaceDecision decision = decide_round(state, RaceSettings{});
  EXPECT_EQ(decision.stopped, (std::vector<std::int64_t>{1}));
  EXPECT_EQ(decision.selected, 2);
}

}  // namespace
}  // namespace vivfarm::results
