// A study through a real SQLite study file: what is stored rebuilds the same
// cases and decks as the study that was created, bit for bit.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <memory>

#include "solver/deck/deck_override.hpp"
#include "storage/study_db.hpp"
#include "study/case_deck.hpp"
#include "study/study_builder.hpp"
#include "study/study_compare.hpp"

namespace vivfarm::study {
namespace {

namespace fs = std::filesystem;

std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

class StoredStudy : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("vivfarm_study_db_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    auto created = create_study(fs::path(VIVFARM_SOURCE_DIR) / "examples/studies/demo.toml");
    ASSERT_TRUE(created.ok()) << created.error().message;
    study_ = std::move(*created);
    db_path_ = (dir_ / "demo.db").string();
    auto db = storage::StudyDb::create(db_path_, study_.definition, study_.cases,
                                       /*overwrite=*/true);
    ASSERT_TRUE(db.ok()) << db.error().message;
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
  std::string db_path_;
  Study study_;
};

TEST_F(StoredStudy, DefinitionReadsBackWithItsSettings) {
  auto db = storage::StudyDb::open_read_only(db_path_);
  ASSERT_TRUE(db.ok()) << db.error().message;
  auto def = db->load_definition();
  ASSERT_TRUE(def.ok()) << def.error().message;
  const StudyDefinition& made = study_.definition;
  EXPECT_EQ(def->name, "demo");
  EXPECT_EQ(def->seed, made.seed);
  EXPECT_EQ(def->spec_text, made.spec_text);
  EXPECT_EQ(def->deck_text, made.deck_text);
  EXPECT_EQ(def->baseline_deck_text, made.baseline_deck_text);
  EXPECT_EQ(def->current_text, made.current_text);
  EXPECT_EQ(def->current_kind, 2);
  EXPECT_EQ(def->variable_names, made.variable_names);
  EXPECT_EQ(def->objective_names, objective_names(3));
  EXPECT_EQ(def->settings.t_end, 2.0);  // demo.toml
  EXPECT_EQ(def->settings.window, made.settings.window);
  EXPECT_EQ(def->settings.sensor_z, made.settings.sensor_z);
  EXPECT_EQ(def->settings.scheme, "auto");
  EXPECT_FALSE(def->settings.dt.has_value());
}

TEST_F(StoredStudy, EveryStoredCaseRebuildsTheSameDeck) {
  auto db = storage::StudyDb::open_read_only(db_path_);
  ASSERT_TRUE(db.ok());
  auto def = db->load_definition();
  ASSERT_TRUE(def.ok());
  auto records = db->load_cases();
  ASSERT_TRUE(records.ok()) << records.error().message;
  ASSERT_EQ(records->size(), study_.cases.size());
  for (std::size_t i = 0; i < records->size(); ++i) {
    const CaseDef* stored = &(*records)[i].definition;
    const CaseDef& made = study_.cases[i];
    ASSERT_EQ(stored->id, made.id);
    ASSERT_EQ(stored->deck_ref, made.deck_ref);
    ASSERT_EQ(stored->overrides.size(), made.overrides.size());
    for (const auto& [name, value] : made.design) {
      ASSERT_EQ(bits(stored->design.at(name)), bits(value)) << "case " << i << " " << name;
    }
    auto from_db = case_deck(*def, *stored);
    auto direct = case_deck(study_.definition, made);
    ASSERT_TRUE(from_db.ok() && direct.ok());
    for (const std::string& path : deck::override_paths(*direct)) {
      ASSERT_EQ(bits(*deck::read_field(*from_db, path)), bits(*deck::read_field(*direct, path)))
          << "case " << i << " field " << path;
    }
  }
}

// The stored cases, `size` at a time, as `vivfarm run` reads them to compare.
StoredCasePages pages_of(storage::StudyDb& db, const StudyDefinition& definition, std::size_t size) {
  auto after = std::make_shared<std::int64_t>(-1);
  return [&db, definition, size, after]() -> Expected<std::vector<CaseDef>> {
    auto page = db.load_all_cases_page(*after, size, definition);
    if (!page) return page.error();
    std::vector<CaseDef> out;
    for (storage::CaseRecord& r : *page) out.push_back(std::move(r.definition));
    if (!out.empty()) *after = out.back().id;
    return out;
  };
}

// Whether the study stored in `path` is the demo spec's, compared 5 stored cases at a time.
bool same_as_demo(const std::string& path) {
  auto db = storage::StudyDb::open_read_only(path);
  EXPECT_TRUE(db.ok()) << db.error().message;
  auto def = db->load_definition();
  EXPECT_TRUE(def.ok());
  auto plan = plan_study(fs::path(VIVFARM_SOURCE_DIR) / "examples/studies/demo.toml", def->seed);
  EXPECT_TRUE(plan.ok());
  auto same = same_first_round(pages_of(*db, *def, 5), plan->cases);
  EXPECT_TRUE(same.ok()) << same.error().message;
  return *same;
}

TEST_F(StoredStudy, ComparedPageByPageItIsTheStudyItsSpecBuilds) { EXPECT_TRUE(same_as_demo(db_path_)); }

TEST_F(StoredStudy, OneChangedValueOrOneMissingCaseIsAnotherStudy) {
  std::vector<CaseDef> changed = study_.cases;
  changed[17].overrides.back().second *= 1.0 + 1e-15;  // one override, in a page of its own
  const std::string changed_path = (dir_ / "changed.db").string();
  ASSERT_TRUE(storage::StudyDb::create(changed_path, study_.definition, changed, true).ok());
  EXPECT_FALSE(same_as_demo(changed_path));

  std::vector<CaseDef> fewer(study_.cases.begin(), study_.cases.end() - 1);
  const std::string fewer_path = (dir_ / "fewer.db").string();
  ASSERT_TRUE(storage::StudyDb::create(fewer_path, study_.definition, fewer, true).ok());
  EXPECT_FALSE(same_as_demo(fewer_path));
}

}  // namespace
}  // namespace vivfarm::study
