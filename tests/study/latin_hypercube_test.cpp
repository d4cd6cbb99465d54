// Latin Hypercube sampling with mass tiling: strata, bit-for-bit reproducibility
// against the algorithm documented in study/latin_hypercube.hpp (written out
// again here), seeds, and the tiling rule.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <random>
#include <set>
#include <vector>

#include "study/latin_hypercube.hpp"
#include "study/portable_math.hpp"

namespace vivfarm::study {
namespace {

// The paper's design space (section 4.2): three masses in [3, 5] kg, three
// chord stiffnesses with log10 EA in [6, 10]; 10,000 designs, 100 mass triplets.
StudySpec paper_space(int n_designs, int mass_triplets) {
  StudySpec spec;
  spec.n_designs = n_designs;
  if (mass_triplets > 0) spec.tiles["mass"] = mass_triplets;
  for (int j = 1; j <= 3; ++j) {
    DesignVariable m;
    m.name = "M" + std::to_string(j);
    m.target = "point." + std::to_string(j + 2) + ".mass";
    m.min = 3.0;
    m.max = 5.0;
    m.group = "mass";
    spec.variables.push_back(m);
  }
  for (int j = 1; j <= 3; ++j) {
    DesignVariable ea;
    ea.name = "EA" + std::to_string(j);
    ea.target = "line_type.bungee" + std::to_string(j) + ".EA";
    ea.min = 1e6;
    ea.max = 1e10;
    ea.scale = Scale::Log10;
    spec.variables.push_back(ea);
  }
  return spec;
}

std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

// The documented algorithm, independently: one mt19937_64 stream; per variable
// a Fisher-Yates permutation from the back (rejection-sampled indices), then one
// u = (x >> 11) 2^-53 per stratum, t = (p + u) / n nudged into its stratum.
std::vector<std::vector<double>> documented_values(const StudySpec& spec, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  auto below = [&](std::uint64_t m) {
    const std::uint64_t rest = (0 - m) % m;
    for (;;) {
      const std::uint64_t x = engine();
      if (rest == 0 || x < 0 - rest) return x % m;
    }
  };
  const std::size_t nd = static_cast<std::size_t>(spec.n_designs);
  std::vector<std::vector<double>> values(nd, std::vector<double>(spec.variables.size()));
  for (std::size_t v = 0; v < spec.variables.size(); ++v) {
    const DesignVariable& var = spec.variables[v];
    const std::uint32_t n = spec.tiles.count(var.group) ? static_cast<std::uint32_t>(spec.tiles.at(var.group))
                                                        : static_cast<std::uint32_t>(nd);
    std::vector<std::uint32_t> p(n);
    std::iota(p.begin(), p.end(), 0u);
    for (std::size_t i = n - 1; i >= 1; --i) std::swap(p[i], p[below(i + 1)]);
    std::vector<double> t(n);
    for (std::uint32_t k = 0; k < n; ++k) {
      const double u = static_cast<double>(engine() >> 11) / 9007199254740992.0;
      double x = (p[k] + u) / n;
      while (std::floor(x * n) > p[k]) x = std::nextafter(x, 0.0);
      while (std::floor(x * n) < p[k]) x = std::nextafter(x, 1.0);
      t[k] = x;
    }
    for (std::size_t d = 0; d < nd; ++d) {
      const double td = t[d % n];
      const double lo = portable_log(var.min), hi = portable_log(var.max);
      values[d][v] = var.scale == Scale::Log10
                         ? std::clamp(portable_exp(lo + (hi - lo) * td), var.min, var.max)
                         : var.min + (var.max - var.min) * td;
    }
  }
  return values;
}

TEST(LatinHypercube, UnitColumnHasOneSampleInEachStratum) {
  UnitRandom random(99u);
  for (std::uint32_t n : {1u, 2u, 7u, 1000u, 10000u}) {
    const std::vector<double> column = lhs_unit_column(random, n);
    ASSERT_EQ(column.size(), n);
    std::vector<int> hits(n, 0);
    for (double t : column) {
      ASSERT_GE(t, 0.0);
      ASSERT_LT(t, 1.0);
      ++hits[static_cast<std::size_t>(std::floor(t * n))];
    }
    for (std::uint32_t k = 0; k < n; ++k) ASSERT_EQ(hits[k], 1) << "n " << n << " stratum " << k;
  }
}

TEST(LatinHypercube, EachVariableFallsOncePerStratumInItsOwnRange) {
  const StudySpec spec = paper_space(10000, 100);
  const SampledDesigns s = sample_designs(spec, 12345u);
  ASSERT_EQ(s.values.size(), 10000u);
  ASSERT_EQ(s.strata, (std::vector<std::uint32_t>{100, 100, 100, 10000, 10000, 10000}));
  for (std::size_t v = 0; v < spec.variables.size(); ++v) {
    const DesignVariable& var = spec.variables[v];
    const std::uint32_t n = s.strata[v];
    // A tiled column repeats every n designs: its strata are those of designs 0..n-1.
    std::vector<int> hits(n, 0);
    for (std::size_t d = 0; d < n; ++d) {
      const double x = s.values[d][v];
      // Stratum in the variable's own coordinate: linear, or the exponent for log10.
      const double r = var.scale == Scale::Log10 ? (std::log10(x) - 6.0) / 4.0  // exponent range [6, 10]
                                                 : (x - var.min) / (var.max - var.min);
      ASSERT_GE(r, -1e-12) << var.name;
      ASSERT_LT(r, 1.0 + 1e-12) << var.name;
      const double k = std::floor(s.unit[d][v] * n);
      // The value lies in its unit sample's stratum up to the rounding of the map.
      ASSERT_GE(r, k / n - 1e-12) << var.name << " design " << d;
      ASSERT_LE(r, (k + 1) / n + 1e-12) << var.name << " design " << d;
      ++hits[static_cast<std::size_t>(k)];
    }
    for (std::uint32_t k = 0; k < n; ++k) ASSERT_EQ(hits[k], 1) << var.name << " stratum " << k;
  }
}

TEST(LatinHypercube, SameSeedGivesTheDocumentedBitsEveryTime) {
  const StudySpec spec = paper_space(2000, 40);
  const SampledDesigns first = sample_designs(spec, 20260101u);
  const SampledDesigns second = sample_designs(spec, 20260101u);
  const auto expected = documented_values(spec, 20260101u);
  for (std::size_t d = 0; d < expected.size(); ++d) {
    for (std::size_t v = 0; v < spec.variables.size(); ++v) {
      ASSERT_EQ(bits(first.values[d][v]), bits(expected[d][v])) << "design " << d << " var " << v;
      ASSERT_EQ(bits(second.values[d][v]), bits(first.values[d][v]));
    }
  }
}

TEST(LatinHypercube, DifferentSeedsGiveDifferentEnsembles) {
  const StudySpec spec = paper_space(500, 20);
  const SampledDesigns a = sample_designs(spec, 1u);
  const SampledDesigns b = sample_designs(spec, 2u);
  std::size_t same = 0;
  for (std::size_t d = 0; d < a.values.size(); ++d) {
    for (std::size_t v = 0; v < spec.variables.size(); ++v) same += a.values[d][v] == b.values[d][v];
  }
  // Two independent continuous draws coincide with probability ~0.
  EXPECT_EQ(same, 0u);
}

TEST(LatinHypercube, MassTilingRepeatsTheTripletsAndKeepsStiffnessesDistinct) {
  const StudySpec spec = paper_space(10000, 100);
  const SampledDesigns s = sample_designs(spec, 777u);
  std::set<std::vector<double>> masses, stiffnesses;
  for (std::size_t d = 0; d < s.values.size(); ++d) {
    const auto& x = s.values[d];
    masses.insert({x[0], x[1], x[2]});
    stiffnesses.insert({x[3], x[4], x[5]});
    // The tiling rule: design d takes triplet d mod 100.
    ASSERT_EQ(x[0], s.values[d % 100][0]);
    ASSERT_EQ(x[2], s.values[d % 100][2]);
  }
  EXPECT_EQ(masses.size(), 100u);         // [sampling.tiles] mass = 100
  EXPECT_EQ(stiffnesses.size(), 10000u);  // a full LHS over the 10,000 designs
}

TEST(LatinHypercube, WithoutTilingMassesGetTheFullLhs) {
  const StudySpec spec = paper_space(300, 0);
  const SampledDesigns s = sample_designs(spec, 5u);
  std::set<std::vector<double>> masses;
  for (const auto& x : s.values) masses.insert({x[0], x[1], x[2]});
  EXPECT_EQ(masses.size(), 300u);
  EXPECT_EQ(s.strata[0], 300u);
}

TEST(LatinHypercube, Log10SamplesTheExponentUniformly) {
  const StudySpec spec = paper_space(4000, 10);
  const SampledDesigns s = sample_designs(spec, 31u);
  // Uniform exponent in [6, 10]: a quarter of the samples per decade (LHS makes
  // it exact: 1000 strata of the 4000 in each decade).
  int decade[4] = {0, 0, 0, 0};
  for (const auto& x : s.values) {
    const int k = static_cast<int>(std::floor(std::log10(x[3]))) - 6;
    ASSERT_GE(k, 0);
    ASSERT_LT(k, 4);
    ++decade[k];
  }
  for (int k = 0; k < 4; ++k) EXPECT_EQ(decade[k], 1000) << "decade 1e" << (6 + k);
}

}  // namespace
}  // namespace vivfarm::study
