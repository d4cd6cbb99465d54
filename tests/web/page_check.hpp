// The browser checks of tests/browser/check_page.mjs, run from a test: Node.js drives
// Debian's headless Chromium over a page and prints one JSON object (tests/browser/README.md).
// When Chromium, Node.js or the harness's npm packages are missing the test fails, naming
// what to install, unless VIVFARM_SKIP_BROWSER_TESTS is set: then it is skipped.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace vivfarm::web_test {

namespace fs = std::filesystem;

inline fs::path check_page_script() { return fs::path(VIVFARM_SOURCE_DIR) / "tests/browser/check_page.mjs"; }

inline std::string chromium_path() {
  const char* set = std::getenv("CHROMIUM");
  return set != nullptr && *set != '\0' ? set : "/usr/bin/chromium";
}

// A program run to its end (or killed at `bound`), its stdout and stderr in files.
class ProgramRun {
 public:
  ProgramRun(std::vector<std::string> argv, const fs::path& out, const fs::path& err) : out_(out), err_(err) {
    std::vector<char*> args;
    for (std::string& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    const int out_fd = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    const int err_fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    const pid_t parent = getpid();
    pid_ = fork();
    if (pid_ == 0) {
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (getppid() != parent) _exit(127);
      dup2(out_fd, STDOUT_FILENO);
      dup2(err_fd, STDERR_FILENO);
      execvp(args[0], args.data());
      _exit(127);
    }
    close(out_fd);
    close(err_fd);
  }
  ProgramRun(const ProgramRun&) = delete;
  ProgramRun& operator=(const ProgramRun&) = delete;
  ~ProgramRun() { kill9(); }

  // The exit code (128 + signal), or nullopt while it still runs at `bound`.
  std::optional<int> wait_for(std::chrono::milliseconds bound) {
    const auto deadline = std::chrono::steady_clock::now() + bound;
    while (pid_ > 0) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        pid_ = -1;
        break;
      }
      if (std::chrono::steady_clock::now() >= deadline) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return code_;
  }
  void kill9() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
  }
  std::string out() const { return text_of(out_); }
  std::string err() const { return text_of(err_); }

  static std::string text_of(const fs::path& p) {
    std::ifstream in(p);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

 private:
  pid_t pid_ = -1;
  std::optional<int> code_;
  fs::path out_, err_;
};

// "" when the browser checks can run here; else what is missing.
inline std::string browser_missing() {
  if (access(chromium_path().c_str(), X_OK) != 0)
    return chromium_path() + " is missing (Debian's chromium package; scripts/install-deps.sh installs it)";
  if (!fs::exists(fs::path(VIVFARM_SOURCE_DIR) / "tests/browser/node_modules/playwright-core/package.json"))
    return "tests/browser/node_modules/playwright-core is missing (scripts/install-deps.sh runs npm ci "
           "there)";
  const fs::path scratch = fs::temp_directory_path() / ("node-version-" + std::to_string(getpid()));
  ProgramRun node({"node", "--version"}, scratch, scratch.string() + ".err");
  const auto code = node.wait_for(std::chrono::seconds(30));
  std::error_code ignored;
  fs::remove(scratch, ignored);
  fs::remove(scratch.string() + ".err", ignored);
  if (code != 0) return "node is not on PATH (Debian's nodejs package; scripts/install-deps.sh installs it)";
  return {};
}

#define VIVFARM_REQUIRE_BROWSER()                                                                   \
  do {                                                                                              \
    const std::string missing_ = ::vivfarm::web_test::browser_missing();                            \
    if (!missing_.empty()) {                                                                        \
      if (std::getenv("VIVFARM_SKIP_BROWSER_TESTS") != nullptr) GTEST_SKIP() << missing_;           \
      FAIL() << missing_ << "; set VIVFARM_SKIP_BROWSER_TESTS=1 to skip the browser tests instead"; \
    }                                                                                               \
  } while (0)

struct PageCheck {
  int exit_code = -1;       // check_page.mjs's: 0 clean, 1 errors in the page, 3 not loaded
  nlohmann::json report;    // its JSON object (null if it printed none)
  std::string diagnostics;  // its stderr and stdout, for a failure message
};

inline std::vector<std::string> check_page_command(const std::string& url,
                                                   const std::vector<std::string>& args) {
  std::vector<std::string> argv{"node", check_page_script().string(), url};
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

inline PageCheck read_page_check(ProgramRun& run, std::chrono::seconds bound) {
  PageCheck out;
  const auto code = run.wait_for(bound);
  out.exit_code = code ? *code : -1;
  const std::string text = run.out();
  out.diagnostics = "check_page stdout:\n" + text + "\nstderr:\n" + run.err();
  try {
    out.report = nlohmann::json::parse(text);
  } catch (const std::exception&) {
    out.report = nullptr;
  }
  return out;
}

// Runs check_page.mjs on `url` to its end (within `bound`); its outputs go to `dir`/`name`.*.
inline PageCheck check_page(const std::string& url, const std::vector<std::string>& args, const fs::path& dir,
                            const std::string& name, std::chrono::seconds bound) {
  ProgramRun run(check_page_command(url, args), dir / (name + ".json"), dir / (name + ".err"));
  return read_page_check(run, bound);
}

}  // namespace vivfarm::web_test
