// The report's page in headless Chromium, through the browser harness
// (tests/browser/check_page.mjs, or the file VIVFARM_CHECK_PAGE names): it loads from
// file:// with no console or page error, its first performance map holds one dot per done
// design, every figure is there, and its screenshot is not blank. Skipped when the harness
// is not in the tree.
#include <gtest/gtest.h>

#include <cstdlib>

#include "tests/report/report_study.hpp"

namespace vivfarm::report_test {
namespace {

fs::path harness() {
  if (const char* given = std::getenv("VIVFARM_CHECK_PAGE")) return given;
  return fs::path(VIVFARM_SOURCE_DIR) / "tests/browser/check_page.mjs";
}

// A selector's count from the harness's "counts" (an object by selector, or a list in
// the order asked).
long count_of(const nlohmann::json& counts, const std::string& selector, std::size_t index) {
  if (counts.is_object()) return counts.at(selector).get<long>();
  const auto& entry = counts.at(index);
  return entry.is_object() ? entry.at("count").get<long>() : entry.get<long>();
}

TEST(ReportInBrowser, LoadsWithoutErrorsAndItsMapHoldsOneDotPerDoneDesign) {
  if (!fs::exists(harness())) GTEST_SKIP() << "no browser harness at " << harness();
  TempDir dir;
  const fs::path db = run_small_study(dir.path(), 6);
  const fs::path out = dir.path() / "report";
  ASSERT_EQ(make_report(dir.path(), db, out), 0) << file_text(dir.path() / "report.log");
  std::size_t done = 0;
  for (const auto& row : exported(dir.path(), db, "results").rows)
    done += row.at("status") == "done" && row.at("is_baseline") == "0";
  ASSERT_EQ(done, 6u);

  const std::string map = "#performance-map-drag-p2p1 circle.design";
  const std::string figures = "svg.figure";
  const fs::path shot = dir.path() / "page.png", result = dir.path() / "browser.json";
  const std::string command = "node '" + harness().string() + "' 'file://" +
                              fs::absolute(out / "report.html").string() + "' --count '" + map +
                              "' --count '" + figures + "' --screenshot '" + shot.string() + "' > '" +
                              result.string() + "' 2> '" + (dir.path() / "browser.err").string() + "'";
  const int code = std::system(command.c_str());
  const std::string text = file_text(result);
  ASSERT_EQ(code, 0) << text << file_text(dir.path() / "browser.err");
  const auto json = nlohmann::json::parse(text);
  EXPECT_TRUE(json.at("console_errors").empty()) << json.at("console_errors").dump();
  EXPECT_TRUE(json.at("page_errors").empty()) << json.at("page_errors").dump();
  EXPECT_EQ(count_of(json.at("counts"), map, 0), static_cast<long>(done));
  EXPECT_EQ(count_of(json.at("counts"), figures, 1), 6);
  EXPECT_TRUE(json.at("screenshot_nonblank").get<bool>());
  EXPECT_TRUE(fs::exists(shot));
}

}  // namespace
}  // namespace vivfarm::report_test
