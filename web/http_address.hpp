// Where the live page listens (`--http ADDR:PORT`): an IP address and a port. A bare PORT
// or localhost means the IPv4 loopback, 127.0.0.1; the page listens beyond this machine
// only when the address says so (0.0.0.0, ::, or an interface's own address).
#pragma once

#include <string>
#include <string_view>

#include "base/expected.hpp"

namespace vivfarm::web {

struct HttpAddress {
  std::string host;  // an IPv4 or IPv6 literal, without brackets
  int port = 0;      // 0: any free port (the server says which once bound)
  bool ipv6() const { return host.find(':') != std::string::npos; }
  // 127.0.0.0/8 or ::1: reachable from this machine only.
  bool loopback() const;
  // "127.0.0.1:8080", "[::1]:8080"
  std::string text() const;
};

// "8080", "127.0.0.1:8080", "localhost:8080", "0.0.0.0:0", "[::1]:8080". Host names other
// than localhost are refused: whether they reach beyond this machine is not known here.
Expected<HttpAddress> parse_http_address(std::string_view text);

}  // namespace vivfarm::web
