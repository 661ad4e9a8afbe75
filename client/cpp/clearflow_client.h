// A thin C++ client for ClearFlowService: one method per RPC, errors as absl::Status with the
// server's code and message.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "clearflow/v1/clearflow_service.grpc.pb.h"

namespace clearflow::client {

// An open Interact stream. One thread may Write while another Reads (gRPC allows one of each
// at a time); WritesDone tells the server no more requests come, then Read until false and
// Finish for the status. Destroying it cancels the stream if it is still open.
class InteractStream {
 public:
  InteractStream(std::unique_ptr<grpc::ClientContext> context,
                 std::unique_ptr<grpc::ClientReaderWriter<v1::InteractRequest, v1::Frame>> stream)
      : context_(std::move(context)), stream_(std::move(stream)) {}
  ~InteractStream();
  InteractStream(const InteractStream&) = delete;
  InteractStream& operator=(const InteractStream&) = delete;

  bool Write(const v1::InteractRequest& request) { return stream_->Write(request); }
  bool WritesDone() { return stream_->WritesDone(); }
  bool Read(v1::Frame* frame) { return stream_->Read(frame); }
  // After Read returned false: the server's status.
  absl::Status Finish();
  // Abandons the stream (as a disconnecting client would); Read then returns false.
  void Cancel() { context_->TryCancel(); }

 private:
  std::unique_ptr<grpc::ClientContext> context_;
  std::unique_ptr<grpc::ClientReaderWriter<v1::InteractRequest, v1::Frame>> stream_;
  bool finished_ = false;
};

// grpc::Status -> absl::Status (shared code numbers). The google.rpc.BadRequest and
// QuotaFailure details the server sends come along as violations
// (common/status/field_violation.h: status::FieldViolationsOf, QuotaViolationsOf).
absl::Status FromGrpcStatus(const grpc::Status& status);

class ClearFlowClient {
 public:
  // `target` is HOST:PORT. Calls time out after `deadline` (a large dataset's first open may
  // take a while, so the default is generous).
  explicit ClearFlowClient(const std::string& target,
                           std::chrono::milliseconds deadline = std::chrono::minutes(10));

  // Progress of a request on the server (see WatchOperation in the proto).
  using ProgressCallback = std::function<void(const v1::OperationProgress&)>;
  // With a callback set, every call below carries a fresh x-request-id and a second stream
  // follows its progress while it runs, calling `callback` (on another thread, one call at a
  // time) with each update; the last has done = true. An empty callback turns it off.
  void SetProgressCallback(ProgressCallback callback) { progress_ = std::move(callback); }
  // Every call carries this x-request-id (instead of a fresh one), so another client can
  // watch or cancel it by a name chosen in advance. Calls must then not overlap. "" = fresh.
  void SetRequestId(std::string request_id) { request_id_ = std::move(request_id); }
  // Follows the request with that id until it is done, calling `callback` with each update;
  // NOT_FOUND for an unknown id.
  absl::Status WatchOperation(const std::string& request_id, const ProgressCallback& callback);
  // Asks the request with that id to stop; returns its progress when asked.
  absl::StatusOr<v1::OperationProgress> CancelOperation(const std::string& request_id);

  // One page (page_size 0 = the server's default of 100; page_token "" = the first page).
  absl::StatusOr<v1::ListDatasetsResponse> ListDatasets(int32_t page_size = 0,
                                                        const std::string& page_token = "");
  // Every page, the datasets in listing order (next_page_token empty).
  absl::StatusOr<v1::ListDatasetsResponse> ListAllDatasets();
  absl::StatusOr<v1::Dataset> GetDataset(const std::string& name);
  absl::StatusOr<v1::AttributeStats> ComputeAttributeStats(const std::string& dataset,
                                                           const std::string& attribute,
                                                           uint32_t step);
  // The whole .vti file, reassembled from the streamed chunks.
  absl::StatusOr<std::string> ExportField(const v1::ExportFieldRequest& request);
  absl::StatusOr<v1::ComputeStreamlinesResponse> ComputeStreamlines(
      const v1::ComputeStreamlinesRequest& request);
  absl::StatusOr<v1::ComputeStreamSurfaceResponse> ComputeStreamSurface(
      const v1::ComputeStreamSurfaceRequest& request);
  absl::StatusOr<v1::Session> CreateSession(uint32_t ttl_seconds);
  absl::Status DeleteSession(const std::string& name);
  // One page of a session's objects, as ListDatasets.
  absl::StatusOr<v1::ListObjectsResponse> ListObjects(const std::string& session,
                                                      int32_t page_size = 0,
                                                      const std::string& page_token = "");
  absl::StatusOr<v1::ListObjectsResponse> ListAllObjects(const std::string& session);
  // The object's .vtp file, reassembled from the streamed chunks.
  absl::StatusOr<std::string> GetObjectGeometry(const std::string& name);
  absl::Status DeleteObject(const std::string& name);
  absl::StatusOr<v1::RenderResponse> Render(const v1::RenderRequest& request);
  // Occlusion figures of session objects (visibility.proto).
  absl::StatusOr<v1::ComputeVisibilityResponse> ComputeVisibility(
      const v1::ComputeVisibilityRequest& request);
  // Multi-aspect glyphs (glyphs.proto).
  absl::StatusOr<v1::ComputeGlyphsResponse> ComputeGlyphs(const v1::ComputeGlyphsRequest& request);
  // Planar reformation (reform.proto).
  absl::StatusOr<v1::ReformSurfaceResponse> ReformSurface(const v1::ReformSurfaceRequest& request);
  absl::StatusOr<v1::ReformFamilyResponse> ReformFamily(const v1::ReformFamilyRequest& request);
  absl::StatusOr<v1::ComputeFamilyStatisticsResponse> ComputeFamilyStatistics(
      const v1::ComputeFamilyStatisticsRequest& request);
  // Hierarchical splitting (split.proto).
  absl::StatusOr<v1::SplitSurfaceResponse> SplitSurface(const v1::SplitSurfaceRequest& request);
  // Expressive seeding of stream surfaces and its baselines (seeding.proto).
  absl::StatusOr<v1::SeedSurfacesResponse> SeedSurfaces(const v1::SeedSurfacesRequest& request);
  // Opens the interactive stream (the deadline applies to the whole stream).
  std::unique_ptr<InteractStream> Interact();
  // Uploads .vtp bytes into a session as an object.
  absl::StatusOr<v1::ObjectInfo> ImportObject(const std::string& session, std::string vtp,
                                              const std::string& dataset = "");
  // Time-dependent structures and families (family_client.cc).
  absl::StatusOr<v1::ComputeStreamlinesResponse> ComputePathlines(
      const v1::ComputePathlinesRequest& request);
  absl::StatusOr<v1::ComputeStreamSurfaceResponse> ComputePathSurface(
      const v1::ComputePathSurfaceRequest& request);
  absl::StatusOr<v1::ComputeFamilyResponse> ComputeStreaklines(
      const v1::ComputeStreaklinesRequest& request);
  absl::StatusOr<v1::ComputeFamilyResponse> ComputeTimelines(
      const v1::ComputeTimelinesRequest& request);
  absl::StatusOr<v1::ComputeFamilyResponse> ComputeStreakSurfaces(
      const v1::ComputeStreakSurfacesRequest& request);
  absl::StatusOr<v1::ComputeFamilyResponse> ComputeTimeSurfaces(
      const v1::ComputeTimeSurfacesRequest& request);

 private:
  std::unique_ptr<grpc::ClientContext> NewContext() const;
  // Tags `context` with the x-request-id (set or fresh) when one is wanted, and with a progress
  // callback follows it from a second stream until the returned handle is destroyed (after
  // the call returned); else returns null.
  std::shared_ptr<void> FollowProgress(grpc::ClientContext& context);
  // One unary call: fresh context with the deadline, status converted.
  template <typename Request, typename Response, typename Method>
  absl::StatusOr<Response> Unary(Method method, const Request& request) {
    Response response;
    auto context = NewContext();
    std::shared_ptr<void> progress = FollowProgress(*context);
    const grpc::Status s = (stub_.get()->*method)(context.get(), request, &response);
    progress.reset();
    if (!s.ok()) return FromGrpcStatus(s);
    return response;
  }
  template <typename Request>
  absl::StatusOr<std::string> ReadChunks(
      std::unique_ptr<grpc::ClientReader<v1::FileChunk>> (v1::ClearFlowService::Stub::*method)(
          grpc::ClientContext*, const Request&),
      const Request& request);

  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::ClearFlowService::Stub> stub_;
  std::chrono::milliseconds deadline_;
  ProgressCallback progress_;
  std::string request_id_;
};


}  // namespace clearflow::client
