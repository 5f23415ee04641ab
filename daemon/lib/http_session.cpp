#include "http_session.hpp"

#include "http_files.hpp"
#include "web_hub.hpp"
#include "web_session.hpp"

#include <boost/beast/websocket.hpp>
#include <spdlog/spdlog.h>

#include <chrono>

namespace imud::daemon {

namespace beast = boost::beast;
namespace http = beast::http;

namespace {

constexpr auto kRequestTimeout = std::chrono::seconds(30);
constexpr std::uint32_t kHeaderLimit = 8 * 1024;
constexpr const char* kServerName = "imud/" IMUD_VERSION_STRING;

std::shared_ptr<spdlog::logger> web_log() {
  static auto l = spdlog::get("web") ? spdlog::get("web") : spdlog::default_logger();
  return l;
}

std::string peer_of(const boost::asio::ip::tcp::socket& socket) {
  beast::error_code ec;
  const auto remote = socket.remote_endpoint(ec);
  return ec ? std::string("?") : remote.address().to_string() + ":" + std::to_string(remote.port());
}

}  // namespace

HttpSession::HttpSession(boost::asio::ip::tcp::socket socket, WebHub& hub, const HttpRoots& roots)
    : stream_(std::move(socket)), hub_(hub), roots_(roots), peer_(peer_of(stream_.socket())) {}

void HttpSession::read() {
  parser_.emplace();
  parser_->header_limit(kHeaderLimit);
  parser_->body_limit(0);  // GET and the upgrade have no body
  stream_.expires_after(kRequestTimeout);
  http::async_read(stream_, buffer_, *parser_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
    if (ec == http::error::end_of_stream || ec == beast::error::timeout || ec == boost::asio::error::eof ||
        ec == boost::asio::error::connection_reset || ec == boost::asio::error::operation_aborted) {
      beast::error_code ignored;
      self->stream_.socket().shutdown(boost::asio::ip::tcp::socket::shutdown_both, ignored);
      return;
    }
    if (ec) {
      // Anything else is a request that does not parse: answer it, then hang up (the byte stream
      // cannot be trusted to hold another request).
      web_log()->info("{}: bad HTTP request: {}", self->peer_, ec.message());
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
    if (hub_.sessions() >= hub_.max_sessions()) {
      web_log()->warn("{}: live display refused: {} already open", peer_, hub_.max_sessions());
      reply_text(request, http::status::service_unavailable,
                 "too many live displays open (at most " + std::to_string(hub_.max_sessions()) + ")\n", false);
      return;
    }
    auto session = std::make_shared<WebSession>(std::move(stream_), hub_, peer_);
    session->start(std::move(request));
    return;
  }
  if (request.method() != http::verb::get && request.method() != http::verb::head) {
    reply_text(request, http::status::method_not_allowed, "only GET and HEAD\n", request.keep_alive());
    return;
  }
  const auto file = resolve_static_file(target, roots_.web_root, roots_.modules_root);
  http::file_body::value_type body;
  beast::error_code ec;
  if (file) body.open(file->path.c_str(), beast::file_mode::scan, ec);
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
