// A set of case ids at one bit a case: which cases of a study are final, for a coordinator
// that holds only the cases in flight. A study's ids run from 0 up (study::create_study), so
// the bits run from 0 to the largest id held: 125 kB for a study of a million cases. An id
// outside that dense range (negative, or past kDenseIds) is held in a plain set instead, so
// that a stray id never makes the bits grow.
#pragma once

#include <cstddef>
#include <cstdint>
#include <set>
#include <vector>

namespace vivfarm::coordinator {

class CaseIdSet {
 public:
  // Ids below this are bits (8 MiB of them at most); others are kept one by one.
  static constexpr std::int64_t kDenseIds = std::int64_t{1} << 26;

  void insert(std::int64_t id) {
    if (!dense(id)) {
      sparse_.insert(id);
      return;
    }
    const std::size_t word = static_cast<std::size_t>(id) / 64;
    if (word >= words_.size()) words_.resize(word + 1, 0);
    words_[word] |= bit(id);
  }
  bool contains(std::int64_t id) const {
    if (!dense(id)) return sparse_.count(id) != 0;
    const std::size_t word = static_cast<std::size_t>(id) / 64;
    return word < words_.size() && (words_[word] & bit(id)) != 0;
  }
  // What the set takes, for the memory figures (the sparse ids at a set node's usual cost).
  std::size_t bytes() const { return words_.size() * sizeof(std::uint64_t) + sparse_.size() * 48; }

 private:
  static bool dense(std::int64_t id) { return id >= 0 && id < kDenseIds; }
  static std::uint64_t bit(std::int64_t id) {
    return std::uint64_t{1} << (static_cast<std::uint64_t>(id) % 64);
  }

  std::vector<std::uint64_t> words_;
  std::set<std::int64_t> sparse_;
};

}  // namespace vivfarm::coordinator
