// Subcommands of `vivfarm` register themselves from their own files, so each
// command lives beside nothing else. Order sets the place in --help.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "base/expected.hpp"

namespace CLI {
class App;
}

namespace vivfarm::cli {

// Adds a subcommand to `app`; returns the exit code through the callback it sets.
using CommandSetup = std::function<void(CLI::App& app, int& exit_code)>;

struct CommandEntry {
  int order;
  std::string name;
  CommandSetup setup;
};

std::vector<CommandEntry>& command_registry();

struct RegisterCommand {
  RegisterCommand(int order, std::string name, CommandSetup setup) {
    command_registry().push_back({order, std::move(name), std::move(setup)});
  }
};

// Exit codes shared by every subcommand (documented in README "Exit codes").
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;   // runtime failure (I/O, network, database)
inline constexpr int kExitBadInput = 2;  // bad arguments, deck, spec or file
inline constexpr int kExitDiverged = 3;  // the simulation blew up

// A study database that cannot be opened: bad input (2), unless the machine failed (1).
inline int exit_for_open(const Error& error) { return error.io_failure ? kExitFailure : kExitBadInput; }

}  // namespace vivfarm::cli
