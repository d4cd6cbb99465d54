#include "worker/text_cache.hpp"

#include "proto/content_hash.hpp"
#include "solver/current/current_reader.hpp"
#include "solver/deck/deck_reader.hpp"

namespace vivfarm::worker {

bool TextCache::has(const std::string& hash) const { return hash.empty() || texts_.count(hash) != 0; }

bool TextCache::store(const std::string& hash, std::string text) {
  if (proto::content_hash(text) != hash) return false;
  if (texts_.size() >= kMaxTexts) {
    texts_.clear();
    decks_.clear();
    currents_.clear();
  }
  texts_[hash] = std::move(text);
  return true;
}

Expected<std::shared_ptr<const deck::Deck>> TextCache::deck(const std::string& hash) {
  auto cached = decks_.find(hash);
  if (cached != decks_.end()) return cached->second;
  auto text = texts_.find(hash);
  if (text == texts_.end()) return Error{"deck " + hash + " was never fetched"};
  auto parsed = deck::read_deck_text(text->second, "deck " + hash);
  Expected<std::shared_ptr<const deck::Deck>> entry =
      parsed ? Expected<std::shared_ptr<const deck::Deck>>(
                   std::make_shared<const deck::Deck>(std::move(*parsed)))
             : Expected<std::shared_ptr<const deck::Deck>>(parsed.error());
  decks_.emplace(hash, entry);
  return entry;
}

Expected<std::shared_ptr<const current::CurrentField>> TextCache::current(const std::string& hash, int kind) {
  using Entry = Expected<std::shared_ptr<const current::CurrentField>>;
  const auto key = std::make_pair(hash, kind);
  auto cached = currents_.find(key);
  if (cached != currents_.end()) return cached->second;
  Entry entry = Error{""};
  if (hash.empty() || kind == 0) {
    entry = std::make_shared<const current::CurrentField>();
  } else {
    auto text = texts_.find(hash);
    if (text == texts_.end()) return Error{"current " + hash + " was never fetched"};
    auto parsed = current::read_current_text(text->second, kind, "current " + hash);
    entry = parsed ? Entry(std::make_shared<const current::CurrentField>(std::move(*parsed)))
                   : Entry(parsed.error());
  }
  currents_.emplace(key, entry);
  return entry;
}

}  // namespace vivfarm::worker
