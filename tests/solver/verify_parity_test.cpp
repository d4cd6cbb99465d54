// MoorDyn parity (docs/verification.md, "MoorDyn parity"): the three decks of
// the reference folder, read unchanged, at their own dtM = 1e-4 s with RK4,
// against MoorDyn v2.7.1's metrics.json and sensors.csv.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "solver/current/current_reader.hpp"
#include "solver/deck/deck_reader.hpp"
#include "solver/integrate/stepper.hpp"
#include "solver/model/model_builder.hpp"
#include "solver/run/initial_condition.hpp"
#include "solver/run/simulate.hpp"

namespace vivfarm::verify {
namespace {

const std::filesystem::path kRef = std::filesystem::path(VIVFARM_SHARED_DIR) / "reference";

struct Case {
  std::string name;
  double energy_tol;  // relative, E_VIV and E_drag
  double p2p_tol;     // relative, each P2P
  // MoorDyn v2.7.1 drops the bending moment of a line clamped to a rod
  // (docs/moordyn-internals.md 3.3); the BNES deck compares with that.
  bool rod_end_moments;
};

// Test listings show the case by its folder name.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  std::string out;  // p1_bnes_ea1e6 -> P1BnesEa1e6
  bool up = true;
  for (char c : info.param.name) {
    if (c == '_') {
      up = true;
      continue;
    }
    out += up ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
    up = false;
  }
  return out;
}

// The bounds (issue 2, section 5): bare cable 3 % on the energies and
// 5 % on P2P; the BNES deck 10 % and 15 %, because MoorDyn itself moves its
// E_VIV and E_drag by 1.7 % and P2P(-10 m) by 9 % when the current is scaled
// by 1.0001 (the bare cable by 0.3 %).
const std::vector<Case> kCases{{"steady_uniform", 0.03, 0.05, true},
                               {"p1_baseline", 0.03, 0.05, true},
                               {"p1_bnes_ea1e6", 0.10, 0.15, false}};

nlohmann::json reference_metrics(const std::string& name) {
  std::ifstream in(kRef / name / "metrics.json");
  EXPECT_TRUE(in.good()) << "cannot read " << (kRef / name / "metrics.json");
  nlohmann::json j;
  if (in.good()) in >> j;
  return j;
}

struct SensorSeries {
  std::vector<double> t;               // s
  std::vector<std::vector<double>> y;  // m, per sensor
};

// sensors.csv: `t,y_z-5,y_z-10,y_z-19,E_VIV,E_drag`, every 10 ms.
SensorSeries reference_series(const std::string& name, double t_max) {
  std::ifstream in(kRef / name / "sensors.csv");
  EXPECT_TRUE(in.good()) << "cannot read sensors.csv of " << name;
  SensorSeries s;
  s.y.resize(3);
  std::string row;
  std::getline(in, row);  // header
  while (std::getline(in, row)) {
    std::stringstream ss(row);
    std::string cell;
    std::vector<double> v;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    if (v.size() < 4 || v[0] > t_max + 1e-9) break;
    s.t.push_back(v[0]);
    for (int k = 0; k < 3; ++k) s.y[static_cast<size_t>(k)].push_back(v[static_cast<size_t>(k + 1)]);
  }
  return s;
}

deck::Deck reference_deck(const std::string& name) {
  auto d = deck::read_deck_file(kRef / name / (name + ".dat"));
  EXPECT_TRUE(d.ok()) << (d.ok() ? "" : d.error().message);
  return d.ok() ? *d : deck::Deck{};
}

class MoorDynParity : public ::testing::TestWithParam<Case> {};

TEST_P(MoorDynParity, MetricsOverTenSecondsMatchMoorDyn) {
  const Case& c = GetParam();
  const deck::Deck d = reference_deck(c.name);
  auto cur = current::read_deck_current(d);
  ASSERT_TRUE(cur.ok()) << cur.error().message;
  run::RunSettings s;  // t_end 10, window [0, 10], sensors -5, -10, -19: the reference's
  s.rod_end_moments = c.rod_end_moments;
  auto r = run::simulate(d, *cur, s);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->status, run::RunStatus::Ok) << r->reason;
  EXPECT_EQ(r->scheme, "rk4");  // the deck's tScheme and dtM, as MoorDyn steps it
  EXPECT_DOUBLE_EQ(r->dt, 1e-4);
  EXPECT_NEAR(r->t_end, 10.0, 1e-9);

  const nlohmann::json ref = reference_metrics(c.name);
  const double ev = ref["E_VIV_10s_J"], ed = ref["E_drag_10s_J"];
  std::printf("%s: E_VIV %.2f J (MoorDyn %.2f, %+.2f %%), E_drag %.2f J (MoorDyn %.2f, %+.2f %%)\n",
              c.name.c_str(), r->E_VIV, ev, 100 * (r->E_VIV / ev - 1), r->E_drag, ed,
              100 * (r->E_drag / ed - 1));
  EXPECT_NEAR(r->E_VIV, ev, c.energy_tol * std::abs(ev));
  EXPECT_NEAR(r->E_drag, ed, c.energy_tol * std::abs(ed));
  ASSERT_EQ(r->sensors.size(), 3u);
  ASSERT_EQ(r->P2P.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    const auto& rs = ref["sensors"][k];
    // The same sensing nodes: nearest to -5, -10, -19 m at t = 0.
    EXPECT_EQ(r->sensors[k].line_id, rs["line"].get<int>()) << "sensor " << k;
    EXPECT_EQ(r->sensors[k].node, rs["node"].get<int>()) << "sensor " << k;
    const double p = ref["P2P_m"][k];
    std::printf("  P2P(z %.0f) %.5f m (MoorDyn %.5f, %+.2f %%)\n", r->sensors[k].z_target, r->P2P[k], p,
                100 * (r->P2P[k] / p - 1));
    EXPECT_NEAR(r->P2P[k], p, c.p2p_tol * p) << "sensor " << k;
  }
}

TEST_P(MoorDynParity, SensorTimeSeriesTrackMoorDynOverTheFirstTwoSeconds) {
  const Case& c = GetParam();
  const deck::Deck d = reference_deck(c.name);
  auto cur = current::read_deck_current(d);
  ASSERT_TRUE(cur.ok()) << cur.error().message;
  auto built = model::build_model(d, *cur);
  ASSERT_TRUE(built.ok()) << built.error().message;
  built->rod_end_moments = c.rod_end_moments;
  const model::Model& m = *built;
  physics::System sys(m);

  integrate::StepSettings ss;
  ss.dt = d.options.dtM;  // 1e-4 s
  ss.rms_memory = 0.05;   // s, = 500 MoorDyn steps at this dtM
  auto made = integrate::make_stepper(*integrate::parse_scheme(d.options.tScheme), ss);
  ASSERT_TRUE(made.ok()) << made.error().message;
  auto& stepper = *made;
  physics::StateVec x;
  run::make_initial_state(sys, d.options, {run::StepRule::DeckDtM, ss.dt}, ss.rms_memory,
                          x);  // steady_uniform relaxes

  const nlohmann::json ref = reference_metrics(c.name);
  std::vector<std::pair<int, int>> nodes;  // (model line index, node)
  for (const auto& rs : ref["sensors"]) {
    int k = -1;
    for (size_t i = 0; i < m.lines.size(); ++i)
      if (m.lines[i].deck_id == rs["line"].get<int>()) k = static_cast<int>(i);
    ASSERT_GE(k, 0);
    nodes.emplace_back(k, rs["node"].get<int>());
  }
  const SensorSeries series = reference_series(c.name, 2.0);
  ASSERT_EQ(series.t.size(), 201u);  // 0, 0.01, ..., 2.00 s

  // The solver's y at the sensing nodes at the same times: MoorDyn's rows are
  // the accepted state after every 100 steps of 1e-4 s.
  std::vector<std::vector<double>> y(3);
  sys.kinematics(x);
  const auto sample = [&] {
    for (size_t k = 0; k < 3; ++k)
      y[k].push_back(
          sys.lines()[static_cast<size_t>(nodes[k].first)].r[static_cast<size_t>(nodes[k].second)].y());
  };
  sample();
  const int per_row = static_cast<int>(std::lround(0.01 / ss.dt));
  for (size_t row = 1; row < series.t.size(); ++row) {
    for (int k = 0; k < per_row; ++k) {
      const double t = (static_cast<double>(row - 1) * per_row + k) * ss.dt;
      stepper->step(sys, t, x);
    }
    sys.kinematics(x);
    sample();
  }
  for (size_t k = 0; k < 3; ++k) {
    double peak = 0, worst = 0, t_worst = 0;
    for (size_t i = 0; i < series.t.size(); ++i) peak = std::max(peak, std::abs(series.y[k][i]));
    for (size_t i = 0; i < series.t.size(); ++i) {
      const double e = std::abs(y[k][i] - series.y[k][i]);
      if (e > worst) {
        worst = e;
        t_worst = series.t[i];
      }
    }
    std::printf(
        "%s sensor %zu (line %d node %d): peak |y| %.3e m over [0, 2] s, worst |y - y_MoorDyn| %.3e m "
        "(%.2f %% of peak) at t %.2f s\n",
        c.name.c_str(), k + 1, m.lines[static_cast<size_t>(nodes[k].first)].deck_id, nodes[k].second, peak,
        worst, 100 * worst / peak, t_worst);
    EXPECT_GT(peak, 0.0);
    // Issue 2's bound: within 5 % of the series' peak, all along the first 2 s.
    EXPECT_LE(worst, 0.05 * peak) << "sensor " << k + 1;
  }
}

INSTANTIATE_TEST_SUITE_P(ReferenceDecks, MoorDynParity, ::testing::ValuesIn(kCases), case_name);

}  // namespace
}  // namespace vivfarm::verify
