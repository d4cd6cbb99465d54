// Current files and CurrentField: the reference P1 profile against its formula
// (docs/model-equations.md section 5), linear interpolation in z and t, clamping in z, the
// periodic time axis (section 9), and the file errors.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "solver/current/current_reader.hpp"
#include "solver/deck/deck_override.hpp"
#include "solver/deck/deck_reader.hpp"

namespace vivfarm::current {
namespace {

const std::filesystem::path kRef = std::filesystem::path(VIVFARM_SHARED_DIR) / "reference";

// P1: U = 2.0 exp(z/40) min(t/2, 1) (0.85 + 0.15 sin(2 pi t / 5)), ux only (docs/model-equations.md section
// 5).
double p1(double z, double t) {
  return 2.0 * std::exp(z / 40) * std::min(t / 2, 1.0) *
         (0.85 + 0.15 * std::sin(2 * std::numbers::pi * t / 5));
}

// The file prints 10 significant digits: half a unit in the 10th digit of u,
// plus the double rounding of the formula itself.
double file_rounding(double u) {
  if (u == 0) return 1e-300;
  return 0.5e-9 * std::pow(10.0, std::floor(std::log10(std::abs(u)))) * (1 + 1e-9) + 1e-15;
}
// The same bound for a value below 10 m/s, for comparisons of interpolated values.
constexpr double kFileDigits = 0.5e-9 + 1e-15;

CurrentField p1_field() {
  Expected<CurrentField> f = read_current_file(kRef / "p1_baseline" / "current_profile_dynamic.txt", 2);
  EXPECT_TRUE(f.ok()) << f.error().message;
  return f.ok() ? *f : CurrentField{};
}

std::string error_of(const std::string& text, int kind) {
  Expected<CurrentField> f = read_current_text(text, kind, "cur.txt");
  EXPECT_FALSE(f.ok()) << "accepted";
  return f.ok() ? "" : f.error().message;
}

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(CurrentP1, GridMatchesTheFormulaAtTheFileRows) {
  const CurrentField f = p1_field();
  ASSERT_TRUE(f.is_dynamic());
  // Line 5: z = -25 .. 0 every 1 m; rows t = 0 .. 10.5 every 0.05 s (README).
  ASSERT_EQ(f.z_levels().size(), 26u);
  EXPECT_EQ(f.z_levels().front(), -25);
  EXPECT_EQ(f.z_levels().back(), 0);
  ASSERT_EQ(f.times().size(), 211u);
  EXPECT_EQ(f.times().back(), 10.5);
  for (double t : {0.0, 0.05, 1.0, 2.0, 3.35, 7.5, 10.0}) {
    for (double z : {-25.0, -19.0, -10.0, -5.0, 0.0}) {
      const Vec3 u = f.velocity(z, t);
      EXPECT_NEAR(u[0], p1(z, t), file_rounding(p1(z, t))) << "z " << z << " t " << t;
      EXPECT_EQ(u[1], 0.0);  // ux only: uy, uz columns are zero
      EXPECT_EQ(u[2], 0.0);
    }
  }
}

TEST(CurrentP1, LinearInZBetweenLevels) {
  const CurrentField f = p1_field();
  const double t = 3.0;
  const double a = f.velocity(-10, t)[0], b = f.velocity(-9, t)[0];
  EXPECT_DOUBLE_EQ(f.velocity(-9.5, t)[0], 0.5 * (a + b));
  EXPECT_DOUBLE_EQ(f.velocity(-9.75, t)[0], 0.75 * a + 0.25 * b);  // a quarter of the way up
  // The chord of exp(z/40) over 1 m, not the curve: 0.5 (U(-10) + U(-9)).
  EXPECT_NEAR(f.velocity(-9.5, t)[0], 0.5 * (p1(-10, t) + p1(-9, t)), kFileDigits);
  EXPECT_GT(std::abs(f.velocity(-9.5, t)[0] - p1(-9.5, t)), 1e-6);  // so it is not the formula
}

TEST(CurrentP1, LinearInTimeBetweenRows) {
  const CurrentField f = p1_field();
  const double z = -5;
  const double a = f.velocity(z, 3.30)[0], b = f.velocity(z, 3.35)[0];
  EXPECT_NEAR(f.velocity(z, 3.325)[0], 0.5 * (a + b), 1e-15);
  EXPECT_NEAR(f.velocity(z, 3.34)[0], 0.2 * a + 0.8 * b, 1e-14);
  EXPECT_NEAR(f.velocity(z, 0.025)[0], 0.5 * p1(z, 0.05), kFileDigits);  // ramp from 0 at t = 0
}

TEST(CurrentP1, ClampedOutsideTheDepthTable) {
  const CurrentField f = p1_field();
  EXPECT_EQ(f.velocity(-40, 4.0)[0], f.velocity(-25, 4.0)[0]);
  EXPECT_EQ(f.velocity(0.5, 4.0)[0], f.velocity(0, 4.0)[0]);
}

TEST(CurrentP1, TimeWrapsPeriodicallyAfterTheLastRow) {
  const CurrentField f = p1_field();
  // Period = 10.5 s span + the last 0.05 s interval: after 10.5 the field returns to
  // the t = 0 row (zero) over one more interval, as MoorDyn's modulo-indexed grid does.
  const double z = 0;
  EXPECT_NEAR(f.velocity(z, 10.5)[0], p1(z, 10.5), kFileDigits);
  EXPECT_NEAR(f.velocity(z, 10.525)[0], 0.5 * f.velocity(z, 10.5)[0], 1e-15);
  EXPECT_NEAR(f.velocity(z, 10.55)[0], 0.0, 1e-12);
  EXPECT_NEAR(f.velocity(z, 10.55 + 3.0)[0], f.velocity(z, 3.0)[0], 1e-12);
  EXPECT_NEAR(f.velocity(z, 2 * 10.55 + 7.5)[0], p1(z, 7.5), 1e-9);
}

TEST(CurrentP1, ScaledMultipliesEveryComponent) {
  const CurrentField f = p1_field();
  const CurrentField g = f.scaled(1.5);
  EXPECT_DOUBLE_EQ(g.velocity(-7.3, 4.21)[0], 1.5 * f.velocity(-7.3, 4.21)[0]);
}

TEST(CurrentSteady, ReferenceUniformProfile) {
  Expected<CurrentField> f = read_current_file(kRef / "steady_uniform" / "current_profile.txt", 1);
  ASSERT_TRUE(f.ok()) << f.error().message;
  EXPECT_FALSE(f->is_dynamic());
  EXPECT_EQ(f->z_levels().size(), 7u);  // z = -30 .. 0 every 5 m
  for (double z : {-35.0, -25.0, -12.5, -0.1, 0.0})
    EXPECT_EQ(f->velocity(z, 123.0), (Vec3{1.5, 0, 0}));  // uniform 1.5 m/s in +x
}

TEST(CurrentSteady, InterpolatesAndFillsMissingComponents) {
  // MoorDyn's documented example: between z = -6 (0.7) and -5 (0.6), z = -5.5 gives 0.65.
  const std::string text =
      "--- MoorDyn steady currents File ---\nheader\nz ux uy uz\n"
      "-10.0 1.25 0.1 0.01\n-6.0 0.7 0.3 0.02\n-5.0 0.6 0.5 0.03\n0.0 0.0 0 0\n";
  Expected<CurrentField> f = read_current_text(text, 1, "cur.txt");
  ASSERT_TRUE(f.ok()) << f.error().message;
  const Vec3 u = f->velocity(-5.5, 0);
  EXPECT_DOUBLE_EQ(u[0], 0.65);
  EXPECT_DOUBLE_EQ(u[1], 0.4);
  EXPECT_DOUBLE_EQ(u[2], 0.025);
  Expected<CurrentField> two = read_current_text("a\nb\nc\n-10 1\n0 2\n", 1, "cur.txt");
  ASSERT_TRUE(two.ok()) << two.error().message;
  EXPECT_EQ(two->velocity(-5, 0), (Vec3{1.5, 0, 0}));  // only ux given: uy = uz = 0
}

TEST(CurrentDynamic, ReadsUyAfterUx) {
  // Two levels: columns t ux(z1) ux(z2) uy(z1) uy(z2).
  const std::string text = "1\n2\n3\n4\n-10 0\n6\n0 1 2 3 4\n10 5 6 7 8\n";
  Expected<CurrentField> f = read_current_text(text, 2, "cur.txt");
  ASSERT_TRUE(f.ok()) << f.error().message;
  EXPECT_EQ(f->velocity(-10, 0), (Vec3{1, 3, 0}));
  EXPECT_EQ(f->velocity(0, 10), (Vec3{6, 8, 0}));
  EXPECT_EQ(f->velocity(-5, 5), (Vec3{3.5, 5.5, 0}));  // bilinear: mean of all four
}

TEST(CurrentField, StillWater) {
  const CurrentField f;
  EXPECT_TRUE(f.is_still());
  EXPECT_EQ(f.velocity(-3, 2), (Vec3{0, 0, 0}));
}

TEST(CurrentFiles, Errors) {
  const std::string steady_head = "a\nb\nc\n";
  EXPECT_TRUE(has(error_of(steady_head + "-10 1 0 0\n-5 1 0\n", 1),
                  "cur.txt:5: expected 4 values, as in the first row (line 4), got '-5 1 0'"));
  EXPECT_TRUE(has(error_of(steady_head + "-5 1\n-10 1\n", 1),
                  "cur.txt:5: expected z levels strictly ascending (after -5), got '-10'"));
  EXPECT_TRUE(
      has(error_of(steady_head + "-5 1\n-5 1\n", 1), "cur.txt:5: expected z levels strictly ascending"));
  EXPECT_TRUE(has(error_of(steady_head + "-5 fast\n", 1),
                  "cur.txt:4: expected a profile row 'z ux [uy [uz]]' as numbers, got 'fast'"));
  EXPECT_TRUE(has(error_of(steady_head + "-5\n", 1), "cur.txt:4: expected 2 to 4 values"));
  EXPECT_TRUE(has(error_of(steady_head, 1),
                  "expected profile rows 'z ux [uy [uz]]' after the 3 header lines, got 'none'"));

  const std::string dyn_head = "1\n2\n3\n4\n-10 -5 0\n6\n";
  EXPECT_TRUE(has(error_of("1\n2\n3\n4\n-10 0 -5\n6\n0 1 1 1\n", 2),
                  "cur.txt:5: expected z levels strictly ascending (after 0), got '-5'"));
  EXPECT_TRUE(
      has(error_of(dyn_head + "0 1 1 1 1\n", 2),
          "cur.txt:7: expected 1 + 3, 1 + 6 or 1 + 9 values (t, then ux, uy, uz at the 3 z levels), 5 in"));
  EXPECT_TRUE(has(error_of(dyn_head + "0 1 1 1\n1 1 1 1 0 0 0\n", 2),
                  "cur.txt:8: expected 4 values, as in the first row (line 7), 7 in"));
  EXPECT_TRUE(has(error_of(dyn_head + "0 1 1 1\n2 1 1 1\n1 1 1 1\n", 2),
                  "cur.txt:9: expected times strictly ascending (after 2), got '1'"));
  EXPECT_TRUE(has(error_of(dyn_head, 2), "expected time rows 't ux(z1..zn) ...' from line 7 on, got 'none'"));
  EXPECT_TRUE(has(error_of("1\n2\n3\n4\n-10 deep 0\n6\n0 1 1 1\n", 2),
                  "cur.txt:5: expected the z levels (m) as numbers, got 'deep'"));
  EXPECT_TRUE(
      has(error_of("1\n2\n3\n", 2), "cur.txt:5: expected the z levels (m) on line 5, got 'end of file'"));
  EXPECT_TRUE(has(error_of(dyn_head + "0 1 nan 1\n", 2), "got 'nan'"));
  EXPECT_TRUE(has(error_of(dyn_head, 3), "expected a current file kind of 1 (steady profile) or 2"));
  Expected<CurrentField> missing = read_current_file("/nonexistent/current_profile.txt", 1);
  ASSERT_FALSE(missing.ok());
  EXPECT_TRUE(has(missing.error().message, "current profile /nonexistent/current_profile.txt: no such file"));
}

TEST(CurrentFiles, DefaultPathFollowsTheDeck) {
  Expected<deck::Deck> d = deck::read_deck_file(kRef / "p1_baseline" / "p1_baseline.dat");
  ASSERT_TRUE(d.ok()) << d.error().message;
  EXPECT_EQ(default_current_path(*d), kRef / "p1_baseline" / "current_profile_dynamic.txt");
  Expected<CurrentField> f = read_deck_current(*d);
  ASSERT_TRUE(f.ok()) << f.error().message;
  EXPECT_NEAR(f->velocity(-10, 5)[0], p1(-10, 5), kFileDigits);
  Expected<deck::Deck> s = deck::read_deck_file(kRef / "steady_uniform" / "steady_uniform.dat");
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(default_current_path(*s), kRef / "steady_uniform" / "current_profile.txt");
  ASSERT_TRUE(deck::apply_override(*s, "option.Currents", 0).ok());
  EXPECT_TRUE(default_current_path(*s).empty());
  Expected<CurrentField> still = read_deck_current(*s);
  ASSERT_TRUE(still.ok());
  EXPECT_TRUE(still->is_still());
}

}  // namespace
}  // namespace vivfarm::current
