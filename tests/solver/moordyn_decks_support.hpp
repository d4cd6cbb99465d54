// What the MoorDyn-deck tests share (moordyn_decks_test.cpp, moordyn_start_test.cpp): a scratch
// copy of a deck folder of MoorDyn's own test suite, `vivfarm simulate` run on it as a process,
// MoorDyn's compare_out.py on what it wrote, and a reader of MoorDyn-style output files.
#pragma once

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace vivfarm::moordyn_test {

namespace fs = std::filesystem;

// MoorDyn v2.7.1's runs of four decks of its test suite, and compare_out.py (its README).
inline const fs::path kDecks = fs::path(VIVFARM_SHARED_DIR) / "reference" / "moordyn-tests";

inline std::string file_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A scratch folder named for the running test, removed afterwards.
class Scratch {
 public:
  Scratch() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "_" + info->name();
    for (char& c : name)
      if (c == '/') c = '_';
    dir_ = fs::temp_directory_path() / ("vivfarm_moordyn_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~Scratch() { fs::remove_all(dir_); }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  const fs::path& path() const { return dir_; }

 private:
  fs::path dir_;
};

// The deck folder `name` (deck, current, fileIC; not MoorDyn's outputs) copied into dir.
inline void copy_deck(const std::string& name, const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(kDecks / name))
    if (e.path().extension() != ".gz") fs::copy_file(e.path(), dir / e.path().filename());
}

// dir/deck with the row that starts with `row` replaced by `with` (the test fails if absent).
inline void replace_row(const fs::path& deck, const std::string& row, const std::string& with) {
  std::string text = file_text(deck);
  const std::size_t at = text.find("\n" + row);
  ASSERT_NE(at, std::string::npos) << row << " not in " << deck;
  const std::size_t end = text.find('\n', at + 1);
  text.replace(at + 1, end - at - 1, with);
  std::ofstream(deck) << text;
}

struct Outcome {
  int code = -1;
  long peak_rss_kb = 0;  // the process's peak resident memory
  std::string out, err;
};

// `vivfarm ARGS...` in dir, stdout and stderr captured; its exit code and peak memory.
inline Outcome vivfarm(const fs::path& dir, const std::vector<std::string>& args) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir(dir.c_str()) != 0) ::_exit(127);
    if (!std::freopen(out.c_str(), "w", stdout) || !std::freopen(err.c_str(), "w", stderr)) ::_exit(127);
    std::vector<std::string> all{VIVFARM_BIN};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(VIVFARM_BIN, argv.data());
    ::_exit(127);
  }
  Outcome o;
  int status = 0;
  struct rusage use {};
  if (pid > 0 && ::wait4(pid, &status, 0, &use) == pid) {
    o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    o.peak_rss_kb = use.ru_maxrss;
  }
  o.out = file_text(out);
  o.err = file_text(err);
  return o;
}

// MoorDyn's file `ref` (gzip) against ours by compare_out.py at tolerance tol (a fraction):
// whether every channel is within it, and the script's line (worst channels, figures).
struct Comparison {
  bool within = false;
  std::string line;
};
inline Comparison compare_out(const fs::path& ref, const fs::path& ours, double tol) {
  const fs::path log = ours.string() + ".compare";
  std::ostringstream cmd;
  cmd.precision(17);
  cmd << "python3 " << (kDecks / "compare_out.py") << " " << ref << " " << ours << " --tol " << tol << " > "
      << log << " 2>&1";
  const int status = std::system(cmd.str().c_str());
  Comparison c;
  c.within = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  c.line = file_text(log);
  return c;
}

// A MoorDyn-style output file: channel names, then rows of numbers (time first).
struct OutFile {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  std::size_t column(const std::string& name) const {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return i;
    ADD_FAILURE() << "no channel " << name;
    return 0;
  }
  // The row at time t (to 1e-9 s); empty when there is none.
  std::vector<double> at(double t) const {
    for (const auto& r : rows)
      if (!r.empty() && std::abs(r[0] - t) < 1e-9) return r;
    return {};
  }
};
inline OutFile read_out(const std::string& text) {
  OutFile f;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  std::istringstream names(line);
  for (std::string w; names >> w;) f.names.push_back(w);
  std::getline(in, line);  // units
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::vector<double> v;
    for (double x; row >> x;) v.push_back(x);
    if (!v.empty()) f.rows.push_back(std::move(v));
  }
  return f;
}
inline OutFile read_out_file(const fs::path& p) { return read_out(file_text(p)); }
// One of MoorDyn's gzip files, unpacked by gzip into dir.
inline OutFile read_reference(const fs::path& gz, const fs::path& dir) {
  const fs::path plain = dir / gz.stem();
  const std::string cmd = "gzip -dc '" + gz.string() + "' > '" + plain.string() + "'";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return read_out_file(plain);
}

}  // namespace vivfarm::moordyn_test
