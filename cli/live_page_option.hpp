// `--http ADDR:PORT` of `vivfarm coordinator` and `vivfarm run`: the study's live page
// beside the coordinator (docs/live-page.md). Off unless asked; a bare PORT listens on
// loopback; beyond loopback only for a study with a token.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "base/expected.hpp"
#include "cli/number_checks.hpp"
#include "cli/output_guard.hpp"
#include "web/http_address.hpp"
#include "web/live_server.hpp"

namespace vivfarm::cli {

inline constexpr const char* kHttpOptionHelp =
    "serve the study's live page over HTTP at [ADDRESS:]PORT (a bare PORT or localhost: 127.0.0.1; PORT 0: "
    "any free port). An address beyond loopback needs the study's token, which every request must then "
    "carry (?token=TOKEN or 'Authorization: Bearer TOKEN'); docs/live-page.md";

struct LivePageOption {
  std::string http;      // [ADDRESS:]PORT; "" = no page
  std::string url_file;  // where the page's address is written once it listens; "" = nowhere

  void add_to(CLI::App* cmd, bool with_url_file) {
    cmd->add_option("--http", http, kHttpOptionHelp)->type_name("[ADDR:]PORT");
    if (with_url_file)
      cmd->add_option(
             "--http-url-file", url_file,
             "also write the live page's address (http://ADDRESS:PORT/, without the token) to this file "
             "once it listens, before the endpoint file")
          ->check(file_name("a file name"));
  }

  // "" when the page may be served (or none is asked); else why not, for the user. `inputs`
  // are the files the command reads (output_guard.hpp), which the url file must not be.
  std::string check(const std::string& token,
                    const std::vector<std::pair<std::string, std::string>>& inputs) const {
    if (http.empty()) return {};
    if (std::string why = overwrites_input("--http-url-file", url_file, inputs); !why.empty()) return why;
    auto address = web::parse_http_address(http);
    if (!address) return address.error().message;
    if (!address->loopback() && token.empty())
      return "--http " + http + " listens beyond this machine (" + address->host +
             " is not a loopback address) and this study has no token: give it one (--token-file FILE, or "
             "the VIVFARM_TOKEN environment variable), or listen on loopback (--http 127.0.0.1:" +
             std::to_string(address->port) + ")";
    return {};
  }

  // Starts the page beside the coordinator bound at `endpoint`, says where on stdout and in
  // url_file; nullptr when no page is asked. `check` must have passed. `status_keys`: the
  // page's own key pair, when the coordinator serves CURVE and admits it.
  Expected<std::unique_ptr<web::LiveServer>> start(const std::string& token, const std::string& db,
                                                   const std::string& endpoint,
                                                   const proto::CurveClientKeys& status_keys = {}) const {
    if (http.empty()) return std::unique_ptr<web::LiveServer>();
    auto address = web::parse_http_address(http);
    if (!address) return address.error();
    web::LiveServerConfig config;
    config.address = *address;
    config.token = token;
    config.db_path = db;
    config.coordinator_endpoint = endpoint;
    config.status_keys = status_keys;
    auto server = web::LiveServer::start(config);
    if (!server) return server.error();
    std::printf("vivfarm coordinator: live page on %s%s\n", (*server)->url().c_str(),
                token.empty() ? "" : " (add ?token=TOKEN, the study's token)");
    std::fflush(stdout);
    if (!url_file.empty()) {
      const std::string tmp = url_file + ".tmp";
      std::ofstream(tmp, std::ios::trunc) << (*server)->url() << "\n";
      std::error_code ec;
      std::filesystem::rename(tmp, url_file, ec);
      if (ec) return Error{"cannot write the live page's address to " + url_file + ": " + ec.message()};
    }
    return server;
  }
};

// The line `vivfarm run` prints for a page whose coordinator wrote its address to
// `url_file`: the address with the token, ready to open. "" when there is none.
inline std::string live_page_line(const std::string& url_file, const std::string& token) {
  std::ifstream in(url_file);
  std::string url;
  std::getline(in, url);
  if (url.empty()) return {};
  return "live page: " + url + (token.empty() ? "" : "?token=" + token);
}

}  // namespace vivfarm::cli
