#include "results/scenario_aggregate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

namespace vivfarm::results {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double weighted_mean(const std::vector<double>& x, const std::vector<double>& w) {
  double sw = 0, swx = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sw += w[i];
    swx += w[i] * x[i];
  }
  return sw > 0 ? swx / sw : kNaN;
}

// The mean of the largest values holding `tail` of the total weight (the last one in part).
double upper_tail_mean(const std::vector<double>& x, const std::vector<double>& w, double tail) {
  std::vector<std::size_t> order(x.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  // Largest first; equal values by index, so that the result does not depend on the sort.
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return x[a] > x[b] || (x[a] == x[b] && a < b); });
  const double total = std::accumulate(w.begin(), w.end(), 0.0);
  const double want = tail * total;
  double taken = 0, sum = 0;
  for (std::size_t i : order) {
    const double part = std::min(w[i], want - taken);
    if (part <= 0) break;
    taken += part;
    sum += part * x[i];
  }
  return taken > 0 ? sum / taken : kNaN;
}

std::vector<double> column(const std::vector<ScenarioSample>& samples, std::size_t j) {
  std::vector<double> out;
  out.reserve(samples.size());
  for (const auto& s : samples) out.push_back(s.objectives[j]);
  return out;
}

std::vector<double> weights_of(const std::vector<ScenarioSample>& samples) {
  std::vector<double> out;
  out.reserve(samples.size());
  for (const auto& s : samples) out.push_back(s.weight);
  return out;
}

}  // namespace

const char* to_string(AggregateKind kind) {
  switch (kind) {
    case AggregateKind::mean:
      return "mean";
    case AggregateKind::worst:
      return "worst";
    case AggregateKind::cvar:
      return "cvar";
  }
  return "unknown";
}

Expected<AggregateKind> aggregate_kind_from(const std::string& name) {
  for (AggregateKind k : {AggregateKind::mean, AggregateKind::worst, AggregateKind::cvar})
    if (name == to_string(k)) return k;
  return Error{"unknown aggregate '" + name + "' (mean, worst or cvar)"};
}

double aggregate_one(const std::vector<double>& values, const std::vector<double>& weights,
                     const AggregateRule& rule) {
  if (values.empty()) return kNaN;
  switch (rule.kind) {
    case AggregateKind::mean:
      return weighted_mean(values, weights);
    case AggregateKind::worst:
      return *std::max_element(values.begin(), values.end());
    case AggregateKind::cvar:
      return upper_tail_mean(values, weights, 1.0 - rule.cvar_level);
  }
  return kNaN;
}

std::vector<double> aggregate(const std::vector<ScenarioSample>& samples, const AggregateRule& rule) {
  if (samples.empty()) return {};
  const std::vector<double> w = weights_of(samples);
  std::vector<double> out;
  for (std::size_t j = 0; j < samples.front().objectives.size(); ++j)
    out.push_back(aggregate_one(column(samples, j), w, rule));
  return out;
}

AggregateSummary summarize(const std::vector<ScenarioSample>& samples, const AggregateRule& rule,
                           std::int64_t scenarios_per_block) {
  AggregateSummary s;
  s.count = samples.size();
  if (samples.empty()) return s;
  const std::size_t m = samples.front().objectives.size();
  s.value = aggregate(samples, rule);
  const std::vector<double> w = weights_of(samples);
  double v1 = 0, v2 = 0;
  for (double x : w) {
    v1 += x;
    v2 += x * x;
  }
  // Reliability weights: the n - 1 of the unweighted sample variance when all weights are equal.
  const double denominator = v1 - v2 / v1;
  for (std::size_t j = 0; j < m; ++j) {
    const std::vector<double> x = column(samples, j);
    const double mu = weighted_mean(x, w);
    double ss = 0;
    for (std::size_t i = 0; i < x.size(); ++i) ss += w[i] * (x[i] - mu) * (x[i] - mu);
    s.sd.push_back(denominator > 0 ? std::sqrt(ss / denominator) : kNaN);
  }
  // Delete-one-block jackknife.
  std::map<std::int64_t, std::vector<std::size_t>> blocks;
  const std::int64_t per_block = std::max<std::int64_t>(1, scenarios_per_block);
  for (std::size_t i = 0; i < samples.size(); ++i) blocks[samples[i].scenario / per_block].push_back(i);
  const std::size_t g = blocks.size();
  s.se.assign(m, kNaN);
  if (g < 2) return s;
  std::vector<std::vector<double>> leave_out;  // [block][objective]
  for (const auto& [block, members] : blocks) {
    std::vector<ScenarioSample> rest;
    rest.reserve(samples.size() - members.size());
    std::size_t next = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      if (next < members.size() && members[next] == i) {
        ++next;
        continue;
      }
      rest.push_back(samples[i]);
    }
    leave_out.push_back(aggregate(rest, rule));
  }
  for (std::size_t j = 0; j < m; ++j) {
    double mean = 0;
    for (const auto& t : leave_out) mean += t[j];
    mean /= static_cast<double>(g);
    double ss = 0;
    for (const auto& t : leave_out) ss += (t[j] - mean) * (t[j] - mean);
    s.se[j] = std::sqrt(static_cast<double>(g - 1) / static_cast<double>(g) * ss);
  }
  return s;
}

}  // namespace vivfarm::results
