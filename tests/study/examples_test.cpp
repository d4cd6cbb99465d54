// The example decks and current files: what examples/README.md says they are.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "base/text_file.hpp"
#include "solver/deck/deck_reader.hpp"

namespace vivfarm::study {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = VIVFARM_SOURCE_DIR;
const fs::path kDecks = kSource / "examples/decks";
const fs::path kReference = fs::path(VIVFARM_SHARED_DIR) / "reference";

std::string text(const fs::path& file) {
  auto t = read_text_file(file, "example");
  EXPECT_TRUE(t.ok()) << t.error().message;
  return t.ok() ? *t : std::string();
}

// The row of a Currents 2 file at time t_label ("2.00"): t, ux(z1..zn), uy, uz.
std::vector<double> current_row(const std::string& file_text, const std::string& t_label) {
  std::istringstream in(file_text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(t_label + " ", 0) != 0) continue;
    std::istringstream row(line);
    std::vector<double> values;
    double x;
    while (row >> x) values.push_back(x);
    return values;
  }
  return {};
}

TEST(Examples, DeckCopiesInEachProfileFolderAreIdentical) {
  for (const char* deck : {"cable_baseline.dat", "cable_bnes3.dat"}) {
    const std::string p1 = text(kDecks / "p1" / deck);
    EXPECT_FALSE(p1.empty());
    EXPECT_EQ(text(kDecks / "p2" / deck), p1) << deck;
    EXPECT_EQ(text(kDecks / "p3" / deck), p1) << deck;
  }
}

TEST(Examples, P1CurrentIsTheMoorDynReferenceFileByteForByte) {
  const fs::path reference = kReference / "p1_baseline/current_profile_dynamic.txt";
  if (!fs::exists(reference)) GTEST_SKIP() << "no reference data at " << reference;
  EXPECT_EQ(text(kDecks / "p1/current_profile_dynamic.txt"), text(reference));
}

TEST(Examples, CurrentFilesAreWhatTheGeneratorWrites) {
  const fs::path out = fs::temp_directory_path() / ("vivfarm_currents_" + std::to_string(::getpid()));
  const std::string command =
      "python3 " + (kSource / "tools/make_current_profile.py").string() + " --all " + out.string();
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  for (const char* p : {"p1", "p2", "p3"}) {
    EXPECT_EQ(text(out / p / "current_profile_dynamic.txt"), text(kDecks / p / "current_profile_dynamic.txt"))
        << p;
  }
  fs::remove_all(out);
}

TEST(Examples, CurrentFilesFollowTheSpecFormulas) {
  // docs/model-equations.md section 5: U = Upeak s(z) g(t); at t = 2 s, g = 0.85 + 0.15 sin(0.8 pi).
  const double g2 = 0.85 + 0.15 * std::sin(0.8 * std::numbers::pi);
  struct Profile {
    const char* folder;
    double upeak;  // m/s
    double scale;  // m, s(z) = exp(z / scale)
  };
  for (const Profile& p : {Profile{"p1", 2.0, 40.0}, Profile{"p2", 3.0, 40.0}, Profile{"p3", 3.0, 5.0}}) {
    const std::string file = text(kDecks / p.folder / "current_profile_dynamic.txt");
    const std::vector<double> row = current_row(file, "2.00");
    ASSERT_EQ(row.size(), 1u + 3u * 26u) << p.folder;  // t, then ux uy uz at 26 levels
    for (int iz = 0; iz < 26; ++iz) {
      const double z = -25.0 + iz;  // m, levels every 1 m from -25 to 0
      const double expected = p.upeak * std::exp(z / p.scale) * g2;
      EXPECT_NEAR(row[1 + iz], expected, 1e-9 * expected) << p.folder << " z " << z;  // 10 digits
      EXPECT_EQ(row[1 + 26 + iz], 0.0);                                               // uy
      EXPECT_EQ(row[1 + 52 + iz], 0.0);                                               // uz
    }
    EXPECT_EQ(current_row(file, "0.00").size(), row.size());   // starts at rest
    EXPECT_EQ(current_row(file, "10.50").size(), row.size());  // runs past 10 s (MoorDyn wraps)
  }
}

TEST(Examples, BnesDeckHasThreeSlidersAlongY) {
  auto deck = deck::read_deck_file(kDecks / "p1/cable_bnes3.dat");
  ASSERT_TRUE(deck.ok()) << deck.error().message;
  ASSERT_EQ(deck->sliders.size(), 3u);
  for (int j = 0; j < 3; ++j) {
    const auto& s = deck->sliders[j];
    EXPECT_EQ(s.point_id, 3 + j);
    EXPECT_EQ(s.rod_id, 1 + j);
    EXPECT_EQ(s.ref_dir, (deck::Vec3{0, 1, 0}));
  }
  // docs/model-equations.md section 3: y0 = sqrt(l0^2 - L^2) with l0 = 0.5 m, 2L = 0.99807 m.
  const double y0 = std::sqrt(0.25 - 0.499035 * 0.499035);
  const double zc[3] = {-6.5, -12.5, -14.5};  // m, BNES 1 (top) to 3 (bottom)
  for (int j = 0; j < 3; ++j) {
    const auto* mass = deck->find_point(3 + j);
    ASSERT_NE(mass, nullptr);
    EXPECT_NEAR(mass->pos[1], y0, 1e-9);
    EXPECT_EQ(mass->pos[2], zc[j]);
    EXPECT_EQ(mass->mass, 4.0);
    const auto* rod = deck->find_rod(1 + j);
    ASSERT_NE(rod, nullptr);
    EXPECT_NEAR(rod->end_a[2], zc[j] + 0.499035, 1e-12);  // end A above end B
    EXPECT_NEAR(rod->end_b[2], zc[j] - 0.499035, 1e-12);
  }
  for (const char* type : {"bungee1", "bungee2", "bungee3"}) {
    const auto* t = deck->find_line_type(type);
    ASSERT_NE(t, nullptr) << type;
    EXPECT_EQ(t->EA, 1e6);
    EXPECT_EQ(t->BA, 300.0);  // max(1e6 / 1e6, 300)
  }
}

TEST(Examples, BareCableDeckIsTheReferenceBaselineModel) {
  auto deck = deck::read_deck_file(kDecks / "p1/cable_baseline.dat");
  ASSERT_TRUE(deck.ok()) << deck.error().message;
  ASSERT_EQ(deck->lines.size(), 1u);
  EXPECT_EQ(deck->lines[0].num_segs, 40);
  EXPECT_EQ(deck->lines[0].unstretched_length, 25.5);
  EXPECT_EQ(deck->options.Currents, 2);
  EXPECT_EQ(deck->options.dtM, 1e-4);
}

}  // namespace
}  // namespace vivfarm::study
