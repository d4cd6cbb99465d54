// What the launch tests share: a scratch folder, files written and read whole, shell
// scripts to run as children, and waiting for a condition up to a deadline.
#pragma once

#include <stdlib.h>
#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tests/support/wait_for.hpp"

namespace vivfarm::launch_test {

namespace fs = std::filesystem;

// A fresh folder under the system temp dir, removed at the end of the test (kept, for a
// look at the logs, when VIVFARM_KEEP_TEST_DIRS is set).
class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern = (fs::temp_directory_path() / "vivfarm-launch-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~ScratchDir() {
    if (std::getenv("VIVFARM_KEEP_TEST_DIRS") != nullptr) {
      std::fprintf(stderr, "kept %s\n", path_.c_str());
      return;
    }
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

inline std::string file_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// An executable /bin/sh script holding `body`.
inline fs::path write_script(const fs::path& path, const std::string& body) {
  std::ofstream(path) << "#!/bin/sh\n" << body;
  chmod(path.c_str(), 0755);
  return path;
}

using test_support::wait_for;  // a condition polled up to a deadline

// Bounds for conditions that hold within milliseconds on an idle machine; generous for a
// loaded one.
constexpr std::chrono::milliseconds kSoon{30000};

}  // namespace vivfarm::launch_test
