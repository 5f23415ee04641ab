// imud to a broker that wants TLS and a password (a second, plain listener of the same broker lets
// the test subscribe without either). The certificates are made fresh by openssl for each run.
#include "mosquitto_broker.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

namespace imud::mqtt_test {
namespace {

/// A CA, and a server certificate for IP 127.0.0.1 signed by it; a password file for imud:secret.
void make_credentials(const e2e::ScratchDir& dir) {
  e2e::write_text(dir.file("san.ext"), "subjectAltName=IP:127.0.0.1\n");
  const std::string d = dir.path().string();
  const std::string ec = " -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes";
  const std::string script =
      "cd '" + d + "' && openssl req -x509" + ec + " -keyout ca.key -out ca.pem -days 2 -subj /CN=imud-test-ca" +
      " && openssl req" + ec + " -keyout server.key -out server.csr -subj /CN=127.0.0.1" +
      " && openssl x509 -req -in server.csr -CA ca.pem -CAkey ca.key -CAcreateserial -out server.pem -days 2"
      " -extfile san.ext && mosquitto_passwd -b -c passwd imud secret"
      " && chmod 644 *";  // a broker started as root reads them as user mosquitto
  ASSERT_EQ(std::system(("(" + script + ") > '" + d + "/openssl.log' 2>&1").c_str()), 0)
      << e2e::read_text(dir.file("openssl.log"));
}

std::string tls_listener(const e2e::ScratchDir& dir, std::uint16_t port) {
  return "listener " + std::to_string(port) + " 127.0.0.1\n" + "cafile " + dir.file("ca.pem") + "\ncertfile " +
         dir.file("server.pem") + "\nkeyfile " + dir.file("server.key") + "\nallow_anonymous false\npassword_file " +
         dir.file("passwd") + "\n";
}

std::string imud_config(const e2e::ScratchDir& dir, std::uint16_t tls_port, const std::string& password) {
  return "listen = \"127.0.0.1:0\"\n[mqtt]\nbroker = \"mqtts://127.0.0.1:" + std::to_string(tls_port) +
         "/t\"\nhostname = \"testhost\"\nretry_initial_s = 0.1\nretry_max_s = 0.4\nca_file = \"" + dir.file("ca.pem") +
         "\"\nusername = \"imud\"\npassword = \"" + password + "\"\n[[device]]\nuri = \"sim:turntable?rate=200\"\nname = \"table\"\n";
}

TEST(ImudMqtt, TlsAndAPassword) {
  e2e::ScratchDir dir("mqtt_tls");
  ASSERT_NO_FATAL_FAILURE(make_credentials(dir));
  const std::uint16_t tls_port = free_loopback_port();
  MosquittoBroker broker(dir, 0, tls_listener(dir, tls_port));
  broker.start();
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (!accepts_connections(tls_port) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(10ms);
  MqttSubscriber sub(broker.port(), "t/#");
  ASSERT_TRUE(sub.wait_subscribed());

  e2e::write_text(dir.file("imud.toml"), imud_config(dir, tls_port, "secret"));
  e2e::ImudProcess imud({"--config", dir.file("imud.toml")}, dir.file("imud.log"));
  ASSERT_TRUE(sub.wait_for([](const auto& all) { return on_topic(all, "t/testhost/table/att").size() > 10; }))
      << imud.log();
  EXPECT_NE(imud.log().find("connected to mqtts://127.0.0.1:" + std::to_string(tls_port)), std::string::npos);

  // A wrong password: refused, said once, retried; the daemon itself runs on.
  e2e::ScratchDir other("mqtt_tls_bad");
  e2e::write_text(other.file("imud.toml"), imud_config(dir, tls_port, "wrong"));
  e2e::ImudProcess refused({"--config", other.file("imud.toml")}, other.file("imud.log"));
  const std::uint16_t port = refused.wait_for_port(20s);
  ASSERT_NE(port, 0) << refused.log();
  EXPECT_TRUE(refused.wait_for_log("the broker refused the connection", 10s)) << refused.log();
  e2e::Client client(port);
  client.send("?WATCH={\"enable\":true,\"json\":true};");
  for (int i = 0; i < 400; ++i) ASSERT_TRUE(client.next_of("ATT", 10s).is_object());  // 2 s: several retries
  const std::string log = refused.log();
  std::size_t errors = 0;
  for (auto at = log.find("cannot connect"); at != std::string::npos; at = log.find("cannot connect", at + 1)) ++errors;
  EXPECT_EQ(errors, 1u) << "one error line per distinct reason, the retries at debug level:\n" << log;
}

TEST(ImudMqtt, AnUnreadableCaFileFailsAtStartNamingIt) {
  e2e::ScratchDir dir("mqtt_tls_noca");
  e2e::write_text(dir.file("imud.toml"), "[mqtt]\nca_file = \"" + dir.file("none.pem") + "\"\n");
  e2e::ImudProcess imud({"--config", dir.file("imud.toml"), "--listen", "127.0.0.1:0"}, dir.file("imud.log"));
  EXPECT_EQ(imud.wait_exit(20s), 1);
  EXPECT_NE(imud.log().find("mqtt.ca_file " + dir.file("none.pem") + ": No such file"), std::string::npos)
      << imud.log();
}

}  // namespace
}  // namespace imud::mqtt_test
