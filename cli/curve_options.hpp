// The CURVE key options of the farm's clients (`vivfarm worker`, `vivfarm status --connect`):
// the coordinator's public key and this side's secret key (docs/protocol.md, "Keys").
#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace vivfarm::cli {

struct CurveClientArgs {
  std::string server_key;  // the coordinator's public key file
  std::string key;         // this side's secret key file
};

inline void add_curve_client_options(CLI::App* cmd, CurveClientArgs& args) {
  cmd->add_option("--server-key", args.server_key,
                  "the coordinator's public key file (COORDINATOR.pub from `vivfarm keys new`): talk CURVE, "
                  "encrypted; with --key")
      ->check(CLI::ExistingFile);
  cmd->add_option("--key", args.key,
                  "this side's secret key file (NAME.key); its public key must be in the coordinator's "
                  "--authorized-keys")
      ->check(CLI::ExistingFile);
}

}  // namespace vivfarm::cli
