// A request's x-request-id and its line in the server log, for the two kinds of calls: the
// pooled ones (ClearFlowServiceImpl::Serve) and the Interact stream (interact_handler.cc).
// Defined in serve.cc, next to Serve.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

#include <grpcpp/server_context.h>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "server/service/call.h"

namespace clearflow::server {

inline constexpr char kRequestIdKey[] = "x-request-id";

// The client's x-request-id, validated, or a fresh one.
absl::StatusOr<std::string> RequestIdOf(const grpc::ServerContextBase& context);

// One JSON line: request_id, method, peer, session, dataset, code, error, the timings and the
// bytes sent; at a level set by the code (errors for the server's faults, warnings for running
// out of something, info for the rest).
void LogRequest(const grpc::ServerContextBase& context, const CallLabels& labels,
                const std::string& request_id, const absl::Status& status,
                std::chrono::steady_clock::duration queued,
                std::chrono::steady_clock::duration run,
                std::chrono::steady_clock::duration total, size_t bytes_out);

}  // namespace clearflow::server
