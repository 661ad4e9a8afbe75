#include "server/service/status_convert.h"

#include <string>

#include "common/status/field_violation.h"
#include "google/rpc/error_details.pb.h"
#include "google/rpc/status.pb.h"

namespace clearflow::server {

grpc::Status ToGrpcStatus(const absl::Status& status) {
  if (status.ok()) return grpc::Status::OK;
  const auto code = static_cast<grpc::StatusCode>(status.code());
  std::string message(status.message());
  const std::vector<status::FieldViolation> fields = status::FieldViolationsOf(status);
  const std::vector<status::QuotaViolation> quotas = status::QuotaViolationsOf(status);
  if (fields.empty() && quotas.empty()) return grpc::Status(code, std::move(message));

  google::rpc::Status details;
  details.set_code(int(status.code()));
  details.set_message(message);
  if (!fields.empty()) {
    google::rpc::BadRequest bad_request;
    for (const status::FieldViolation& v : fields) {
      google::rpc::BadRequest::FieldViolation* out = bad_request.add_field_violations();
      out->set_field(v.field);
      out->set_description(v.description);
    }
    details.add_details()->PackFrom(bad_request);
  }
  if (!quotas.empty()) {
    google::rpc::QuotaFailure quota_failure;
    for (const status::QuotaViolation& v : quotas) {
      google::rpc::QuotaFailure::Violation* out = quota_failure.add_violations();
      out->set_subject(v.subject);
      out->set_description(v.description);
    }
    details.add_details()->PackFrom(quota_failure);
  }
  return grpc::Status(code, std::move(message), details.SerializeAsString());
}

}  // namespace clearflow::server
