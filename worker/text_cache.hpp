// The deck and current texts a worker fetched, by content hash, and what they
// parse to. Each text is fetched once and parsed once (a parse error is kept
// too), then shared read-only by every case that uses it. Main thread only.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <utility>

#include "base/expected.hpp"
#include "solver/current/current_field.hpp"
#include "solver/deck/deck.hpp"

namespace vivfarm::worker {

class TextCache {
 public:
  // "" (no text) counts as present: a still-water current.
  bool has(const std::string& hash) const;
  // Keeps `text` if its content hash is `hash`; false (nothing kept) otherwise.
  bool store(const std::string& hash, std::string text);

  Expected<std::shared_ptr<const deck::Deck>> deck(const std::string& hash);
  Expected<std::shared_ptr<const current::CurrentField>> current(const std::string& hash, int kind);

  std::size_t size() const { return texts_.size(); }

 private:
  // Beyond this many texts (many studies served over time) the cache starts
  // afresh; anything still needed is fetched again.
  static constexpr std::size_t kMaxTexts = 64;

  std::map<std::string, std::string> texts_;
  std::map<std::string, Expected<std::shared_ptr<const deck::Deck>>> decks_;
  std::map<std::pair<std::string, int>, Expected<std::shared_ptr<const current::CurrentField>>> currents_;
};

}  // namespace vivfarm::worker
