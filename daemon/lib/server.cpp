#include "server.hpp"

#include "client_session.hpp"

#include <spdlog/spdlog.h>

#include <stdexcept>

namespace imud::daemon {

namespace {
std::shared_ptr<spdlog::logger> daemon_log() {
  static auto l = spdlog::get("daemon") ? spdlog::get("daemon") : spdlog::default_logger();
  return l;
}

/// " (N similar lines not logged)" when the budget held some back since its last line.
std::string not_logged(LogBudget& budget) {
  const auto n = budget.take_suppressed();
  return n == 0 ? std::string() : " (" + std::to_string(n) + " similar lines not logged)";
}
}  // namespace

nlohmann::ordered_json stats_object(const ServerStats& s) {
  return nlohmann::ordered_json{{"class", "STATS"},
                                {"clients", s.clients_now},
                                {"clients_accepted", s.clients_accepted},
                                {"clients_refused", s.clients_refused},
                                {"clients_dropped_slow", s.clients_dropped_slow},
                                {"clients_dropped_bad", s.clients_dropped_bad},
                                {"clients_disconnected", s.clients_disconnected},
                                {"requests_bad", s.requests_bad},
                                {"reports_in", s.reports_in}};
}

Server::Server(asio::io_context& io, ServerOptions options, std::vector<DeviceInfo> devices)
    : io_(io), options_(std::move(options)), devices_(std::move(devices)), latest_(devices_.size()) {
  asio::ip::tcp::resolver resolver(io_);
  for (const auto& address : options_.listen) {
    std::error_code ec;
    const auto results = resolver.resolve(address.host, std::to_string(address.port),
                                          asio::ip::resolver_base::passive | asio::ip::resolver_base::numeric_service, ec);
    if (ec || results.empty())
      throw std::runtime_error("listen " + address.text() + ": cannot resolve host: " + ec.message());
    const asio::ip::tcp::endpoint endpoint = results.begin()->endpoint();
    auto acceptor = std::make_unique<asio::ip::tcp::acceptor>(io_);
    acceptor->open(endpoint.protocol(), ec);
    if (!ec) acceptor->set_option(asio::ip::tcp::acceptor::reuse_address(true), ec);
    if (!ec) acceptor->bind(endpoint, ec);
    if (!ec) acceptor->listen(asio::socket_base::max_listen_connections, ec);
    if (ec) throw std::runtime_error("listen " + address.text() + ": " + ec.message());
    acceptors_.push_back(std::move(acceptor));
  }
  for (std::size_t i = 0; i < acceptors_.size(); ++i) accept(i);
}

Server::~Server() { stop(); }

std::vector<asio::ip::tcp::endpoint> Server::local_endpoints() const {
  std::vector<asio::ip::tcp::endpoint> out;
  for (const auto& a : acceptors_) {
    std::error_code ec;
    const auto ep = a->local_endpoint(ec);
    if (!ec) out.push_back(ep);
  }
  return out;
}

void Server::accept(std::size_t index) {
  acceptors_[index]->async_accept([this, index](std::error_code ec, asio::ip::tcp::socket socket) {
    if (stopped_) return;
    if (!ec && sessions_.size() >= options_.max_clients) {
      refuse(socket);
    } else if (!ec) {
      std::error_code opt_ec;
      socket.set_option(asio::ip::tcp::no_delay(true), opt_ec);
      if (options_.client_send_buffer_bytes > 0)
        socket.set_option(asio::socket_base::send_buffer_size(options_.client_send_buffer_bytes), opt_ec);
      auto session = std::make_shared<ClientSession>(*this, std::move(socket), devices_.size());
      sessions_.insert(session);
      ++stats_.clients_accepted;
      stats_.clients_now = sessions_.size();
      if (connection_log_.allow())
        daemon_log()->info("client {} connected ({} now){}", session->peer(), sessions_.size(), not_logged(connection_log_));
      session->start();
    } else if (ec != asio::error::operation_aborted) {
      daemon_log()->warn("accept failed: {}", ec.message());
    }
    accept(index);
  });
}

void Server::refuse(asio::ip::tcp::socket& socket) {
  ++stats_.clients_refused;
  // One short line into an empty send buffer: written at once or not at all, never waited for.
  const std::string line =
      to_line(error_object("too many clients (at most " + std::to_string(options_.max_clients) + "); try again later"));
  std::error_code ec;
  socket.non_blocking(true, ec);
  socket.write_some(asio::buffer(line), ec);
  socket.shutdown(asio::ip::tcp::socket::shutdown_both, ec);
  socket.close(ec);
  if (drop_log_.allow())
    daemon_log()->warn("client refused: {} clients already ({} refused so far){}", options_.max_clients,
                       stats_.clients_refused, not_logged(drop_log_));
}

void Server::publish(std::size_t device, const ReportBatch& batch) {
  if (device >= devices_.size() || batch.empty()) return;
  stats_.reports_in += batch.size();
  for (auto it = batch.rbegin(); it != batch.rend(); ++it) {
    if (it->estimate) {
      latest_[device] = *it;
      break;
    }
  }
  if (sessions_.empty()) return;
  // A session may drop itself while offered a line, so iterate over a copy. Lines are only queued
  // here; each session then writes everything it queued at once.
  fanout_.assign(sessions_.begin(), sessions_.end());
  for (const Report& report : batch) {
    ReportLines lines(devices_[device].path, report);
    for (const auto& s : fanout_) s->offer(device, report, lines);
  }
  for (const auto& s : fanout_) s->flush();
  fanout_.clear();
  update_backlog();
}

void Server::update_backlog() {
  std::size_t deepest = 0;
  for (const auto& s : sessions_) deepest = std::max(deepest, s->queued());
  backlog_.store(deepest, std::memory_order_relaxed);
}

void Server::set_device(std::size_t device, DeviceInfo info) {
  if (device >= devices_.size()) return;
  devices_[device] = std::move(info);
  if (!devices_[device].activated_unix_ns) latest_[device].reset();
  const std::vector<std::shared_ptr<ClientSession>> sessions(sessions_.begin(), sessions_.end());
  for (const auto& s : sessions) s->announce_device(devices_[device]);
}

void Server::session_closed(const std::shared_ptr<ClientSession>& session, CloseReason reason) {
  if (sessions_.erase(session) == 0) return;
  session->close();
  stats_.clients_now = sessions_.size();
  update_backlog();
  switch (reason) {
    case CloseReason::slow:
      ++stats_.clients_dropped_slow;
      if (drop_log_.allow())
        daemon_log()->warn("client {} dropped: not reading, {} lines queued ({} dropped so far){}", session->peer(),
                           options_.client_queue_limit, stats_.clients_dropped_slow, not_logged(drop_log_));
      break;
    case CloseReason::bad_requests:
      ++stats_.clients_dropped_bad;
      if (drop_log_.allow())
        daemon_log()->warn("client {} dropped: {} bad requests in a row ({} dropped so far){}", session->peer(),
                           options_.max_bad_requests, stats_.clients_dropped_bad, not_logged(drop_log_));
      break;
    case CloseReason::peer:
      ++stats_.clients_disconnected;
      if (connection_log_.allow())
        daemon_log()->info("client {} disconnected ({} now){}", session->peer(), sessions_.size(),
                           not_logged(connection_log_));
      break;
  }
}

void Server::bad_request(const ClientSession& session, const std::string& error) {
  ++stats_.requests_bad;
  if (request_log_.allow())
    daemon_log()->warn("client {}: bad request: {} ({} so far){}", session.peer(), error, stats_.requests_bad,
                       not_logged(request_log_));
}

void Server::stop() {
  if (stopped_) return;
  stopped_ = true;
  for (auto& a : acceptors_) {
    std::error_code ec;
    a->close(ec);
  }
  for (const auto& s : sessions_) s->close();
  sessions_.clear();
  stats_.clients_now = 0;
}

}  // namespace imud::daemon
