#include "mosquitto_broker.hpp"

#include <gtest/gtest.h>
#include <mosquitto.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <thread>

namespace imud::mqtt_test {

namespace {

sockaddr_in loopback(std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return a;
}

std::int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

std::uint16_t free_loopback_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a = loopback(0);
  socklen_t len = sizeof a;
  std::uint16_t port = 0;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0)
    port = ntohs(a.sin_port);
  ::close(fd);
  return port;
}

bool accepts_connections(std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a = loopback(port);
  const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  ::close(fd);
  return ok;
}

MosquittoBroker::MosquittoBroker(const e2e::ScratchDir& dir, std::uint16_t port, const std::string& more_listeners)
    : port_(port ? port : free_loopback_port()), conf_(dir.file("mosquitto.conf")), log_(dir.file("mosquitto")) {
  e2e::write_text(conf_, "per_listener_settings true\npersistence false\nlog_dest stderr\nlistener " +
                             std::to_string(port_) + " 127.0.0.1\nallow_anonymous true\n" + more_listeners);
}

MosquittoBroker::~MosquittoBroker() = default;  // the process helper kills it

void MosquittoBroker::start() {
  process_ = std::make_unique<e2e::ImudProcess>("/usr/sbin/mosquitto", std::vector<std::string>{"-c", conf_},
                                                log_ + "." + std::to_string(++starts_) + ".log");
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (!accepts_connections(port_) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(10ms);
  ASSERT_TRUE(accepts_connections(port_)) << "mosquitto did not start on port " << port_ << ":\n" << process_->log();
}

void MosquittoBroker::stop() {
  if (!process_) return;
  process_->signal(SIGTERM);
  EXPECT_TRUE(process_->wait_exit(10s).has_value()) << "mosquitto did not stop";
  process_.reset();
}

void MosquittoBroker::signal(int sig) {
  if (process_) process_->signal(sig);
}

MqttSubscriber::MqttSubscriber(std::uint16_t port, std::string filter) : filter_(std::move(filter)) {
  mosquitto_lib_init();
  mosq_ = mosquitto_new(nullptr, true, this);
  mosquitto_connect_callback_set(mosq_, [](mosquitto* m, void* self, int rc) {
    if (rc == 0) mosquitto_subscribe(m, nullptr, static_cast<MqttSubscriber*>(self)->filter_.c_str(), 1);
  });
  mosquitto_subscribe_callback_set(mosq_, [](mosquitto*, void* self, int, int, const int*) {
    auto* s = static_cast<MqttSubscriber*>(self);
    std::lock_guard lock(s->mutex_);
    s->subscribed_ = true;
    s->cv_.notify_all();
  });
  mosquitto_disconnect_callback_set(mosq_, [](mosquitto*, void* self, int) {
    auto* s = static_cast<MqttSubscriber*>(self);
    std::lock_guard lock(s->mutex_);
    s->subscribed_ = false;
  });
  mosquitto_message_callback_set(mosq_, [](mosquitto*, void* self, const mosquitto_message* m) {
    auto* s = static_cast<MqttSubscriber*>(self);
    MqttMessage msg{m->topic, std::string(static_cast<const char*>(m->payload), static_cast<std::size_t>(m->payloadlen)),
                    m->retain, steady_now_ns()};
    std::lock_guard lock(s->mutex_);
    s->messages_.push_back(std::move(msg));
    s->cv_.notify_all();
  });
  mosquitto_reconnect_delay_set(mosq_, 1, 1, false);  // the broker restart test: back within a second
  EXPECT_EQ(mosquitto_connect(mosq_, "127.0.0.1", port, 30), MOSQ_ERR_SUCCESS);
  mosquitto_loop_start(mosq_);
}

MqttSubscriber::~MqttSubscriber() {
  mosquitto_disconnect(mosq_);
  mosquitto_loop_stop(mosq_, false);
  mosquitto_destroy(mosq_);
}

bool MqttSubscriber::wait_subscribed(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  return cv_.wait_for(lock, timeout, [&] { return subscribed_; });
}

bool MqttSubscriber::wait_for(const std::function<bool(const std::vector<MqttMessage>&)>& done,
                              std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  return cv_.wait_for(lock, timeout, [&] { return done(messages_); });
}

std::vector<MqttMessage> MqttSubscriber::messages() const {
  std::lock_guard lock(mutex_);
  return messages_;
}

std::vector<MqttMessage> on_topic(const std::vector<MqttMessage>& all, const std::string& topic) {
  std::vector<MqttMessage> out;
  for (const auto& m : all)
    if (m.topic == topic) out.push_back(m);
  return out;
}

}  // namespace imud::mqtt_test
