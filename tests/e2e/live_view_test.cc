// The CLI's browser live view (client/cpp/live_view.h) over loopback: the page, the newest frame,
// the multipart stream of new frames (each whole at once, with the next part's headers; ending with
// the closing boundary when the view closes), a viewer that stops reading, errors for unknown paths
// and methods, and a clear error for a bad address.
#include "client/cpp/live_view.h"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/time.h>

#include <algorithm>
#include <atomic>
#include <boost/asio.hpp>
#include <chrono>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "tests/e2e/http_get.h"

namespace clearflow::testing {
namespace {

TEST(LiveView, ServesThePageTheNewestFrameAndErrors) {
  auto view = client::LiveView::Start("127.0.0.1:0");
  ASSERT_TRUE(view.ok()) << view.status();
  const int port = (*view)->port();
  ASSERT_GT(port, 0);
  EXPECT_EQ((*view)->url(), "http://127.0.0.1:" + std::to_string(port) + "/");
  EXPECT_NE(HttpGet(port, "/").find("<img id=\"view\" src=\"/stream\""), std::string::npos);
  EXPECT_EQ(HttpGet(port, "/frame.png").rfind("HTTP/1.1 404", 0), 0u);
  (*view)->Publish("first frame");
  (*view)->Publish("second frame");
  const std::string frame = HttpGet(port, "/frame.png");
  EXPECT_EQ(frame.rfind("HTTP/1.1 200 OK", 0), 0u) << frame;
  EXPECT_NE(frame.find("Content-Type: image/png"), std::string::npos);
  EXPECT_EQ(frame.substr(frame.size() - 12), "second frame");
  EXPECT_EQ(HttpGet(port, "/nope").rfind("HTTP/1.1 404", 0), 0u);
  EXPECT_EQ(HttpRequest(port, "POST / HTTP/1.1\r\n\r\n").rfind("HTTP/1.1 405", 0), 0u);
}

TEST(LiveView, StreamsEveryNewFrameUntilItCloses) {
  auto view = client::LiveView::Start("127.0.0.1:0");
  ASSERT_TRUE(view.ok()) << view.status();
  const int port = (*view)->port();
  (*view)->Publish("frame 1");
  std::string stream;
  std::thread viewer([&] { stream = HttpGet(port, "/stream"); });
  // Publish a few more while the viewer reads, then close the view: the stream ends.
  for (int i = 2; i <= 4; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    (*view)->Publish("frame " + std::to_string(i));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  view->reset();
  viewer.join();
  EXPECT_EQ(stream.rfind("HTTP/1.1 200 OK", 0), 0u) << stream;
  EXPECT_NE(stream.find("multipart/x-mixed-replace; boundary=clearflowframe"), std::string::npos);
  size_t parts = 0;
  for (size_t at = stream.find("frame "); at != std::string::npos; at = stream.find("frame ", at + 1)) ++parts;
  // 100 ms apart, normally none is skipped; on a loaded machine the viewer may connect late or read
  // slowly and skip to the newest, but the newest is always sent before the stream ends.
  EXPECT_GE(parts, 2u) << stream;
  EXPECT_LE(parts, 4u) << stream;
  EXPECT_NE(stream.find("frame 4"), std::string::npos) << stream;
  EXPECT_EQ(stream.substr(stream.size() - 20), "--clearflowframe--\r\n");
}

// What arrives on a /stream connection until `want` bytes came or nothing more came for 5 s. recv(2)
// honours SO_RCVTIMEO (asio's blocking read would wait in poll() without a limit).
std::string ReadStream(boost::asio::ip::tcp::socket& socket, size_t want) {
  std::string got;
  char buf[16384];
  while (got.size() < want) {
    const ssize_t n = ::recv(socket.native_handle(), buf, sizeof buf, 0);
    if (n <= 0) break;
    got.append(buf, static_cast<size_t>(n));
  }
  return got;
}

// A still camera: one frame and nothing after it. A browser completes a part when it has parsed the
// next part's headers, so the whole PNG and, right after it, the delimiter and the headers of the
// next part must arrive without a further frame (they used to wait for the next frame, and the
// page showed a broken image until the camera moved).
TEST(LiveView, EachFrameArrivesWholeWithTheNextPartsHeaders) {
  namespace asio = boost::asio;
  auto view = client::LiveView::Start("127.0.0.1:0");
  ASSERT_TRUE(view.ok()) << view.status();
  std::string png(154203, '\0');  // the size of the frame of the report; bytes that vary
  for (size_t i = 0; i < png.size(); ++i) png[i] = static_cast<char>((i * 2654435761u) >> 13);
  (*view)->Publish(png);
  asio::io_context io;
  asio::ip::tcp::socket socket(io);
  socket.connect(asio::ip::tcp::endpoint(asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>((*view)->port())));
  timeval five_seconds{5, 0};  // a read that waits longer ends the test instead of hanging it
  setsockopt(socket.native_handle(), SOL_SOCKET, SO_RCVTIMEO, &five_seconds, sizeof five_seconds);
  asio::write(socket, asio::buffer(std::string("GET /stream HTTP/1.1\r\nHost: x\r\n\r\n")));
  const std::string part_headers = "--clearflowframe\r\nContent-Type: image/png\r\n\r\n";
  std::string head;
  while (head.find("\r\n\r\n") == std::string::npos) {
    const std::string got = ReadStream(socket, 1);
    if (got.empty()) break;
    head += got;
  }
  const size_t body_at = head.find("\r\n\r\n");
  ASSERT_NE(body_at, std::string::npos) << head;
  EXPECT_NE(head.find("multipart/x-mixed-replace; boundary=clearflowframe"), std::string::npos) << head;
  std::string body = head.substr(body_at + 4);
  const std::string first = part_headers + png + "\r\n" + part_headers;
  body += ReadStream(socket, first.size() - std::min(first.size(), body.size()));
  ASSERT_EQ(body.size(), first.size()) << "the frame or the next part's headers were held back";
  EXPECT_TRUE(body == first) << "not the frame as published, then the next part's headers";
  // The next frame: its PNG alone completes the part opened after the first.
  png[100] ^= 1;
  (*view)->Publish(png);
  const std::string second = png + "\r\n" + part_headers;
  const std::string more = ReadStream(socket, second.size());
  ASSERT_EQ(more.size(), second.size());
  EXPECT_TRUE(more == second);
  view->reset();
  EXPECT_EQ(ReadStream(socket, 1 << 20), "\r\n--clearflowframe--\r\n") << "the open part is closed";
}

// A viewer that connects and stops reading (a frozen tab, a stalled tunnel): once the socket's
// buffers are full, the stream gives up after its 5 s send timeout, and closing the view does not
// wait for that viewer (it used to wait for ever: asio's blocking write ignores SO_SNDTIMEO).
TEST(LiveView, AViewerThatStopsReadingDoesNotHoldTheViewOpen) {
  namespace asio = boost::asio;
  auto view = client::LiveView::Start("127.0.0.1:0");
  ASSERT_TRUE(view.ok()) << view.status();
  asio::io_context io;
  asio::ip::tcp::socket socket(io);
  socket.connect(asio::ip::tcp::endpoint(asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>((*view)->port())));
  asio::write(socket, asio::buffer(std::string("GET /stream HTTP/1.1\r\nHost: x\r\n\r\n")));
  (*view)->Publish(std::string(64 << 20, 'x'));  // far more than loopback's socket buffers hold
  std::atomic<bool> closed{false};
  std::thread closer([&] {
    view->reset();
    closed = true;
  });
  for (int i = 0; i < 600 && !closed; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_TRUE(closed) << "closing the view waited for a viewer that reads nothing";
  socket.close();  // lets the old code's write fail, so that the test ends either way
  closer.join();
}

TEST(LiveView, CameraMovesReachTheHandler) {
  auto view = client::LiveView::Start("127.0.0.1:0");
  ASSERT_TRUE(view.ok()) << view.status();
  const int port = (*view)->port();
  EXPECT_EQ(HttpGet(port, "/camera").rfind("HTTP/1.1 404", 0), 0u) << "no handler: watch only";
  std::vector<std::string> calls;
  (*view)->SetCameraHandler([&](std::optional<double> az, std::optional<double> el, std::optional<double> zoom) {
    auto text = [](std::optional<double> v) { return v ? std::to_string(int(*v)) : std::string("-"); };
    calls.push_back(text(az) + " " + text(el) + " " + text(zoom));
    return std::string("{\"azimuth\": 1}");
  });
  const std::string answer = HttpGet(port, "/camera?azimuth=120&zoom=2");
  EXPECT_EQ(answer.rfind("HTTP/1.1 200 OK", 0), 0u) << answer;
  EXPECT_NE(answer.find("application/json"), std::string::npos);
  EXPECT_EQ(answer.substr(answer.size() - 14), "{\"azimuth\": 1}");
  HttpGet(port, "/camera");
  EXPECT_EQ(HttpGet(port, "/camera?zoom=big").rfind("HTTP/1.1 400", 0), 0u);
  EXPECT_NE(HttpGet(port, "/camera?tilt=3").find("'tilt=3'"), std::string::npos);
  EXPECT_EQ(HttpGet(port, "/camera?elevation=nan").rfind("HTTP/1.1 400", 0), 0u);
  ASSERT_EQ(calls.size(), 2u);
  EXPECT_EQ(calls[0], "120 - 2");
  EXPECT_EQ(calls[1], "- - -");
}

TEST(LiveView, ClicksReachThePickHandler) {
  auto view = client::LiveView::Start("127.0.0.1:0");
  ASSERT_TRUE(view.ok()) << view.status();
  const int port = (*view)->port();
  EXPECT_EQ(HttpGet(port, "/pick?x=1&y=2").rfind("HTTP/1.1 404", 0), 0u) << "no handler: no picking";
  std::vector<std::pair<uint32_t, uint32_t>> calls;
  (*view)->SetPickHandler([&](uint32_t x, uint32_t y) {
    calls.emplace_back(x, y);
    return std::string("{\"x\": 1}");
  });
  const std::string answer = HttpGet(port, "/pick?x=320&y=7");
  EXPECT_EQ(answer.rfind("HTTP/1.1 200 OK", 0), 0u) << answer;
  EXPECT_EQ(answer.substr(answer.size() - 8), "{\"x\": 1}");
  EXPECT_EQ(HttpGet(port, "/pick?x=3").rfind("HTTP/1.1 400", 0), 0u) << "y is required";
  EXPECT_EQ(HttpGet(port, "/pick?x=-1&y=2").rfind("HTTP/1.1 400", 0), 0u);
  EXPECT_NE(HttpGet(port, "/pick?x=1&z=2").find("'z=2'"), std::string::npos);
  ASSERT_EQ(calls.size(), 1u);
  EXPECT_EQ(calls[0], std::pair(320u, 7u));
  // The page sends a click (not a drag) to /pick.
  EXPECT_NE(HttpGet(port, "/").find("/pick?x="), std::string::npos);
}

// This process's virtual memory in MiB (/proc/self/status VmSize): a finished thread that is never
// joined keeps its stack (8 MiB) mapped.
double VirtualMib() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmSize:", 0) == 0) return std::stod(line.substr(7)) / 1024.0;
  }
  return 0;
}

TEST(LiveView, ManyCameraMovesLeaveNoThreadsBehind) {
  auto view = client::LiveView::Start("127.0.0.1:0");
  ASSERT_TRUE(view.ok()) << view.status();
  (*view)->SetCameraHandler([](auto, auto, auto) { return std::string("{}"); });
  const double before = VirtualMib();
  for (int i = 0; i < 300; ++i) ASSERT_EQ(HttpGet((*view)->port(), "/camera?azimuth=" + std::to_string(i)).rfind("HTTP/1.1 200", 0), 0u);
  // The margin is for malloc: each connection thread that runs while others still do gets an arena
  // of its own (64 MiB reserved), so a loaded machine adds a few hundred MiB (seen: 208) that are
  // no leak; 300 unjoined threads would add their 8 MiB stacks, ~2.4 GiB.
  EXPECT_LT(VirtualMib(), before + 1024) << "finished connections are joined (300 unjoined: ~2.4 GiB of stacks)";
}

TEST(LiveView, BadAddressesNameTheFlag) {
  for (const std::string address : {"127.0.0.1", "127.0.0.1:99999", "nohost:80", "127.0.0.1:x"}) {
    auto view = client::LiveView::Start(address);
    ASSERT_FALSE(view.ok()) << address;
    EXPECT_EQ(view.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_NE(view.status().message().find("--live-view '" + address + "'"), std::string::npos) << view.status();
  }
}

}  // namespace
}  // namespace clearflow::testing
