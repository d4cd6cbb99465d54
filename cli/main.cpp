// vivfarm: one program, one subcommand per job (simulate, study, run, ...).
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <string>

#include "base/version.hpp"
#include "cli/command_registry.hpp"

namespace vivfarm::cli {
std::vector<CommandEntry>& command_registry() {
  static std::vector<CommandEntry> entries;
  return entries;
}
}  // namespace vivfarm::cli

int main(int argc, char** argv) {
  using namespace vivfarm::cli;
  // Log lines go to stderr, so that stdout holds only what a command prints
  // (one JSON object with --json, a CSV to '-').
  spdlog::set_default_logger(
      std::make_shared<spdlog::logger>("", std::make_shared<spdlog::sinks::stderr_color_sink_mt>()));
  CLI::App app{"vivfarm: VIV of subsea cables with BNES attachments, simulated and optimised as a job farm"};
  app.require_subcommand(1);
  app.fallthrough();  // --log-level after the command too (the commands, made below, inherit it)
  app.set_version_flag("--version",
                       std::string("vivfarm ") + vivfarm::kVersion + " (git " + vivfarm::kGitRevision + ")");
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));

  auto& entries = command_registry();
  std::sort(entries.begin(), entries.end(),
            [](const CommandEntry& a, const CommandEntry& b) { return a.order < b.order; });
  int exit_code = kExitOk;
  for (auto& entry : entries) entry.setup(app, exit_code);

  app.parse_complete_callback([&] { spdlog::set_level(spdlog::level::from_str(log_level)); });
  // A first word that names no command: CLI11 says only "A subcommand is required".
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word == "--log-level") {
      ++i;
      continue;
    }
    // Another option before the command: CLI11 names it if it is wrong.
    if (word.rfind("--log-level=", 0) == 0) continue;
    if (!word.empty() && word[0] == '-') break;
    const bool known =
        std::any_of(entries.begin(), entries.end(), [&](const CommandEntry& e) { return e.name == word; });
    if (!known) {
      std::string names;
      for (const auto& e : entries)  // "case series" adds to a group: not a command of its own
        if (e.name.find(' ') == std::string::npos) names += (names.empty() ? "" : ", ") + e.name;
      std::cerr << "vivfarm: unknown command '" << word << "' (commands: " << names
                << "; see vivfarm --help)\n";
      return kExitBadInput;
    }
    // A group (study, case, export): its next word must name one of its commands.
    const std::vector<CLI::App*> inner = app.get_subcommand(word)->get_subcommands({});
    if (!inner.empty() && i + 1 < argc && argv[i + 1][0] != '-') {
      const std::string next = argv[i + 1];
      if (std::none_of(inner.begin(), inner.end(),
                       [&](const CLI::App* c) { return c->get_name() == next; })) {
        std::string names;
        for (const CLI::App* c : inner) names += (names.empty() ? "" : ", ") + c->get_name();
        std::cerr << "vivfarm " << word << ": unknown command '" << next << "' (commands: " << names
                  << "; see vivfarm " << word << " --help)\n";
        return kExitBadInput;
      }
    }
    break;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitBadInput;
  } catch (const std::exception& e) {
    // Every expected failure is a value with a message; this is a fault, said plainly.
    std::cerr << "vivfarm: internal error: " << e.what() << "\n";
    return kExitFailure;
  }
  // What a command printed must have reached stdout (a full disk, a closed pipe).
  std::cout.flush();
  errno = 0;
  const bool flushed = std::fflush(stdout) == 0;
  const int flush_errno = errno;  // the reason only when this flush failed; an earlier one is not known
  if (!flushed || std::ferror(stdout) != 0 || !std::cout) {
    std::cerr << "vivfarm: cannot write to standard output"
              << (!flushed && flush_errno != 0 ? std::string(": ") + std::strerror(flush_errno)
                                               : std::string(""))
              << "\n";
    if (exit_code == kExitOk) return kExitFailure;
  }
  return exit_code;
}
