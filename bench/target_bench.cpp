// The two speed targets, timed the way this machine allows: `--scheme auto`
// on the bare cable and on the cable with three BNES on sliders at chord EA 1e10
// (BA 1e4), 10 s of P1 each, the two runs alternated so that both see the same
// phases of a shared machine. Prints every run's wall and thread CPU time and their
// min / median / max against the targets (0.5 s and 2 s). Asserts nothing.
//
//   build/bench/target_bench [--repeats 10] [--decks DIR]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "bench_decks.hpp"
#include "run/simulate.hpp"

namespace {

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
  vivfarm::solver::RunSettings s;
  s.t_end = 10.0;
  s.scheme = "auto";
  const double c0 = thread_cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = vivfarm::solver::simulate(deck, cur, s);
  Timing t{std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), thread_cpu_seconds() - c0};
  if (!r || r->status != vivfarm::solver::RunStatus::Ok) {
    std::fprintf(stderr, "error: the run did not finish ok\n");
    std::exit(1);
  }
  return t;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<size_t>(pos);
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

void summary(const char* label, const std::vector<Timing>& runs, double target) {
  std::vector<double> wall, cpu;
  for (const auto& t : runs) {
    wall.push_back(t.wall);
    cpu.push_back(t.cpu);
  }
  int under = 0;
  for (double w : wall) under += w <= target;
  std::printf("%-22s wall min %.3f  median %.3f  max %.3f s | cpu min %.3f  median %.3f s | target %.1f s: %d of %zu runs\n",
              label, quantile(wall, 0), quantile(wall, 0.5), quantile(wall, 1), quantile(cpu, 0), quantile(cpu, 0.5),
              target, under, wall.size());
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
  std::printf("run  bare cable wall / cpu [s]   sliders EA 1e10 wall / cpu [s]\n");
  for (int i = 0; i < repeats; ++i) {
    bare.push_back(time_auto(decks->base, decks->current));
    sliders.push_back(time_auto(ea1e10, decks->current));
    std::printf("%3d  %.3f / %.3f                %.3f / %.3f\n", i + 1, bare.back().wall, bare.back().cpu,
                sliders.back().wall, sliders.back().cpu);
    std::fflush(stdout);
  }
  summary("bare cable P1", bare, 0.5);
  summary("sliders EA 1e10 P1", sliders, 2.0);
  return 0;
}
