// End to end: the Interact stream answers requests with frames in order, coalesces a burst
// (latest wins, drops counted, the last request always answered), ends bad streams with the
// status Render would give, and survives clients that go away mid-stream. ImportObject turns
// .vtp bytes into a drawable session object.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <fcntl.h>

#include <boost/asio.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "client/cpp/clearflow_client.h"
#include "server/render/image.h"
#include "tests/e2e/http_get.h"
#include "tests/e2e/server_process.h"
#include "tests/e2e/session_fixture.h"
#include "tests/renderer_requirement.h"

extern char** environ;

namespace clearflow::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class InteractiveE2eTest : public SessionFixture<InteractiveE2eTest> {
 public:
  static constexpr const char* kName = "interact-e2e";

 protected:
  void SetUp() override {
    SessionFixture::SetUp();
    if (HasFatalFailure()) return;
    v1::ComputeStreamlinesRequest request;
    request.set_dataset("builtin/saddle");
    for (const auto& [x, y, z] : {std::array{0.1, 0.2, 0.3}, std::array{-0.5, 0.5, 0.0}}) {
      v1::Vec3* seed = request.add_seeds();
      seed->set_x(x), seed->set_y(y), seed->set_z(z);
    }
    request.mutable_params()->set_step_size(0.05);
    request.set_session(session_);
    auto lines = client_->ComputeStreamlines(request);
    ASSERT_TRUE(lines.ok()) << lines.status();
    object_ = lines->object();
    // Render answers UNAVAILABLE on a server without EGL: nothing below can draw then.
    v1::RenderRequest probe;
    probe.set_session(session_);
    probe.add_items()->set_object(object_);
    probe.set_width(16);
    probe.set_height(16);
    auto r = client_->Render(probe);
    if (!r.ok() && testing::SaysNoRenderer(r.status().message()))
      CLEARFLOW_SKIP_WITHOUT_RENDERER(r.status().ToString());
    ASSERT_TRUE(r.ok()) << r.status();
  }

  v1::InteractRequest Request(uint64_t id, bool with_scene, uint32_t w = 320, uint32_t h = 240) {
    v1::InteractRequest r;
    r.set_request_id(id);
    if (with_scene) {
      r.set_session(session_);
      v1::RenderItem* item = r.add_items();
      item->set_object(object_);
      item->set_color_by("speed");
      r.set_width(w);
      r.set_height(h);
    }
    r.mutable_camera()->set_azimuth_deg(double(id) * 5.0);
    r.mutable_camera()->set_elevation_deg(20);
    return r;
  }

  std::string object_;
};

TEST_F(InteractiveE2eTest, LockstepRequestsEachGetTheirOwnFrame) {
  auto stream = client_->Interact();
  for (uint64_t id = 1; id <= 4; ++id) {
    ASSERT_TRUE(stream->Write(Request(id, id == 1)));
    v1::Frame frame;
    ASSERT_TRUE(stream->Read(&frame)) << stream->Finish();
    EXPECT_EQ(frame.request_id(), id);
    EXPECT_EQ(frame.dropped(), 0u);
    EXPECT_EQ(frame.width(), 320u);
    EXPECT_EQ(frame.height(), 240u);
    auto image = render::DecodePng(std::vector<uint8_t>(frame.png().begin(), frame.png().end()));
    ASSERT_TRUE(image.ok()) << image.status();
    EXPECT_EQ(image->width, 320);
    EXPECT_EQ(image->height, 240);
    // The scene is uploaded once; later camera moves only re-draw.
    if (id > 1) {
      EXPECT_EQ(frame.compute_seconds(), 0.0);
    }
  }
  // A size change applies from that request on.
  v1::InteractRequest resize = Request(5, false);
  resize.set_width(200);
  resize.set_height(100);
  ASSERT_TRUE(stream->Write(resize));
  v1::Frame frame;
  ASSERT_TRUE(stream->Read(&frame));
  EXPECT_EQ(frame.request_id(), 5u);
  EXPECT_EQ(frame.width(), 200u);
  EXPECT_EQ(frame.height(), 100u);
  stream->WritesDone();
  EXPECT_FALSE(stream->Read(&frame));
  EXPECT_TRUE(stream->Finish().ok());
}

TEST_F(InteractiveE2eTest, BurstIsCoalescedAndTheLastRequestIsAnswered) {
  constexpr uint64_t kRequests = 50;
  auto stream = client_->Interact();
  for (uint64_t id = 1; id <= kRequests; ++id)
    ASSERT_TRUE(stream->Write(Request(id, id == 1, 1024, 768)));
  stream->WritesDone();
  std::vector<v1::Frame> frames;
  v1::Frame frame;
  while (stream->Read(&frame)) frames.push_back(frame);
  ASSERT_TRUE(stream->Finish().ok());
  ASSERT_FALSE(frames.empty());
  EXPECT_LT(frames.size(), kRequests);
  uint64_t dropped = 0, previous = 0;
  for (const v1::Frame& f : frames) {
    EXPECT_GE(f.request_id(), 1u);
    EXPECT_LE(f.request_id(), kRequests);
    EXPECT_GT(f.request_id(), previous);  // ids only grow
    // Every request is answered or counted as dropped, none twice.
    EXPECT_EQ(f.request_id() - previous, f.dropped() + 1);
    previous = f.request_id();
    dropped += f.dropped();
    EXPECT_EQ(f.width(), 1024u);  // the size of request 1 is kept when it was coalesced away
  }
  EXPECT_GT(dropped, 0u);
  EXPECT_EQ(frames.back().request_id(), kRequests);
  EXPECT_EQ(frames.size() + dropped, kRequests);
}

TEST_F(InteractiveE2eTest, UnknownObjectEndsTheStreamWithNotFound) {
  auto stream = client_->Interact();
  v1::InteractRequest r = Request(1, true);
  r.mutable_items(0)->set_object(session_ + "/objects/999");
  ASSERT_TRUE(stream->Write(r));
  v1::Frame frame;
  EXPECT_FALSE(stream->Read(&frame));  // no WritesDone: the server ends the stream itself
  const absl::Status s = stream->Finish();
  EXPECT_EQ(s.code(), absl::StatusCode::kNotFound) << s;
  EXPECT_NE(s.message().find("items[0].object"), std::string_view::npos) << s;
}

TEST_F(InteractiveE2eTest, HugeSizeEndsTheStreamWithInvalidArgument) {
  auto stream = client_->Interact();
  ASSERT_TRUE(stream->Write(Request(1, true, 100000, 768)));
  v1::Frame frame;
  EXPECT_FALSE(stream->Read(&frame));
  const absl::Status s = stream->Finish();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
  EXPECT_NE(s.message().find("width and height"), std::string_view::npos) << s;
}

TEST_F(InteractiveE2eTest, BadRequestAfterGoodFramesEndsTheStream) {
  auto stream = client_->Interact();
  ASSERT_TRUE(stream->Write(Request(1, true)));
  v1::Frame frame;
  ASSERT_TRUE(stream->Read(&frame));
  v1::InteractRequest bad = Request(2, false);
  bad.mutable_camera()->set_elevation_deg(95);
  stream->Write(bad);
  EXPECT_FALSE(stream->Read(&frame));
  const absl::Status s = stream->Finish();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
  EXPECT_NE(s.message().find("request 2"), std::string_view::npos) << s;
}

TEST_F(InteractiveE2eTest, FirstRequestWithoutItemsIsRefused) {
  auto stream = client_->Interact();
  ASSERT_TRUE(stream->Write(Request(1, false)));
  v1::Frame frame;
  EXPECT_FALSE(stream->Read(&frame));
  EXPECT_EQ(stream->Finish().code(), absl::StatusCode::kInvalidArgument);
}

TEST_F(InteractiveE2eTest, ClientsThatGoAwayMidStreamLeaveTheServerServing) {
  {  // cancels while frames are in flight (the stream's destructor cancels too)
    auto stream = client_->Interact();
    for (uint64_t id = 1; id <= 20; ++id) stream->Write(Request(id, id == 1, 1024, 768));
    v1::Frame frame;
    ASSERT_TRUE(stream->Read(&frame));
    stream->Cancel();
  }
  {  // a CLI process killed mid-stream: the connection just drops
    const std::string cli = BinaryPath("clearflow"), address = server_->address(),
                      out = (dir_ / "killed").string();
    std::vector<std::string> args = {
        cli,     "--server", address, "interactive", "--session", session_,    "--item",
        object_, "--frames", "400",   "--rate",      "200",       "--out-dir", out};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid;
    ASSERT_EQ(posix_spawn(&pid, cli.c_str(), nullptr, nullptr, argv.data(), environ), 0);
    for (int i = 0; i < 200 && !fs::exists(fs::path(out) / "frame_0002.png"); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    EXPECT_TRUE(fs::exists(fs::path(out) / "frame_0001.png"));
  }
  auto stream = client_->Interact();
  ASSERT_TRUE(stream->Write(Request(1, true)));
  v1::Frame frame;
  ASSERT_TRUE(stream->Read(&frame)) << stream->Finish();
  EXPECT_EQ(frame.request_id(), 1u);
  stream->WritesDone();
  while (stream->Read(&frame)) {
  }
  EXPECT_TRUE(stream->Finish().ok());
  v1::RenderRequest render;
  render.set_session(session_);
  render.add_items()->set_object(object_);
  EXPECT_TRUE(client_->Render(render).ok());
}

TEST_F(InteractiveE2eTest, CliWritesNumberedFramesAndLatencies) {
  const std::string out = (dir_ / "cli").string();
  const CommandResult r =
      RunCommand({BinaryPath("clearflow"), "--server", server_->address(), "--json", "interactive",
                  "--session", session_, "--item", object_ + ":speed", "--frames", "6",
                  "--azimuth-step", "15", "--width", "256", "--height", "192", "--out-dir", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("requests").get<int>(), 6);
  EXPECT_EQ(j.at("last_request_id").get<int>(), 6);
  const int frames = j.at("frames").get<int>();
  EXPECT_EQ(frames + j.at("dropped").get<int>(), 6);
  EXPECT_GT(j.at("latency_p99_seconds").get<double>(), 0.0);
  EXPECT_GE(j.at("latency_p99_seconds").get<double>(), j.at("latency_p50_seconds").get<double>());
  for (int i = 1; i <= frames; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d.png", i);
    EXPECT_TRUE(fs::exists(fs::path(out) / name)) << name;
  }
  char extra[32];
  std::snprintf(extra, sizeof extra, "frame_%04d.png", frames + 1);
  EXPECT_FALSE(fs::exists(fs::path(out) / extra));
}

// A free loopback port (the kernel's pick; the tiny race with other processes is acceptable here).
int FreeLoopbackPort() {
  boost::asio::io_context io;
  boost::asio::ip::tcp::acceptor probe(
      io, boost::asio::ip::tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), 0));
  return probe.local_endpoint().port();
}

// Starts args[0] with args, its stdout into `out_file`; the pid, or -1.
pid_t SpawnWithStdout(std::vector<std::string>& args, const std::string& out_file) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  if (posix_spawn(&pid, args[0].c_str(), &actions, nullptr, argv.data(), environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

// --live-view: while the CLI streams, a browser (here a socket) watching /stream gets the frames
// as PNG parts; the CLI's --json names the URL.
TEST_F(InteractiveE2eTest, CliLiveViewStreamsTheFramesToABrowser) {
  namespace asio = boost::asio;
  const int port = FreeLoopbackPort();
  const std::string cli = BinaryPath("clearflow"), address = server_->address(),
                    live = "127.0.0.1:" + std::to_string(port), out_file = (dir_ / "live.json").string();
  std::vector<std::string> args = {cli,  "--server", address, "--json", "interactive", "--session", session_, "--item",
                                   object_, "--frames", "60", "--rate", "20", "--width", "160", "--height", "120",
                                   "--live-view", live};
  const pid_t pid = SpawnWithStdout(args, out_file);
  ASSERT_GT(pid, 0);
  // Watch: connect (retrying while the CLI starts), read until two PNG parts came.
  std::string seen;
  asio::io_context io;
  for (int attempt = 0; attempt < 100 && seen.empty(); ++attempt) {
    asio::ip::tcp::socket socket(io);
    boost::system::error_code ec;
    socket.connect(asio::ip::tcp::endpoint(asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)), ec);
    if (ec) {
      std::this_thread::sleep_for(std::chrono::milliseconds(30));
      continue;
    }
    asio::write(socket, asio::buffer(std::string("GET /stream HTTP/1.1\r\n\r\n")), ec);
    char buf[8192];
    const std::string png_signature = "\x89PNG\r\n\x1a\n";
    size_t pngs = 0;
    while (!ec && pngs < 2) {
      const size_t n = socket.read_some(asio::buffer(buf), ec);
      seen.append(buf, n);
      pngs = 0;
      for (size_t at = seen.find(png_signature); at != std::string::npos; at = seen.find(png_signature, at + 1)) ++pngs;
    }
    EXPECT_GE(pngs, 2u) << ec.message();
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  EXPECT_NE(seen.find("Content-Type: multipart/x-mixed-replace"), std::string::npos) << seen.substr(0, 200);
  std::ifstream in(out_file);
  const json j = json::parse(in);
  EXPECT_EQ(j.at("live_view").get<std::string>(), "http://" + live + "/");
  EXPECT_GE(j.at("frames").get<int>(), 2);
}

// --control: the browser's camera moves become requests; the frame it watches changes; Ctrl-C
// ends the CLI cleanly with its summary.
TEST_F(InteractiveE2eTest, CliControlTurnsTheCameraFromTheBrowser) {
  const int port = FreeLoopbackPort();
  const std::string cli = BinaryPath("clearflow"), address = server_->address(),
                    live = "127.0.0.1:" + std::to_string(port), out_file = (dir_ / "control.json").string();
  std::vector<std::string> args = {cli,     "--server", address,  "--json",   "interactive", "--session", session_,
                                   "--item", object_ + ":speed", "--width", "160", "--height", "120",
                                   "--live-view", live, "--control"};
  const pid_t pid = SpawnWithStdout(args, out_file);
  ASSERT_GT(pid, 0);
  auto wait_for = [&](auto&& done) {
    for (int i = 0; i < 200; ++i) {
      if (done()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(25));
    }
    return false;
  };
  std::string first;
  EXPECT_TRUE(wait_for([&] {
    const std::string r = HttpGet(port, "/frame.png");
    if (r.rfind("HTTP/1.1 200", 0) == 0) first = HttpBody(r);
    return !first.empty();
  })) << "no first frame";
  const json start = json::parse(HttpBody(HttpGet(port, "/camera")));
  EXPECT_EQ(start.at("azimuth").get<double>(), 30.0);
  const json moved = json::parse(HttpBody(HttpGet(port, "/camera?azimuth=120&elevation=10")));
  EXPECT_EQ(moved.at("azimuth").get<double>(), 120.0);
  EXPECT_EQ(moved.at("elevation").get<double>(), 10.0);
  EXPECT_TRUE(wait_for([&] { return HttpBody(HttpGet(port, "/frame.png")) != first; })) << "the view did not turn";
  EXPECT_EQ(HttpGet(port, "/camera?zoom=x").rfind("HTTP/1.1 400", 0), 0u);
  kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  std::ifstream in(out_file);
  const json j = json::parse(in);
  EXPECT_GE(j.at("requests").get<int>(), 2);
  EXPECT_GE(j.at("last_request_id").get<int>(), 2);
}

TEST_F(InteractiveE2eTest, ImportedVtpIsAnObjectThatRenders) {
  auto vtp = client_->GetObjectGeometry(object_);
  ASSERT_TRUE(vtp.ok()) << vtp.status();
  auto info = client_->ImportObject(session_, *vtp, "copy.vtp");
  ASSERT_TRUE(info.ok()) << info.status();
  EXPECT_EQ(info->kind(), v1::OBJECT_KIND_IMPORTED);
  EXPECT_EQ(info->lines(), 2u);
  EXPECT_EQ(info->name().rfind(session_ + "/objects/", 0), 0u);
  v1::RenderRequest render;
  render.set_session(session_);
  render.add_items()->set_object(info->name());
  render.mutable_items(0)->set_color_by("speed");
  EXPECT_TRUE(client_->Render(render).ok());

  EXPECT_EQ(client_->ImportObject(session_, "<VTKFile>not really", "").status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(client_->ImportObject(session_, "", "").status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(client_->ImportObject("sessions/nope", *vtp, "").status().code(),
            absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace clearflow::testing
