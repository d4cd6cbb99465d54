// Validators for ZeroMQ endpoints given on the command line: tcp://HOST:PORT (a bind may take
// any free port with *), or ipc://PATH. ZeroMQ itself only says "Invalid argument".
#pragma once

#include <CLI/CLI.hpp>

#include <cctype>
#include <string>

namespace vivfarm::cli {

inline CLI::Validator zmq_endpoint(bool bind) {
  const std::string expected = bind ? "tcp://HOST:PORT (PORT a number or * for any free port), or ipc://PATH"
                                    : "tcp://HOST:PORT (PORT a number), or ipc://PATH";
  return CLI::Validator(
      [bind, expected](std::string& text) -> std::string {
        const std::string bad = "expected " + expected + ", got '" + text + "'";
        if (text.rfind("ipc://", 0) == 0) return text.size() > 6 ? std::string() : bad;
        if (text.rfind("tcp://", 0) != 0) return bad;
        const auto colon = text.rfind(':');
        if (colon <= 6 || colon + 1 >= text.size()) return bad;  // no host, or no port
        if (!bind && text.substr(6, colon - 6) == "*")
          return bad;  // "all interfaces" is a bind's, not a peer
        const std::string port = text.substr(colon + 1);
        if (port == "*") return bind ? std::string() : bad;
        if (port.size() > 5) return bad;
        for (char c : port)
          if (!std::isdigit(static_cast<unsigned char>(c))) return bad;
        const long n = std::stol(port);
        return n >= (bind ? 0 : 1) && n <= 65535 ? std::string()
                                                 : bad;  // a bind on port 0 takes any free port
      },
      bind ? "ENDPOINT (bind)" : "ENDPOINT");
}

}  // namespace vivfarm::cli
