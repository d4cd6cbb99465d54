// Content hash of a text (deck, current file): the key under which a worker
// caches what it fetched once. 64-bit FNV-1a plus the length; the worker
// checks the hash of what it receives, so a mismatch is caught, not cached.
#pragma once

#include <string>
#include <string_view>

namespace vivfarm::proto {

// "fnv1a64-<16 hex digits>-<length in bytes>"; "" for an empty text.
std::string content_hash(std::string_view text);

}  // namespace vivfarm::proto
