// Plain HTTP/1.1 requests to a loopback port for the live view tests: send one request, read the
// answer until the server closes the connection.
#pragma once

#include <boost/asio.hpp>
#include <string>

namespace clearflow::testing {

// The whole answer (status line, headers, body), or "" when nothing listens on the port.
inline std::string HttpRequest(int port, const std::string& request) {
  namespace asio = boost::asio;
  asio::io_context io;
  asio::ip::tcp::socket socket(io);
  boost::system::error_code ec;
  socket.connect(asio::ip::tcp::endpoint(asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)), ec);
  if (!ec) asio::write(socket, asio::buffer(request), ec);
  std::string out;
  if (ec) return out;
  char buf[8192];
  while (!ec) {
    const size_t n = socket.read_some(asio::buffer(buf), ec);
    out.append(buf, n);
  }
  return out;
}

inline std::string HttpGet(int port, const std::string& path) {
  return HttpRequest(port, "GET " + path + " HTTP/1.1\r\nHost: x\r\n\r\n");
}

// The body of an answer ("" without one).
inline std::string HttpBody(const std::string& response) {
  const size_t at = response.find("\r\n\r\n");
  return at == std::string::npos ? std::string() : response.substr(at + 4);
}

}  // namespace clearflow::testing
