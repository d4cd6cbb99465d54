// Pareto archive throughput: updates per second for 1e5 random results in five
// objectives, under three distributions, with the front size each one leaves.
// Prints figures; asserts nothing.
//   build/bench/pareto_bench [--results N] [--seed S]
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <random>
#include <vector>

#include "results/objectives.hpp"
#include "results/pareto_archive.hpp"
#include "results/study_front.hpp"

namespace {

// J of a study with the paper's three sensors: |E_drag|, |E_VIV|, P2P1..P2P3.
constexpr std::size_t kObjectiveCount = 5;
using Points = std::vector<std::array<double, kObjectiveCount>>;

// uniform: independent U(0,1). correlated: a shared "badness" plus small
// noise, so good designs are good everywhere (small front). anti-correlated:
// near the simplex sum = 1, so improving one objective costs another (large front).
Points make_points(const char* shape, std::size_t n, std::uint32_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Points points(n);
  const std::string s = shape;
  for (auto& p : points) {
    if (s == "uniform") {
      for (auto& x : p) x = u(rng);
    } else if (s == "correlated") {
      const double common = u(rng);
      for (auto& x : p) x = common + 0.1 * u(rng);
    } else {
      double sum = 0.0;
      for (auto& x : p) sum += (x = u(rng));
      for (auto& x : p) x = x / sum + 0.05 * u(rng);
    }
  }
  return points;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Process CPU seconds: on a shared machine wall time also counts other work.
double cpu_seconds_since(std::clock_t c0) { return static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC; }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Pareto archive updates per second (5 objectives)"};
  std::size_t n = 100000;
  std::uint32_t seed = 1;
  app.add_option("--results", n, "results offered per distribution");
  app.add_option("--seed", seed, "random seed");
  CLI11_PARSE(app, argc, argv);

  std::printf("%-16s %10s %10s %10s %14s %10s %10s\n", "distribution", "results", "wall_s", "cpu_s",
              "updates/cpu_s", "front", "evictions");
  for (const char* shape : {"uniform", "correlated", "anti-correlated"}) {
    const Points points = make_points(shape, n, seed);
    vivfarm::results::ParetoArchive archive(kObjectiveCount);
    std::size_t evictions = 0;
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    for (std::size_t i = 0; i < points.size(); ++i) {
      evictions += archive.insert(static_cast<std::int64_t>(i), points[i]).evicted.size();
    }
    const double s = seconds_since(t0);
    const double cpu = cpu_seconds_since(c0);
    std::printf("%-16s %10zu %10.3f %10.3f %14.0f %10zu %10zu\n", shape, n, s, cpu,
                static_cast<double>(n) / cpu, archive.size(), evictions);
  }

  // What the coordinator does per result: archive update plus re-selection
  // of the design nearest the baseline-scaled origin whenever the front changes.
  const Points points = make_points("uniform", n, seed + 1);
  vivfarm::results::StudyFront front(kObjectiveCount);
  vivfarm::storage::CaseResult baseline;
  baseline.metrics = {0.5, 0.5, {0.5, 0.5, 0.5}};
  vivfarm::results::offer_result(front, baseline, true);
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  for (std::size_t i = 0; i < points.size(); ++i) {
    vivfarm::storage::CaseResult r;
    r.case_id = static_cast<std::int64_t>(i + 1);
    r.metrics = {points[i][1], points[i][0], {points[i][2], points[i][3], points[i][4]}};
    vivfarm::results::offer_result(front, r, false);
  }
  const double s = seconds_since(t0);
  const double cpu = cpu_seconds_since(c0);
  std::printf("%-16s %10zu %10.3f %10.3f %14.0f %10zu  (StudyFront: archive + selection)\n", "uniform", n, s,
              cpu, static_cast<double>(n) / cpu, front.archive.size());
  return 0;
}
