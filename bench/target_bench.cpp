// The two speed targets, timed the way this machine allows: `--scheme auto`
// on the bare cable and on the cable with three BNES on sliders at chord EA 1e10
// (BA 1e4), 10 s of P1 each, the two runs alternated so that both see the same
// phases of a shared machine. Prints every run's wall and thread CPU time and their
// min / median / max against the targets (0.5 s and 2 s). Asserts nothing.
//
// Around each run it times a probe: fixed multiply-add chains, the same
// instructions every time, so its time follows the machine's speed and nothing
// else. Each run is also shown scaled by the fastest probe over its own (about
// what it would take in the machine's fastest phase during this benchmark).
//
//   build/bench/target_bench [--repeats 10] [--decks DIR]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "bench/bench_decks.hpp"
#include "bench/bench_stats.hpp"
#include "solver/run/simulate.hpp"

namespace {

using vivfarm::bench::quantile;
using vivfarm::current::CurrentField;
using vivfarm::deck::Deck;

struct Timing {
  double wall = 0, cpu = 0;
};

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

Timing time_auto(const Deck& deck, const CurrentField& cur) {
  vivfarm::run::RunSettings s;
  s.t_end = 10.0;
  s.scheme = "auto";
  const double c0 = thread_cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = vivfarm::run::simulate(deck, cur, s);
  Timing t{std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
           thread_cpu_seconds() - c0};
  if (!r || r->status != vivfarm::run::RunStatus::Ok) {
    std::fprintf(stderr, "error: the run did not finish ok\n");
    std::exit(1);
  }
  return t;
}

// About 0.1 s of a fixed workload: 16 independent multiply-add chains, so that
// (like the solver, and unlike one dependent chain) it runs at several
// instructions per cycle and slows down when the core's other thread is busy.
double probe_seconds() {
  double x[16], y[16];
  for (int k = 0; k < 16; ++k) {
    x[k] = 0.5 + 0.01 * k;
    y[k] = 0;
  }
  const double c0 = thread_cpu_seconds();
  for (int i = 0; i < 25'000'000; ++i)
    for (int k = 0; k < 16; ++k) {
      x[k] = x[k] * 0.9999999 + 1e-7;
      y[k] += x[k] * x[k];
    }
  const double t = thread_cpu_seconds() - c0;
  double sum = 0;
  for (int k = 0; k < 16; ++k) sum += y[k];
  if (!(sum > 0)) std::exit(3);  // uses the result, so the loop stays
  return t;
}

void summary(const char* label, const std::vector<Timing>& runs, const std::vector<double>& probes,
             double fastest, double target) {
  std::vector<double> wall, cpu, scaled;
  for (size_t i = 0; i < runs.size(); ++i) {
    wall.push_back(runs[i].wall);
    cpu.push_back(runs[i].cpu);
    scaled.push_back(runs[i].wall * fastest / probes[i]);
  }
  int under = 0, under_scaled = 0;
  for (double w : wall) under += w <= target;
  for (double w : scaled) under_scaled += w <= target;
  std::printf(
      "%-22s wall min %.3f  median %.3f  max %.3f s | cpu min %.3f  median %.3f s | target %.1f s: %d of %zu "
      "runs\n",
      label, quantile(wall, 0), quantile(wall, 0.5), quantile(wall, 1), quantile(cpu, 0), quantile(cpu, 0.5),
      target, under, wall.size());
  std::printf("%-22s at the fastest probe: min %.3f  median %.3f  max %.3f s | target: %d of %zu runs\n", "",
              quantile(scaled, 0), quantile(scaled, 0.5), quantile(scaled, 1), under_scaled, scaled.size());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vivfarm speed targets: auto on the bare cable and on the EA 1e10 slider deck, alternated"};
  int repeats = 10;
  std::string dir = std::string(VIVFARM_SOURCE_DIR) + "/examples/decks/p1";
  app.add_option("--repeats", repeats, "runs of each deck")->check(CLI::PositiveNumber);
  app.add_option("--decks", dir, "folder with cable_baseline.dat, cable_bnes3.dat and the P1 current");
  CLI11_PARSE(app, argc, argv);

  const auto decks = vivfarm::bench::read_example_decks(dir);
  if (!decks) return 2;
  const Deck ea1e10 = vivfarm::bench::with_chords(decks->bnes, {}, {1e10, 1e10, 1e10});
  std::vector<Timing> bare, sliders;
  std::vector<double> bare_probe, sliders_probe;
  std::printf("run  bare cable wall / cpu [s] (probe)   sliders EA 1e10 wall / cpu [s] (probe)\n");
  for (int i = 0; i < repeats; ++i) {
    // Each run's probe: the mean of one just before it and one just after.
    const double p0 = probe_seconds();
    bare.push_back(time_auto(decks->base, decks->current));
    const double p1 = probe_seconds();
    sliders.push_back(time_auto(ea1e10, decks->current));
    const double p2 = probe_seconds();
    bare_probe.push_back(0.5 * (p0 + p1));
    sliders_probe.push_back(0.5 * (p1 + p2));
    std::printf("%3d  %.3f / %.3f (%.3f)                %.3f / %.3f (%.3f)\n", i + 1, bare.back().wall,
                bare.back().cpu, bare_probe.back(), sliders.back().wall, sliders.back().cpu,
                sliders_probe.back());
    std::fflush(stdout);
  }
  std::vector<double> probes = bare_probe;
  probes.insert(probes.end(), sliders_probe.begin(), sliders_probe.end());
  const double fastest = quantile(probes, 0);
  std::printf(
      "probe (fixed arithmetic) min %.3f  median %.3f  max %.3f s: the machine's speed varied by %.2f "
      "times\n",
      fastest, quantile(probes, 0.5), quantile(probes, 1), quantile(probes, 1) / fastest);
  summary("bare cable P1", bare, bare_probe, fastest, 0.5);
  summary("sliders EA 1e10 P1", sliders, sliders_probe, fastest, 2.0);
  return 0;
}
