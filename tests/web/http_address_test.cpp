// `--http` addresses: what listens on loopback, what beyond it, and what is refused.
#include <gtest/gtest.h>

#include "web/http_address.hpp"

namespace vivfarm::web {
namespace {

TEST(HttpAddress, ABarePortListensOnTheIpv4Loopback) {
  auto a = parse_http_address("8080");
  ASSERT_TRUE(a) << a.error().message;
  EXPECT_EQ(a->host, "127.0.0.1");
  EXPECT_EQ(a->port, 8080);
  EXPECT_TRUE(a->loopback());
  EXPECT_EQ(a->text(), "127.0.0.1:8080");
}

TEST(HttpAddress, LocalhostIsTheIpv4Loopback) {
  auto a = parse_http_address("localhost:0");
  ASSERT_TRUE(a) << a.error().message;
  EXPECT_EQ(a->host, "127.0.0.1");
  EXPECT_EQ(a->port, 0);
}

TEST(HttpAddress, TheWhole127NetworkAndIpv6OneAreLoopback) {
  for (const char* text : {"127.0.0.1:1", "127.255.0.9:1", "[::1]:1"}) {
    auto a = parse_http_address(text);
    ASSERT_TRUE(a) << text << ": " << a.error().message;
    EXPECT_TRUE(a->loopback()) << text;
  }
  auto v6 = parse_http_address("[::1]:8080");
  EXPECT_EQ(v6->text(), "[::1]:8080");
}

TEST(HttpAddress, AllInterfacesAndOtherAddressesAreNotLoopback) {
  for (const char* text : {"0.0.0.0:8080", "[::]:8080", "10.1.2.3:8080", "128.0.0.1:80", "[fe80::1]:80",
                           "[::ffff:127.0.0.1]:80"}) {
    auto a = parse_http_address(text);
    ASSERT_TRUE(a) << text << ": " << a.error().message;
    EXPECT_FALSE(a->loopback()) << text;
  }
}

TEST(HttpAddress, RefusesHostNamesBadPortsAndBareIpv6NamingTheOption) {
  for (const char* text : {"", "example.org:80", "127.0.0.1:", "127.0.0.1:65536", "127.0.0.1:8o", ":80",
                           "::1:80", "[::1]", "[::1]80", "[nonsense]:80", "123456", "1.2.3:80"}) {
    auto a = parse_http_address(text);
    EXPECT_FALSE(a) << "'" << text << "' was taken as " << (a ? a->text() : "");
    if (!a) {
      EXPECT_NE(a.error().message.find("--http"), std::string::npos) << a.error().message;
    }
  }
}

}  // namespace
}  // namespace vivfarm::web
