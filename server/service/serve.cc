// ClearFlowServiceImpl::Serve: the one path every pooled request takes — request id, operation
// record, worker pool, cancellation mapping and the request's log line. RunRequest is that path
// past the request id, which the live objects of an Interact stream take too.
#include <chrono>
#include <cmath>

#include <grpcpp/server_context.h>

#include "absl/strings/str_cat.h"
#include "server/log/log.h"
#include "server/service/clearflow_service.h"
#include "server/service/guarded.h"
#include "server/service/request_log.h"

namespace clearflow::server {
namespace {

using Clock = std::chrono::steady_clock;

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

// INTERNAL-type failures are the server's fault (error); running out of something is worth a
// look (warn); the rest, including the caller's mistakes and cancellations, are routine.
log::Level LevelOf(absl::StatusCode code) {
  switch (code) {
    case absl::StatusCode::kInternal:
    case absl::StatusCode::kUnknown:
    case absl::StatusCode::kDataLoss: return log::Level::kError;
    case absl::StatusCode::kResourceExhausted:
    case absl::StatusCode::kUnavailable: return log::Level::kWarn;
    default: return log::Level::kInfo;
  }
}

}  // namespace

absl::StatusOr<std::string> RequestIdOf(const grpc::ServerContextBase& context) {
  const auto& metadata = context.client_metadata();
  auto it = metadata.find(kRequestIdKey);
  if (it == metadata.end()) return OperationRegistry::NewId();
  std::string id(it->second.data(), it->second.size());
  if (absl::Status s = OperationRegistry::ValidateId(id); !s.ok()) return s;
  return id;
}

void LogRequest(const grpc::ServerContextBase& context, const CallLabels& labels,
                const std::string& request_id, const absl::Status& status, Clock::duration queued,
                Clock::duration run, Clock::duration total, size_t bytes_out) {
  const log::Level level = LevelOf(status.code());
  if (!log::Enabled(level)) return;
  nlohmann::ordered_json f;
  f["request_id"] = request_id;
  f["method"] = labels.method;
  f["peer"] = context.peer();
  if (!labels.session.empty()) f["session"] = labels.session;
  if (!labels.dataset.empty()) f["dataset"] = labels.dataset;
  f["code"] = absl::StatusCodeToString(status.code());
  if (!status.ok()) f["error"] = status.message();
  f["queue_ms"] = std::round(Ms(queued) * 1000) / 1000;
  f["run_ms"] = std::round(Ms(run) * 1000) / 1000;
  f["total_ms"] = std::round(Ms(total) * 1000) / 1000;
  f["bytes_out"] = bytes_out;
  log::Write(level, "request", std::move(f));
}

grpc::Status ClearFlowServiceImpl::Serve(grpc::ServerContext* context, const CallLabels& labels,
                                         const google::protobuf::Message* response,
                                         const std::function<absl::Status(Call&)>& handler) {
  const auto start = Clock::now();
  absl::StatusOr<std::string> id = RequestIdOf(*context);
  if (!id.ok()) {
    LogRequest(*context, labels, "", id.status(), {}, {}, Clock::now() - start, 0);
    return ToGrpcStatus(id.status());
  }
  context->AddInitialMetadata(kRequestIdKey, *id);
  return ToGrpcStatus(RunRequest(
      *context, labels, *id, [context] { return context->IsCancelled(); }, response, handler,
      start));
}

absl::Status ClearFlowServiceImpl::RunRequest(const grpc::ServerContextBase& context,
                                              const CallLabels& labels, const std::string& id,
                                              OperationControl::CancelCheck cancelled,
                                              const google::protobuf::Message* response,
                                              const std::function<absl::Status(Call&)>& handler,
                                              Clock::time_point start) {
  auto operation = operations_.Start(id, labels.method, std::move(cancelled));
  if (!operation.ok()) {
    LogRequest(context, labels, id, operation.status(), {}, {}, Clock::now() - start, 0);
    return operation.status();
  }
  (*operation)->BeginStage("queued", 0, 0);
  Call call(**operation);
  absl::Status status;
  Clock::duration queued{}, run{};
  absl::Status admitted = GuardedStatus(labels.method, [&]() -> absl::Status {
    return pool_.Run(
        labels.session,
        [&] {
          const auto run_start = Clock::now();
          // A request whose client gave up while it waited does not start at all.
          status = call.Cancelled() ? absl::CancelledError("cancelled while queued")
                                    : GuardedStatus(labels.method, [&] { return handler(call); });
          run = Clock::now() - run_start;
        },
        &queued);
  });
  if (!admitted.ok()) status = admitted;
  // A cancelled call past its deadline is what the client sees as DEADLINE_EXCEEDED; say so
  // in the log and the operation record too. The client's own deadline timer fires first and
  // cancels the call slightly before the server's copy of the deadline (the server counts the
  // grpc-timeout from when the request arrived), so a cancel within kDeadlineSlack of it is
  // the deadline too (seen in CI: cancelled ~ms before the server-side deadline).
  constexpr auto kDeadlineSlack = std::chrono::milliseconds(250);
  if (status.code() == absl::StatusCode::kCancelled &&
      context.deadline() <= std::chrono::system_clock::now() + kDeadlineSlack)
    status = absl::DeadlineExceededError(
        absl::StrCat("deadline exceeded (", status.message(), ")"));
  size_t bytes_out = call.bytes_out();
  if (status.ok() && response) bytes_out += response->ByteSizeLong();
  operations_.Finish(*operation, status);
  LogRequest(context, labels, id, status, queued, run, Clock::now() - start, bytes_out);
  return status;
}

}  // namespace clearflow::server
