// End to end: how Interact streams end. Ending a stream (the client cancels) stops its live
// streamlines / stream surface mid-computation: the live object's request (STREAM_ID:LIVE_ID in
// WatchOperation and the log) ends CANCELLED part-way, in a small fraction of the time the same
// computation takes in full (measured in the same test), and the only worker is free at once
// for other clients. CancelOperation stops a live computation too. At shutdown, the request
// in hand is answered, then every open stream ends with UNAVAILABLE and the server exits 0.
// The servers run with --workers 1 and their log in a file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <string>
#include <thread>

#include <grpcpp/grpcpp.h>
#include <nlohmann/json.hpp>

#include "client/cpp/clearflow_client.h"
#include "tests/e2e/server_process.h"
#include "tests/renderer_requirement.h"

namespace clearflow::testing {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// A clearflow-server whose stderr (the JSON log) goes to a file of its own.
class LoggedServer {
 public:
  explicit LoggedServer(std::vector<std::string> flags) {
    char path[] = "/tmp/clearflow-e2e-interact-log-XXXXXX";
    const int fd = mkstemp(path);
    log_path_ = path;
    const int saved = dup(STDERR_FILENO);
    setenv("CLEARFLOW_E2E_SERVER_LOG", "1", 1);  // ServerProcess then keeps the child's stderr
    dup2(fd, STDERR_FILENO);
    server_ = std::make_unique<ServerProcess>(std::move(flags));
    dup2(saved, STDERR_FILENO);
    close(saved);
    close(fd);
    unsetenv("CLEARFLOW_E2E_SERVER_LOG");
  }
  ~LoggedServer() {
    server_.reset();
    std::remove(log_path_.c_str());
  }
  ServerProcess& process() { return *server_; }

  // The log's lines, parsed.
  std::vector<json> Lines() const {
    std::ifstream in(log_path_);
    std::vector<json> lines;
    std::string line;
    while (std::getline(in, line))
      if (!line.empty()) lines.push_back(json::parse(line));
    return lines;
  }
  // The request line of `request_id`, waiting (up to 10 s) for it: a request's line is written
  // just after it finished.
  json RequestLine(const std::string& request_id) const {
    for (int i = 0; i < 500; ++i) {
      for (const json& j : Lines())
        if (j.value("msg", "") == "request" && j.value("request_id", "") == request_id) return j;
      std::this_thread::sleep_for(20ms);
    }
    ADD_FAILURE() << "no log line for request " << request_id;
    return json::object();
  }

 private:
  std::string log_path_;
  std::unique_ptr<ServerProcess> server_;
};

// Follows request `id` until `until` holds for an update (true) or the watch ends (false).
template <typename Predicate>
bool WatchUntil(v1::ClearFlowService::Stub& stub, const std::string& id, Predicate until,
                v1::OperationProgress* last = nullptr) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + 120s);
  v1::WatchOperationRequest request;
  request.set_request_id(id);
  auto reader = stub.WatchOperation(&context, request);
  v1::OperationProgress p;
  bool held = false;
  while (!held && reader->Read(&p)) held = until(p);
  if (last) *last = p;
  if (held) context.TryCancel();
  while (reader->Read(&p)) {
  }
  reader->Finish();
  return held;
}

// Waits (up to 60 s) until request `id` exists and `accept` holds for its progress (`seen`).
template <typename Predicate>
bool WaitFor(v1::ClearFlowService::Stub& stub, const std::string& id, Predicate accept,
             v1::OperationProgress* seen = nullptr) {
  const auto end = Clock::now() + 60s;
  while (Clock::now() < end) {
    if (WatchUntil(stub, id, accept, seen)) return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

// A compute request whose algorithm has reported progress (the service's own stages end at
// 0.1, the algorithm's run over [0.1, 0.85]), or one that is done already.
bool UnderWay(const v1::OperationProgress& p) { return p.done() || p.fraction() > 0.11; }

// The last progress of request `id`: the one with done = true.
v1::OperationProgress FinalProgress(v1::ClearFlowService::Stub& stub, const std::string& id) {
  v1::OperationProgress last;
  WatchUntil(stub, id, [](const v1::OperationProgress& p) { return p.done(); }, &last);
  return last;
}

// An Interact stream with our own x-request-id (the C++ client's Interact makes none).
struct TaggedStream {
  TaggedStream(v1::ClearFlowService::Stub& stub, const std::string& id) {
    context.AddMetadata("x-request-id", id);
    context.set_deadline(std::chrono::system_clock::now() + 120s);
    stream = stub.Interact(&context);
  }
  grpc::Status Finish() {
    v1::Frame frame;
    while (stream->Read(&frame)) {
    }
    return stream->Finish();
  }
  grpc::ClientContext context;
  std::unique_ptr<grpc::ClientReaderWriter<v1::InteractRequest, v1::Frame>> stream;
};

// Streamlines in the ABC flow from `count` seeds on a rake across the domain.
v1::LiveObject Rake(uint32_t count, uint32_t max_steps, double step = 0.01) {
  v1::LiveObject live;
  live.set_id("rake");
  v1::ComputeStreamlinesRequest* r = live.mutable_streamlines();
  r->set_dataset("builtin/abc");
  r->mutable_params()->set_step_size(step);
  r->mutable_params()->set_max_steps(max_steps);
  v1::SeedRake* rake = live.mutable_rake();
  rake->mutable_start()->set_x(0.5), rake->mutable_start()->set_y(0.7);
  rake->mutable_start()->set_z(0.9);
  rake->mutable_end()->set_x(5.5), rake->mutable_end()->set_y(5.1);
  rake->mutable_end()->set_z(4.7);
  rake->set_count(count);
  return live;
}
// The same streamlines as a unary request: the rake's seeds spelled out (as the server does).
v1::ComputeStreamlinesRequest Unary(const v1::LiveObject& live, const std::string& session) {
  v1::ComputeStreamlinesRequest r = live.streamlines();
  const v1::SeedRake& rake = live.rake();
  for (uint32_t k = 0; k < rake.count(); ++k) {
    const double f = rake.count() == 1 ? 0.0 : double(k) / double(rake.count() - 1);
    v1::Vec3* s = r.add_seeds();
    s->set_x(rake.start().x() + f * (rake.end().x() - rake.start().x()));
    s->set_y(rake.start().y() + f * (rake.end().y() - rake.start().y()));
    s->set_z(rake.start().z() + f * (rake.end().z() - rake.start().z()));
  }
  r.set_session(session);
  r.set_omit_geometry(true);
  return r;
}

// A stream surface in the ABC flow from a front of `points` particles advanced `length`.
v1::LiveObject Surface(uint32_t points, double length) {
  v1::LiveObject live;
  live.set_id("sheet");
  v1::ComputeStreamSurfaceRequest* r = live.mutable_stream_surface();
  r->set_dataset("builtin/abc");
  r->mutable_seed_start()->set_x(1), r->mutable_seed_start()->set_y(1);
  r->mutable_seed_start()->set_z(1);
  r->mutable_seed_end()->set_x(4), r->mutable_seed_end()->set_y(4);
  r->mutable_seed_end()->set_z(1);
  r->set_seed_points(points);
  r->set_arc_length(length);
  return live;
}

v1::LiveObject LongRake() { return Rake(20000, 800, 0.005); }

v1::InteractRequest Request(uint64_t id, const std::string& session, const v1::LiveObject& live) {
  v1::InteractRequest r;
  r.set_request_id(id);
  r.set_session(session);
  *r.add_live() = live;
  v1::RenderItem* item = r.add_items();
  item->set_object("live/" + live.id());
  item->set_line_style(v1::LINE_STYLE_LINE);
  r.set_width(160);
  r.set_height(120);
  r.mutable_camera()->set_azimuth_deg(30);
  r.mutable_camera()->set_elevation_deg(20);
  return r;
}

class InteractLifetimeE2eTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { server_ = new LoggedServer({"--workers", "1"}); }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
  }

  void SetUp() override {
    ASSERT_TRUE(server_->process().ok()) << server_->process().error();
    client_ = std::make_unique<client::ClearFlowClient>(server_->process().address(), 120s);
    stub_ = v1::ClearFlowService::NewStub(
        grpc::CreateChannel(server_->process().address(), grpc::InsecureChannelCredentials()));
    auto session = client_->CreateSession(0);
    ASSERT_TRUE(session.ok()) << session.status();
    session_ = session->name();
    // Where the server has no EGL renderer no stream draws, so nothing here can run.
    auto probe = client_->Interact();
    probe->Write(Request(1, session_, Rake(2, 10)));
    probe->WritesDone();
    v1::Frame frame;
    while (probe->Read(&frame)) {
    }
    const absl::Status s = probe->Finish();
    if (SaysNoRenderer(s.message())) CLEARFLOW_SKIP_WITHOUT_RENDERER(s.ToString());
    ASSERT_TRUE(s.ok()) << s;
  }

  // Another client, in a session of its own, gets a frame of a small live rake; returns how
  // long that took (the server has one worker: a computation still running would hold it).
  double ServeAnotherClient() {
    const auto start = Clock::now();
    client::ClearFlowClient other(server_->process().address(), 120s);
    auto session = other.CreateSession(0);
    EXPECT_TRUE(session.ok()) << session.status();
    if (!session.ok()) return 1e9;
    auto stream = other.Interact();
    EXPECT_TRUE(stream->Write(Request(1, session->name(), Rake(3, 50))));
    v1::Frame frame;
    EXPECT_TRUE(stream->Read(&frame));
    EXPECT_EQ(frame.request_id(), 1u);
    EXPECT_EQ(frame.recomputed_size(), 1);
    stream->WritesDone();
    EXPECT_FALSE(stream->Read(&frame));
    EXPECT_TRUE(stream->Finish().ok());
    return MsSince(start);
  }

  // Starts stream `stream_id` with `live`, waits until its computation is under way, and ends
  // the stream (the client cancels). Then the computation must have stopped there: another
  // client is served at once (the server has one worker), the live request ended CANCELLED
  // part-way, and it ran a small fraction of the time the same computation takes in full
  // (`run_full` runs it as a unary call and returns its request id; it runs after the cut, so
  // on warm caches, which makes the comparison stricter).
  void ExpectEndingTheStreamStops(const v1::LiveObject& live, const std::string& stream_id,
                                  const std::function<std::string()>& run_full) {
    const std::string op = stream_id + ":" + live.id();
    TaggedStream stream(*stub_, stream_id);
    ASSERT_TRUE(stream.stream->Write(Request(1, session_, live)));
    v1::OperationProgress seen;
    ASSERT_TRUE(WaitFor(*stub_, op, UnderWay, &seen)) << op << " never showed up";
    ASSERT_FALSE(seen.done()) << "the computation ended before the test could end the stream: "
                              << seen.code() << " " << seen.message();
    stream.context.TryCancel();  // what a client that goes away does too
    const double others_wait_ms = ServeAnotherClient();
    EXPECT_EQ(stream.Finish().error_code(), grpc::StatusCode::CANCELLED);
    const v1::OperationProgress last = FinalProgress(*stub_, op);
    EXPECT_TRUE(last.done());
    EXPECT_EQ(last.code(), int(grpc::StatusCode::CANCELLED)) << last.message();
    EXPECT_LT(last.fraction(), 0.85) << "stopped while computing (seen at " << seen.fraction()
                                      << " when the stream ended)";
    const json line = server_->RequestLine(op);
    EXPECT_EQ(line.value("code", ""), "CANCELLED") << line;
    EXPECT_EQ(line.value("session", ""), session_) << line;
    const json stream_line = server_->RequestLine(stream_id);
    EXPECT_EQ(stream_line.value("method", ""), "Interact") << stream_line;
    EXPECT_EQ(stream_line.value("code", ""), "CANCELLED") << stream_line;

    const std::string full_id = run_full();
    const double full_ms = server_->RequestLine(full_id).value("run_ms", 0.0);
    ASSERT_GT(full_ms, 150.0) << "too short a computation to be cut";
    const double cut_ms = line.value("run_ms", 1e9);
    std::printf("[ measured ] %s: full %.0f ms, cut after %.0f ms (seen at %.3f), the next "
                "client served in %.0f ms\n",
                op.c_str(), full_ms, cut_ms, seen.fraction(), others_wait_ms);
    EXPECT_LT(cut_ms, 0.5 * full_ms) << line;
    EXPECT_LT(others_wait_ms, 0.5 * full_ms)
        << "another client waited " << others_wait_ms << " ms after the stream ended; the full "
        << "computation takes " << full_ms << " ms";
  }

  static inline LoggedServer* server_ = nullptr;
  std::unique_ptr<client::ClearFlowClient> client_;
  std::unique_ptr<v1::ClearFlowService::Stub> stub_;
  std::string session_;
};

TEST_F(InteractLifetimeE2eTest, EndingTheStreamStopsLiveStreamlinesMidComputation) {
  // A second or more on two cores; the curves (up to 6.4 M vertices) are dropped at once.
  const v1::LiveObject live = LongRake();
  ExpectEndingTheStreamStops(live, "lifetime-cut-lines", [&] {
    client_->SetRequestId("lifetime-full-lines");
    auto full = client_->ComputeStreamlines(Unary(live, session_));
    client_->SetRequestId("");
    EXPECT_TRUE(full.ok()) << full.status();
    if (full.ok()) {
      EXPECT_TRUE(client_->DeleteObject(full->object()).ok());
    }
    return std::string("lifetime-full-lines");
  });
}

TEST_F(InteractLifetimeE2eTest, EndingTheStreamStopsALiveStreamSurfaceMidComputation) {
  // The front still grows at length 3 (longer, all of it leaves the domain before length 5), so
  // its progress, the length reached, tracks the work.
  const v1::LiveObject live = Surface(20000, 3.0);
  ExpectEndingTheStreamStops(live, "lifetime-cut-sheet", [&] {
    v1::ComputeStreamSurfaceRequest full = live.stream_surface();
    full.set_session(session_);
    full.set_omit_geometry(true);
    client_->SetRequestId("lifetime-full-sheet");
    auto done = client_->ComputeStreamSurface(full);
    client_->SetRequestId("");
    EXPECT_TRUE(done.ok()) << done.status();
    return std::string("lifetime-full-sheet");
  });
}

// A live computation is a request of its own: CancelOperation stops it, and the stream ends
// with CANCELLED naming the live object.
TEST_F(InteractLifetimeE2eTest, CancelOperationStopsALiveComputation) {
  TaggedStream stream(*stub_, "lifetime-op");
  ASSERT_TRUE(stream.stream->Write(Request(1, session_, LongRake())));
  v1::OperationProgress seen;
  ASSERT_TRUE(WaitFor(*stub_, "lifetime-op:rake", UnderWay, &seen));
  ASSERT_FALSE(seen.done()) << "the computation ended before the test could cancel it";
  auto cancelled = client_->CancelOperation("lifetime-op:rake");
  ASSERT_TRUE(cancelled.ok()) << cancelled.status();
  EXPECT_EQ(cancelled->method(), "InteractLiveStreamlines");
  const grpc::Status s = stream.Finish();
  EXPECT_EQ(s.error_code(), grpc::StatusCode::CANCELLED) << s.error_message();
  EXPECT_NE(s.error_message().find("request 1: live[0] (rake): "), std::string::npos)
      << s.error_message();
  EXPECT_EQ(FinalProgress(*stub_, "lifetime-op:rake").code(), int(grpc::StatusCode::CANCELLED));
  ServeAnotherClient();
}

// SIGTERM while one stream computes a live object and another idles: the request in hand is
// answered (drain), then both streams end with UNAVAILABLE at once instead of idling until
// --drain-seconds, and the server exits 0.
TEST(InteractShutdownE2eTest, TheRequestInHandIsAnsweredThenStreamsEndUnavailable) {
  LoggedServer server({"--workers", "1", "--drain-seconds", "120"});
  ASSERT_TRUE(server.process().ok()) << server.process().error();
  client::ClearFlowClient c(server.process().address(), 120s);
  auto stub = v1::ClearFlowService::NewStub(
      grpc::CreateChannel(server.process().address(), grpc::InsecureChannelCredentials()));
  auto session = c.CreateSession(0);
  ASSERT_TRUE(session.ok());

  TaggedStream idle(*stub, "drain-idle");
  ASSERT_TRUE(idle.stream->Write(Request(1, session->name(), Rake(3, 50))));
  v1::Frame frame;
  if (!idle.stream->Read(&frame)) {
    const grpc::Status s = idle.Finish();
    if (SaysNoRenderer(s.error_message())) CLEARFLOW_SKIP_WITHOUT_RENDERER(s.error_message());
    FAIL() << s.error_message();
  }
  TaggedStream busy(*stub, "drain-busy");
  ASSERT_TRUE(busy.stream->Write(Request(7, session->name(), Surface(2000, 3.0))));
  v1::OperationProgress seen;
  ASSERT_TRUE(WaitFor(*stub, "drain-busy:sheet", UnderWay, &seen));
  ASSERT_FALSE(seen.done()) << "the computation ended before the test could stop the server";
  auto stopped = std::async(std::launch::async, [&] { return server.process().Stop(); });

  // The request in hand gets its frame, with the live object computed in full.
  ASSERT_TRUE(busy.stream->Read(&frame)) << busy.Finish().error_message();
  EXPECT_EQ(frame.request_id(), 7u);
  ASSERT_EQ(frame.recomputed_size(), 1);
  EXPECT_EQ(frame.recomputed(0), "sheet");
  EXPECT_FALSE(busy.stream->Read(&frame));
  const grpc::Status busy_end = busy.stream->Finish();
  EXPECT_EQ(busy_end.error_code(), grpc::StatusCode::UNAVAILABLE) << busy_end.error_message();
  EXPECT_NE(busy_end.error_message().find("shutting down"), std::string::npos);
  const grpc::Status idle_end = idle.Finish();
  EXPECT_EQ(idle_end.error_code(), grpc::StatusCode::UNAVAILABLE) << idle_end.error_message();

  ASSERT_EQ(stopped.wait_for(60s), std::future_status::ready)
      << "the server did not exit (it would idle until --drain-seconds 120 if streams stayed)";
  EXPECT_EQ(stopped.get(), 0);
  const std::vector<json> lines = server.Lines();
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back().value("msg", ""), "stopped");
  std::map<std::string, json> requests;
  for (const json& j : lines)
    if (j.value("msg", "") == "request") requests[j.value("request_id", "")] = j;
  EXPECT_EQ(requests["drain-busy:sheet"].value("code", ""), "OK") << "the drain let it finish";
  EXPECT_EQ(requests["drain-busy"].value("code", ""), "UNAVAILABLE");
  EXPECT_EQ(requests["drain-idle"].value("code", ""), "UNAVAILABLE");
}

}  // namespace
}  // namespace clearflow::testing
