// Creating a study from cases given a piece at a time (StudyDb::create with CasePieces):
// the same rows as a study created whole, all or nothing, and the paged read of every case.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <sstream>

#include "storage/study_db.hpp"
#include "study/case_json.hpp"
#include "tests/storage/study_fixture.hpp"

namespace vivfarm::storage {
namespace {

using testing::sample_cases;
using testing::sample_definition;
using testing::TempDir;

// `cases` `size` at a time, then an empty piece.
StudyDb::CasePieces pieces_of(const std::vector<study::CaseDef>& cases, std::size_t size) {
  auto at = std::make_shared<std::size_t>(0);
  return [&cases, size, at]() -> Expected<std::vector<study::CaseDef>> {
    const std::size_t end = std::min(cases.size(), *at + size);
    std::vector<study::CaseDef> piece(cases.begin() + static_cast<std::ptrdiff_t>(*at),
                                      cases.begin() + static_cast<std::ptrdiff_t>(end));
    *at = end;
    return piece;
  };
}

// A case's stored row as text: id, state, baseline, design and overrides JSON.
std::vector<std::string> rows_of(const std::string& path) {
  auto db = StudyDb::open_read_only(path);
  EXPECT_TRUE(db.ok()) << db.error().message;
  auto cases = db->load_cases();
  EXPECT_TRUE(cases.ok());
  std::vector<std::string> rows;
  for (const CaseRecord& c : *cases) {
    rows.push_back(std::to_string(c.definition.id) + " " + to_string(c.state) + " " + c.definition.deck_ref +
                   " " + study::design_to_json(c.definition.design) + " " +
                   study::overrides_to_json(c.definition.overrides));
  }
  return rows;
}

TEST(StudyCreatedInPieces, HoldsTheRowsOfTheStudyCreatedWhole) {
  TempDir dir;
  const auto cases = sample_cases(100);
  ASSERT_TRUE(StudyDb::create(dir.file("whole.db"), sample_definition(), cases, false).ok());
  // 7 does not divide 101 cases: the last piece is short.
  auto made = StudyDb::create(dir.file("pieces.db"), sample_definition(), pieces_of(cases, 7), false);
  ASSERT_TRUE(made.ok()) << made.error().message;
  const auto whole = rows_of(dir.file("whole.db"));
  EXPECT_EQ(whole.size(), 101u);
  EXPECT_EQ(rows_of(dir.file("pieces.db")), whole);
}

TEST(StudyCreatedInPieces, AFailingSourceLeavesTheOldStudyAsItWas) {
  TempDir dir;
  const std::string path = dir.file("study.db");
  const auto old_cases = sample_cases(5);
  ASSERT_TRUE(StudyDb::create(path, sample_definition(), old_cases, false).ok());
  const auto before = rows_of(path);
  int calls = 0;
  const auto cases = sample_cases(50);
  auto first = pieces_of(cases, 10);
  auto made = StudyDb::create(
      path, sample_definition(),
      [&]() -> Expected<std::vector<study::CaseDef>> {
        if (++calls == 3) return Error{"case 21: the deck refuses it"};
        return first();
      },
      /*overwrite=*/true);
  ASSERT_FALSE(made.ok());
  EXPECT_EQ(made.error().message, "case 21: the deck refuses it");
  EXPECT_EQ(rows_of(path), before);  // the old study, not the two pieces written
  EXPECT_FALSE(std::filesystem::exists(path + "-creating"));
}

TEST(StudyCreatedInPieces, RefusesCasesOutOfIdOrderAndWritesNothing) {
  TempDir dir;
  auto cases = sample_cases(10);
  std::swap(cases[4], cases[6]);  // 0 1 2 3 6 5 4 ...: 5 is the first out of order
  auto made = StudyDb::create(dir.file("study.db"), sample_definition(), pieces_of(cases, 3), false);
  ASSERT_FALSE(made.ok());
  EXPECT_NE(made.error().message.find("case 5 comes after case 6"), std::string::npos)
      << made.error().message;
  EXPECT_FALSE(std::filesystem::exists(dir.file("study.db")));
}

TEST(StudyCreatedInPieces, ReplacesAnOldStudyOnlyWithOverwrite) {
  TempDir dir;
  const std::string path = dir.file("study.db");
  ASSERT_TRUE(StudyDb::create(path, sample_definition(), sample_cases(3), false).ok());
  const auto cases = sample_cases(20);
  EXPECT_FALSE(StudyDb::create(path, sample_definition(), pieces_of(cases, 4), false).ok());
  EXPECT_EQ(rows_of(path).size(), 4u);
  ASSERT_TRUE(StudyDb::create(path, sample_definition(), pieces_of(cases, 4), true).ok());
  EXPECT_EQ(rows_of(path).size(), 21u);
}

TEST(AllCasesPages, ReadEveryCaseOnceInIdOrderWhateverItsState) {
  TempDir dir;
  const std::string path = dir.file("study.db");
  const auto cases = sample_cases(30);
  auto db = StudyDb::create(path, sample_definition(), cases, false);
  ASSERT_TRUE(db.ok());
  ASSERT_TRUE(db->mark_leased({3, 17}, "w", 1).ok());  // two states, so no page is one state's
  std::vector<std::int64_t> ids;
  std::int64_t after = -1;
  for (;;) {
    auto page = db->load_all_cases_page(after, 4, sample_definition());
    ASSERT_TRUE(page.ok()) << page.error().message;
    if (page->empty()) break;
    EXPECT_LE(page->size(), 4u);
    for (const CaseRecord& c : *page) ids.push_back(c.definition.id);
    after = page->back().definition.id;
  }
  std::vector<std::int64_t> want(31);
  for (std::size_t k = 0; k < want.size(); ++k) want[k] = static_cast<std::int64_t>(k);
  EXPECT_EQ(ids, want);
}

}  // namespace
}  // namespace vivfarm::storage
