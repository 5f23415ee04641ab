#pragma once
// One HTTP connection to the web server: GET (and HEAD) of the page's files, and the upgrade of
// /ws to a WebSocket (handed over to a WebSession). A request that does not parse gets
// 400 Bad Request and the connection is closed; other methods get 405, unknown names 404.

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include <memory>
#include <optional>
#include <string>

namespace imud::daemon {

class WebHub;

struct HttpRoots {
  std::string web_root;
  std::string modules_root;
};

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(boost::asio::ip::tcp::socket socket, WebHub& hub, const HttpRoots& roots);
  void start() { read(); }

 private:
  using Request = boost::beast::http::request<boost::beast::http::empty_body>;
  void read();
  void handle(Request request);
  void reply_text(const Request& request, boost::beast::http::status status, const std::string& text,
                  bool keep_alive);
  template <typename Response>
  void write(std::shared_ptr<Response> response);

  boost::beast::tcp_stream stream_;
  WebHub& hub_;
  const HttpRoots& roots_;
  std::string peer_;
  boost::beast::flat_buffer buffer_;
  std::optional<boost::beast::http::request_parser<boost::beast::http::empty_body>> parser_;
};

}  // namespace imud::daemon
