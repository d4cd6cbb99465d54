// How fast two runs of one deck part, and what that does to the metrics.
//
//   build/bench/chaos_bench [--t-end 10] [--fine-dt 2.5e-5] [--decks DIR]
//
// For the bare cable and the cable with three BNES on sliders (chord EA 1e6, 1e8,
// 1e10; BA = max(EA/1e6, 300)) under P1: the fine RK4 reference (rk4c), the same
// with the current scaled by 1 + eps for eps = 1e-4 (the floor), 1e-8 and
// 1e-12 (near rounding), and auto. For each against the reference it prints when
// the sensors' y and the sliders' offsets first part by 1e-4, 1e-3, 1e-2 and 1e-1 of
// the reference's peak, the exponential growth rate between 1e-4 and 1e-1, and
// the relative difference of the five objectives at t_end. Prints figures;
// asserts nothing.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "bench/bench_decks.hpp"
#include "solver/output/run_outputs.hpp"
#include "solver/run/simulate.hpp"

namespace {

namespace fs = std::filesystem;
using vivfarm::current::CurrentField;
using vivfarm::deck::Deck;

// One run's metric series: sample times, the watched columns (y_z*, s_rel_*), objectives.
struct Series {
  std::vector<double> t;
  std::vector<std::vector<double>> cols;
  std::array<double, 5> J{};  // |E_drag|, |E_VIV|, P2P1..3
  double dt = 0;
  bool ok = false;
};

constexpr std::array<double, 4> kLevels{1e-4, 1e-3, 1e-2, 1e-1};  // of the reference's peak

std::optional<Series> read_series(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  if (!std::getline(in, line)) return std::nullopt;
  std::vector<size_t> watched;
  {
    std::stringstream h(line);
    std::string name;
    for (size_t k = 0; std::getline(h, name, ','); ++k)
      if (name.rfind("y_z", 0) == 0 || name.rfind("s_rel_", 0) == 0) watched.push_back(k);
  }
  Series s;
  s.cols.resize(watched.size());
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream r(line);
    std::string field;
    while (std::getline(r, field, ',')) v.push_back(std::stod(field));
    if (v.empty()) continue;
    s.t.push_back(v[0]);
    for (size_t j = 0; j < watched.size(); ++j) s.cols[j].push_back(v.at(watched[j]));
  }
  return s;
}

Series run(const Deck& deck, const CurrentField& cur, const std::string& scheme, std::optional<double> dt,
           double t_end, const fs::path& dir) {
  fs::remove_all(dir);
  vivfarm::run::RunSettings s;
  s.t_end = t_end;
  s.scheme = scheme;
  s.dt = dt;
  const auto files = vivfarm::output::open_run_outputs(dir, /*metric_series=*/true);
  vivfarm::run::StepObserver* const observers[] = {files.get()};
  const auto r = vivfarm::run::simulate(deck, cur, s, observers);
  Series out;
  if (!r || r->status != vivfarm::run::RunStatus::Ok) {
    std::fprintf(stderr, "run failed: %s\n", r ? r->reason.c_str() : r.error().message.c_str());
    return out;
  }
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.size() > 12 && name.ends_with("_metrics.csv")) {
      if (auto s2 = read_series(e.path())) out = std::move(*s2);
    }
  }
  out.J = {std::abs(r->E_drag), std::abs(r->E_VIV), r->P2P[0], r->P2P[1], r->P2P[2]};
  out.dt = r->dt;
  out.ok = !out.t.empty();
  return out;
}

// The reference's column j at time t: its own sample when the times agree,
// otherwise cubic (Catmull-Rom) between samples.
double at(const Series& ref, size_t j, double t) {
  const auto& T = ref.t;
  const auto& y = ref.cols[j];
  auto i = static_cast<size_t>(std::lower_bound(T.begin(), T.end(), t) - T.begin());
  if (i < T.size() && std::abs(T[i] - t) <= 1e-12 * std::max(1.0, t)) return y[i];
  if (i == 0) return y.front();
  if (i >= T.size()) return y.back();
  const double u = (t - T[i - 1]) / (T[i] - T[i - 1]);
  if (i < 2 || i + 1 >= T.size()) return y[i - 1] + u * (y[i] - y[i - 1]);
  const double p0 = y[i - 2], p1 = y[i - 1], p2 = y[i], p3 = y[i + 1];
  return p1 + 0.5 * u * (p2 - p0 + u * (2 * p0 - 5 * p1 + 4 * p2 - p3 + u * (3 * (p1 - p2) + p3 - p0)));
}

// First times the running maximum of |other - ref| / peak(ref), over the watched
// columns, reaches each of kLevels (negative: never), and that maximum at the end.
struct Parting {
  std::array<double, kLevels.size()> t_at{};
  double final_dev = 0;
};

Parting parting(const Series& ref, const Series& other) {
  std::vector<double> peak(ref.cols.size(), 0.0);
  for (size_t j = 0; j < ref.cols.size(); ++j)
    for (double v : ref.cols[j]) peak[j] = std::max(peak[j], std::abs(v));
  Parting p;
  p.t_at.fill(-1);
  double dev = 0;
  for (size_t i = 0; i < other.t.size(); ++i) {
    const double t = other.t[i];
    if (t > ref.t.back()) break;
    for (size_t j = 0; j < ref.cols.size(); ++j)
      if (peak[j] > 0) dev = std::max(dev, std::abs(other.cols[j][i] - at(ref, j, t)) / peak[j]);
    for (size_t l = 0; l < kLevels.size(); ++l)
      if (p.t_at[l] < 0 && dev >= kLevels[l]) p.t_at[l] = t;
  }
  p.final_dev = dev;
  return p;
}

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

void print_row(const char* deck, const std::string& who, const Series& ref, const Series& s) {
  const Parting p = parting(ref, s);
  std::printf("%-18s %-16s", deck, who.c_str());
  for (double t : p.t_at) t < 0 ? std::printf("     -  ") : std::printf(" %6.2f ", t);
  if (p.t_at.front() >= 0 && p.t_at.back() > p.t_at.front())
    std::printf("  %6.2f  ", std::log(kLevels.back() / kLevels.front()) / (p.t_at.back() - p.t_at.front()));
  else
    std::printf("      -   ");
  std::printf(" %7.1e ", p.final_dev);
  for (size_t k = 0; k < 5; ++k) std::printf(" %6.2f", 100 * rel(s.J[k], ref.J[k]));
  std::printf("\n");
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vivfarm chaos benchmark: how fast nearby runs part"};
  double t_end = 10.0, fine_dt = 2.5e-5;
  std::string dir = std::string(VIVFARM_SOURCE_DIR) + "/examples/decks/p1";
  app.add_option("--t-end", t_end, "simulated time, s")->check(CLI::PositiveNumber);
  app.add_option("--fine-dt", fine_dt, "step of the fine RK4 reference (rk4c), s")
      ->check(CLI::PositiveNumber);
  app.add_option("--decks", dir, "folder with cable_baseline.dat, cable_bnes3.dat and the P1 current");
  CLI11_PARSE(app, argc, argv);

  auto decks = vivfarm::bench::read_example_decks(dir);
  if (!decks) return 2;
  const CurrentField& P1 = decks->current;
  const fs::path work = fs::temp_directory_path() / ("vivfarm-chaos-" + std::to_string(::getpid()));

  std::printf(
      "Against the fine reference (rk4c, dt %.3g s), over %.3g s of P1. Parting: first time the\n"
      "sensors' y and sliders' offsets differ by the given fraction of the reference's peak.\n\n",
      fine_dt, t_end);
  std::printf(
      "%-18s %-16s  t(1e-4) t(1e-3) t(1e-2) t(1e-1)  growth    max dev   "
      "rel. difference at t_end [%%]\n",
      "deck", "run");
  std::printf(
      "%-18s %-16s   [s]     [s]     [s]     [s]     [1/s]              "
      "|E_drag| |E_VIV| P2P1  P2P2  P2P3\n",
      "", "");
  const auto study = [&](const char* label, const Deck& d) {
    const Series ref = run(d, P1, "rk4c", fine_dt, t_end, work / "ref");
    if (!ref.ok) return;
    for (double eps : {1e-4, 1e-8, 1e-12}) {
      const Series s = run(d, P1.scaled(1 + eps), "rk4c", fine_dt, t_end, work / "eps");
      char who[32];
      std::snprintf(who, sizeof who, "current x 1+%.0e", eps);
      if (s.ok) print_row(label, who, ref, s);
    }
    const Series a = run(d, P1, "auto", std::nullopt, t_end, work / "auto");
    char who[32];
    std::snprintf(who, sizeof who, "auto, dt %.3g", a.dt);
    if (a.ok) print_row(label, who, ref, a);
  };
  study("bare cable", decks->base);
  char label[32];
  for (double ea : {1e6, 1e8, 1e10}) {
    std::snprintf(label, sizeof label, "sliders EA %.0e", ea);
    study(label, vivfarm::bench::with_chords(decks->bnes, {}, {ea, ea, ea}));
  }
  fs::remove_all(work);
  return 0;
}
