// The live page's server over real sockets on 127.0.0.1 and a real study database, without
// a coordinator (the page says so): who is answered, and what.
#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include "tests/farm/farm_study.hpp"
#include "web/live_server.hpp"

namespace vivfarm::web {
namespace {

using farm_test::TempDir;

constexpr const char* kToken = "0123456789abcdef0123456789abcdef";

class LiveServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    LiveServerConfig config;
    config.address = {"127.0.0.1", 0};
    config.token = kToken;
    config.db_path = farm_test::stored_study(dir.path(), 3).string();
    // Nothing listens on port 1: the coordinator's part of the page is "not answering".
    config.coordinator_endpoint = "tcp://127.0.0.1:1";
    config.status_timeout = std::chrono::milliseconds(100);
    auto started = LiveServer::start(config);
    ASSERT_TRUE(started) << started.error().message;
    server = std::move(*started);
    client = std::make_unique<httplib::Client>("127.0.0.1", server->port());
  }

  TempDir dir;
  std::unique_ptr<LiveServer> server;
  std::unique_ptr<httplib::Client> client;
};

TEST_F(LiveServerTest, TellsItsAddressWithThePortItBound) {
  EXPECT_GT(server->port(), 0);
  EXPECT_EQ(server->url(), "http://127.0.0.1:" + std::to_string(server->port()) + "/");
}

TEST_F(LiveServerTest, RefusesEveryPathWithoutTheToken) {
  for (const char* path : {"/", "/status.json", "/nothing-here"}) {
    auto res = client->Get(path);
    ASSERT_TRUE(res) << path;
    EXPECT_EQ(res->status, 401) << path;
    EXPECT_EQ(res->body.find("\"cases\""), std::string::npos) << path << ": no study data";
  }
  auto wrong = client->Get("/status.json", {{"Authorization", std::string("Bearer ") + kToken + "0"}});
  ASSERT_TRUE(wrong);
  EXPECT_EQ(wrong->status, 401);
  auto prefix = client->Get(std::string("/status.json?token=") + std::string(kToken).substr(0, 31));
  ASSERT_TRUE(prefix);
  EXPECT_EQ(prefix->status, 401);
}

TEST_F(LiveServerTest, AnswersTheTokenAsHeaderOrAsQuery) {
  auto header = client->Get("/status.json", {{"Authorization", std::string("Bearer ") + kToken}});
  ASSERT_TRUE(header);
  EXPECT_EQ(header->status, 200);
  EXPECT_EQ(header->get_header_value("Content-Type"), "application/json");
  EXPECT_EQ(header->get_header_value("Cache-Control"), "no-store");
  const nlohmann::json doc = nlohmann::json::parse(header->body);
  EXPECT_EQ(doc["cases"]["total"], 4) << "the baseline and 3 designs";
  EXPECT_EQ(doc["cases_from"], "database");
  EXPECT_FALSE(doc["coordinator"]["reachable"].get<bool>());
  EXPECT_EQ(doc["study"]["name"], "farm-test");

  auto query = client->Get(std::string("/status.json?token=") + kToken);
  ASSERT_TRUE(query);
  EXPECT_EQ(query->status, 200);
}

TEST_F(LiveServerTest, ServesOnePageWithItsScriptAndChartJsInlined) {
  auto res = client->Get(std::string("/?token=") + kToken);
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200);
  EXPECT_EQ(res->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_NE(res->get_header_value("Content-Security-Policy").find("default-src 'none'"), std::string::npos);
  const std::string& page = res->body;
  EXPECT_NE(page.find("Chart.js v4.6.3"), std::string::npos) << "the pinned library's banner";
  EXPECT_NE(page.find("status.json"), std::string::npos);
  EXPECT_EQ(page.find("/*vivfarm:"), std::string::npos) << "a slot left unfilled";
  EXPECT_EQ(page.find("src=\"http"), std::string::npos) << "nothing loaded from elsewhere";
  EXPECT_EQ(page.find("sourceMappingURL"), std::string::npos);
}

TEST_F(LiveServerTest, SendsGzipToWhoTakesItAndNeverBrotli) {
  // The library's own brotli takes seconds on a large study's document: never used.
  client->set_decompress(false);
  const std::string auth = std::string("Bearer ") + kToken;
  auto plain = client->Get("/", {{"Authorization", auth}, {"Accept-Encoding", "br"}});
  auto packed = client->Get("/", {{"Authorization", auth}, {"Accept-Encoding", "gzip, deflate, br, zstd"}});
  auto refused = client->Get("/", {{"Authorization", auth}, {"Accept-Encoding", "gzip;q=0, br"}});
  ASSERT_TRUE(plain && packed && refused);
  EXPECT_FALSE(plain->has_header("Content-Encoding"));
  EXPECT_NE(plain->body.find("<!doctype html>"), std::string::npos);
  EXPECT_FALSE(refused->has_header("Content-Encoding"));
  EXPECT_EQ(refused->body, plain->body);
  EXPECT_EQ(packed->get_header_value("Content-Encoding"), "gzip");
  EXPECT_EQ(packed->get_header_value("Vary"), "Accept-Encoding");
  ASSERT_GE(packed->body.size(), 2u);
  EXPECT_EQ(static_cast<unsigned char>(packed->body[0]), 0x1f);
  EXPECT_LT(packed->body.size(), plain->body.size() / 2);
  // Read back by the client's own gzip, the same page.
  httplib::Client reader("127.0.0.1", server->port());
  auto unpacked = reader.Get("/", {{"Authorization", auth}, {"Accept-Encoding", "gzip"}});
  ASSERT_TRUE(unpacked);
  EXPECT_EQ(unpacked->body, plain->body);
}

TEST_F(LiveServerTest, OnLoopbackAnswersOnlyLoopbackHostNames) {
  const httplib::Headers token{{"Authorization", std::string("Bearer ") + kToken}};
  for (const char* host : {"attacker.example", "attacker.example:80", "10.0.0.1"}) {
    httplib::Headers h = token;
    h.emplace("Host", host);
    auto res = client->Get("/status.json", h);
    ASSERT_TRUE(res) << host;
    EXPECT_EQ(res->status, 403) << host;
  }
  for (const std::string& host : {std::string("localhost:") + std::to_string(server->port()),
                                  std::string("[::1]"), std::string("127.0.0.1")}) {
    httplib::Headers h = token;
    h.emplace("Host", host);
    auto res = client->Get("/status.json", h);
    ASSERT_TRUE(res) << host;
    EXPECT_EQ(res->status, 200) << host;
  }
}

TEST_F(LiveServerTest, StopsAndFreesItsPort) {
  const int port = server->port();
  server->stop();
  httplib::Client after("127.0.0.1", port);
  after.set_connection_timeout(1, 0);
  EXPECT_FALSE(after.Get("/status.json")) << "nothing listens once stopped";
}

TEST(LiveServerRefusal, WillNotListenBeyondLoopbackWithoutAToken) {
  LiveServerConfig config;
  config.address = {"0.0.0.0", 0};
  config.db_path = "unused.db";
  config.coordinator_endpoint = "tcp://127.0.0.1:1";
  auto started = LiveServer::start(config);
  ASSERT_FALSE(started) << "listening on " << (*started)->url();
  EXPECT_NE(started.error().message.find("token"), std::string::npos) << started.error().message;
}

TEST(LocalEndpoint, AnAllInterfacesBindIsReachedByLoopback) {
  EXPECT_EQ(local_endpoint_of("tcp://0.0.0.0:5555"), "tcp://127.0.0.1:5555");
  EXPECT_EQ(local_endpoint_of("tcp://[::]:5555"), "tcp://[::1]:5555");
  EXPECT_EQ(local_endpoint_of("tcp://10.1.2.3:5555"), "tcp://10.1.2.3:5555");
  EXPECT_EQ(local_endpoint_of("ipc:///tmp/x"), "ipc:///tmp/x");
}

}  // namespace
}  // namespace vivfarm::web
