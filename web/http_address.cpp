#include "web/http_address.hpp"

#include <arpa/inet.h>

#include <cctype>
#include <cstring>

namespace vivfarm::web {
namespace {

bool is_ipv4(const std::string& host) {
  in_addr parsed{};
  return inet_pton(AF_INET, host.c_str(), &parsed) == 1;
}

bool is_ipv6(const std::string& host) {
  in6_addr parsed{};
  return inet_pton(AF_INET6, host.c_str(), &parsed) == 1;
}

}  // namespace

bool HttpAddress::loopback() const {
  if (is_ipv4(host)) {
    in_addr parsed{};
    inet_pton(AF_INET, host.c_str(), &parsed);
    return (ntohl(parsed.s_addr) >> 24) == 127;
  }
  in6_addr parsed{};
  if (inet_pton(AF_INET6, host.c_str(), &parsed) != 1) return false;
  return IN6_IS_ADDR_LOOPBACK(&parsed);
}

std::string HttpAddress::text() const {
  return (ipv6() ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

Expected<HttpAddress> parse_http_address(std::string_view text) {
  const std::string given(text);
  const auto bad = [&](const std::string& why) {
    return Error{"--http '" + given + "': " + why +
                 " (expected PORT, ADDRESS:PORT or [IPV6]:PORT, ADDRESS an IP address or localhost)"};
  };
  std::string host = "127.0.0.1";
  std::string port_text = given;
  if (!given.empty() && given.front() == '[') {
    const auto close = given.find(']');
    if (close == std::string::npos || close + 1 >= given.size() || given[close + 1] != ':')
      return bad("an IPv6 address in brackets needs :PORT after it");
    host = given.substr(1, close - 1);
    port_text = given.substr(close + 2);
    if (!is_ipv6(host)) return bad("'" + host + "' is not an IPv6 address");
  } else if (const auto colon = given.rfind(':'); colon != std::string::npos) {
    host = given.substr(0, colon);
    port_text = given.substr(colon + 1);
    if (host.find(':') != std::string::npos) return bad("write an IPv6 address in brackets");
    if (host == "localhost") host = "127.0.0.1";
    if (!is_ipv4(host)) return bad("'" + host + "' is not an IPv4 address");
  }
  if (port_text.empty() || port_text.size() > 5) return bad("no port number");
  for (char c : port_text)
    if (!std::isdigit(static_cast<unsigned char>(c))) return bad("'" + port_text + "' is not a port number");
  const int port = std::stoi(port_text);
  if (port > 65535) return bad("port " + port_text + " is above 65535");
  return HttpAddress{host, port};
}

}  // namespace vivfarm::web
