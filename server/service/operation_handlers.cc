// WatchOperation and CancelOperation: follow or stop a request by its x-request-id.
#include <grpcpp/server_context.h>

#include <chrono>

#include "absl/strings/str_cat.h"
#include "common/status/field_violation.h"
#include "common/status/status_macros.h"
#include "server/log/log.h"
#include "server/service/clearflow_service.h"
#include "server/service/enum_convert.h"
#include "server/service/guarded.h"

namespace clearflow::server {
namespace {

void ToProto(const Operation& operation, const Operation::Progress& p,
             v1::OperationProgress& out) {
  out.set_request_id(operation.id());
  out.set_method(operation.method());
  out.set_fraction(p.fraction);
  out.set_stage(OperationStageFromName(p.stage));
  out.set_done(p.done);
  if (p.done) {
    out.set_code(int(p.status.code()));
    out.set_message(std::string(p.status.message()));
  }
}

// How often a watcher wakes without news, to notice that its own client went away.
constexpr std::chrono::milliseconds kWatchPoll{200};

}  // namespace

grpc::Status ClearFlowServiceImpl::WatchOperation(
    grpc::ServerContext* context, const v1::WatchOperationRequest* request,
    grpc::ServerWriter<v1::OperationProgress>* writer) {
  return Guarded("WatchOperation", [&]() -> absl::Status {
    if (request->request_id().empty())
      return status::InvalidField("request_id", "is required (the x-request-id to follow)");
    ASSIGN_OR_RETURN(std::shared_ptr<Operation> operation,
                     operations_.Find(request->request_id()));
    Operation::Progress p = operation->Get();
    v1::OperationProgress message;
    while (true) {
      message.Clear();
      ToProto(*operation, p, message);
      if (!writer->Write(message)) return absl::CancelledError("the watcher went away");
      if (p.done) return absl::OkStatus();
      const uint64_t seen = p.version;
      do {
        if (context->IsCancelled()) return absl::CancelledError("the watcher went away");
        p = operation->WaitForChange(seen, kWatchPoll);
      } while (p.version == seen && !p.done);
    }
  });
}

grpc::Status ClearFlowServiceImpl::CancelOperation(grpc::ServerContext* context,
                                                   const v1::CancelOperationRequest* request,
                                                   v1::OperationProgress* response) {
  return Guarded("CancelOperation", [&]() -> absl::Status {
    if (request->request_id().empty())
      return absl::InvalidArgumentError("request_id is required (the x-request-id to cancel)");
    ASSIGN_OR_RETURN(std::shared_ptr<Operation> operation,
                     operations_.Find(request->request_id()));
    ToProto(*operation, operation->Get(), *response);
    operation->Cancel();
    log::Info("cancel requested", {{"request_id", operation->id()},
                                   {"method", operation->method()},
                                   {"peer", context->peer()}});
    return absl::OkStatus();
  });
}

}  // namespace clearflow::server
