// End to end: request ids, progress (WatchOperation), cancellation (client deadline, client
// disconnect, CancelOperation), the bounded job queue, structured logs and graceful drain,
// against the real clearflow-server. The server runs with --workers 1, so a job that did not
// stop would visibly hold the only worker.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fcntl.h>
#include <algorithm>
#include <fstream>
#include <future>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include <grpcpp/grpcpp.h>
#include <nlohmann/json.hpp>

#include "client/cpp/clearflow_client.h"
#include "tests/e2e/cli_suite.h"
#include "tests/renderer_requirement.h"

namespace clearflow::testing {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

// 100k ABC streamlines of 300 steps, kept in a session (no response bytes): tens of seconds
// of work on two cores, so it is surely still running when a test cancels it.
v1::ComputeStreamlinesRequest LongStreamlines(const std::string& session) {
  v1::ComputeStreamlinesRequest request;
  request.set_dataset("builtin/abc");
  request.set_session(session);
  request.set_omit_geometry(true);
  for (int i = 0; i < 100'000; ++i) {
    v1::Vec3* seed = request.add_seeds();
    seed->set_x(0.5 + 5.0 * ((i * 37) % 1000) / 1000.0);
    seed->set_y(0.5 + 5.0 * ((i * 91) % 997) / 997.0);
    seed->set_z(0.5 + 5.0 * ((i * 53) % 991) / 991.0);
  }
  request.mutable_params()->set_step_size(0.01);
  request.mutable_params()->set_max_steps(300);
  request.mutable_params()->set_direction(v1::DIRECTION_FORWARD);
  return request;
}

// Follows request `id` on the server at `address` until `until` holds for an update (true) or the
// watch ends (false).
template <typename Predicate>
bool WatchUntil(const std::string& address, const std::string& id, Predicate until) {
  auto stub = v1::ClearFlowService::NewStub(grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + 60s);
  v1::WatchOperationRequest request;
  request.set_request_id(id);
  auto reader = stub->WatchOperation(&context, request);
  v1::OperationProgress p;
  bool held = false;
  while (!held && reader->Read(&p)) held = until(p);
  if (held) context.TryCancel();
  while (reader->Read(&p)) {
  }
  reader->Finish();
  return held;
}

// Waits (up to 30 s) until request `id` has reached the server at `address`, in a stage `accept`
// takes.
template <typename Predicate>
bool WaitForAt(const std::string& address, const std::string& id, Predicate accept) {
  const auto end = std::chrono::steady_clock::now() + 30s;
  while (std::chrono::steady_clock::now() < end) {
    if (WatchUntil(address, id, accept)) return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

class OperationsE2eTest : public CliSuite {
 protected:
  static void SetUpTestSuite() { StartServer({"--workers", "1", "--max-queued", "1"}); }

  static std::unique_ptr<v1::ClearFlowService::Stub> Stub() {
    return v1::ClearFlowService::NewStub(
        grpc::CreateChannel(server_->address(), grpc::InsecureChannelCredentials()));
  }
  static std::string NewSession(client::ClearFlowClient& c) {
    auto s = c.CreateSession(0);
    EXPECT_TRUE(s.ok()) << s.status();
    return s.ok() ? s->name() : "";
  }
  template <typename Predicate>
  static bool WaitFor(const std::string& id, Predicate accept) {
    return WaitForAt(server_->address(), id, accept);
  }
  static bool WaitRunning(const std::string& id) {
    return WaitFor(id, [](const v1::OperationProgress& p) {
      return !p.done() && p.stage() != v1::OPERATION_STAGE_QUEUED && p.fraction() > 0.1;
    });
  }
  // The final state of a finished request, as WatchOperation reports it.
  static v1::OperationProgress Final(const std::string& id) {
    client::ClearFlowClient c(server_->address(), 60s);
    v1::OperationProgress last;
    EXPECT_TRUE(c.WatchOperation(id, [&](const v1::OperationProgress& p) { last = p; }).ok());
    return last;
  }
  // The server still serves, within a few seconds, on its single worker.
  static void ExpectServing() {
    client::ClearFlowClient c(server_->address(), 20s);
    auto stats = c.ComputeAttributeStats("builtin/saddle", "q", 0);
    EXPECT_TRUE(stats.ok()) << stats.status();
  }
};

TEST_F(OperationsE2eTest, RequestIdIsEchoedOrMadeAndValidated) {
  auto stub = Stub();
  {
    grpc::ClientContext context;
    context.AddMetadata("x-request-id", "echo-me-1");
    v1::ListDatasetsResponse response;
    ASSERT_TRUE(stub->ListDatasets(&context, {}, &response).ok());
    auto it = context.GetServerInitialMetadata().find("x-request-id");
    ASSERT_NE(it, context.GetServerInitialMetadata().end());
    EXPECT_EQ(std::string(it->second.data(), it->second.size()), "echo-me-1");
  }
  {
    grpc::ClientContext context;
    v1::ListDatasetsResponse response;
    ASSERT_TRUE(stub->ListDatasets(&context, {}, &response).ok());
    auto it = context.GetServerInitialMetadata().find("x-request-id");
    ASSERT_NE(it, context.GetServerInitialMetadata().end());
    EXPECT_EQ(it->second.size(), 16u);
  }
  {
    grpc::ClientContext context;
    context.AddMetadata("x-request-id", "no spaces");
    v1::ListDatasetsResponse response;
    const grpc::Status s = stub->ListDatasets(&context, {}, &response);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_NE(s.error_message().find("x-request-id"), std::string::npos) << s.error_message();
  }
}

TEST_F(OperationsE2eTest, UnknownOperationsAreNotFound) {
  client::ClearFlowClient c(server_->address(), 10s);
  EXPECT_EQ(c.WatchOperation("never-seen", nullptr).code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(c.CancelOperation("never-seen").status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(Cli({"cancel", "never-seen"}).exit_code, 3);
  EXPECT_EQ(Cli({"watch", "never-seen"}).exit_code, 3);
}

TEST_F(OperationsE2eTest, ProgressArrivesInOrderAndEndsDone) {
  client::ClearFlowClient c(server_->address(), 120s);
  const std::string session = NewSession(c);
  v1::ComputeStreamlinesRequest request = LongStreamlines(session);
  request.mutable_seeds()->DeleteSubrange(20'000, request.seeds_size() - 20'000);
  std::mutex mutex;
  std::vector<v1::OperationProgress> seen;
  c.SetProgressCallback([&](const v1::OperationProgress& p) {
    std::lock_guard<std::mutex> lock(mutex);
    seen.push_back(p);
  });
  auto result = c.ComputeStreamlines(request);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->num_curves(), 20'000u);
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_GE(seen.size(), 2u) << "expected updates while tracing, then the final one";
  for (size_t i = 1; i < seen.size(); ++i) {
    EXPECT_GE(seen[i].fraction(), seen[i - 1].fraction()) << "update " << i;
    EXPECT_EQ(seen[i].request_id(), seen[0].request_id());
    EXPECT_FALSE(seen[i - 1].done()) << "nothing after done";
  }
  EXPECT_EQ(seen.front().method(), "ComputeStreamlines");
  EXPECT_TRUE(seen.back().done());
  EXPECT_EQ(seen.back().code(), 0);
  EXPECT_DOUBLE_EQ(seen.back().fraction(), 1.0);
  bool intermediate = false;
  for (const auto& p : seen) intermediate |= p.fraction() > 0 && p.fraction() < 1;
  EXPECT_TRUE(intermediate);
}

// A request that is over within milliseconds (cached stats) still reports its final update: the
// follower may first be told NOT_FOUND, before the request is registered, and must watch once more
// after the request has returned (it failed that way about once per CI run before).
TEST_F(OperationsE2eTest, QuickRequestsStillReportTheirEnd) {
  client::ClearFlowClient c(server_->address(), 30s);
  ASSERT_TRUE(c.ComputeAttributeStats("builtin/saddle", "q", 0).ok());  // later calls: cached
  std::mutex mutex;
  std::vector<v1::OperationProgress> seen;
  c.SetProgressCallback([&](const v1::OperationProgress& p) {
    std::lock_guard<std::mutex> lock(mutex);
    seen.push_back(p);
  });
  for (int i = 0; i < 40; ++i) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      seen.clear();
    }
    ASSERT_TRUE(c.ComputeAttributeStats("builtin/saddle", "q", 0).ok());
    std::lock_guard<std::mutex> lock(mutex);
    ASSERT_FALSE(seen.empty()) << "call " << i << ": no update at all";
    EXPECT_TRUE(seen.back().done()) << "call " << i;
    EXPECT_EQ(seen.back().code(), 0) << "call " << i;
  }
}

TEST_F(OperationsE2eTest, DeadlineStopsALongComputationAndTheServerGoesOn) {
  client::ClearFlowClient setup(server_->address(), 10s);
  const std::string session = NewSession(setup);
  client::ClearFlowClient c(server_->address(), 400ms);
  c.SetRequestId("deadline-1");
  auto result = c.ComputeStreamlines(LongStreamlines(session));
  EXPECT_EQ(result.status().code(), absl::StatusCode::kDeadlineExceeded) << result.status();
  // The server's record: ended by the deadline part-way, not run to completion.
  const v1::OperationProgress last = Final("deadline-1");
  EXPECT_TRUE(last.done());
  EXPECT_EQ(last.code(), int(grpc::StatusCode::DEADLINE_EXCEEDED)) << last.message();
  EXPECT_LT(last.fraction(), 0.85);
  ExpectServing();
  // Nothing was stored from the cancelled call.
  auto objects = setup.ListObjects(session);
  ASSERT_TRUE(objects.ok());
  EXPECT_EQ(objects->objects_size(), 0);
}

TEST_F(OperationsE2eTest, CancelOperationFromASecondClientStopsTheJob) {
  client::ClearFlowClient c(server_->address(), 120s);
  const std::string session = NewSession(c);
  c.SetRequestId("cancel-me-1");
  auto job = std::async(std::launch::async, [&] {
    return c.ComputeStreamlines(LongStreamlines(session)).status();
  });
  ASSERT_TRUE(WaitRunning("cancel-me-1"));
  const CommandResult cancel = Cli({"--json", "cancel", "cancel-me-1"});
  EXPECT_EQ(cancel.exit_code, 0) << cancel.err;
  EXPECT_EQ(json::parse(cancel.out).at("method"), "ComputeStreamlines");
  ASSERT_EQ(job.wait_for(30s), std::future_status::ready) << "the job did not stop";
  const absl::Status s = job.get();
  EXPECT_EQ(s.code(), absl::StatusCode::kCancelled) << s;
  EXPECT_EQ(Final("cancel-me-1").code(), int(grpc::StatusCode::CANCELLED));
  ExpectServing();
}

TEST_F(OperationsE2eTest, FullQueueAnswersResourceExhausted) {
  client::ClearFlowClient a(server_->address(), 120s), b(server_->address(), 120s);
  const std::string session = NewSession(a);
  a.SetRequestId("queue-a");
  b.SetRequestId("queue-b");
  auto long_job = std::async(std::launch::async, [&] {
    return a.ComputeStreamlines(LongStreamlines(session)).status();
  });
  ASSERT_TRUE(WaitRunning("queue-a"));
  // The only worker is busy: b waits in the queue's single place...
  auto queued = std::async(std::launch::async, [&] {
    return b.ComputeAttributeStats("builtin/saddle", "q", 0).status();
  });
  ASSERT_TRUE(WaitFor("queue-b", [](const v1::OperationProgress& p) {
    return p.stage() == v1::OPERATION_STAGE_QUEUED;
  }));
  // ...so a third call is turned away at once, naming the limit.
  client::ClearFlowClient c(server_->address(), 10s);
  auto rejected = c.ComputeAttributeStats("builtin/saddle", "q", 0);
  EXPECT_EQ(rejected.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_NE(rejected.status().message().find("--max-queued 1"), std::string::npos)
      << rejected.status();
  ASSERT_TRUE(c.CancelOperation("queue-a").ok());
  EXPECT_EQ(long_job.get().code(), absl::StatusCode::kCancelled);
  EXPECT_TRUE(queued.get().ok()) << "the queued call runs once the worker is free";
}

// A live object of the Interact stream is recomputed on the worker pool, on its session's
// strand: while a unary call of the same session holds the only worker, the stream's first frame
// (which needs the live streamlines) cannot come; it comes once that call is cancelled.
TEST_F(OperationsE2eTest, LiveRecomputationWaitsForTheSessionsEarlierCall) {
  client::ClearFlowClient a(server_->address(), 120s), b(server_->address(), 120s);
  {  // Can this server draw? An empty first request is refused, or the stream has no renderer.
    auto probe = b.Interact();
    probe->Write(v1::InteractRequest());
    probe->WritesDone();
    v1::Frame ignored;
    while (probe->Read(&ignored)) {
    }
    const absl::Status s = probe->Finish();
    if (SaysNoRenderer(s.message())) CLEARFLOW_SKIP_WITHOUT_RENDERER(s.ToString());
  }
  const std::string session = NewSession(a);
  a.SetRequestId("strand-a");
  // Well beyond the 1.5 s below (it is cancelled then): LongStreamlines alone sometimes ended within
  // 1.5 s here, and the live frame then rightly followed it. The same lines in 3.3x the steps
  // (99M points, under the 100M a request may hold).
  v1::ComputeStreamlinesRequest longer = LongStreamlines(session);
  longer.mutable_params()->set_step_size(0.003);
  longer.mutable_params()->set_max_steps(990);
  auto long_job = std::async(std::launch::async, [&] { return a.ComputeStreamlines(longer).status(); });
  ASSERT_TRUE(WaitFor("strand-a", [](const v1::OperationProgress& p) {
    return !p.done() && p.stage() != v1::OPERATION_STAGE_QUEUED &&
           p.fraction() > 0;  // running: holds the session's strand
  }));
  v1::InteractRequest request;
  request.set_request_id(7);
  request.set_session(session);
  request.set_width(64);
  request.set_height(48);
  v1::LiveObject* live = request.add_live();
  live->set_id("rake");
  live->mutable_streamlines()->set_dataset("builtin/abc");
  live->mutable_streamlines()->mutable_params()->set_step_size(0.05);
  live->mutable_streamlines()->mutable_params()->set_max_steps(50);
  live->mutable_rake()->mutable_start()->set_x(1);
  live->mutable_rake()->mutable_end()->set_x(4);
  live->mutable_rake()->set_count(4);
  request.add_items()->set_object("live/rake");
  auto stream = b.Interact();
  ASSERT_TRUE(stream->Write(request));
  v1::Frame frame;
  auto first = std::async(std::launch::async, [&] { return stream->Read(&frame); });
  EXPECT_EQ(first.wait_for(1500ms), std::future_status::timeout)
      << "the live recomputation ran beside the session's running call";
  ASSERT_TRUE(a.CancelOperation("strand-a").ok());
  EXPECT_EQ(long_job.get().code(), absl::StatusCode::kCancelled);
  ASSERT_EQ(first.wait_for(60s), std::future_status::ready);
  if (!first.get()) {  // only acceptable reason: a server without an EGL renderer
    const absl::Status s = stream->Finish();
    ASSERT_TRUE(testing::SaysNoRenderer(s.message())) << s;
    CLEARFLOW_SKIP_WITHOUT_RENDERER(s.ToString());
  }
  EXPECT_EQ(frame.request_id(), 7u);
  ASSERT_EQ(frame.recomputed_size(), 1);
  EXPECT_EQ(frame.recomputed(0), "rake");
  stream->WritesDone();
  while (stream->Read(&frame)) {
  }
  EXPECT_TRUE(stream->Finish().ok());
  ExpectServing();
}

TEST_F(OperationsE2eTest, ClientDisconnectDuringExportFieldEndsTheStream) {
  auto stub = Stub();
  grpc::ClientContext context;
  context.AddMetadata("x-request-id", "export-gone-1");
  v1::ExportFieldRequest request;
  request.set_dataset("builtin/abc");
  request.add_attributes("q");
  request.add_attributes("vorticity");
  auto reader = stub->ExportField(&context, request);
  v1::FileChunk chunk;
  ASSERT_TRUE(reader->Read(&chunk));
  ASSERT_GT(chunk.total_bytes(), 4 * chunk.data().size()) << "needs several chunks";
  context.TryCancel();  // as a client that goes away mid-stream
  while (reader->Read(&chunk)) {
  }
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::CANCELLED);
  const v1::OperationProgress last = Final("export-gone-1");
  EXPECT_TRUE(last.done());
  EXPECT_EQ(last.code(), int(grpc::StatusCode::CANCELLED)) << last.message();
  ExpectServing();
}

TEST_F(OperationsE2eTest, CliProgressPrintsStagesAndTheEnd) {
  const CommandResult text =
      Cli({"--progress", "stats", "builtin/abc", "--attribute", "lambda2"});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.err.find("ComputeAttributeStats: "), std::string::npos) << text.err;
  EXPECT_NE(text.err.find("100%  done"), std::string::npos) << text.err;
  const CommandResult as_json =
      Cli({"--json", "stats", "builtin/abc", "--attribute", "shear", "--progress"});
  ASSERT_EQ(as_json.exit_code, 0) << as_json.err;
  std::istringstream lines(as_json.err);
  std::string line;
  json last;
  double previous = 0;
  while (std::getline(lines, line)) {
    last = json::parse(line);
    EXPECT_GE(last.at("fraction").get<double>(), previous);
    previous = last.at("fraction").get<double>();
  }
  EXPECT_EQ(last.at("done"), true);
  EXPECT_EQ(last.at("code"), "OK");
  EXPECT_EQ(json::parse(as_json.out).at("attribute"), "shear");
}

// A server of its own whose stderr goes to a file: its log lines, then SIGTERM while a call
// runs (the call completes: drain), then the last lines.
TEST(ServerLogE2eTest, OneJsonLinePerRequestAndAGracefulDrain) {
  char path[] = "/tmp/clearflow-e2e-log-XXXXXX";
  const int log_fd = mkstemp(path);
  ASSERT_GE(log_fd, 0);
  const int saved = dup(STDERR_FILENO);
  setenv("CLEARFLOW_E2E_SERVER_LOG", "1", 1);  // ServerProcess then keeps the child's stderr
  dup2(log_fd, STDERR_FILENO);
  auto server = std::make_unique<ServerProcess>(std::vector<std::string>{"--workers", "2"});
  dup2(saved, STDERR_FILENO);
  close(saved);
  close(log_fd);
  unsetenv("CLEARFLOW_E2E_SERVER_LOG");
  ASSERT_TRUE(server->ok()) << server->error();

  client::ClearFlowClient c(server->address(), 60s);
  c.SetRequestId("log-ok-1");
  ASSERT_TRUE(c.ComputeAttributeStats("builtin/saddle", "q", 0).ok());
  c.SetRequestId("log-missing-1");
  EXPECT_EQ(c.GetDataset("builtin/nope").status().code(), absl::StatusCode::kNotFound);
  // A call in flight when SIGTERM arrives still completes.
  // The session gets an id of its own: were it "log-drain-1" too, the wait below would see that
  // finished call and stop the server before the streamlines arrived (the test's old flake).
  c.SetRequestId("log-session-1");
  auto session = c.CreateSession(0);
  ASSERT_TRUE(session.ok());
  c.SetRequestId("log-drain-1");
  v1::ComputeStreamlinesRequest request = LongStreamlines(session->name());
  // 3,000 seeds: long enough to be in flight at SIGTERM, short enough to finish inside the 5 s
  // drain under ASan on a loaded 2-core machine (10,000 took 5.4 s there once: CANCELLED).
  request.mutable_seeds()->DeleteSubrange(3'000, request.seeds_size() - 3'000);
  auto in_flight = std::async(std::launch::async, [&] { return c.ComputeStreamlines(request); });
  // SIGTERM once the server has the call (a fixed sleep could stop it before the call arrived).
  ASSERT_TRUE(WaitForAt(server->address(), "log-drain-1",
                        [](const v1::OperationProgress& p) { return !p.done(); }))
      << "the call never reached the server";
  const int exit_code = server->Stop();
  auto drained = in_flight.get();
  const bool drained_ok = drained.ok();
  EXPECT_EQ(exit_code, 0);

  std::ifstream in(path);
  std::string line;
  std::map<std::string, json> requests;
  std::vector<std::string> messages;
  std::string whole_log;
  while (std::getline(in, line)) {
    whole_log += line + "\n";
    const json j = json::parse(line);  // every line is one JSON object
    ASSERT_TRUE(j.contains("ts") && j.contains("level") && j.contains("msg")) << line;
    messages.push_back(j.at("msg"));
    if (j.at("msg") == "request") requests[j.at("request_id")] = j;
  }
  std::remove(path);
  SCOPED_TRACE("the server's log:\n" + whole_log);
  ASSERT_TRUE(requests.count("log-ok-1"));
  const json& ok = requests["log-ok-1"];
  EXPECT_EQ(ok.at("method"), "ComputeAttributeStats");
  EXPECT_EQ(ok.at("dataset"), "builtin/saddle");
  EXPECT_EQ(ok.at("code"), "OK");
  EXPECT_GT(ok.at("bytes_out").get<int>(), 0);
  EXPECT_NE(ok.at("peer").get<std::string>().find("127.0.0.1"), std::string::npos);
  for (const char* key : {"queue_ms", "run_ms", "total_ms"}) EXPECT_GE(ok.at(key), 0.0) << key;
  EXPECT_GE(ok.at("total_ms").get<double>(), ok.at("run_ms").get<double>());
  ASSERT_TRUE(requests.count("log-missing-1"));
  EXPECT_EQ(requests["log-missing-1"].at("code"), "NOT_FOUND");
  EXPECT_NE(requests["log-missing-1"].at("error").get<std::string>().find("builtin/nope"),
            std::string::npos);
  ASSERT_TRUE(requests.count("log-drain-1"));
  EXPECT_EQ(requests["log-drain-1"].at("method"), "ComputeStreamlines");
  EXPECT_EQ(requests["log-drain-1"].at("code"), "OK");
  ASSERT_FALSE(messages.empty());
  auto at = [&](const char* msg) { return std::find(messages.begin(), messages.end(), msg); };
  EXPECT_LT(at("listening"), at("draining"));
  EXPECT_NE(at("draining"), messages.end());
  EXPECT_EQ(messages.back(), "stopped");
  EXPECT_TRUE(drained_ok) << drained.status();
}

}  // namespace
}  // namespace clearflow::testing
