// `vivfarm keys new PREFIX`: a CURVE key pair (libzmq's own) as PREFIX.key (the secret) and
// PREFIX.pub (the public key), Z85 text, both mode 0600. docs/protocol.md, "Keys".
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "cli/command_registry.hpp"
#include "proto/curve_keys.hpp"

namespace vivfarm::cli {
namespace {

struct KeysArgs {
  std::string prefix;
  bool force = false;
};

int new_keys(const KeysArgs& a) {
  auto keys = proto::new_curve_key_pair();
  if (!keys) {
    std::cerr << "vivfarm keys new: " << keys.error().message << "\n";
    return kExitFailure;
  }
  if (Status written = proto::write_curve_key_files(a.prefix, *keys, a.force); !written) {
    std::cerr << "vivfarm keys new: " << written.error().message << "\n";
    return kExitFailure;
  }
  std::printf("wrote %s.key (secret: keep it private) and %s.pub; public key %s\n", a.prefix.c_str(),
              a.prefix.c_str(), keys->public_key.c_str());
  return kExitOk;
}

const RegisterCommand reg(75, "keys", [](CLI::App& app, int& exit_code) {
  auto args = std::make_shared<KeysArgs>();
  auto* cmd =
      app.add_subcommand("keys", "Make CURVE keys for an encrypted farm (coordinator, workers, status)");
  cmd->require_subcommand(1);
  auto* make = cmd->add_subcommand("new", "Write a new key pair: PREFIX.key (secret, 0600) and PREFIX.pub");
  make->add_option("prefix", args->prefix, "where to write, e.g. keys/coordinator")->required();
  make->add_flag("--force", args->force, "replace existing key files");
  make->footer(
      "The coordinator serves with its .key (--key) and admits the workers and status clients\n"
      "whose .pub lines are in its --authorized-keys file; they reach it with its .pub\n"
      "(--server-key) and their own .key (--key). Exit codes: 0 written, 1 cannot write\n"
      "(or the file exists, without --force), 2 bad arguments. See deploy/README.md.");
  make->callback([args, &exit_code] { exit_code = new_keys(*args); });
});

}  // namespace
}  // namespace vivfarm::cli
