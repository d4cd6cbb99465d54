// The shared secret a coordinator asks of its workers (docs/protocol.md, "Token"): from
// --token-file, else from the environment variable VIVFARM_TOKEN, else none. It never goes
// on a command line, where other users of the machine could read it.
#pragma once

#include <cstdlib>
#include <fstream>
#include <random>
#include <string>

#include "base/expected.hpp"

namespace vivfarm::cli {

inline constexpr const char* kTokenVariable = "VIVFARM_TOKEN";

// Blanks, CRs and newlines at either end do not count, from a file or the environment alike.
inline std::string trimmed(std::string token) {
  const auto blank = [](char c) { return c == '\r' || c == '\n' || c == ' ' || c == '\t'; };
  while (!token.empty() && blank(token.back())) token.pop_back();
  std::size_t first = 0;
  while (first < token.size() && blank(token[first])) ++first;
  return token.substr(first);
}

inline Expected<std::string> study_token(const std::string& token_file) {
  if (token_file.empty()) {
    const char* env = std::getenv(kTokenVariable);
    const std::string set = env != nullptr ? env : "";
    // Set but blank would be no token at all, so any worker would get cases: a mistake, said.
    if (!set.empty() && trimmed(set).empty())
      return Error{std::string(kTokenVariable) +
                   " holds only blanks; unset it for no token, or give a secret"};
    return trimmed(set);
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
