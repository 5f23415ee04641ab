#include "http_session.hpp"

#include "http_files.hpp"
#include "log_text.hpp"
#include "named_logs.hpp"
#include "web_hub.hpp"
#include "web_session.hpp"

#include <boost/beast/websocket.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>

namespace imud::daemon {

namespace beast = boost::beast;
namespace http = beast::http;

namespace {

constexpr auto kRequestTimeout = std::chrono::seconds(30);
constexpr std::uint32_t kHeaderLimit = 8 * 1024;
constexpr const char* kServerName = "imud/" IMUD_VERSION_STRING;

std::string peer_of(const boost::asio::ip::tcp::socket& socket) {
  beast::error_code ec;
  const auto remote = socket.remote_endpoint(ec);
  return ec ? std::string("?") : remote.address().to_string() + ":" + std::to_string(remote.port());
}

}  // namespace

HttpSession::HttpSession(boost::asio::ip::tcp::socket socket, WebHub& hub, const HttpSite& site)
    : stream_(std::move(socket)), hub_(hub), site_(site), peer_(peer_of(stream_.socket())) {}

HttpSession::~HttpSession() {
  if (serial_ != 0) hub_.http_closed(serial_);
}

void HttpSession::start() {
  serial_ = hub_.http_opened(shared_from_this());
  read();
}

void HttpSession::close() {
  if (upgraded_) return;  // the WebSession owns the socket now
  beast::error_code ignored;
  stream_.socket().shutdown(boost::asio::ip::tcp::socket::shutdown_both, ignored);
  stream_.socket().close(ignored);
}

bool HttpSession::origin_allowed(const Request& request) const {
  const auto origin = request.find(http::field::origin);
  if (origin == request.end()) return true;  // not a browser: nothing a web page could abuse
  const beast::string_view value = origin->value();
  const auto host = request.find(http::field::host);
  // The page's own origin. Scheme and host compare without case (RFC 6454).
  if (host != request.end()) {
    const std::string own = "http://" + std::string(host->value());
    if (beast::iequals(value, own)) return true;
  }
  for (const auto& allowed : site_.allowed_origins)
    if (beast::iequals(value, allowed)) return true;
  return false;
}

void HttpSession::read() {
  parser_.emplace();
  parser_->header_limit(kHeaderLimit);
  parser_->body_limit(0);  // GET and the upgrade have no body
  stream_.expires_after(kRequestTimeout);
  idle_ = buffer_.size() == 0;
  http::async_read(stream_, buffer_, *parser_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
    self->idle_ = false;
    if (ec == http::error::end_of_stream || ec == beast::error::timeout || ec == boost::asio::error::eof ||
        ec == boost::asio::error::connection_reset || ec == boost::asio::error::operation_aborted) {
      beast::error_code ignored;
      self->stream_.socket().shutdown(boost::asio::ip::tcp::socket::shutdown_both, ignored);
      return;
    }
    if (ec) {
      // Anything else is a request that does not parse: answer it, then hang up (the byte stream
      // cannot be trusted to hold another request).
      if (self->hub_.request_log.allow())
        web_log()->info("{}: bad HTTP request: {}{}", self->peer_, ec.message(), self->hub_.request_log.not_logged());
      Request none;
      none.version(11);
      self->reply_text(none, http::status::bad_request, "bad request: " + ec.message() + "\n", false);
      return;
    }
    self->handle(self->parser_->release());
  });
}

void HttpSession::handle(Request request) {
  const std::string_view target(request.target().data(), request.target().size());
  if (target == "/ws" || target.starts_with("/ws?")) {
    if (!beast::websocket::is_upgrade(request)) {
      reply_text(request, http::status::bad_request, "/ws is a WebSocket\n", request.keep_alive());
      return;
    }
    if (!origin_allowed(request)) {
      const auto origin = request.find(http::field::origin);
      if (hub_.request_log.allow())
        web_log()->warn("{}: WebSocket refused for origin {} (not this page's, not in http.allowed_origins){}", peer_,
                        printable(std::string(origin->value())), hub_.request_log.not_logged());
      reply_text(request, http::status::forbidden, "this origin may not open the live stream\n", false);
      return;
    }
    if (hub_.sessions() >= hub_.max_sessions()) {
      hub_.refused(peer_);
      reply_text(request, http::status::service_unavailable,
                 "too many live displays open (at most " + std::to_string(hub_.max_sessions()) + ")\n", false);
      return;
    }
    upgraded_ = true;
    auto session = std::make_shared<WebSession>(std::move(stream_), hub_, peer_);
    session->start(std::move(request));
    return;
  }
  if (request.method() != http::verb::get && request.method() != http::verb::head) {
    reply_text(request, http::status::method_not_allowed, "only GET and HEAD\n", request.keep_alive());
    return;
  }
  const auto file = resolve_static_file(target, site_.web_root, site_.modules_root);
  http::file_body::value_type body;
  beast::error_code ec;
  // A directory opens (and reports a size) but cannot be read: only regular files are served.
  std::error_code fs_ec;
  if (file && !std::filesystem::is_regular_file(file->path, fs_ec)) ec = beast::http::error::bad_target;
  if (file && !ec) body.open(file->path.c_str(), beast::file_mode::scan, ec);
  if (!file || ec) {
    reply_text(request, http::status::not_found, "not found\n", request.keep_alive());
    return;
  }
  const auto size = body.size();
  if (request.method() == http::verb::head) {
    auto response = std::make_shared<http::response<http::empty_body>>(http::status::ok, request.version());
    response->set(http::field::server, kServerName);
    response->set(http::field::content_type, file->content_type);
    response->content_length(size);
    response->keep_alive(request.keep_alive());
    write(std::move(response));
    return;
  }
  auto response = std::make_shared<http::response<http::file_body>>(
      std::piecewise_construct, std::make_tuple(std::move(body)), std::make_tuple(http::status::ok, request.version()));
  response->set(http::field::server, kServerName);
  response->set(http::field::content_type, file->content_type);
  // The page and its libraries change with a rebuild or an npm ci, never while imud runs; a reload
  // should still see a new version.
  response->set(http::field::cache_control, "no-cache");
  response->content_length(size);
  response->keep_alive(request.keep_alive());
  write(std::move(response));
}

void HttpSession::reply_text(const Request& request, http::status status, const std::string& text, bool keep_alive) {
  auto response = std::make_shared<http::response<http::string_body>>(status, request.version());
  response->set(http::field::server, kServerName);
  response->set(http::field::content_type, "text/plain; charset=utf-8");
  response->body() = text;
  response->keep_alive(keep_alive);
  response->prepare_payload();
  write(std::move(response));
}

template <typename Response>
void HttpSession::write(std::shared_ptr<Response> response) {
  const bool keep_alive = response->keep_alive();
  http::async_write(stream_, *response,
                    [self = shared_from_this(), response, keep_alive](beast::error_code ec, std::size_t) {
                      if (!ec && keep_alive) {
                        self->read();
                        return;
                      }
                      beast::error_code ignored;
                      self->stream_.socket().shutdown(boost::asio::ip::tcp::socket::shutdown_send, ignored);
                    });
}

}  // namespace imud::daemon
