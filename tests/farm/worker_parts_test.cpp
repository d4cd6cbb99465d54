// The worker's pure parts: its reconnect back-off and its text cache.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "proto/content_hash.hpp"
#include "worker/reconnect_backoff.hpp"
#include "worker/text_cache.hpp"

namespace vivfarm::worker {
namespace {

using std::chrono::milliseconds;

TEST(ReconnectBackoff, DoublesFromMinToMaxAndResets) {
  ReconnectBackoff b(milliseconds(100), milliseconds(700));
  EXPECT_EQ(b.next(), milliseconds(100));
  EXPECT_EQ(b.next(), milliseconds(200));
  EXPECT_EQ(b.next(), milliseconds(400));
  EXPECT_EQ(b.next(), milliseconds(700));  // 800 capped at max
  EXPECT_EQ(b.next(), milliseconds(700));
  b.reset();
  EXPECT_EQ(b.next(), milliseconds(100));
}

std::string example_deck() {
  std::ifstream in(std::filesystem::path(VIVFARM_SOURCE_DIR) / "examples/decks/p1/cable_bnes3.dat");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(TextCache, KeepsOnlyTextsMatchingTheirHashAndParsesOnce) {
  TextCache cache;
  const std::string deck = example_deck();
  ASSERT_FALSE(deck.empty());
  const std::string hash = proto::content_hash(deck);
  EXPECT_FALSE(cache.has(hash));
  EXPECT_FALSE(cache.store(hash, deck + " "));  // one byte more: another text
  EXPECT_FALSE(cache.has(hash));
  EXPECT_TRUE(cache.store(hash, deck));
  EXPECT_TRUE(cache.has(hash));
  auto first = cache.deck(hash);
  ASSERT_TRUE(first) << first.error().message;
  auto second = cache.deck(hash);
  ASSERT_TRUE(second);
  EXPECT_EQ(first->get(), second->get());  // the same parsed deck, shared
  EXPECT_GT((*first)->lines.size(), 0u);
}

TEST(TextCache, StillWaterNeedsNoTextAndABadDeckStaysAnError) {
  TextCache cache;
  EXPECT_TRUE(cache.has(""));
  auto still = cache.current("", 0);
  ASSERT_TRUE(still);
  EXPECT_TRUE((*still)->is_still());
  const std::string junk = "this is not a MoorDyn deck\n";
  ASSERT_TRUE(cache.store(proto::content_hash(junk), junk));
  EXPECT_FALSE(cache.deck(proto::content_hash(junk)));
  EXPECT_FALSE(cache.deck("fnv1a64-0000000000000000-1"));  // never fetched
}

}  // namespace
}  // namespace vivfarm::worker
