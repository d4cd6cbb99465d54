// The live page of a real study: `vivfarm coordinator --http` and workers as processes on
// 127.0.0.1, the page loaded in headless Chromium (tests/browser/check_page.mjs), its
// numbers compared with `vivfarm status --db --json` and `vivfarm export results`.
#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <regex>
#include <set>

#include "tests/common/csv_table.hpp"
#include "tests/farm/child_process.hpp"
#include "tests/farm/farm_study.hpp"
#include "tests/support/wait_for.hpp"
#include "tests/web/page_check.hpp"

namespace vivfarm::web_test {
namespace {

using farm_test::ChildProcess;
using farm_test::file_text;
using farm_test::TempDir;
using farm_test::TestStudyOptions;
using nlohmann::json;
using test_support::wait_for;

constexpr auto kListenBound = std::chrono::seconds(30);
constexpr auto kBrowserBound = std::chrono::seconds(180);
constexpr auto kStudyBound = std::chrono::seconds(240);
constexpr const char* kToken = "5eb0c0ffee5eb0c0ffee5eb0c0ffee00";

// The study's token in this process's environment, for the coordinator and the workers it
// starts (as `vivfarm run` hands its token to its children); the variable as it was after.
class StudyToken {
 public:
  explicit StudyToken(const char* token) {
    if (const char* was = std::getenv("VIVFARM_TOKEN")) was_ = was;
    if (token != nullptr) {
      setenv("VIVFARM_TOKEN", token, 1);
    } else {
      unsetenv("VIVFARM_TOKEN");
    }
  }
  ~StudyToken() {
    if (was_) {
      setenv("VIVFARM_TOKEN", was_->c_str(), 1);
    } else {
      unsetenv("VIVFARM_TOKEN");
    }
  }

 private:
  std::optional<std::string> was_;
};

// A coordinator with its live page on a free port of 127.0.0.1; kept serving after the
// study is complete, so that the page can be read then.
struct LiveCoordinator {
  ChildProcess process;
  std::string endpoint;
  std::string url;  // http://127.0.0.1:PORT/
  fs::path log;

  LiveCoordinator(const fs::path& dir, const fs::path& db) : log(dir / "coordinator.log") {
    const fs::path endpoint_file = dir / "endpoint";
    const fs::path url_file = dir / "page-url";
    process.start({"coordinator", "--db", db.string(), "--bind", "tcp://127.0.0.1:*", "--endpoint-file",
                   endpoint_file.string(), "--http", "127.0.0.1:0", "--http-url-file", url_file.string()},
                  log);
    (void)wait_for(
        "the coordinator's endpoint file",
        [&] {
          std::ifstream(endpoint_file) >> endpoint;
          return !endpoint.empty() || !process.running();
        },
        kListenBound);
    std::ifstream(url_file) >> url;
  }
  int port() const { return std::stoi(url.substr(url.rfind(':') + 1)); }
};

// A study whose cases take a few tenths of a second each, some of whose designs diverge (the
// lightest masses make RK4 at 1e-4 s unstable, as in the farm's diverging-design test), so
// the page has failures to list.
fs::path slow_study(const fs::path& dir, int designs) {
  TestStudyOptions o;
  o.n_designs = designs;
  o.t_end = 0.6;
  o.scheme = "rk4";
  o.dt = 1e-4;
  o.m1_min = 1e-5;
  o.m1_log = true;
  const fs::path db = dir / "study.db";
  farm_test::create_study_db(farm_test::write_test_spec(dir, o), db);
  return db;
}

json status_from_db(const fs::path& db, const fs::path& dir) {
  const fs::path out = dir / "status.log";
  ChildProcess status({"status", "--db", db.string(), "--json"}, out);
  EXPECT_EQ(status.wait_for(std::chrono::seconds(60)), 0) << status.log_text();
  return json::parse(status.log_text());
}

// The ids of the designs export lists as done.
std::vector<std::int64_t> done_designs(const fs::path& db, const fs::path& dir) {
  const fs::path csv = dir / "results.csv";
  EXPECT_EQ(farm_test::run_vivfarm({"export", "results", "--db", db.string(), "-o", csv.string()},
                                   dir / "export.log", std::chrono::seconds(60)),
            0);
  std::vector<std::int64_t> ids;
  for (const auto& row : test_csv::read_csv(csv).rows)
    if (row.at("is_baseline") == "0" && row.at("status") == "done")
      ids.push_back(std::stoll(row.at("case_id")));
  std::sort(ids.begin(), ids.end());
  return ids;
}

// True once the page has shown `n` different numbers of done cases, kept in the order seen
// (in window.__seen, which the harness reads back).
std::string seen_done_counts(int n) {
  return "(() => { const t = document.getElementById('cases-done').textContent;"
         " const s = (window.__seen = window.__seen || []);"
         " if (/^[0-9]+$/.test(t) && s[s.length - 1] !== Number(t)) s.push(Number(t));"
         " return s.length >= " +
         std::to_string(n) + "; })()";
}

constexpr const char* kChartIds =
    "Array.from(document.querySelectorAll('canvas.map-canvas')).map(c => Chart.getChart(c)"
    ".data.datasets.find(d => d.label === 'designs').data.map(p => p.id).sort((a, b) => a - b))";

TEST(LivePageProcess, FollowsTheRunningStudyAndEndsWithEveryDoneDesignOnTheMap) {
  VIVFARM_REQUIRE_BROWSER();
  TempDir dir;
  const StudyToken token(kToken);
  // 40 designs of about 0.3 s each on one worker (measured here): ten seconds or more, in
  // which the page, refreshed every 0.25 s from a status at most 1 s old, shows many counts.
  const fs::path db = slow_study(dir.path(), 40);
  LiveCoordinator coordinator(dir.path(), db);
  ASSERT_FALSE(coordinator.url.empty()) << file_text(coordinator.log);
  const std::string page = coordinator.url + "?token=" + kToken + "&refresh=0.25";

  // The page is watched from before the first case until it has shown four counts of done
  // cases; the workers start once it has asked for the status, so the first it shows is 0.
  ProgramRun watching(check_page_command(page, {"--wait-for", seen_done_counts(4), "--eval", "window.__seen",
                                                "--timeout", "150"}),
                      dir.path() / "watch.json", dir.path() / "watch.err");
  ASSERT_TRUE(wait_for(
      "the page to ask for the status",
      [&] {
        return file_text(coordinator.log).find("live page: serving the study's status") != std::string::npos;
      },
      std::chrono::seconds(150), std::chrono::milliseconds(100)))
      << "the page never asked for the status\n"
      << file_text(coordinator.log) << watching.err();
  ChildProcess worker({"worker", "--connect", coordinator.endpoint, "--jobs", "1", "--until-done"},
                      dir.path() / "worker.log");

  const PageCheck watched = read_page_check(watching, kBrowserBound);
  ASSERT_EQ(watched.exit_code, 0) << watched.diagnostics;
  EXPECT_TRUE(watched.report["console_errors"].empty()) << watched.diagnostics;
  EXPECT_TRUE(watched.report["page_errors"].empty()) << watched.diagnostics;
  const std::vector<int> seen = watched.report["evals"]["window.__seen"].get<std::vector<int>>();
  ASSERT_GE(seen.size(), 4u) << watched.diagnostics;
  EXPECT_EQ(seen.front(), 0) << "the page showed the study before its first outcome";
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end())) << watched.diagnostics;

  ASSERT_EQ(worker.wait_for(kStudyBound), 0) << worker.log_text();
  const json status = status_from_db(db, dir.path());
  ASSERT_TRUE(status["complete"].get<bool>()) << status.dump(2);
  const std::vector<std::int64_t> designs = done_designs(db, dir.path());
  const std::int64_t done = status["cases"]["done"].get<std::int64_t>();
  ASSERT_EQ(static_cast<std::int64_t>(designs.size()), done - 1)
      << "done cases are the baseline and the designs";
  const std::int64_t failed = status["cases"]["failed"].get<std::int64_t>();

  const fs::path screenshot = dir.path() / "live.png";
  const PageCheck final_page =
      check_page(coordinator.url + "?token=" + kToken,
                 {"--wait-for",
                  "window.vivfarmLive && window.vivfarmLive.document && window.vivfarmLive.document.complete",
                  "--count",
                  "canvas.map-canvas",
                  "--count",
                  "#front tbody tr",
                  "--count",
                  "#failures tbody tr",
                  "--eval",
                  kChartIds,
                  "--eval",
                  "document.getElementById('cases-done').textContent",
                  "--eval",
                  "document.getElementById('cases-failed').textContent",
                  "--eval",
                  "document.getElementById('failures').innerText",
                  "--eval",
                  "document.getElementById('state').textContent",
                  "--screenshot",
                  screenshot.string()},
                 dir.path(), "final", kBrowserBound);
  ASSERT_EQ(final_page.exit_code, 0) << final_page.diagnostics;
  const json& r = final_page.report;
  EXPECT_TRUE(r["console_errors"].empty()) << final_page.diagnostics;
  EXPECT_TRUE(r["page_errors"].empty()) << final_page.diagnostics;
  // One chart per sensor and energy: P2P1..3 against |E_drag| and against |E_VIV|.
  EXPECT_EQ(r["counts"]["canvas.map-canvas"], 6);
  const std::vector<std::vector<std::int64_t>> charts = r["evals"][kChartIds];
  ASSERT_EQ(charts.size(), 6u);
  for (const auto& ids : charts) EXPECT_EQ(ids, designs) << "each map holds every done design once";
  EXPECT_EQ(r["evals"]["document.getElementById('cases-done').textContent"], std::to_string(done));
  EXPECT_EQ(r["evals"]["document.getElementById('cases-failed').textContent"], std::to_string(failed));
  EXPECT_EQ(r["evals"]["document.getElementById('state').textContent"], "complete");
  EXPECT_EQ(r["counts"]["#front tbody tr"], status["front_size"]);
  EXPECT_EQ(r["counts"]["#failures tbody tr"], failed);
  if (failed > 0) {
    EXPECT_NE(r["evals"]["document.getElementById('failures').innerText"].get<std::string>().find("diverged"),
              std::string::npos)
        << "a failure shows its reason";
  }
  EXPECT_TRUE(r["screenshot_nonblank"].get<bool>()) << final_page.diagnostics;
  EXPECT_TRUE(fs::file_size(screenshot) > 0);

  coordinator.process.signal(SIGTERM);
  EXPECT_EQ(coordinator.process.wait_for(std::chrono::seconds(30)), 0) << file_text(coordinator.log);
}

// Four designs so alike that the race cannot stop any of them (the robust study test's
// spec): it doubles their scenarios from 2 to 4 to 8, three rounds, in 0.3 s runs.
fs::path raced_study(const fs::path& dir) {
  const fs::path deck = fs::path(VIVFARM_SOURCE_DIR) / "examples/decks/p1/cable_bnes3.dat";
  const fs::path spec = dir / "robust.toml";
  std::ofstream(spec)
      << "name = \"robust-test\"\nseed = 11\ndeck = \"" + deck.string() +
             "\"\nmass_matching = true\n"
             "[simulation]\nt_end = 0.3\nscheme = \"auto\"\n"
             "[metrics]\nwindow = [0.0, 0.3]\n"
             "[sampling]\nn_designs = 4\n"
             "[[variable]]\nname = \"M1\"\ntarget = \"point.3.mass\"\nmin = 4.0\nmax = 4.001\n"
             "[[variable]]\nname = \"EA1\"\ntarget = \"line_type.bungee1.EA\"\nmin = 1e6\n"
             "max = 1.001e6\nscale = \"log10\"\n"
             "[[derived]]\ntarget = \"line_type.bungee1.BA\"\nexpr = \"max(EA1/1e6, 300)\"\n"
             "[scenarios]\n[scenarios.scale]\nspread = 0.05\n"
             "[scenarios.time_shift]\ndistribution = \"uniform\"\nspread = 0.05\n"
             "[scenarios.race]\nmin = 2\nmax = 8\nconfidence = 0.95\ntolerance = 0\n";
  return spec;
}

TEST(LivePageProcess, ARobustStudysRaceAndChoiceAreThoseStatusGives) {
  TempDir dir;
  const StudyToken none(nullptr);
  const fs::path db = dir.path() / "study.db";
  ASSERT_EQ(
      farm_test::run_vivfarm({"run", raced_study(dir.path()).string(), "--db", db.string(), "--workers", "2"},
                             dir.path() / "run.log", kStudyBound),
      0)
      << file_text(dir.path() / "run.log");
  const json status = status_from_db(db, dir.path());
  ASSERT_TRUE(status["robust"].is_object()) << status.dump(2);

  LiveCoordinator coordinator(dir.path(), db);  // on the finished study: the page as it ended
  ASSERT_FALSE(coordinator.url.empty()) << file_text(coordinator.log);
  httplib::Client client("127.0.0.1", coordinator.port());
  auto answer = client.Get("/status.json");
  ASSERT_TRUE(answer);
  ASSERT_EQ(answer->status, 200) << answer->body;
  const json doc = json::parse(answer->body);
  const json& race = doc["race"];
  const json& robust = status["robust"];
  ASSERT_TRUE(race.is_object()) << doc.dump(2);
  for (const char* key : {"round", "designs", "designs_in_race", "scenarios_per_design", "runs_done",
                          "runs_planned", "resolved", "ending", "indistinguishable"})
    EXPECT_EQ(race[key], robust[key]) << key;
  EXPECT_NEAR(race["p_best"].get<double>(), robust["p_best"].get<double>(), 1e-5) << "6 significant digits";
  EXPECT_EQ(race["round"], 2) << "three rounds: 2, 4 and 8 scenarios";
  EXPECT_EQ(race["decisions"], 3);
  EXPECT_EQ(doc["selected"]["kind"], "design");
  EXPECT_EQ(doc["selected"]["id"], status["selected"]["design_id"]);
  EXPECT_EQ(doc["front"]["size"], status["front_size"]);
  // Each design a point: its aggregate over the 8 scenarios it ran.
  ASSERT_EQ(doc["map"]["points"].size(), 4u);
  for (const json& p : doc["map"]["points"]) EXPECT_EQ(p["scenarios"], 8) << p;
  for (const json& c : doc["selected"]["change_against_baseline"]) {
    const std::string name = c["objective"];
    EXPECT_NEAR(c["pct"].get<double>(),
                status["selected"]["change_against_baseline"][name]["pct"].get<double>(),
                1e-5 * std::abs(c["pct"].get<double>()))
        << name;
    EXPECT_TRUE(c.contains("low") && c.contains("high")) << "a robust change has its interval";
  }
}

TEST(LivePageProcess, RefusesARequestWithoutTheStudysToken) {
  VIVFARM_REQUIRE_BROWSER();
  TempDir dir;
  const StudyToken token(kToken);
  const fs::path db = farm_test::stored_study(dir.path(), 2);
  LiveCoordinator coordinator(dir.path(), db);
  ASSERT_FALSE(coordinator.url.empty()) << file_text(coordinator.log);

  httplib::Client client("127.0.0.1", coordinator.port());
  for (const char* path : {"/", "/status.json"}) {
    auto bare = client.Get(path);
    ASSERT_TRUE(bare) << path;
    EXPECT_EQ(bare->status, 401) << path;
    auto wrong = client.Get(path, {{"Authorization", "Bearer not-the-token"}});
    ASSERT_TRUE(wrong) << path;
    EXPECT_EQ(wrong->status, 401) << path;
    auto right = client.Get(path, {{"Authorization", std::string("Bearer ") + kToken}});
    ASSERT_TRUE(right) << path;
    EXPECT_EQ(right->status, 200) << path;
  }
  EXPECT_NE(file_text(coordinator.log).find("live page: refused GET /status.json"), std::string::npos);

  // In the browser, the page without its token is the refusal and nothing of the study.
  const PageCheck refused =
      check_page(coordinator.url, {"--count", "#cases-done", "--eval", "document.body.innerText"}, dir.path(),
                 "refused", kBrowserBound);
  EXPECT_EQ(refused.exit_code, 1) << "Chromium logs the 401 as a console error\n" << refused.diagnostics;
  EXPECT_FALSE(refused.report["console_errors"].empty()) << refused.diagnostics;
  EXPECT_EQ(refused.report["counts"]["#cases-done"], 0) << refused.diagnostics;
  EXPECT_NE(
      refused.report["evals"]["document.body.innerText"].get<std::string>().find("this study has a token"),
      std::string::npos)
      << refused.diagnostics;
  const PageCheck with_token =
      check_page(coordinator.url + "?token=" + kToken,
                 {"--wait-for", "window.vivfarmLive && window.vivfarmLive.updates > 0"}, dir.path(),
                 "with-token", kBrowserBound);
  EXPECT_EQ(with_token.exit_code, 0) << with_token.diagnostics;
}

TEST(LivePageProcess, ABeyondLoopbackAddressWithoutATokenIsRefusedNamingTheFlags) {
  TempDir dir;
  const StudyToken no_token(nullptr);
  const fs::path db = farm_test::stored_study(dir.path(), 2);
  const fs::path log = dir.path() / "coordinator.log";
  EXPECT_EQ(farm_test::run_vivfarm({"coordinator", "--db", db.string(), "--bind", "tcp://127.0.0.1:*",
                                    "--http", "0.0.0.0:0", "--exit-when-done"},
                                   log, std::chrono::seconds(30)),
            2);
  const std::string said = file_text(log);
  EXPECT_NE(said.find("--http 0.0.0.0:0"), std::string::npos) << said;
  EXPECT_NE(said.find("--token-file"), std::string::npos) << said;
  EXPECT_EQ(said.find("listening on"), std::string::npos) << "refused before it served anything\n" << said;

  const fs::path bad = dir.path() / "bad.log";
  EXPECT_EQ(farm_test::run_vivfarm({"coordinator", "--db", db.string(), "--http", "example.org:80"}, bad,
                                   std::chrono::seconds(30)),
            2);
  EXPECT_NE(file_text(bad).find("--http 'example.org:80'"), std::string::npos) << file_text(bad);
}

TEST(LivePageProcess, RunPrintsThePagesAddressWithItsTokenAndServesIt) {
  TempDir dir;
  const StudyToken none(nullptr);  // run draws a token of its own
  TestStudyOptions o;
  o.n_designs = 40;  // about 0.15 s each (measured here): the page outlives the request below
  o.t_end = 0.5;
  const fs::path spec = farm_test::write_test_spec(dir.path(), o);
  const fs::path db = dir.path() / "study.db";
  const fs::path log = dir.path() / "run.log";
  ChildProcess run({"run", spec.string(), "--db", db.string(), "--workers", "1", "--http", "0"}, log);
  const std::regex line("live page: (http://127\\.0\\.0\\.1:([0-9]+)/)\\?token=([0-9a-f]{32})\n");
  std::smatch m;
  std::string text;
  ASSERT_TRUE(wait_for(
      "run to print the live page's address",
      [&] {
        text = file_text(log);
        return std::regex_search(text, m, line) || !run.running();
      },
      std::chrono::seconds(60), std::chrono::milliseconds(50)))
      << text;
  ASSERT_FALSE(m.empty()) << "no page address printed\n" << text;
  const std::string port = m[2], printed_token = m[3];
  EXPECT_TRUE(fs::exists(db.string() + ".http-url"));

  httplib::Client client("127.0.0.1", std::stoi(port));
  auto bare = client.Get("/status.json");
  auto served = client.Get("/status.json?token=" + printed_token);
  ASSERT_TRUE(bare && served) << "the page was gone before it was asked (the study ended first?)\n" << text;
  EXPECT_EQ(bare->status, 401);
  ASSERT_EQ(served->status, 200) << served->body;
  EXPECT_EQ(json::parse(served->body)["cases"]["total"], o.n_designs + 1);

  ASSERT_EQ(run.wait_for(kStudyBound), 0) << run.log_text();
  EXPECT_FALSE(fs::exists(db.string() + ".http-url")) << "removed with its coordinator";
}

}  // namespace
}  // namespace vivfarm::web_test
