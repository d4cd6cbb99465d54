// The live page's HTTP server (docs/live-page.md): `/` the page, `/status.json` the study's
// status (web/status_document.hpp). It runs beside a coordinator and never touches it: it
// asks the coordinator's own status socket, as `vivfarm status --connect` does, and reads
// the study database read-only, as `vivfarm status --db` does.
//
// Threads: start() binds and serves on threads of its own (two at most); the object may be
// stopped and destroyed from the thread that started it. Requests are answered one at a
// time from a document rebuilt at most once per LiveServerConfig::max_age, so a page left
// open by many people costs the coordinator one status request and one database read per
// max_age.
//
// Access: with a token, every request must carry it, as `Authorization: Bearer TOKEN` or
// `?token=TOKEN`; without one, the server refuses to listen beyond loopback. Listening on
// loopback, it answers only requests whose Host is a loopback address or localhost, so
// that a web site cannot read it through a name that resolves to 127.0.0.1.
#pragma once

#include <chrono>
#include <memory>
#include <string>

#include "base/expected.hpp"
#include "proto/curve_keys.hpp"
#include "web/http_address.hpp"

namespace vivfarm::web {

struct LiveServerConfig {
  HttpAddress address;                 // where to listen; port 0 takes a free port
  std::string token;                   // the study's shared secret; "" = none
  std::string db_path;                 // the study database, opened read-only
  std::string coordinator_endpoint;    // the coordinator's bound endpoint (Coordinator::endpoint())
  proto::CurveClientKeys status_keys;  // when the coordinator serves CURVE: a key pair it admits
  std::chrono::milliseconds status_timeout{1000};  // for the coordinator's answer
  std::chrono::milliseconds max_age{1000};         // a document is served again for this long
};

class LiveServer {
 public:
  // Binds and starts serving. Refused: a non-loopback address without a token, an address
  // that cannot be bound (in use, not this machine's).
  static Expected<std::unique_ptr<LiveServer>> start(const LiveServerConfig& config);
  ~LiveServer();  // stops
  LiveServer(const LiveServer&) = delete;
  LiveServer& operator=(const LiveServer&) = delete;

  // Stops listening and waits for the serving threads; a request under way is finished.
  void stop();
  // http://HOST:PORT/ with the port bound; without the token.
  const std::string& url() const;
  int port() const;

 private:
  struct Impl;
  explicit LiveServer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// The address a status client on this machine reaches `endpoint` (a bound ZeroMQ
// endpoint) by: tcp://0.0.0.0:P and tcp://[::]:P, bound on every interface, by loopback.
std::string local_endpoint_of(const std::string& endpoint);

}  // namespace vivfarm::web
