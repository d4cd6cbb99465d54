#include "web/live_server.hpp"

#include <httplib.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "coordinator/status_client.hpp"
#include "storage/study_db.hpp"
#include "study/study_definition.hpp"
#include "web/gzip_text.hpp"
#include "web/live_page.hpp"
#include "web/status_document.hpp"

namespace vivfarm::web {
namespace {

using Clock = std::chrono::steady_clock;

// Compares in time that depends on the lengths only, not on where the texts differ.
bool same_secret(const std::string& given, const std::string& token) {
  if (given.size() != token.size()) return false;
  unsigned char differ = 0;
  for (std::size_t k = 0; k < token.size(); ++k) differ |= static_cast<unsigned char>(given[k] ^ token[k]);
  return differ == 0;
}

std::int64_t epoch_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// The Host header's name, without its port: "127.0.0.1", "localhost", "::1".
std::string host_name(const std::string& host) {
  if (!host.empty() && host.front() == '[') {
    const auto close = host.find(']');
    return close == std::string::npos ? host : host.substr(1, close - 1);
  }
  const auto colon = host.find(':');
  return colon == std::string::npos ? host : host.substr(0, colon);
}

bool loopback_host(const std::string& host) {
  const std::string name = host_name(host);
  if (name == "localhost") return true;
  auto parsed = parse_http_address((name.find(':') != std::string::npos ? "[" + name + "]" : name) + ":0");
  return parsed && parsed->loopback();
}

// Headers on every answer: nothing cached, nothing fetched from elsewhere, no referrer (the
// page's address may hold the token).
void common_headers(httplib::Response& res) {
  res.set_header("Cache-Control", "no-store");
  res.set_header("X-Content-Type-Options", "nosniff");
  res.set_header("Referrer-Policy", "no-referrer");
  res.set_header("X-Frame-Options", "DENY");
}

// A body as sent: as it is, and gzipped for a client that takes gzip.
struct Body {
  std::shared_ptr<const std::string> plain;
  std::shared_ptr<const std::string> gzip;  // empty when zlib failed
};

Body body_of(std::string text) {
  auto plain = std::make_shared<const std::string>(std::move(text));
  return {plain, std::make_shared<const std::string>(gzip_text(*plain))};
}

// Sent byte for byte (a sized content provider, which the library does not compress again).
void send(const httplib::Request& req, httplib::Response& res, const Body& body, const std::string& type) {
  res.set_header("Vary", "Accept-Encoding");
  std::shared_ptr<const std::string> bytes = body.plain;
  if (!body.gzip->empty() && accepts_gzip(req.get_header_value("Accept-Encoding"))) {
    bytes = body.gzip;
    res.set_header("Content-Encoding", "gzip");
  }
  res.set_content_provider(bytes->size(), type,
                           [bytes](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
                             return sink.write(bytes->data() + offset, length);
                           });
}

}  // namespace

std::string local_endpoint_of(const std::string& endpoint) {
  for (const auto& [any, local] : {std::pair<std::string, std::string>{"tcp://0.0.0.0:", "tcp://127.0.0.1:"},
                                   {"tcp://[::]:", "tcp://[::1]:"}}) {
    if (endpoint.rfind(any, 0) == 0) return local + endpoint.substr(any.size());
  }
  return endpoint;
}

struct LiveServer::Impl {
  LiveServerConfig config;
  httplib::Server http;
  std::thread thread;
  int port = 0;
  std::string url;

  Body page;  // built once

  std::mutex document_mutex;  // guards what follows
  std::optional<storage::StudyDb> db;
  Body document;
  Clock::time_point document_at{};
  Clock::duration document_took{};  // to build the last one
  bool have_document = false;
  std::set<std::string> readers;  // remote addresses served a status so far, each logged once

  bool authorised(const httplib::Request& req) const {
    if (config.token.empty()) return true;
    const std::string bearer = "Bearer ";
    const std::string header = req.get_header_value("Authorization");
    if (header.rfind(bearer, 0) == 0 && same_secret(header.substr(bearer.size()), config.token)) return true;
    return req.has_param("token") && same_secret(req.get_param_value("token"), config.token);
  }

  // Refuses a request before it is routed: a Host that is not this loopback server's, a
  // missing or wrong token. Returns true when it has answered.
  bool refuse(const httplib::Request& req, httplib::Response& res) const {
    common_headers(res);
    if (config.address.loopback() && !loopback_host(req.get_header_value("Host"))) {
      spdlog::warn("live page: refused {} {} from {}: Host '{}' is not loopback", req.method, req.path,
                   req.remote_addr, req.get_header_value("Host"));
      res.status = 403;
      res.set_content(
          "vivfarm live page: this server listens on loopback and answers only requests for "
          "127.0.0.1, [::1] or localhost\n",
          "text/plain; charset=utf-8");
      return true;
    }
    if (authorised(req)) return false;
    spdlog::warn("live page: refused {} {} from {}: no token, or a wrong one", req.method, req.path,
                 req.remote_addr);
    res.status = 401;
    res.set_header("WWW-Authenticate", "Bearer realm=\"vivfarm study\"");
    res.set_content(
        "vivfarm live page: this study has a token; open the page as " + url +
            "?token=TOKEN (the secret in the coordinator's --token-file or VIVFARM_TOKEN), or send "
            "it as 'Authorization: Bearer TOKEN'\n",
        "text/plain; charset=utf-8");
    return true;
  }

  // The status document, rebuilt when older than max_age or than 5 times what the last one
  // took to build: however many look, and however large the study, building it takes at most
  // a sixth of one thread's time.
  Body status_now(const std::string& remote) {
    std::lock_guard<std::mutex> lock(document_mutex);
    if (readers.insert(remote).second) spdlog::info("live page: serving the study's status to {}", remote);
    const Clock::time_point now = Clock::now();
    const Clock::duration fresh = std::max<Clock::duration>(config.max_age, 5 * document_took);
    if (have_document && now - document_at < fresh) return document;
    std::string text;
    CoordinatorReading live;
    live.endpoint = config.coordinator_endpoint;
    auto reply = coordinator::request_live_status(local_endpoint_of(config.coordinator_endpoint),
                                                  config.status_timeout, config.status_keys);
    if (reply) {
      live.reply = std::move(*reply);
    } else {
      live.error = reply.error().message;
    }
    if (!db) {
      auto opened = storage::StudyDb::open_read_only(config.db_path);
      if (opened) db.emplace(std::move(*opened));
      if (!opened)
        text = status_document_without_study(live, config.db_path, opened.error().message, epoch_ms());
    }
    if (db) {
      auto snapshot = db->load_snapshot();
      if (snapshot) {
        study::name_stored_definition(snapshot->definition);
        text = status_document(*snapshot, live, config.db_path, epoch_ms());
      } else {
        text = status_document_without_study(live, config.db_path, snapshot.error().message, epoch_ms());
        db.reset();  // opened again next time
      }
    }
    document = body_of(std::move(text));
    document_at = Clock::now();
    document_took = document_at - now;
    have_document = true;
    return document;
  }
};

LiveServer::LiveServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
LiveServer::~LiveServer() { stop(); }

Expected<std::unique_ptr<LiveServer>> LiveServer::start(const LiveServerConfig& config) {
  if (!config.address.loopback() && config.token.empty())
    return Error{"live page on " + config.address.text() +
                 ": an address beyond loopback needs the study's token, and this study has none"};
  auto impl = std::make_unique<Impl>();
  impl->config = config;
  Impl* self = impl.get();
  httplib::Server& http = impl->http;
  http.new_task_queue = [] { return new httplib::ThreadPool(2); };
  http.set_keep_alive_max_count(100);
  http.set_read_timeout(5, 0);
  http.set_write_timeout(5, 0);
  http.set_payload_max_length(64 * 1024);
  http.set_pre_routing_handler([self](const httplib::Request& req, httplib::Response& res) {
    return self->refuse(req, res) ? httplib::Server::HandlerResponse::Handled
                                  : httplib::Server::HandlerResponse::Unhandled;
  });
  impl->page = body_of(std::string(live_page_html()));
  http.Get("/", [self](const httplib::Request& req, httplib::Response& res) {
    res.set_header("Content-Security-Policy",
                   "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; "
                   "connect-src 'self'; img-src data:; base-uri 'none'; form-action 'none'");
    send(req, res, self->page, "text/html; charset=utf-8");
  });
  http.Get("/status.json", [self](const httplib::Request& req, httplib::Response& res) {
    send(req, res, self->status_now(req.remote_addr), "application/json");
  });
  http.set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, const std::exception_ptr& error) {
        std::string what = "unknown error";
        try {
          if (error) std::rethrow_exception(error);
        } catch (const std::exception& e) {
          what = e.what();
        } catch (...) {
        }
        res.status = 500;
        res.set_content("vivfarm live page: " + what + "\n", "text/plain; charset=utf-8");
      });

  const std::string& host = config.address.host;
  if (config.address.port == 0) {
    impl->port = http.bind_to_any_port(host);
    if (impl->port <= 0)
      return Error{"live page: cannot listen on " + config.address.text() + " (any free port)"};
  } else {
    if (!http.bind_to_port(host, config.address.port))
      return Error{"live page: cannot listen on " + config.address.text() +
                   " (in use, or not an address of this machine)"};
    impl->port = config.address.port;
  }
  HttpAddress bound = config.address;
  bound.port = impl->port;
  impl->url = "http://" + bound.text() + "/";
  impl->thread = std::thread([self] { self->http.listen_after_bind(); });
  // stop() takes effect only once the server runs: wait for it here, so it always does.
  const auto deadline = Clock::now() + std::chrono::seconds(10);
  while (!http.is_running() && Clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  if (!http.is_running()) {
    // Its thread may still start serving on it: the server is left to it, never freed under it.
    impl->thread.detach();
    static_cast<void>(impl.release());
    return Error{"live page: the server on " + bound.text() + " did not start within 10 s"};
  }
  return std::unique_ptr<LiveServer>(new LiveServer(std::move(impl)));
}

void LiveServer::stop() {
  if (!impl_ || !impl_->thread.joinable()) return;
  impl_->http.stop();
  impl_->thread.join();
}

const std::string& LiveServer::url() const { return impl_->url; }
int LiveServer::port() const { return impl_->port; }

}  // namespace vivfarm::web
