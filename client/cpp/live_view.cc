#include "client/cpp/live_view.h"

#include <sys/socket.h>
#include <sys/time.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <boost/asio.hpp>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"

namespace clearflow::client {
namespace {

namespace asio = boost::asio;
using asio::ip::tcp;

constexpr char kBoundary[] = "clearflowframe";
// The page: the stream as an image; with camera control (GET /camera answers), dragging turns the
// camera (0.3 degrees per pixel) and the wheel zooms, one move in flight at a time; a click (a
// press and release less than 4 pixels apart) asks GET /pick?x=..&y=.. for the image pixel under it.
constexpr char kPage[] = R"(<!doctype html><html><head><meta charset="utf-8"><title>ClearFlow live view</title>
<style>body{margin:0;background:#1b1b22;display:flex;align-items:center;justify-content:center;height:100vh}
img{max-width:100vw;max-height:100vh;user-select:none;-webkit-user-drag:none}</style></head>
<body><img id="view" src="/stream" alt="ClearFlow interactive stream" draggable="false">
<script>
let cam = null, busy = false, dirty = false, drag = null, down = null;
function send() {
  if (!cam || busy || !dirty) return;
  busy = true; dirty = false;
  fetch(`/camera?azimuth=${cam.azimuth}&elevation=${cam.elevation}&zoom=${cam.zoom}`)
    .then(r => r.ok ? r.json() : null).then(c => { if (c) cam = Object.assign(c, dirty ? cam : {}); })
    .finally(() => { busy = false; send(); });
}
fetch('/camera').then(r => r.ok ? r.json() : null).then(c => { cam = c; }).catch(() => {});
const view = document.getElementById('view');
view.addEventListener('pointerdown', e => {
  drag = [e.clientX, e.clientY]; down = [e.clientX, e.clientY]; view.setPointerCapture(e.pointerId);
});
view.addEventListener('pointerup', e => {
  drag = null;
  if (!cam || !down || !(Math.hypot(e.clientX - down[0], e.clientY - down[1]) < 4)) return;
  const box = view.getBoundingClientRect();
  const x = Math.floor((e.clientX - box.left) / box.width * view.naturalWidth);
  const y = Math.floor((e.clientY - box.top) / box.height * view.naturalHeight);
  fetch(`/pick?x=${x}&y=${y}`).catch(() => {});
});
view.addEventListener('pointermove', e => {
  if (!drag || !cam) return;
  cam.azimuth -= 0.3 * (e.clientX - drag[0]);
  cam.elevation = Math.max(-89, Math.min(89, cam.elevation + 0.3 * (e.clientY - drag[1])));
  drag = [e.clientX, e.clientY]; dirty = true; send();
});
view.addEventListener('wheel', e => {
  if (!cam) return;
  e.preventDefault();
  cam.zoom = Math.max(0.05, Math.min(50, cam.zoom * Math.exp(-0.001 * e.deltaY))); dirty = true; send();
}, {passive: false});
</script></body></html>
)";

// A blocked write to a viewer that stopped reading gives up after this long.
void SetSendTimeout(tcp::socket& socket, int seconds) {
  timeval tv{seconds, 0};
  setsockopt(socket.native_handle(), SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
  setsockopt(socket.native_handle(), SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
}

}  // namespace

struct LiveView::Impl {
  asio::io_context io;
  tcp::acceptor acceptor{io};
  std::thread accept_thread;
  std::mutex mu;
  std::condition_variable changed;
  std::string frame;      // newest PNG
  uint64_t sequence = 0;  // frames published so far
  bool closing = false;
  LiveView::CameraHandler camera;
  LiveView::PickHandler pick;
  // One thread per connection; the page's camera moves are a connection each, so finished ones are
  // joined as new ones come (a long session would otherwise keep every finished thread).
  struct Connection {
    std::thread thread;
    std::shared_ptr<std::atomic<bool>> done;
  };
  std::vector<Connection> connections;
  std::vector<std::shared_ptr<tcp::socket>> sockets;  // to shut down on close

  // Joins the finished connections (their last step is setting `done`). mu is held.
  void ReapFinished() {
    for (auto it = connections.begin(); it != connections.end();) {
      if (it->done->load()) {
        it->thread.join();
        it = connections.erase(it);
      } else {
        ++it;
      }
    }
  }

  void AcceptLoop() {
    for (;;) {
      auto socket = std::make_shared<tcp::socket>(io);
      boost::system::error_code ec;
      acceptor.accept(*socket, ec);
      std::lock_guard<std::mutex> lock(mu);
      if (closing) return;
      if (ec) continue;
      SetSendTimeout(*socket, 5);
      ReapFinished();
      sockets.push_back(socket);
      auto done = std::make_shared<std::atomic<bool>>(false);
      connections.push_back({std::thread([this, socket, done] {
                               Serve(*socket);
                               {
                                 // The viewer sees the end of the response. Closed under the lock, so
                                 // that the destructor's shutdown never meets a closed (and perhaps
                                 // reused) descriptor.
                                 std::lock_guard<std::mutex> finished(mu);
                                 std::erase(sockets, socket);
                                 boost::system::error_code ignored;
                                 socket->shutdown(tcp::socket::shutdown_both, ignored);
                                 socket->close(ignored);
                               }
                               done->store(true);
                             }),
                             done});
    }
  }

  // Every byte, in order, or false. send(2) itself, not asio::write: asio's blocking write waits
  // for a full send buffer in poll() without a limit, so the socket's SO_SNDTIMEO would never end a
  // write to a viewer that stopped reading (and the destructor would wait for it for ever).
  static bool Write(tcp::socket& socket, absl::string_view bytes) {
    while (!bytes.empty()) {
      const ssize_t n = ::send(socket.native_handle(), bytes.data(), bytes.size(), MSG_NOSIGNAL);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return false;  // the viewer left, or read nothing for the send timeout
      bytes.remove_prefix(static_cast<size_t>(n));
    }
    return true;
  }

  // GET /camera?azimuth=..&elevation=..&zoom=..: each given parameter must be a finite number.
  template <class Respond>
  void Camera(const std::string& path, Respond& respond) {
    if (!camera) return respond("404 Not Found", "text/plain", "this view only watches (no --control)\n");
    std::optional<double> values[3];
    const char* names[3] = {"azimuth", "elevation", "zoom"};
    const size_t q = path.find('?');
    if (q != std::string::npos) {
      for (absl::string_view pair : absl::StrSplit(absl::string_view(path).substr(q + 1), '&', absl::SkipEmpty())) {
        const size_t eq = pair.find('=');
        const absl::string_view key = pair.substr(0, eq), value = eq == absl::string_view::npos ? "" : pair.substr(eq + 1);
        int k = 0;
        while (k < 3 && key != names[k]) ++k;
        double v = 0;
        if (k == 3 || !absl::SimpleAtod(value, &v) || !std::isfinite(v))
          return respond("400 Bad Request", "text/plain",
                         absl::StrCat("/camera: '", pair, "': expected azimuth, elevation or zoom = a finite number\n"));
        values[k] = v;
      }
    }
    respond("200 OK", "application/json", camera(values[0], values[1], values[2]));
  }

  // GET /pick?x=..&y=..: an image pixel (non-negative integers) for the pick handler.
  template <class Respond>
  void Pick(const std::string& path, Respond& respond) {
    if (!pick) return respond("404 Not Found", "text/plain", "this view does not pick (no --control)\n");
    int64_t xy[2] = {-1, -1};
    for (absl::string_view pair : absl::StrSplit(absl::string_view(path).substr(6), '&', absl::SkipEmpty())) {
      const size_t eq = pair.find('=');
      const absl::string_view key = pair.substr(0, eq), value = eq == absl::string_view::npos ? "" : pair.substr(eq + 1);
      int64_t v = -1;
      if ((key != "x" && key != "y") || !absl::SimpleAtoi(value, &v) || v < 0 || v > 65535)
        return respond("400 Bad Request", "text/plain",
                       absl::StrCat("/pick: '", pair, "': expected x or y = a pixel index in [0, 65535]\n"));
      xy[key == "x" ? 0 : 1] = v;
    }
    if (xy[0] < 0 || xy[1] < 0) return respond("400 Bad Request", "text/plain", "/pick needs x and y\n");
    respond("200 OK", "application/json", pick(uint32_t(xy[0]), uint32_t(xy[1])));
  }

  void Serve(tcp::socket& socket) {
    asio::streambuf request;
    boost::system::error_code ec;
    asio::read_until(socket, request, "\r\n\r\n", ec);
    if (ec) return;
    std::string line;
    std::istream in(&request);
    std::getline(in, line);
    // "GET /path HTTP/1.1"
    const size_t a = line.find(' '), b = a == std::string::npos ? a : line.find(' ', a + 1);
    const std::string method = line.substr(0, a), path = a == std::string::npos ? "" : line.substr(a + 1, b - a - 1);
    auto respond = [&](absl::string_view status, absl::string_view type, absl::string_view body) {
      Write(socket, absl::StrCat("HTTP/1.1 ", status, "\r\nContent-Type: ", type, "\r\nContent-Length: ", body.size(),
                                 "\r\nCache-Control: no-store\r\nConnection: close\r\n\r\n"));
      Write(socket, body);
    };
    if (method != "GET") return respond("405 Method Not Allowed", "text/plain", "GET only\n");
    if (path == "/" || path == "/index.html") return respond("200 OK", "text/html; charset=utf-8", kPage);
    if (path == "/frame.png") {
      std::string png;
      {
        std::lock_guard<std::mutex> lock(mu);
        png = frame;
      }
      if (png.empty()) return respond("404 Not Found", "text/plain", "no frame yet\n");
      return respond("200 OK", "image/png", png);
    }
    if (path == "/camera" || path.rfind("/camera?", 0) == 0) return Camera(path, respond);
    if (path.rfind("/pick?", 0) == 0) return Pick(path, respond);
    if (path != "/stream") return respond("404 Not Found", "text/plain", "try / , /stream or /frame.png\n");
    // A browser shows a part only once it has parsed the headers of the part after it (Chromium's
    // multipart image parser: the part ends at the next delimiter's header block, not at its bytes
    // or its Content-Length), so each frame goes out followed at once by the delimiter and the
    // headers of the next part, whose PNG comes with the next frame: a still camera still shows its
    // frame. Parts carry no Content-Length, since their headers leave before their frame exists.
    const std::string next_part = absl::StrCat("\r\n--", kBoundary, "\r\nContent-Type: image/png\r\n\r\n");
    boost::system::error_code ignored;
    socket.set_option(tcp::no_delay(true), ignored);  // the short trailer must not wait for an ACK
    if (!Write(socket, absl::StrCat("HTTP/1.1 200 OK\r\nContent-Type: multipart/x-mixed-replace; boundary=", kBoundary,
                                    "\r\nCache-Control: no-store\r\nConnection: close\r\n\r\n--", kBoundary,
                                    "\r\nContent-Type: image/png\r\n\r\n")))
      return;
    uint64_t sent = 0;
    for (;;) {
      std::string png;
      {
        std::unique_lock<std::mutex> lock(mu);
        changed.wait(lock, [&] { return closing || sequence > sent; });
        if (closing && sequence == sent) break;
        png = frame;  // the newest: frames published meanwhile are skipped
        sent = sequence;
      }
      // The whole PNG, then at once the next part's headers (TCP_NODELAY: nothing is held back).
      if (!Write(socket, png) || !Write(socket, next_part)) return;
    }
    // The part opened after the last frame stays empty; a browser keeps showing the last frame.
    Write(socket, absl::StrCat("\r\n--", kBoundary, "--\r\n"));
  }
};

LiveView::LiveView(std::unique_ptr<Impl> impl, std::string host, int port)
    : impl_(std::move(impl)), host_(std::move(host)), port_(port) {}

absl::StatusOr<std::unique_ptr<LiveView>> LiveView::Start(const std::string& address) {
  const size_t colon = address.rfind(':');
  int port = -1;
  if (colon == std::string::npos || !absl::SimpleAtoi(address.substr(colon + 1), &port) || port < 0 || port > 65535)
    return absl::InvalidArgumentError(absl::StrCat("--live-view '", address, "': expected HOST:PORT (PORT 0..65535)"));
  const std::string host = address.substr(0, colon);
  auto impl = std::make_unique<Impl>();
  boost::system::error_code ec;
  const asio::ip::address ip = asio::ip::make_address(host.empty() ? "127.0.0.1" : host, ec);
  if (ec) return absl::InvalidArgumentError(absl::StrCat("--live-view '", address, "': ", ec.message()));
  const tcp::endpoint endpoint(ip, static_cast<unsigned short>(port));
  impl->acceptor.open(endpoint.protocol(), ec);
  if (!ec) impl->acceptor.set_option(tcp::acceptor::reuse_address(true), ec);
  if (!ec) impl->acceptor.bind(endpoint, ec);
  if (!ec) impl->acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) return absl::InvalidArgumentError(absl::StrCat("--live-view '", address, "': ", ec.message()));
  const int bound = impl->acceptor.local_endpoint().port();
  Impl* raw = impl.get();
  impl->accept_thread = std::thread([raw] { raw->AcceptLoop(); });
  return std::unique_ptr<LiveView>(new LiveView(std::move(impl), ip.to_string(), bound));
}

LiveView::~LiveView() {
  {
    std::lock_guard<std::mutex> lock(impl_->mu);
    impl_->closing = true;
  }
  impl_->changed.notify_all();  // streams send the closing boundary and end
  // Closing a listening socket does not wake a blocked accept() on Linux: connect to it once.
  {
    boost::system::error_code ec;
    tcp::socket wake(impl_->io);
    const auto local = impl_->acceptor.local_endpoint(ec);
    const auto target = local.address().is_unspecified() ? asio::ip::make_address("127.0.0.1") : local.address();
    if (!ec) wake.connect(tcp::endpoint(target, local.port()), ec);
  }
  impl_->accept_thread.join();
  boost::system::error_code ec;
  impl_->acceptor.close(ec);
  // A connection still reading its request stops reading (its writes, the streams' last parts,
  // still go out; a viewer that stopped reading times out after 5 s).
  std::vector<Impl::Connection> connections;
  {
    std::lock_guard<std::mutex> lock(impl_->mu);
    for (const auto& socket : impl_->sockets) ::shutdown(socket->native_handle(), SHUT_RD);
    connections.swap(impl_->connections);
  }
  for (Impl::Connection& c : connections) c.thread.join();
}

std::string LiveView::url() const { return absl::StrCat("http://", host_, ":", port_, "/"); }

void LiveView::SetCameraHandler(CameraHandler handler) {
  std::lock_guard<std::mutex> lock(impl_->mu);
  impl_->camera = std::move(handler);
}

void LiveView::SetPickHandler(PickHandler handler) {
  std::lock_guard<std::mutex> lock(impl_->mu);
  impl_->pick = std::move(handler);
}

void LiveView::Publish(std::string png) {
  {
    std::lock_guard<std::mutex> lock(impl_->mu);
    impl_->frame = std::move(png);
    ++impl_->sequence;
  }
  impl_->changed.notify_all();
}

}  // namespace clearflow::client
