// status_convert and enum_convert: field and quota violations become google.rpc.Status details
// any gRPC client decodes (BadRequest / QuotaFailure packed in Any, googleapis' field numbers),
// a status without violations sends no details, and every stage name the service uses has an
// OperationStage.
#include "server/service/status_convert.h"

#include <gtest/gtest.h>

#include "common/status/field_violation.h"
#include "google/rpc/error_details.pb.h"
#include "google/rpc/status.pb.h"
#include "server/service/enum_convert.h"

namespace clearflow::server {
namespace {

google::rpc::Status Details(const grpc::Status& s) {
  google::rpc::Status details;
  EXPECT_TRUE(details.ParseFromString(s.error_details()));
  return details;
}

TEST(StatusConvertTest, FieldViolationsBecomeABadRequest) {
  absl::Status status = status::InvalidField("seeds[3].x", "must be finite, got nan");
  status::AddFieldViolation(status, {"params.step_size", "must be > 0"});
  const grpc::Status s = ToGrpcStatus(status);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(s.error_message(), "seeds[3].x must be finite, got nan");
  const google::rpc::Status details = Details(s);
  EXPECT_EQ(details.code(), int(grpc::StatusCode::INVALID_ARGUMENT));
  EXPECT_EQ(details.message(), s.error_message());
  ASSERT_EQ(details.details_size(), 1);
  EXPECT_EQ(details.details(0).type_url(), "type.googleapis.com/google.rpc.BadRequest");
  google::rpc::BadRequest bad_request;
  ASSERT_TRUE(details.details(0).UnpackTo(&bad_request));
  ASSERT_EQ(bad_request.field_violations_size(), 2);
  EXPECT_EQ(bad_request.field_violations(0).field(), "seeds[3].x");
  EXPECT_EQ(bad_request.field_violations(0).description(), "must be finite, got nan");
  EXPECT_EQ(bad_request.field_violations(1).field(), "params.step_size");
}

TEST(StatusConvertTest, QuotaViolationsBecomeAQuotaFailure) {
  const grpc::Status s =
      ToGrpcStatus(status::QuotaExceeded("--max-queued", "the server is busy: 64 jobs wait"));
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  const google::rpc::Status details = Details(s);
  ASSERT_EQ(details.details_size(), 1);
  google::rpc::QuotaFailure quota;
  ASSERT_TRUE(details.details(0).UnpackTo(&quota));
  ASSERT_EQ(quota.violations_size(), 1);
  EXPECT_EQ(quota.violations(0).subject(), "--max-queued");
}

TEST(StatusConvertTest, PlainStatusesSendNoDetails) {
  const grpc::Status s = ToGrpcStatus(absl::NotFoundError("dataset 'x' not found"));
  EXPECT_EQ(s.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(s.error_message(), "dataset 'x' not found");
  EXPECT_TRUE(s.error_details().empty());
  EXPECT_TRUE(ToGrpcStatus(absl::OkStatus()).ok());
}

TEST(EnumConvertTest, EveryStageTheServiceNamesHasAnEnumValue) {
  for (const char* stage : {"queued", "load", "describe", "derive", "stats", "trace",
                            "advance fronts", "scene", "render", "encode", "store", "send"})
    EXPECT_NE(OperationStageFromName(stage), v1::OPERATION_STAGE_UNSPECIFIED) << stage;
  EXPECT_EQ(OperationStageFromName(""), v1::OPERATION_STAGE_UNSPECIFIED);
  EXPECT_EQ(ObjectKindFromName("time_surface"), v1::OBJECT_KIND_TIME_SURFACE);
  EXPECT_EQ(DatasetFormatFromName("vtk-legacy"), v1::DATASET_FORMAT_VTK_LEGACY);
  EXPECT_EQ(ToProto(integrate::Termination::kEndOfData), v1::TERMINATION_REASON_END_OF_DATA);
  EXPECT_EQ(ToProto(integrate::Termination::kNone), v1::TERMINATION_REASON_UNSPECIFIED);
}

}  // namespace
}  // namespace clearflow::server
