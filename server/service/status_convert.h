// absl::Status -> grpc::Status in one place. absl and gRPC share the google.rpc.Code numbers,
// so the code is a cast and the message is kept; the field and quota violations a status
// carries (common/status/field_violation.h) become google.rpc.BadRequest / QuotaFailure
// details of a google.rpc.Status, which gRPC sends in the `grpc-status-details-bin` trailer.
#pragma once

#include <grpcpp/support/status.h>

#include "absl/status/status.h"

namespace clearflow::server {

grpc::Status ToGrpcStatus(const absl::Status& status);

}  // namespace clearflow::server
