// The [http] section of the configuration file.
#include "config.hpp"
#include "config_error_of.hpp"

#include <gtest/gtest.h>

namespace imud::daemon {
namespace {

std::string error_of(const std::string& text) { return test::config_error_of(text); }

TEST(HttpConfig, OffUnlessAskedFor) { EXPECT_FALSE(parse_config("", "imud.toml").http); }

TEST(HttpConfig, AnEmptySectionServesOnLoopback) {
  const auto c = parse_config("[http]\n", "imud.toml");
  ASSERT_TRUE(c.http);
  EXPECT_EQ(c.http->listen.host, "127.0.0.1");
  EXPECT_EQ(c.http->listen.port, kDefaultHttpPort);
  EXPECT_EQ(c.http->queue_limit, 64u);
  EXPECT_TRUE(c.http->web_root.empty());
}

TEST(HttpConfig, AllKeys) {
  const auto c = parse_config(R"(
[http]
listen = "[::1]:9000"
root = "/usr/share/imud/web"
modules = "/usr/share/imud/node_modules"
queue_limit = 16
max_connections = 10
allowed_origins = ["http://dash.example:3000", "https://other.example"]
)",
                              "imud.toml");
  ASSERT_TRUE(c.http);
  EXPECT_EQ(c.http->listen.host, "::1");
  EXPECT_EQ(c.http->listen.port, 9000);
  EXPECT_EQ(c.http->web_root, "/usr/share/imud/web");
  EXPECT_EQ(c.http->modules_root, "/usr/share/imud/node_modules");
  EXPECT_EQ(c.http->queue_limit, 16u);
  EXPECT_EQ(c.http->max_connections, 10u);
  EXPECT_EQ(c.http->allowed_origins, (std::vector<std::string>{"http://dash.example:3000", "https://other.example"}));
}

TEST(HttpConfig, ConnectionLimitAndOriginsByDefault) {
  const auto c = parse_config("[http]\n", "imud.toml");
  EXPECT_EQ(c.http->max_connections, 64u);
  EXPECT_TRUE(c.http->allowed_origins.empty());
}

TEST(ClientsConfig, IdleTimeout) {
  EXPECT_EQ(parse_config("", "imud.toml").server.idle_timeout, std::chrono::seconds(60));
  EXPECT_EQ(parse_config("[clients]\nidle_timeout_s = 0\n", "imud.toml").server.idle_timeout, std::chrono::seconds(0));
  EXPECT_EQ(error_of("[clients]\nidle_timeout_s = -1\n"), "imud.toml:2:18: clients.idle_timeout_s = -1 is outside its valid range [0, 86400]");
}

TEST(HttpConfig, MistakesNameTheKey) {
  EXPECT_EQ(error_of("[http]\nlisten = \"nowhere\"\n"),
            "imud.toml:2:10: http.listen: expected HOST:PORT, e.g. \"127.0.0.1:2948\"");
  EXPECT_EQ(error_of("[http]\nport = 80\n").substr(0, 26), "imud.toml:2:1: http.port: ");
  EXPECT_EQ(error_of("[http]\nqueue_limit = 0\n"), "imud.toml:2:15: http.queue_limit = 0 is outside its valid range [1, 1048576]");
  EXPECT_EQ(error_of("http = 1\n"), "imud.toml:1:8: http: expected a table");
  EXPECT_EQ(error_of("[http]\nmax_connections = 0\n"), "imud.toml:2:19: http.max_connections = 0 is outside its valid range [1, 65536]");
  EXPECT_EQ(error_of("[http]\nallowed_origins = \"x\"\n").substr(0, 40), "imud.toml:2:19: http.allowed_origins: ex");
}

}  // namespace
}  // namespace imud::daemon
