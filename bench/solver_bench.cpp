// Solver benchmark: wall time, steps and accuracy of `--scheme auto` against a
// fine-step RK4 reference of the same model (issue: performance and accuracy).
//
//   build/bench/solver_bench [--designs 20] [--quick] [--candidate SCHEME[:DT]]... [--per-design]
//                            [--ranking-only] [--floor-eps 1e-4] [--extra-floors 1e-6,1e-8,...] [--jobs 1]
//                            [--only 4,18,...]
//
// Cases: the bare cable under P1, and the cable with three BNES on sliders
// under P1 with chord EA 1e6, 1e8, 1e10 (BA = max(EA/1e6, 300)); then N designs
// drawn from the paper's design space (masses 3-5 kg, log10 EA in [6, 10]),
// ranked by auto and by the fine reference; and the cable with three BNES on
// chords without sliders (MoorDyn's model) at EA 1e8 and 1e10. Prints
// figures; asserts nothing.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <numeric>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "bench/bench_decks.hpp"
#include "bench/bench_stats.hpp"
#include "solver/run/simulate.hpp"

namespace {

using vivfarm::bench::median;
using vivfarm::bench::with_chords;
using vivfarm::current::CurrentField;
using vivfarm::deck::Deck;
using vivfarm::run::RunSettings;

struct Metrics {
  std::vector<double> J;  // |E_drag|, |E_VIV|, P2P1..3
  double wall = 0;
  long long steps = 0;
  double dt = 0;
  bool ok = false;
};

const char* kNames[5] = {"|E_drag|", "|E_VIV|", "P2P1", "P2P2", "P2P3"};

Metrics run(const Deck& deck, const CurrentField& cur, const std::string& scheme, std::optional<double> dt) {
  RunSettings s;
  s.t_end = 10.0;
  s.scheme = scheme;
  s.dt = dt;
  const auto t0 = std::chrono::steady_clock::now();
  auto r = vivfarm::run::simulate(deck, cur, s);
  Metrics m;
  m.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!r) {
    std::fprintf(stderr, "error: %s\n", r.error().message.c_str());
    return m;
  }
  m.ok = r->status == vivfarm::run::RunStatus::Ok;
  m.J = {std::abs(r->E_drag), std::abs(r->E_VIV), r->P2P[0], r->P2P[1], r->P2P[2]};
  m.steps = r->steps;
  m.dt = r->dt;
  return m;
}

// A scheme under test: a scheme name and, optionally, its step ("lsrk54-split:4.25e-4").
struct Candidate {
  std::string scheme;
  std::optional<double> dt;
  std::string label;
};

Candidate parse_candidate(const std::string& text) {
  Candidate c;
  c.label = text;
  const auto colon = text.find(':');
  c.scheme = text.substr(0, colon);
  if (colon != std::string::npos) c.dt = std::stod(text.substr(colon + 1));
  return c;
}

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

std::vector<double> ranks(const std::vector<double>& v) {
  std::vector<size_t> idx(v.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (size_t i = 0; i < idx.size(); ++i) r[idx[i]] = static_cast<double>(i);
  return r;
}

double spearman(const std::vector<double>& a, const std::vector<double>& b) {
  const auto ra = ranks(a), rb = ranks(b);
  const double n = static_cast<double>(a.size());
  double d2 = 0;
  for (size_t i = 0; i < a.size(); ++i) d2 += (ra[i] - rb[i]) * (ra[i] - rb[i]);
  return 1.0 - 6.0 * d2 / (n * (n * n - 1));
}

// The bar for one objective: the candidate's median error against the fine reference
// at most max(2 %, the floor's), and its Spearman correlation at least min(0.95, the floor's).
struct BarCheck {
  double med_a, med_s, rho_a, rho_s;
  bool med_ok, rho_ok;
};

// The median over designs of a run's relative error against the fine reference.
double median_error(const std::vector<double>& run, const std::vector<double>& fine) {
  std::vector<double> err;
  for (size_t i = 0; i < fine.size(); ++i) err.push_back(rel(run[i], fine[i]));
  return median(err);
}

BarCheck bar_check(const std::vector<double>& cand, const std::vector<double>& floor,
                   const std::vector<double>& fine) {
  BarCheck b{median_error(cand, fine),
             median_error(floor, fine),
             spearman(cand, fine),
             spearman(floor, fine),
             false,
             false};
  b.med_ok = b.med_a <= std::max(0.02, b.med_s);
  b.rho_ok = b.rho_a >= std::min(0.95, b.rho_s);
  return b;
}

// How many of the bar's ten checks (median and Spearman, five objectives) a candidate meets
// against one floor; each argument is [objective][design].
int checks_met(const std::vector<std::vector<double>>& cand, const std::vector<std::vector<double>>& floor,
               const std::vector<std::vector<double>>& fine) {
  int met = 0;
  for (int k = 0; k < 5; ++k) {
    const BarCheck b = bar_check(cand[k], floor[k], fine[k]);
    met += b.med_ok + b.rho_ok;
  }
  return met;
}

// The bar between draws: each floor taken as a candidate against every other floor, and each
// candidate against every floor. A candidate exchangeable with the floors meets, on average, as
// many checks as one floor meets against another.
void print_checks_between_draws(const std::vector<Candidate>& candidates,
                                const std::vector<std::vector<std::vector<double>>>& Ja,
                                const std::vector<std::vector<double>>& Jf,
                                const std::vector<std::vector<std::vector<double>>>& Jx,
                                const std::vector<double>& floor_eps_all) {
  const size_t E = Jx.size();
  std::printf(
      "\nthe issue's bar between draws: checks met of 10, row taken as the candidate, column as the floor\n");
  std::printf("%-14s", "");
  for (size_t b = 0; b < E; ++b) std::printf(" %7.0e", floor_eps_all[b]);
  std::printf("   mean\n");
  double pair_sum = 0;
  int pair_all10 = 0;
  for (size_t a = 0; a < E; ++a) {
    char name[32];
    std::snprintf(name, sizeof name, "fine(1+%.0e)", floor_eps_all[a]);
    std::printf("%-14s", name);
    double row = 0;
    for (size_t b = 0; b < E; ++b) {
      if (a == b) {
        std::printf(" %7s", "-");
        continue;
      }
      const int m = checks_met(Jx[a], Jx[b], Jf);
      row += m;
      pair_all10 += m == 10;
      std::printf(" %7d", m);
    }
    pair_sum += row;
    std::printf("   %.2f\n", row / static_cast<double>(E - 1));
  }
  for (size_t c = 0; c < candidates.size(); ++c) {
    std::printf("%-14s", candidates[c].label.c_str());
    double row = 0;
    int all10 = 0;
    for (size_t b = 0; b < E; ++b) {
      const int m = checks_met(Ja[c], Jx[b], Jf);
      row += m;
      all10 += m == 10;
      std::printf(" %7d", m);
    }
    std::printf("   %.2f  (all ten against %d of %zu floors)\n", row / static_cast<double>(E), all10, E);
  }
  const double pairs = static_cast<double>(E * (E - 1));
  std::printf("floor against floor: mean %.2f checks of 10; all ten in %d of %.0f ordered pairs\n",
              pair_sum / pairs, pair_all10, pairs);
}

// With several floor draws: the floors' own median errors and Spearman correlations (their
// range), and each candidate's rank per design among the floors' errors (how many floors are
// closer to the fine reference, ties counted half). A candidate as faithful as the model's
// own sensitivity is exchangeable with the floors: mean rank E/2 for E floors, standard
// error sqrt(((E+1)^2 - 1) / 12 / designs); z is the mean's distance from E/2 in those units.
void print_floor_ranks(const std::vector<Candidate>& candidates,
                       const std::vector<std::vector<std::vector<double>>>& Ja,
                       const std::vector<std::vector<double>>& Jf,
                       const std::vector<std::vector<std::vector<double>>>& Jx) {
  const size_t E = Jx.size(), n = Jf[0].size();
  std::printf("\n%zu floor draws: objective  floors' median error (min-max)  floors' Spearman (min-max)\n",
              E);
  for (int k = 0; k < 5; ++k) {
    double m_lo = 1e300, m_hi = 0, r_lo = 1, r_hi = -1;
    for (size_t e = 0; e < E; ++e) {
      const double med = median_error(Jx[e][k], Jf[k]), rho = spearman(Jx[e][k], Jf[k]);
      m_lo = std::min(m_lo, med);
      m_hi = std::max(m_hi, med);
      r_lo = std::min(r_lo, rho);
      r_hi = std::max(r_hi, rho);
    }
    if (r_lo > r_hi)  // no finite correlation: fewer than three designs
      std::printf("  %-9s  %6.2f - %6.2f %%   -\n", kNames[k], 100 * m_lo, 100 * m_hi);
    else
      std::printf("  %-9s  %6.2f - %6.2f %%   %6.3f - %6.3f\n", kNames[k], 100 * m_lo, 100 * m_hi, r_lo,
                  r_hi);
  }
  // One candidate's errors ([objective][design]) ranked per design among the floors' errors,
  // leaving out floor `skip` (E when none is): the mean rank and its z.
  struct RankZ {
    double mean, z;
  };
  const auto rank_z = [&](const std::vector<std::vector<double>>& cand, int k, size_t skip) {
    double sum = 0;
    for (size_t i = 0; i < n; ++i) {
      const double a = std::abs(cand[k][i] - Jf[k][i]);
      for (size_t e = 0; e < E; ++e) {
        if (e == skip) continue;
        const double f = std::abs(Jx[e][k][i] - Jf[k][i]);
        sum += f < a ? 1.0 : (f == a ? 0.5 : 0.0);
      }
    }
    const double others = static_cast<double>(skip < E ? E - 1 : E);
    const double mean = sum / static_cast<double>(n);
    const double se = std::sqrt(((others + 1) * (others + 1) - 1) / 12 / static_cast<double>(n));
    return RankZ{mean, (mean - 0.5 * others) / se};
  };
  // The same z for each floor taken as the candidate against the other floors: what z an
  // exchangeable candidate reaches on these designs (the designs are shared, so the floors'
  // z spread wider than a standard normal's when a few designs have heavy tails).
  std::vector<std::vector<double>> floor_z(5);
  for (int k = 0; k < 5; ++k)
    for (size_t e = 0; e < E; ++e) floor_z[static_cast<size_t>(k)].push_back(rank_z(Jx[e], k, e).z);
  for (size_t c = 0; c < candidates.size(); ++c) {
    std::printf(
        "%s: objective  mean rank per design among the %zu floors (exchangeable: %.1f)  z  "
        "| each floor against the other %zu: z min-max, floors with z at least the candidate's\n",
        candidates[c].label.c_str(), E, 0.5 * static_cast<double>(E), E - 1);
    for (int k = 0; k < 5; ++k) {
      const auto [mean, z] = rank_z(Ja[c], k, E);
      const auto& fz = floor_z[static_cast<size_t>(k)];
      const auto above =
          std::count_if(fz.begin(), fz.end(), [candidate_z = z](double f) { return f >= candidate_z; });
      std::printf("  %-9s  %5.2f  %+5.2f  | %+5.2f to %+5.2f, %td of %zu\n", kNames[k], mean, z,
                  *std::min_element(fz.begin(), fz.end()), *std::max_element(fz.begin(), fz.end()), above, E);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vivfarm solver benchmark"};
  int designs = 20;
  bool quick = false;
  double fine_dt = 2.5e-5;
  double floor_eps = 1e-4;
  std::string dir = std::string(VIVFARM_SOURCE_DIR) + "/examples/decks/p1";
  app.add_option("--designs", designs, "designs drawn for the ranking study (0 skips it)");
  app.add_option("--fine-dt", fine_dt, "step of the fine RK4 reference (rk4c: RK4 on the auto model), s");
  app.add_option("--decks", dir, "folder with cable_baseline.dat, cable_bnes3.dat and the P1 current");
  app.add_option("--floor-eps", floor_eps,
                 "the ranking's floor: the fine reference with the current x 1 + this (the issue's 1e-4)")
      ->check(CLI::PositiveNumber);
  std::vector<double> extra_floors;
  app.add_option(
         "--extra-floors", extra_floors,
         "more floor draws for the ranking (e.g. 1e-6,1e-8,1e-12): prints each candidate's rank per design "
         "among all the floors' errors")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  int jobs = 1;
  app.add_option("--jobs", jobs,
                 "designs of the ranking study run at once (wall times of its runs then share the cores)")
      ->check(CLI::PositiveNumber);
  bool ranking_only = false;
  app.add_flag("--ranking-only", ranking_only, "skip the bare cable and the three EA cases");
  app.add_flag("--quick", quick, "one fine reference per case, no convergence study, no ranking");
  std::vector<std::string> candidate_text{"auto"};
  bool per_design = false;
  app.add_option("--candidate", candidate_text,
                 "schemes to measure on the BNES cases, SCHEME or SCHEME:DT (default: auto)");
  app.add_flag("--per-design", per_design,
               "print every design's objectives (fine, the floor's run, each candidate)");
  std::vector<int> only;
  app.add_option("--only", only,
                 "run only these of the drawn designs (1-based, as --per-design numbers them), e.g. 18,35,39")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  std::vector<Candidate> candidates;
  try {
    for (const auto& t : candidate_text) candidates.push_back(parse_candidate(t));
  } catch (const std::exception&) {
    std::fprintf(stderr, "--candidate: expected SCHEME or SCHEME:DT\n");
    return 2;
  }

  auto decks = vivfarm::bench::read_example_decks(dir);
  if (!decks) return 2;
  const Deck& base = decks->base;
  const Deck& bnes = decks->bnes;
  const CurrentField& P1 = decks->current;
  const CurrentField P1_up = P1.scaled(1 + 1e-4), P1_dn = P1.scaled(1 - 1e-4);

  if (!ranking_only) {
    std::printf(
        "case                       scheme   dt [s]     steps   wall [s]   max rel. error vs fine RK4\n");
    // Bare cable: converged value by halving the fine step until metrics move < 0.2 %.
    {
      const Metrics a = run(base, P1, "auto", std::nullopt);
      double h = 1e-4;
      Metrics ref = run(base, P1, "rk4c", h);
      while (!quick) {
        const Metrics finer = run(base, P1, "rk4c", h / 2);
        double moved = 0;
        for (int k = 0; k < 5; ++k) moved = std::max(moved, rel(finer.J[k], ref.J[k]));
        ref = finer;
        h /= 2;
        if (moved < 0.002 || h < 1e-5) break;
      }
      double err = 0;
      std::printf("bare cable P1              auto     %-9.3g %7lld   %7.3f   ", a.dt, a.steps, a.wall);
      for (int k = 0; k < 5; ++k) {
        err = std::max(err, rel(a.J[k], ref.J[k]));
        std::printf("%s %.2f%%  ", kNames[k], 100 * rel(a.J[k], ref.J[k]));
      }
      std::printf("(ref dt %.3g)\n", h);
    }
    // One BNES case: auto against the fine reference, and (unless --quick) the
    // fine reference's own spread under currents x 1 +- 1e-4 and at half its step.
    const auto bnes_case = [&](const char* label, const Deck& d, double h_fine) {
      const Metrics ref = run(d, P1, "rk4c", h_fine);
      std::vector<Metrics> runs;
      for (const auto& c : candidates) {
        const Metrics a = run(d, P1, c.scheme, c.dt);
        std::printf("%-27s %-8s %-9.3g %7lld   %7.3f   ", label, c.label.c_str(), a.dt, a.steps, a.wall);
        for (int k = 0; k < 5; ++k) std::printf("%s %.2f%%  ", kNames[k], 100 * rel(a.J[k], ref.J[k]));
        std::printf("\n");
        runs.push_back(a);
      }
      if (quick) return;
      const Metrics up = run(d, P1_up, "rk4c", h_fine), dn = run(d, P1_dn, "rk4c", h_fine);
      // Two controls of the same model: the fine reference at half its step, and under a
      // current changed by one part in 1e12 (a few thousand ulp), far below the spread's 1e-4.
      const Metrics half = run(d, P1, "rk4c", h_fine / 2);
      const Metrics tiny = run(d, P1.scaled(1 + 1e-12), "rk4c", h_fine);
      std::printf("    fine spread (current x 1 +- 1e-4):                       ");
      for (int k = 0; k < 5; ++k)
        std::printf("%s %.2f%%  ", kNames[k], 100 * std::max(rel(up.J[k], ref.J[k]), rel(dn.J[k], ref.J[k])));
      std::printf("\n    fine reference at half its step, moved by:               ");
      for (int k = 0; k < 5; ++k) std::printf("%s %.2f%%  ", kNames[k], 100 * rel(half.J[k], ref.J[k]));
      std::printf("\n    fine reference, current x 1 + 1e-12, moved by:           ");
      for (int k = 0; k < 5; ++k) std::printf("%s %.2f%%  ", kNames[k], 100 * rel(tiny.J[k], ref.J[k]));
      std::printf("\n");
      const auto within = [&](const char* who, const Metrics& r) {
        std::printf("    %-13s error within that spread:                  ", who);
        for (int k = 0; k < 5; ++k) {
          const double spread = std::max(rel(up.J[k], ref.J[k]), rel(dn.J[k], ref.J[k]));
          std::printf("%s %-5s  ", kNames[k], rel(r.J[k], ref.J[k]) <= spread ? "yes" : "NO");
        }
        std::printf("\n");
      };
      for (size_t c = 0; c < candidates.size(); ++c) within(candidates[c].label.c_str(), runs[c]);
      within("fine dt/2", half);
      within("fine(1+1e-12)", tiny);
      std::printf("    fine reference (dt %.2g s) wall %.2f s, %lld steps\n", h_fine, ref.wall, ref.steps);
    };
    char label[64];
    for (double ea : {1e6, 1e8, 1e10}) {
      std::snprintf(label, sizeof label, "BNES sliders EA %.0e", ea);
      bnes_case(label, with_chords(bnes, {}, {ea, ea, ea}), fine_dt);
    }
    // Without the SLIDERS section (MoorDyn's model: free points on chords), where
    // auto steps for the taut chords (physics/chord_points). The fine step must
    // resolve the taut chords themselves: 1e-5 s at EA 1e10.
    for (double ea : {1e8, 1e10}) {
      Deck d = with_chords(bnes, {}, {ea, ea, ea});
      d.sliders.clear();
      std::snprintf(label, sizeof label, "BNES chords EA %.0e", ea);
      bnes_case(label, d, ea > 1e9 ? 1e-5 : fine_dt);
    }
  }
  if (quick || designs <= 0) return 0;

  // Ranking study: designs drawn uniformly (seeded) from the paper's space.
  char floor_name[32];
  std::snprintf(floor_name, sizeof floor_name, "fine(1+%.0e)", floor_eps);
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> u(0, 1);
  const size_t nc = candidates.size();
  std::vector<std::vector<std::vector<double>>> Ja(nc, std::vector<std::vector<double>>(5));
  std::vector<std::vector<double>> Jf(5);
  // Every floor draw's objectives: [floor][objective][design]; floor 0 is --floor-eps.
  std::vector<double> floor_eps_all{floor_eps};
  floor_eps_all.insert(floor_eps_all.end(), extra_floors.begin(), extra_floors.end());
  std::vector<std::vector<std::vector<double>>> Jx(floor_eps_all.size(), std::vector<std::vector<double>>(5));
  // Designs are drawn in order first, so that --jobs does not change which designs are run.
  struct Design {
    size_t number = 0;  // 1-based, in the order drawn
    std::vector<double> mass, ea;
    Metrics fine;
    std::vector<Metrics> floors, cands;
  };
  std::vector<Design> ds(static_cast<size_t>(std::max(designs, 0)));
  for (size_t i = 0; i < ds.size(); ++i) {
    Design& dz = ds[i];
    dz.number = i + 1;
    dz.mass.resize(3);
    dz.ea.resize(3);
    for (auto& x : dz.mass) x = 3 + 2 * u(rng);
    for (auto& x : dz.ea) x = std::pow(10.0, 6 + 4 * u(rng));
  }
  if (!only.empty()) {
    for (const int n : only)
      if (n > designs) {
        std::fprintf(stderr, "--only: design %d is not among the %d drawn (--designs)\n", n, designs);
        return 2;
      }
    std::erase_if(ds, [&](const Design& dz) {
      return std::find(only.begin(), only.end(), static_cast<int>(dz.number)) == only.end();
    });
  }
  std::atomic<size_t> next{0}, done{0};
  std::mutex print_mutex;
  const auto work = [&] {
    for (size_t i = next++; i < ds.size(); i = next++) {
      Design& dz = ds[i];
      const Deck d = with_chords(bnes, dz.mass, dz.ea);
      dz.fine = run(d, P1, "rk4c", fine_dt);
      for (double e : floor_eps_all) dz.floors.push_back(run(d, P1.scaled(1 + e), "rk4c", fine_dt));
      for (const auto& c : candidates) dz.cands.push_back(run(d, P1, c.scheme, c.dt));
      const std::lock_guard<std::mutex> lock(print_mutex);
      std::fprintf(stderr, "  design %zu done, %zu/%zu (fine %.2f s)\n", dz.number, ++done, ds.size(),
                   dz.fine.wall);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < jobs; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (per_design) std::printf("\ndesign  masses [kg]  log10 EA  run: |E_drag| |E_VIV| P2P1 P2P2 P2P3\n");
  for (size_t i = 0; i < ds.size(); ++i) {
    const Design& dz = ds[i];
    for (int k = 0; k < 5; ++k) {
      for (size_t c = 0; c < nc; ++c) Ja[c][k].push_back(dz.cands[c].J[k]);
      Jf[k].push_back(dz.fine.J[k]);
      for (size_t e = 0; e < dz.floors.size(); ++e) Jx[e][k].push_back(dz.floors[e].J[k]);
    }
    if (!per_design) continue;
    const auto row = [&](const char* who, const Metrics& r) {
      std::printf("%3zu  %.2f %.2f %.2f  %.2f %.2f %.2f  %-14s", dz.number, dz.mass[0], dz.mass[1],
                  dz.mass[2], std::log10(dz.ea[0]), std::log10(dz.ea[1]), std::log10(dz.ea[2]), who);
      for (int k = 0; k < 5; ++k) std::printf(" %.6g", r.J[k]);
      std::printf("\n");
    };
    row("fine", dz.fine);
    for (size_t e = 0; e < dz.floors.size(); ++e) {
      char name[32];
      std::snprintf(name, sizeof name, "fine(1+%.0e)", floor_eps_all[e]);
      row(name, dz.floors[e]);
    }
    for (size_t c = 0; c < nc; ++c) row(candidates[c].label.c_str(), dz.cands[c]);
  }
  const auto& Js = Jx[0];  // the floor's objectives (--floor-eps)
  const int n_run = static_cast<int>(ds.size());
  for (size_t c = 0; c < nc; ++c) {
    std::printf("\n%d designs, %s: objective  median rel. err  Spearman  | fine vs %s: median  Spearman\n",
                n_run, candidates[c].label.c_str(), floor_name);
    for (int k = 0; k < 5; ++k) {
      const BarCheck b = bar_check(Ja[c][k], Js[k], Jf[k]);
      // Paired per design: how often the candidate is no farther from fine than the floor's run is;
      // about half of the designs for a candidate as faithful as that perturbation.
      int no_farther = 0;
      for (int i = 0; i < n_run; ++i) {
        const auto ii = static_cast<size_t>(i);
        no_farther += std::abs(Ja[c][k][ii] - Jf[k][ii]) <= std::abs(Js[k][ii] - Jf[k][ii]);
      }
      std::printf(
          "  %-9s            %6.2f%%       %.3f     |  %6.2f%%   %.3f    median %s, Spearman %s; "
          "no farther than %s in %d/%d\n",
          kNames[k], 100 * b.med_a, b.rho_a, 100 * b.med_s, b.rho_s, b.med_ok ? "ok" : "NOT MET",
          b.rho_ok ? "ok" : "NOT MET", floor_name, no_farther, n_run);
    }
  }
  if (!extra_floors.empty()) print_checks_between_draws(candidates, Ja, Jf, Jx, floor_eps_all);
  if (!extra_floors.empty()) print_floor_ranks(candidates, Ja, Jf, Jx);
  return 0;
}
