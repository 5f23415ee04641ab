#include "http_server.hpp"

#include "accept_errors.hpp"
#include "http_session.hpp"
#include "named_logs.hpp"
#include "web_hub.hpp"

#include <boost/asio.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace imud::daemon {

namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {

constexpr auto kStatsInterval = std::chrono::seconds(1);
/// One short response into an empty send buffer: written at once or not at all, never waited for.
void refuse(tcp::socket& socket, std::size_t max_connections) {
  const std::string text = "too many connections (at most " + std::to_string(max_connections) + ")\n";
  const std::string response = "HTTP/1.1 503 Service Unavailable\r\nContent-Type: text/plain; charset=utf-8\r\n"
                               "Content-Length: " + std::to_string(text.size()) + "\r\nConnection: close\r\n\r\n" + text;
  boost::system::error_code ec;
  socket.non_blocking(true, ec);
  socket.write_some(net::buffer(response), ec);
  socket.shutdown(tcp::socket::shutdown_both, ec);
  socket.close(ec);
}

}  // namespace

std::string default_web_root() { return IMUD_WEB_ROOT; }
std::string default_modules_root() { return IMUD_NODE_MODULES; }

struct HttpServer::Impl {
  HttpOptions options;
  // Before the loop, so it outlives it: the connections the loop still holds at the end tell the
  // hub they are gone when they are destroyed.
  WebHub hub;
  HttpSite site;
  // Before everything below, so it is destroyed after them: they hold sockets or timers on it.
  net::io_context io{1};
  tcp::acceptor acceptor{io};
  net::steady_timer stats_timer{io};
  net::steady_timer accept_retry{io};
  std::thread thread;
  std::atomic<std::size_t> in_flight{0};
  std::atomic<std::uint64_t> dropped{0};
  std::mutex dropped_log_mutex;  // publish() runs on the reader threads
  LogBudget dropped_log{1, std::chrono::seconds(10)};
  std::uint64_t connections_refused = 0;
  bool stopped = false;

  Impl(HttpOptions o, std::vector<DeviceInfo> devices)
      : options(std::move(o)),
        hub(std::move(devices), options.queue_limit, options.max_browsers),
        site{options.web_root.empty() ? default_web_root() : options.web_root,
             options.modules_root.empty() ? default_modules_root() : options.modules_root, options.allowed_origins} {}

  void accept() {
    acceptor.async_accept([this](boost::system::error_code ec, tcp::socket socket) {
      if (!acceptor.is_open()) return;
      if (!ec && hub.http_connections() >= options.max_connections) {
        refuse(socket, options.max_connections);
        ++connections_refused;
        if (hub.drop_log.allow())
          web_log()->warn("HTTP connection refused: {} open already ({} refused so far){}", options.max_connections,
                          connections_refused, hub.drop_log.not_logged());
      } else if (!ec) {
        std::make_shared<HttpSession>(std::move(socket), hub, site)->start();
      } else if (out_of_descriptors(ec)) {
        // Accepting again at once would fail again at once: shed the oldest idle connection and
        // wait a little.
        const bool shed = hub.shed_oldest_idle_http();
        if (hub.accept_log.allow())
          web_log()->warn("accept failed: {}; {}, accepting again in {} ms{}", ec.message(),
                          shed ? "closed the oldest idle HTTP connection" : "no idle HTTP connection to close",
                          kAcceptRetry.count(), hub.accept_log.not_logged());
        accept_retry.expires_after(kAcceptRetry);
        accept_retry.async_wait([this](boost::system::error_code wait_ec) {
          if (!wait_ec && acceptor.is_open()) accept();
        });
        return;
      } else if (hub.accept_log.allow()) {
        web_log()->warn("accept failed: {}{}", ec.message(), hub.accept_log.not_logged());
      }
      accept();
    });
  }

  void schedule_stats() {
    stats_timer.expires_after(kStatsInterval);
    stats_timer.async_wait([this](boost::system::error_code ec) {
      if (ec) return;
      hub.tick(std::chrono::steady_clock::now());
      schedule_stats();
    });
  }
};

HttpServer::HttpServer(HttpOptions options, std::vector<DeviceInfo> devices)
    : impl_(std::make_unique<Impl>(std::move(options), std::move(devices))) {
  const ListenAddress& address = impl_->options.listen;
  boost::system::error_code ec;
  tcp::resolver resolver(impl_->io);
  const auto results = resolver.resolve(address.host, std::to_string(address.port),
                                        tcp::resolver::passive | tcp::resolver::numeric_service, ec);
  if (ec || results.empty())
    throw std::runtime_error("http " + address.text() + ": cannot resolve host: " + ec.message());
  const tcp::endpoint endpoint = results.begin()->endpoint();
  auto& a = impl_->acceptor;
  a.open(endpoint.protocol(), ec);
  if (!ec) a.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) a.bind(endpoint, ec);
  if (!ec) a.listen(net::socket_base::max_listen_connections, ec);
  if (ec) throw std::runtime_error("http " + address.text() + ": " + ec.message());
}

HttpServer::~HttpServer() { stop(); }

std::uint16_t HttpServer::port() const {
  boost::system::error_code ec;
  const auto ep = impl_->acceptor.local_endpoint(ec);
  return ec ? 0 : ep.port();
}

std::string HttpServer::url() const {
  ListenAddress shown = impl_->options.listen;
  shown.port = port();
  return "http://" + shown.text() + "/";
}

void HttpServer::set_control(DeviceControl* control) { impl_->hub.set_control(control); }

void HttpServer::start() {
  impl_->accept();
  impl_->schedule_stats();
  impl_->thread = std::thread([impl = impl_.get()] {
    try {
      impl->io.run();
    } catch (const std::exception& e) {
      web_log()->error("web server stopped: {}", e.what());
    }
  });
}

void HttpServer::publish(std::size_t device, std::shared_ptr<const ReportBatch> batch) {
  Impl* impl = impl_.get();
  if (impl->in_flight.load(std::memory_order_relaxed) >= kMaxBatchesInFlight) {
    const auto dropped = impl->dropped.fetch_add(1, std::memory_order_relaxed) + 1;
    const std::lock_guard lock(impl->dropped_log_mutex);
    if (impl->dropped_log.allow())
      web_log()->warn("web server behind: {} batches dropped so far{}", dropped, impl->dropped_log.not_logged());
    return;
  }
  impl->in_flight.fetch_add(1, std::memory_order_relaxed);
  net::post(impl->io, [impl, device, batch = std::move(batch)] {
    impl->in_flight.fetch_sub(1, std::memory_order_relaxed);
    impl->hub.publish(device, *batch);
  });
}

void HttpServer::set_device(std::size_t device, const DeviceInfo& info) {
  Impl* impl = impl_.get();
  net::post(impl->io, [impl, device, info]() mutable { impl->hub.set_device(device, std::move(info)); });
}

std::uint64_t HttpServer::batches_dropped() const { return impl_->dropped.load(); }

void HttpServer::stop() {
  if (!impl_ || impl_->stopped) return;
  impl_->stopped = true;
  Impl* impl = impl_.get();
  if (impl->thread.joinable()) {
    net::post(impl->io, [impl] {
      boost::system::error_code ec;
      impl->acceptor.close(ec);
      impl->stats_timer.cancel();
      impl->accept_retry.cancel();
      impl->hub.close_all();
      impl->io.stop();
    });
    impl->thread.join();
  }
}

}  // namespace imud::daemon
