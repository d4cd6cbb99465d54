#include "results/race_policy.hpp"

#include <boost/math/distributions/students_t.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "results/pareto_archive.hpp"
#include "study/unit_random.hpp"

namespace vivfarm::results {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A design's (or the baseline's) samples grouped by block, blocks 0..g-1 in order, with
// each block's weighted sums: for the mean, an aggregate over any multiset of blocks is
// then a sum of block sums (the bootstrap's many resamples need nothing else).
struct Blocks {
  std::vector<std::vector<ScenarioSample>> samples;  // [block] -> its scenarios
  std::vector<std::vector<double>> weighted_sum;     // [block][objective]: sum of w * J
  std::vector<double> weight;                        // [block]: sum of w
};

Blocks by_block(const std::vector<ScenarioSample>& samples, std::int64_t per_block, std::size_t g) {
  Blocks blocks;
  blocks.samples.resize(g);
  blocks.weighted_sum.resize(g);
  blocks.weight.assign(g, 0.0);
  for (const auto& s : samples) {
    const auto b = static_cast<std::size_t>(s.scenario / per_block);
    if (b >= g) continue;
    blocks.samples[b].push_back(s);
    auto& sum = blocks.weighted_sum[b];
    sum.resize(s.objectives.size(), 0.0);
    for (std::size_t j = 0; j < s.objectives.size(); ++j) sum[j] += s.weight * s.objectives[j];
    blocks.weight[b] += s.weight;
  }
  return blocks;
}

std::vector<ScenarioSample> gather(const Blocks& blocks, const std::vector<std::size_t>& picks) {
  std::vector<ScenarioSample> out;
  for (std::size_t b : picks) out.insert(out.end(), blocks.samples[b].begin(), blocks.samples[b].end());
  return out;
}

std::vector<double> aggregate_over(const Blocks& x, const std::vector<std::size_t>& picks,
                                   const AggregateRule& rule) {
  if (rule.kind != AggregateKind::mean) return aggregate(gather(x, picks), rule);
  std::vector<double> sum;
  double weight = 0;
  for (std::size_t b : picks) {
    const auto& s = x.weighted_sum[b];
    if (sum.empty()) sum.assign(s.size(), 0.0);
    for (std::size_t j = 0; j < s.size() && j < sum.size(); ++j) sum[j] += s[j];
    weight += x.weight[b];
  }
  if (!(weight > 0)) return {};
  for (double& v : sum) v /= weight;
  return sum;
}

double norm_over(const Blocks& design, const Blocks& baseline, const std::vector<std::size_t>& picks,
                 const AggregateRule& rule) {
  const std::vector<double> a = aggregate_over(design, picks, rule);
  const std::vector<double> r = aggregate_over(baseline, picks, rule);
  if (a.empty() || a.size() != r.size()) return kNaN;
  return scaled_norm(a, r);
}

std::vector<std::size_t> all_but(std::size_t g, std::size_t left_out) {
  std::vector<std::size_t> picks;
  for (std::size_t b = 0; b < g; ++b)
    if (b != left_out) picks.push_back(b);
  return picks;
}

std::vector<std::size_t> all_of(std::size_t g) { return all_but(g, g); }

// Jackknife standard error of a statistic from its leave-one-block-out values.
double jackknife_se(const std::vector<double>& leave_out) {
  const std::size_t g = leave_out.size();
  if (g < 2) return kNaN;
  double mean = 0;
  for (double v : leave_out) mean += v;
  mean /= static_cast<double>(g);
  double ss = 0;
  for (double v : leave_out) ss += (v - mean) * (v - mean);
  return std::sqrt(static_cast<double>(g - 1) / static_cast<double>(g) * ss);
}

// One-sided Student-t critical value at error `alpha` with `dof` degrees of freedom.
double t_critical(double alpha, std::size_t dof) {
  if (dof < 1 || !(alpha > 0) || alpha >= 1) return std::numeric_limits<double>::infinity();
  const boost::math::students_t dist(static_cast<double>(dof));
  return boost::math::quantile(boost::math::complement(dist, alpha));
}

struct Candidate {
  std::int64_t id = 0;
  Blocks blocks;
  double norm = 0;
  std::vector<double> leave_out;  // norm without block b
};

// The jackknife standard error of norm(a) - norm(b), paired over the scenario blocks.
double paired_se(const Candidate& a, const Candidate& b) {
  std::vector<double> leave(a.leave_out.size());
  for (std::size_t k = 0; k < leave.size(); ++k) leave[k] = a.leave_out[k] - b.leave_out[k];
  return jackknife_se(leave);
}

// c dominates d confidently: every normalised objective of d is worse than c's, each by a
// paired jackknife bound at error `alpha`.
bool confidently_dominated(const Candidate& d, const Candidate& c, const Blocks& baseline, std::size_t g,
                           const AggregateRule& rule, double t) {
  const auto ratios = [&](const Blocks& x, const std::vector<std::size_t>& picks) {
    const std::vector<double> a = aggregate_over(x, picks, rule);
    const std::vector<double> r = aggregate_over(baseline, picks, rule);
    std::vector<double> out(a.size());
    for (std::size_t j = 0; j < a.size(); ++j) {
      const double ref = std::isfinite(r[j]) && r[j] != 0 ? std::abs(r[j]) : 1.0;
      out[j] = a[j] / ref;
    }
    return out;
  };
  const std::vector<double> rd = ratios(d.blocks, all_of(g)), rc = ratios(c.blocks, all_of(g));
  std::vector<std::vector<double>> leave(rd.size());
  for (std::size_t b = 0; b < g; ++b) {
    const auto picks = all_but(g, b);
    const std::vector<double> xd = ratios(d.blocks, picks), xc = ratios(c.blocks, picks);
    for (std::size_t j = 0; j < rd.size(); ++j) leave[j].push_back(xd[j] - xc[j]);
  }
  for (std::size_t j = 0; j < rd.size(); ++j) {
    const double se = jackknife_se(leave[j]);
    if (!std::isfinite(se) || !(rd[j] - rc[j] - t * se > 0)) return false;
  }
  return true;
}

}  // namespace

double student_t_quantile(double p, std::size_t dof) {
  if (dof < 1 || !(p > 0 && p < 1)) return kNaN;
  const boost::math::students_t dist(static_cast<double>(dof));
  return boost::math::quantile(dist, p);
}

const char* to_string(RaceEnding ending) {
  switch (ending) {
    case RaceEnding::running:
      return "running";
    case RaceEnding::resolved:
      return "resolved";
    case RaceEnding::max_reached:
      return "max_reached";
    case RaceEnding::budget_spent:
      return "budget_spent";
    case RaceEnding::no_candidate:
      return "no_candidate";
  }
  return "unknown";
}

std::int64_t next_scenario_count(std::int64_t now, const RaceSettings& s) {
  const std::int64_t block = std::max<std::int64_t>(1, s.scenarios_per_block);
  const std::int64_t doubled = (std::max(2 * now, now + block) + block - 1) / block * block;
  const std::int64_t cap = std::max(s.max_scenarios / block * block, now);
  return std::min(doubled, cap);
}

double scaled_aggregate_norm(const std::vector<ScenarioSample>& design,
                             const std::vector<ScenarioSample>& baseline, const AggregateRule& rule) {
  std::map<std::int64_t, const ScenarioSample*> base;
  for (const auto& s : baseline) base[s.scenario] = &s;
  std::vector<ScenarioSample> reference;
  for (const auto& s : design) {
    auto it = base.find(s.scenario);
    if (it == base.end()) return kNaN;
    reference.push_back(*it->second);
  }
  const std::vector<double> a = aggregate(design, rule), r = aggregate(reference, rule);
  if (a.empty() || a.size() != r.size()) return kNaN;
  return scaled_norm(a, r);
}

NormEstimate scaled_aggregate_norm_se(const std::vector<ScenarioSample>& design,
                                      const std::vector<ScenarioSample>& baseline, const AggregateRule& rule,
                                      std::int64_t scenarios_per_block) {
  NormEstimate out;
  out.norm = scaled_aggregate_norm(design, baseline, rule);
  out.se = kNaN;
  if (!std::isfinite(out.norm)) return out;
  const std::int64_t per_block = std::max<std::int64_t>(1, scenarios_per_block);
  std::int64_t last = 0;
  for (const auto& s : design) last = std::max(last, s.scenario);
  const auto g = static_cast<std::size_t>(last / per_block + 1);
  const Blocks d = by_block(design, per_block, g);
  // The baseline over the design's own scenarios only.
  std::map<std::int64_t, const ScenarioSample*> base;
  for (const auto& s : baseline) base[s.scenario] = &s;
  std::vector<ScenarioSample> same;
  for (const auto& s : design) same.push_back(*base.at(s.scenario));
  const Blocks b = by_block(same, per_block, g);
  std::vector<double> leave_out;
  for (std::size_t k = 0; k < g; ++k) {
    if (d.samples[k].empty()) continue;
    std::vector<std::size_t> picks;
    for (std::size_t j = 0; j < g; ++j)
      if (j != k && !d.samples[j].empty()) picks.push_back(j);
    if (picks.empty()) return out;
    leave_out.push_back(norm_over(d, b, picks, rule));
  }
  out.se = jackknife_se(leave_out);
  return out;
}

RaceDecision decide_round(const RaceState& state, const RaceSettings& settings) {
  RaceDecision out;
  const std::int64_t per_block = std::max<std::int64_t>(1, settings.scenarios_per_block);
  const auto g = static_cast<std::size_t>(state.scenarios / per_block);
  const double alpha_total = 1.0 - settings.confidence;
  // Spent over rounds: half in round 0, a quarter in round 1, ...
  const double alpha_round = alpha_total / std::ldexp(1.0, state.round + 1);
  const Blocks baseline = by_block(state.baseline, per_block, g);

  std::vector<Candidate> alive;
  for (const RaceDesign& d : state.designs) {
    if (!d.alive || d.failed) continue;
    Candidate c;
    c.id = d.id;
    c.blocks = by_block(d.samples, per_block, g);
    c.norm = norm_over(c.blocks, baseline, all_of(g), settings.rule);
    for (std::size_t b = 0; b < g; ++b)
      c.leave_out.push_back(norm_over(c.blocks, baseline, all_but(g, b), settings.rule));
    if (!std::isfinite(c.norm)) {
      out.stopped.push_back(c.id);  // nothing to compare: out of the race
      continue;
    }
    alive.push_back(std::move(c));
  }
  for (const RaceDesign& d : state.designs)
    if (d.alive && d.failed) out.stopped.push_back(d.id);
  std::sort(out.stopped.begin(), out.stopped.end());

  const std::size_t k = alive.size();
  out.level = alpha_round / static_cast<double>(std::max<std::size_t>(1, k - (k > 0 ? 1 : 0)));
  const double t = t_critical(out.level, g > 0 ? g - 1 : 0);

  if (k == 0) {
    out.ending = RaceEnding::no_candidate;
    out.next_scenarios = state.scenarios;
    return out;
  }
  // The leader: least norm, ties to the lowest id.
  std::size_t lead = 0;
  for (std::size_t i = 1; i < k; ++i)
    if (alive[i].norm < alive[lead].norm) lead = i;

  // Paired differences to the leader, with their jackknife standard errors.
  std::vector<double> diff(k), diff_se(k);
  for (std::size_t i = 0; i < k; ++i) {
    diff[i] = alive[i].norm - alive[lead].norm;
    diff_se[i] = i == lead ? 0.0 : paired_se(alive[i], alive[lead]);
  }

  // Designs that may still be on the front (keep_front): the leaders of the point front.
  std::vector<std::size_t> front;
  if (settings.keep_front) {
    ParetoArchive archive(state.baseline.empty() ? 0 : state.baseline.front().objectives.size());
    for (std::size_t i = 0; i < k; ++i)
      archive.insert(static_cast<std::int64_t>(i), aggregate_over(alive[i].blocks, all_of(g), settings.rule));
    for (std::int64_t i : archive.case_ids()) front.push_back(static_cast<std::size_t>(i));
  }

  // The rivals a design is compared with: the designs of least norm (ties to the lowest id),
  // at most kRivals of them. Any one of them confidently better stops it.
  std::vector<std::size_t> rivals(k);
  for (std::size_t i = 0; i < k; ++i) rivals[i] = i;
  const std::size_t n_rivals = std::min(k, kRivals);
  std::partial_sort(rivals.begin(), rivals.begin() + static_cast<std::ptrdiff_t>(n_rivals), rivals.end(),
                    [&](std::size_t a, std::size_t b) {
                      return alive[a].norm < alive[b].norm ||
                             (alive[a].norm == alive[b].norm && alive[a].id < alive[b].id);
                    });
  rivals.resize(n_rivals);
  const auto confidently_worse = [&](std::size_t i, std::size_t j) {
    const double d = alive[i].norm - alive[j].norm;
    if (i == j || !(d > 0)) return false;
    const double se = paired_se(alive[i], alive[j]);
    return std::isfinite(se) && d - t * se > 0;
  };

  std::vector<bool> stays(k, true);
  for (std::size_t i = 0; i < k; ++i) {
    if (i == lead) continue;
    const bool worse =
        std::any_of(rivals.begin(), rivals.end(), [&](std::size_t j) { return confidently_worse(i, j); });
    if (!worse) continue;  // no rival is confidently better
    if (settings.keep_front) {
      bool out_of_front = false;
      for (std::size_t c : front)
        out_of_front = out_of_front ||
                       (c != i && confidently_dominated(alive[i], alive[c], baseline, g, settings.rule, t));
      if (!out_of_front) continue;
    }
    stays[i] = false;
    out.stopped.push_back(alive[i].id);
  }
  std::sort(out.stopped.begin(), out.stopped.end());

  std::vector<std::size_t> remain;
  for (std::size_t i = 0; i < k; ++i)
    if (stays[i]) remain.push_back(i);
  for (std::size_t i : remain) out.continuing.push_back(alive[i].id);
  out.selected = alive[lead].id;

  // How sure: the share of paired bootstrap resamples of the blocks in which the selected
  // design has the least norm of those in the race.
  if (remain.size() == 1) {
    out.p_best = 1.0;
  } else if (g >= 1) {
    study::UnitRandom random(settings.seed ^
                             (0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(state.round + 1)));
    int wins = 0;
    std::vector<std::size_t> picks(g);
    for (int r = 0; r < settings.bootstrap_replicates; ++r) {
      for (auto& p : picks) p = static_cast<std::size_t>(random.below(g));
      std::size_t best = remain.front();
      double best_norm = std::numeric_limits<double>::infinity();
      for (std::size_t i : remain) {
        const double n = norm_over(alive[i].blocks, baseline, picks, settings.rule);
        if (n < best_norm) {
          best_norm = n;
          best = i;
        }
      }
      wins += best == lead ? 1 : 0;
    }
    out.p_best = static_cast<double>(wins) / std::max(1, settings.bootstrap_replicates);
  }

  // Two-sided simultaneous intervals of every difference to the selected design.
  const double t2 =
      t_critical(alpha_total / (2.0 * static_cast<double>(std::max<std::size_t>(1, remain.size() - 1))),
                 g > 0 ? g - 1 : 0);
  bool within_tolerance = true;
  for (std::size_t i = 0; i < k; ++i) {
    DesignStanding s;
    s.id = alive[i].id;
    s.norm = alive[i].norm;
    s.norm_se = jackknife_se(alive[i].leave_out);
    s.diff = diff[i];
    s.diff_low = diff[i] - t2 * diff_se[i];
    s.diff_high = diff[i] + t2 * diff_se[i];
    s.scenarios = state.scenarios;
    s.alive = stays[i];
    out.standings.push_back(s);
    if (!stays[i] || i == lead) continue;
    const double band = settings.tolerance * alive[lead].norm;
    if (!(s.diff_low >= -band && s.diff_high <= band)) within_tolerance = false;
    if (s.diff_low <= 0) out.indistinguishable.push_back(s.id);
  }
  // A resample of a few blocks cannot show a spread the blocks did not show: with fewer than
  // kBlocksForProbability blocks the bootstrap's probability is reported, not trusted.
  const bool enough_blocks = g >= kBlocksForProbability || remain.size() == 1;
  out.resolved = (enough_blocks && out.p_best >= settings.confidence) || within_tolerance;

  out.next_scenarios = state.scenarios;
  if (out.resolved) {
    out.ending = RaceEnding::resolved;
    return out;
  }
  const std::int64_t next = next_scenario_count(state.scenarios, settings);
  if (next <= state.scenarios) {
    out.ending = RaceEnding::max_reached;
    return out;
  }
  const std::int64_t cost = static_cast<std::int64_t>(remain.size() + 1) * (next - state.scenarios);
  if (settings.budget > 0 && state.cases_spent + cost > settings.budget) {
    out.ending = RaceEnding::budget_spent;
    return out;
  }
  out.next_scenarios = next;
  return out;
}

}  // namespace vivfarm::results
