// A small real study for the launch tests: a spec over the example deck with three BNES
// (the P1 current beside it), a few designs of a few milliseconds each, stored by the
// built `vivfarm study create` as a user would.
#pragma once

#include <sstream>
#include <string>

#include "launch/child_log.hpp"
#include "launch/child_process.hpp"
#include "tests/launch/scratch.hpp"

namespace vivfarm::launch_test {

struct LaunchStudy {
  int n_designs = 2;
  double t_end = 0.01;  // s
  std::string scheme = "auto";
  double dt = 0;  // s, 0 = the scheme's choice
};

inline std::string study_spec_text(const LaunchStudy& o) {
  const fs::path deck = fs::path(VIVFARM_SOURCE_DIR) / "examples/decks/p1/cable_bnes3.dat";
  std::ostringstream spec;
  spec.precision(17);
  spec << "name = \"launch-test\"\nseed = 5\ndeck = \"" << deck.string() << "\"\nmass_matching = true\n"
       << "[simulation]\nt_end = " << o.t_end << "\nscheme = \"" << o.scheme << "\"\n";
  if (o.dt > 0) spec << "dt = " << o.dt << "\n";
  spec << "[metrics]\nwindow = [0.0, " << o.t_end << "]\n[sampling]\nn_designs = " << o.n_designs << "\n";
  for (int k = 1; k <= 3; ++k)
    spec << "[[variable]]\nname = \"M" << k << "\"\ntarget = \"point." << k + 2
         << ".mass\"\nmin = 3.0\nmax = 5.0\n";
  return spec.str();
}

// Writes the spec to dir/study.toml and stores its study at dir/study.db; returns the
// database's path, or "" (and a failure) when `vivfarm study create` did not succeed.
inline fs::path stored_study(const fs::path& dir, const LaunchStudy& o) {
  const fs::path spec = dir / "study.toml";
  const fs::path db = dir / "study.db";
  std::ofstream(spec) << study_spec_text(o);
  auto log = launch::ChildLog::open(dir / "create.log");
  if (!log) {
    ADD_FAILURE() << log.error().message;
    return {};
  }
  auto create = launch::ChildProcess::start(
      VIVFARM_BIN, {"study", "create", spec.string(), "--db", db.string()}, log->fd());
  if (!create) {
    ADD_FAILURE() << create.error().message;
    return {};
  }
  std::optional<int> code;
  wait_for(
      "the end of vivfarm study create", [&] { return (code = create->poll()).has_value(); }, kSoon);
  if (code != 0) {
    ADD_FAILURE() << "vivfarm study create exited " << (code ? std::to_string(*code) : "not at all") << ":\n"
                  << file_text(log->path());
    return {};
  }
  return db;
}

}  // namespace vivfarm::launch_test
