// The shared secret a coordinator asks of its workers (docs/protocol.md, "Token"): from
// --token-file, else from the environment variable VIVFARM_TOKEN, else none. It never goes
// on a command line, where other users of the machine could read it.
#pragma once

#include <cstdlib>
#include <fstream>
#include <random>
#include <string>

#include "common/expected.hpp"

namespace vivfarm::cli {

inline constexpr const char* kTokenVariable = "VIVFARM_TOKEN";

// Blanks and a CR at the end do not count, from a file or the environment alike.
inline std::string trimmed(std::string token) {
  while (!token.empty() && (token.back() == '\r' || token.back() == ' ' || token.back() == '\t')) token.pop_back();
  return token;
}

inline Expected<std::string> study_token(const std::string& token_file) {
  if (token_file.empty()) {
    const char* env = std::getenv(kTokenVariable);
    return trimmed(env != nullptr ? env : "");
  }
  std::ifstream in(token_file);
  if (!in) return Error{"token file " + token_file + ": cannot open it"};
  std::string token;
  std::getline(in, token);
  token = trimmed(token);
  if (token.empty()) return Error{"token file " + token_file + ": its first line is empty"};
  return token;
}

// 128 random bits as 32 hex digits, for a study run on one machine.
inline std::string new_token() {
  std::random_device random;
  static const char* const kHex = "0123456789abcdef";
  std::string out;
  for (int i = 0; i < 8; ++i) {
    const unsigned v = random() & 0xffffu;
    for (int k = 12; k >= 0; k -= 4) out.push_back(kHex[(v >> k) & 0xfu]);
  }
  return out;
}

}  // namespace vivfarm::cli
