// The CLI's browser live view (client/cpp/live_view.h) over loopback: the page, the newest frame,
// the multipart stream of new frames (ending with the closing boundary when the view closes),
// errors for unknown paths and methods, and a clear error for a bad address.
#include "client/cpp/live_view.h"

#include <gtest/gtest.h>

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
  for (size_t at = stream.find("Content-Type: image/png"); at != std::string::npos;
       at = stream.find("Content-Type: image/png", at + 1))
    ++parts;
  // 100 ms apart, normally none is skipped; on a loaded machine the viewer may connect late or read
  // slowly and skip to the newest, but the newest is always sent before the stream ends.
  EXPECT_GE(parts, 2u) << stream;
  EXPECT_LE(parts, 4u) << stream;
  EXPECT_NE(stream.find("frame 4"), std::string::npos) << stream;
  EXPECT_EQ(stream.substr(stream.size() - 20), "--clearflowframe--\r\n");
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
  EXPECT_LT(VirtualMib(), before + 200) << "finished connections are joined (300 unjoined: ~2.4 GiB of stacks)";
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
