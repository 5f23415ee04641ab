#include "server.hpp"

#include "accept_errors.hpp"
#include "client_session.hpp"
#include "log_text.hpp"
#include "named_logs.hpp"

#include <boost/asio/post.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <stdexcept>

namespace imud::daemon {

Server::Server(asio::io_context& io, ServerOptions options, std::vector<DeviceInfo> devices)
    : io_(io), options_(std::move(options)), registry_(std::move(devices)) {
  asio::ip::tcp::resolver resolver(io_);
  for (const auto& address : options_.listen) {
    boost::system::error_code ec;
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
    accept_retry_.push_back(std::make_unique<asio::steady_timer>(io_));
  }
  for (std::size_t i = 0; i < acceptors_.size(); ++i) accept(i);
}

Server::~Server() { stop(); }

std::vector<asio::ip::tcp::endpoint> Server::local_endpoints() const {
  std::vector<asio::ip::tcp::endpoint> out;
  for (const auto& a : acceptors_) {
    boost::system::error_code ec;
    const auto ep = a->local_endpoint(ec);
    if (!ec) out.push_back(ep);
  }
  return out;
}

void Server::accept(std::size_t index) {
  acceptors_[index]->async_accept([this, index](boost::system::error_code ec, asio::ip::tcp::socket socket) {
    if (stopped_) return;
    if (!ec && sessions_.size() >= options_.max_clients) {
      refuse(socket);
    } else if (!ec) {
      boost::system::error_code opt_ec;
      socket.set_option(asio::ip::tcp::no_delay(true), opt_ec);
      if (options_.client_send_buffer_bytes > 0)
        socket.set_option(asio::socket_base::send_buffer_size(options_.client_send_buffer_bytes), opt_ec);
      auto session = std::make_shared<ClientSession>(*this, std::move(socket));
      sessions_.insert(session);
      ++stats_.clients_accepted;
      stats_.clients_now = sessions_.size();
      if (connection_log_.allow())
        daemon_log()->info("client {} connected ({} now){}", session->peer(), sessions_.size(), connection_log_.not_logged());
      session->start();
    } else if (out_of_descriptors(ec)) {
      accept_later(index, ec);
      return;
    } else if (ec != asio::error::operation_aborted) {
      if (accept_log_.allow()) daemon_log()->warn("accept failed: {}{}", ec.message(), accept_log_.not_logged());
    }
    accept(index);
  });
}

void Server::accept_later(std::size_t index, const boost::system::error_code& ec) {
  std::shared_ptr<ClientSession> oldest_silent;
  for (const auto& s : sessions_)
    if (!s->spoke() && (!oldest_silent || s->serial() < oldest_silent->serial())) oldest_silent = s;
  if (accept_log_.allow())
    daemon_log()->warn("accept failed: {}; {}, accepting again in {} ms{}", ec.message(),
                       oldest_silent ? "closing the oldest client that sent no request (" + oldest_silent->peer() + ")"
                                     : std::string("no silent client to close"),
                       kAcceptRetry.count(), accept_log_.not_logged());
  if (oldest_silent) session_closed(oldest_silent, CloseReason::idle);
  accept_retry_[index]->expires_after(kAcceptRetry);
  accept_retry_[index]->async_wait([this, index](boost::system::error_code wait_ec) {
    if (!wait_ec && !stopped_) accept(index);
  });
}

void Server::refuse(asio::ip::tcp::socket& socket) {
  ++stats_.clients_refused;
  // One short line into an empty send buffer: written at once or not at all, never waited for.
  const auto idle_s = std::chrono::duration_cast<std::chrono::seconds>(options_.idle_timeout).count();
  const std::string idle_note =
      idle_s > 0 ? "; a client that sends no request within " + std::to_string(idle_s) + " s is closed" : "";
  const std::string line = to_line(error_object("too many clients (at most " + std::to_string(options_.max_clients) +
                                                idle_note + "); try again later"));
  boost::system::error_code ec;
  socket.non_blocking(true, ec);
  socket.write_some(asio::buffer(line), ec);
  socket.shutdown(asio::ip::tcp::socket::shutdown_both, ec);
  socket.close(ec);
  if (drop_log_.allow())
    daemon_log()->warn("client refused: {} clients already ({} refused so far){}", options_.max_clients,
                       stats_.clients_refused, drop_log_.not_logged());
}

void Server::publish(std::size_t device, std::shared_ptr<const ReportBatch> batch) {
  in_flight_.fetch_add(batch->size());
  asio::post(io_, [this, device, batch = std::move(batch)] {
    in_flight_.fetch_sub(batch->size());
    deliver(device, *batch);
    notify_room();
  });
}

void Server::set_device(std::size_t device, const DeviceInfo& info) {
  asio::post(io_, [this, device, info] { announce_device(device, info); });
}

bool Server::full() const {
  const std::size_t half_queue = std::max<std::size_t>(options_.client_queue_limit / 2, 1);
  return in_flight_.load() > kMaxReportsInFlight || backlog_.load() > half_queue;
}

bool Server::wait_for_room(std::chrono::steady_clock::time_point deadline, const std::atomic<bool>& stop) {
  if (!full()) return true;
  std::unique_lock lock(room_mutex_);
  // Counted before full() is read again under the lock, so a notify_room() after that read takes
  // the lock (and so comes after the wait began): no wake-up is lost.
  ++room_waiters_;
  constexpr auto kStopCheck = std::chrono::milliseconds(100);
  while (full() && !stop && std::chrono::steady_clock::now() < deadline)
    room_cv_.wait_until(lock, std::min(deadline, std::chrono::steady_clock::now() + kStopCheck));
  --room_waiters_;
  return !full();
}

void Server::notify_room() {
  if (room_waiters_.load() == 0 || full()) return;
  const std::lock_guard lock(room_mutex_);
  room_cv_.notify_all();
}

void Server::deliver(std::size_t device, const ReportBatch& batch) {
  if (batch.empty() || !registry_.record(device, batch)) return;
  stats_.reports_in += batch.size();
  if (sessions_.empty()) return;
  // A session may drop itself while offered a line, so iterate over a copy. Lines are only queued
  // here; each session then writes everything it queued at once.
  fanout_.assign(sessions_.begin(), sessions_.end());
  for (const Report& report : batch) {
    ReportLines lines(registry_.device(device).path, report);
    for (const auto& s : fanout_) s->offer(device, report, lines);
  }
  for (const auto& s : fanout_) s->flush();
  fanout_.clear();
  update_backlog();
}

void Server::update_backlog() {
  std::size_t deepest = 0;
  for (const auto& s : sessions_) deepest = std::max(deepest, s->queued());
  const std::size_t before = backlog_.exchange(deepest);
  if (deepest < before) notify_room();
}

void Server::announce_device(std::size_t device, DeviceInfo info) {
  if (!registry_.set_device(device, std::move(info))) return;
  const std::vector<std::shared_ptr<ClientSession>> sessions(sessions_.begin(), sessions_.end());
  for (const auto& s : sessions) s->announce_device(registry_.device(device));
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
                           options_.client_queue_limit, stats_.clients_dropped_slow, drop_log_.not_logged());
      break;
    case CloseReason::bad_requests:
      ++stats_.clients_dropped_bad;
      if (drop_log_.allow())
        daemon_log()->warn("client {} dropped: {} bad requests in a row ({} dropped so far){}", session->peer(),
                           options_.max_bad_requests, stats_.clients_dropped_bad, drop_log_.not_logged());
      break;
    case CloseReason::idle:
      ++stats_.clients_dropped_idle;
      if (drop_log_.allow())
        daemon_log()->warn("client {} closed: no request since it connected ({} closed so far){}", session->peer(),
                           stats_.clients_dropped_idle, drop_log_.not_logged());
      break;
    case CloseReason::peer:
      ++stats_.clients_disconnected;
      if (connection_log_.allow())
        daemon_log()->info("client {} disconnected ({} now){}", session->peer(), sessions_.size(),
                           connection_log_.not_logged());
      break;
  }
}

void Server::bad_request(const ClientSession& session, const std::string& error) {
  ++stats_.requests_bad;
  if (request_log_.allow())
    daemon_log()->warn("client {}: bad request: {} ({} so far){}", session.peer(), printable(error), stats_.requests_bad,
                       request_log_.not_logged());
}

void Server::stop() {
  if (stopped_) return;
  stopped_ = true;
  const ServerStats& st = stats_;
  daemon_log()->info(
      "clients: {} accepted, {} dropped for not reading, {} disconnected, {} refused (too many), {} dropped for "
      "bad requests, {} bad requests",
      st.clients_accepted, st.clients_dropped_slow, st.clients_disconnected, st.clients_refused,
      st.clients_dropped_bad, st.requests_bad);
  for (auto& a : acceptors_) {
    boost::system::error_code ec;
    a->close(ec);
  }
  for (auto& t : accept_retry_) t->cancel();
  for (const auto& s : sessions_) s->close();
  sessions_.clear();
  stats_.clients_now = 0;
}

}  // namespace imud::daemon
