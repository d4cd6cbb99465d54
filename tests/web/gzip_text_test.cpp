// Answers sent gzipped: a real gzip stream (read back with zlib), and who is sent one.
#include <gtest/gtest.h>
#include <zlib.h>

#include <string>

#include "web/gzip_text.hpp"

namespace vivfarm::web {
namespace {

std::string gunzip(const std::string& data) {
  z_stream z{};
  EXPECT_EQ(inflateInit2(&z, 15 + 16), Z_OK);
  std::string out(1 << 20, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  z.avail_in = static_cast<uInt>(data.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  EXPECT_EQ(inflate(&z, Z_FINISH), Z_STREAM_END);
  out.resize(z.total_out);
  inflateEnd(&z);
  return out;
}

TEST(GzipText, IsAGzipStreamOfTheTextAndSmallerForRepetitiveJson) {
  std::string text;
  for (int k = 0; k < 2000; ++k) text += "{\"id\":" + std::to_string(k) + ",\"n\":[0.812345,0.723456,1.01]},";
  const std::string packed = gzip_text(text);
  ASSERT_GE(packed.size(), 2u);
  EXPECT_EQ(static_cast<unsigned char>(packed[0]), 0x1f) << "gzip magic (RFC 1952)";
  EXPECT_EQ(static_cast<unsigned char>(packed[1]), 0x8b);
  EXPECT_LT(packed.size(), text.size() / 3);
  EXPECT_EQ(gunzip(packed), text);
  EXPECT_EQ(gunzip(gzip_text("")), "");
}

TEST(AcceptsGzip, ReadsTheAcceptEncodingHeaderAsBrowsersSendIt) {
  EXPECT_TRUE(accepts_gzip("gzip, deflate, br, zstd"));  // Chromium's
  EXPECT_TRUE(accepts_gzip("br;q=1.0, gzip;q=0.8, *;q=0.1"));
  EXPECT_TRUE(accepts_gzip(" gzip "));
  EXPECT_FALSE(accepts_gzip(""));
  EXPECT_FALSE(accepts_gzip("br"));
  EXPECT_FALSE(accepts_gzip("identity"));
  EXPECT_FALSE(accepts_gzip("x-gzip2, deflate"));
  EXPECT_FALSE(accepts_gzip("gzip;q=0"));
  EXPECT_FALSE(accepts_gzip("br, gzip; q=0.000"));
}

}  // namespace
}  // namespace vivfarm::web
