#include "proto/content_hash.hpp"

#include <cstdint>
#include <cstdio>

namespace vivfarm::proto {

std::string content_hash(std::string_view text) {
  if (text.empty()) return {};
  // FNV-1a parameters from the reference definition (offset basis, prime).
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return "fnv1a64-" + std::string(hex) + "-" + std::to_string(text.size());
}

}  // namespace vivfarm::proto
