#pragma once
// One HTTP connection to the web server: GET (and HEAD) of the page's files, and the upgrade of
// /ws to a WebSocket (handed over to a WebSession). A request that does not parse gets
// 400 Bad Request and the connection is closed; other methods get 405, unknown names and anything
// that is not a regular file 404. A WebSocket is opened only for the page's own origin (the
// browser's Origin is this server's http://HOST:PORT), a configured one, or a client that sends no
// Origin (not a browser): any other web page the user has open gets 403, so it cannot read the stream.

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace imud::daemon {

class WebHub;

struct HttpSite {
  std::string web_root;
  std::string modules_root;
  /// Origins (scheme://host[:port], as a browser sends them) allowed to open /ws besides the page's own.
  std::vector<std::string> allowed_origins;
};

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(boost::asio::ip::tcp::socket socket, WebHub& hub, const HttpSite& site);
  ~HttpSession();
  void start();
  /// Waiting for a request (between keep-alive requests, or before the first).
  bool idle() const { return idle_; }
  void close();

 private:
  using Request = boost::beast::http::request<boost::beast::http::empty_body>;
  void read();
  void handle(Request request);
  void reply_text(const Request& request, boost::beast::http::status status, const std::string& text,
                  bool keep_alive);
  template <typename Response>
  void write(std::shared_ptr<Response> response);
  bool origin_allowed(const Request& request) const;

  boost::beast::tcp_stream stream_;
  WebHub& hub_;
  const HttpSite& site_;
  std::string peer_;
  std::uint64_t serial_ = 0;
  bool idle_ = false;
  bool upgraded_ = false;
  boost::beast::flat_buffer buffer_;
  std::optional<boost::beast::http::request_parser<boost::beast::http::empty_body>> parser_;
};

}  // namespace imud::daemon
