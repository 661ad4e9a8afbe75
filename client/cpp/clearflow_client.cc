#include "client/cpp/clearflow_client.h"

#include <grpcpp/grpcpp.h>

#include <condition_variable>
#include <mutex>
#include <random>
#include <thread>

#include "common/status/field_violation.h"
#include "google/rpc/error_details.pb.h"
#include "google/rpc/status.pb.h"

namespace clearflow::client {
namespace {

// The server's largest page (ListDatasetsRequest.page_size).
constexpr int32_t kLargestPage = 1000;

std::string NewRequestId() {
  static std::mutex mutex;
  static std::mt19937_64 rng(std::random_device{}());
  std::lock_guard<std::mutex> lock(mutex);
  char id[24];
  std::snprintf(id, sizeof id, "cli-%016llx", static_cast<unsigned long long>(rng()));
  return id;
}

// Follows one request's progress from a second stream while the request runs. The watch may
// reach the server before the request does (NOT_FOUND): it retries until the request is over.
class ProgressFollower {
 public:
  ProgressFollower(v1::ClearFlowService::Stub& stub, std::string id,
                   ClearFlowClient::ProgressCallback callback)
      : stub_(stub), id_(std::move(id)), callback_(std::move(callback)) {
    thread_ = std::thread([this] { Follow(); });
  }
  // The request returned: give the final update a moment to arrive, then stop watching.
  ~ProgressFollower() {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      request_done_ = true;
      cv_.notify_all();
      if (!cv_.wait_for(lock, std::chrono::seconds(2), [&] { return finished_; }) && context_)
        context_->TryCancel();
    }
    thread_.join();
  }

 private:
  void Follow() {
    v1::WatchOperationRequest request;
    request.set_request_id(id_);
    bool last_try = false;
    while (true) {
      grpc::ClientContext context;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        context_ = &context;
      }
      auto reader = stub_.WatchOperation(&context, request);
      v1::OperationProgress progress;
      bool done = false;
      while (reader->Read(&progress)) {
        callback_(progress);
        done = done || progress.done();
      }
      const grpc::Status status = reader->Finish();
      std::unique_lock<std::mutex> lock(mutex_);
      context_ = nullptr;
      if (done || status.error_code() != grpc::StatusCode::NOT_FOUND || last_try) break;
      // Not registered yet. Once the request has returned, one more watch: a quick operation may
      // have started and finished between two tries, and the server keeps it findable for a while
      // after it finished, so that watch still delivers its final update.
      if (!request_done_) cv_.wait_for(lock, std::chrono::milliseconds(20), [&] { return request_done_; });
      last_try = request_done_;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    finished_ = true;
    cv_.notify_all();
  }

  v1::ClearFlowService::Stub& stub_;
  const std::string id_;
  const ClearFlowClient::ProgressCallback callback_;
  std::mutex mutex_;
  std::condition_variable cv_;
  grpc::ClientContext* context_ = nullptr;
  bool request_done_ = false;
  bool finished_ = false;
  std::thread thread_;
};

}  // namespace

absl::Status FromGrpcStatus(const grpc::Status& status) {
  if (status.ok()) return absl::OkStatus();
  absl::Status out(static_cast<absl::StatusCode>(status.error_code()), status.error_message());
  google::rpc::Status details;
  if (status.error_details().empty() || !details.ParseFromString(status.error_details()))
    return out;
  for (const google::protobuf::Any& any : details.details()) {
    google::rpc::BadRequest bad_request;
    google::rpc::QuotaFailure quota_failure;
    if (any.UnpackTo(&bad_request)) {
      for (const auto& v : bad_request.field_violations())
        status::AddFieldViolation(out, {v.field(), v.description()});
    } else if (any.UnpackTo(&quota_failure)) {
      for (const auto& v : quota_failure.violations())
        status::AddQuotaViolation(out, {v.subject(), v.description()});
    }
  }
  return out;
}

ClearFlowClient::ClearFlowClient(const std::string& target, std::chrono::milliseconds deadline)
    : deadline_(deadline) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(256 << 20);
  channel_ = grpc::CreateCustomChannel(target, grpc::InsecureChannelCredentials(), args);
  stub_ = v1::ClearFlowService::NewStub(channel_);
}

std::unique_ptr<grpc::ClientContext> ClearFlowClient::NewContext() const {
  auto context = std::make_unique<grpc::ClientContext>();
  context->set_deadline(std::chrono::system_clock::now() + deadline_);
  return context;
}

std::shared_ptr<void> ClearFlowClient::FollowProgress(grpc::ClientContext& context) {
  if (request_id_.empty() && !progress_) return nullptr;
  std::string id = request_id_.empty() ? NewRequestId() : request_id_;
  context.AddMetadata("x-request-id", id);
  if (!progress_) return nullptr;
  return std::make_shared<ProgressFollower>(*stub_, std::move(id), progress_);
}

absl::Status ClearFlowClient::WatchOperation(const std::string& request_id,
                                             const ProgressCallback& callback) {
  grpc::ClientContext context;  // no deadline: a watch lasts as long as the request
  v1::WatchOperationRequest request;
  request.set_request_id(request_id);
  auto reader = stub_->WatchOperation(&context, request);
  v1::OperationProgress progress;
  while (reader->Read(&progress))
    if (callback) callback(progress);
  return FromGrpcStatus(reader->Finish());
}

absl::StatusOr<v1::OperationProgress> ClearFlowClient::CancelOperation(
    const std::string& request_id) {
  v1::CancelOperationRequest request;
  request.set_request_id(request_id);
  return Unary<v1::CancelOperationRequest, v1::OperationProgress>(
      &v1::ClearFlowService::Stub::CancelOperation, request);
}

absl::StatusOr<v1::ListDatasetsResponse> ClearFlowClient::ListDatasets(
    int32_t page_size, const std::string& page_token) {
  v1::ListDatasetsRequest request;
  request.set_page_size(page_size);
  request.set_page_token(page_token);
  return Unary<v1::ListDatasetsRequest, v1::ListDatasetsResponse>(
      &v1::ClearFlowService::Stub::ListDatasets, request);
}

absl::StatusOr<v1::ListDatasetsResponse> ClearFlowClient::ListAllDatasets() {
  v1::ListDatasetsResponse all;
  std::string token;
  do {  // the largest pages the server gives, for the fewest round trips
    absl::StatusOr<v1::ListDatasetsResponse> page = ListDatasets(kLargestPage, token);
    if (!page.ok()) return page.status();
    for (v1::DatasetSummary& d : *page->mutable_datasets()) *all.add_datasets() = std::move(d);
    token = page->next_page_token();
  } while (!token.empty());
  return all;
}

absl::StatusOr<v1::Dataset> ClearFlowClient::GetDataset(const std::string& name) {
  v1::GetDatasetRequest request;
  request.set_name(name);
  return Unary<v1::GetDatasetRequest, v1::Dataset>(&v1::ClearFlowService::Stub::GetDataset,
                                                   request);
}

absl::StatusOr<v1::AttributeStats> ClearFlowClient::ComputeAttributeStats(
    const std::string& dataset, const std::string& attribute, uint32_t step) {
  v1::ComputeAttributeStatsRequest request;
  request.set_dataset(dataset);
  request.set_attribute(attribute);
  request.set_time_step(step);
  return Unary<v1::ComputeAttributeStatsRequest, v1::AttributeStats>(
      &v1::ClearFlowService::Stub::ComputeAttributeStats, request);
}

template <typename Request>
absl::StatusOr<std::string> ClearFlowClient::ReadChunks(
    std::unique_ptr<grpc::ClientReader<v1::FileChunk>> (v1::ClearFlowService::Stub::*method)(
        grpc::ClientContext*, const Request&),
    const Request& request) {
  auto context = NewContext();
  std::shared_ptr<void> progress = FollowProgress(*context);
  auto reader = (stub_.get()->*method)(context.get(), request);
  std::string bytes;
  v1::FileChunk chunk;
  while (reader->Read(&chunk)) {
    if (bytes.empty()) bytes.reserve(chunk.total_bytes());
    bytes += chunk.data();
  }
  const grpc::Status s = reader->Finish();
  progress.reset();
  if (!s.ok()) return FromGrpcStatus(s);
  return bytes;
}

absl::StatusOr<std::string> ClearFlowClient::ExportField(const v1::ExportFieldRequest& request) {
  return ReadChunks(&v1::ClearFlowService::Stub::ExportField, request);
}

absl::StatusOr<v1::ComputeStreamlinesResponse> ClearFlowClient::ComputeStreamlines(
    const v1::ComputeStreamlinesRequest& request) {
  return Unary<v1::ComputeStreamlinesRequest, v1::ComputeStreamlinesResponse>(
      &v1::ClearFlowService::Stub::ComputeStreamlines, request);
}

absl::StatusOr<v1::ComputeStreamSurfaceResponse> ClearFlowClient::ComputeStreamSurface(
    const v1::ComputeStreamSurfaceRequest& request) {
  return Unary<v1::ComputeStreamSurfaceRequest, v1::ComputeStreamSurfaceResponse>(
      &v1::ClearFlowService::Stub::ComputeStreamSurface, request);
}

absl::StatusOr<v1::Session> ClearFlowClient::CreateSession(uint32_t ttl_seconds) {
  v1::CreateSessionRequest request;
  request.set_ttl_seconds(ttl_seconds);
  return Unary<v1::CreateSessionRequest, v1::Session>(&v1::ClearFlowService::Stub::CreateSession,
                                                      request);
}

absl::Status ClearFlowClient::DeleteSession(const std::string& name) {
  v1::DeleteSessionRequest request;
  request.set_name(name);
  return Unary<v1::DeleteSessionRequest, v1::DeleteResponse>(
             &v1::ClearFlowService::Stub::DeleteSession, request)
      .status();
}

absl::StatusOr<v1::ListObjectsResponse> ClearFlowClient::ListAllObjects(
    const std::string& session) {
  v1::ListObjectsResponse all;
  std::string token;
  do {
    absl::StatusOr<v1::ListObjectsResponse> page = ListObjects(session, kLargestPage, token);
    if (!page.ok()) return page.status();
    for (v1::ObjectInfo& o : *page->mutable_objects()) *all.add_objects() = std::move(o);
    token = page->next_page_token();
  } while (!token.empty());
  return all;
}

absl::StatusOr<v1::ListObjectsResponse> ClearFlowClient::ListObjects(
    const std::string& session, int32_t page_size, const std::string& page_token) {
  v1::ListObjectsRequest request;
  request.set_page_size(page_size);
  request.set_page_token(page_token);
  request.set_session(session);
  return Unary<v1::ListObjectsRequest, v1::ListObjectsResponse>(
      &v1::ClearFlowService::Stub::ListObjects, request);
}

absl::StatusOr<std::string> ClearFlowClient::GetObjectGeometry(const std::string& name) {
  v1::GetObjectGeometryRequest request;
  request.set_name(name);
  return ReadChunks(&v1::ClearFlowService::Stub::GetObjectGeometry, request);
}

absl::Status ClearFlowClient::DeleteObject(const std::string& name) {
  v1::DeleteObjectRequest request;
  request.set_name(name);
  return Unary<v1::DeleteObjectRequest, v1::DeleteResponse>(
             &v1::ClearFlowService::Stub::DeleteObject, request)
      .status();
}

absl::StatusOr<v1::RenderResponse> ClearFlowClient::Render(const v1::RenderRequest& request) {
  return Unary<v1::RenderRequest, v1::RenderResponse>(&v1::ClearFlowService::Stub::Render,
                                                      request);
}

absl::StatusOr<v1::ComputeVisibilityResponse> ClearFlowClient::ComputeVisibility(
    const v1::ComputeVisibilityRequest& request) {
  return Unary<v1::ComputeVisibilityRequest, v1::ComputeVisibilityResponse>(
      &v1::ClearFlowService::Stub::ComputeVisibility, request);
}

absl::StatusOr<v1::ComputeGlyphsResponse> ClearFlowClient::ComputeGlyphs(
    const v1::ComputeGlyphsRequest& request) {
  return Unary<v1::ComputeGlyphsRequest, v1::ComputeGlyphsResponse>(
      &v1::ClearFlowService::Stub::ComputeGlyphs, request);
}

absl::StatusOr<v1::ReformSurfaceResponse> ClearFlowClient::ReformSurface(
    const v1::ReformSurfaceRequest& request) {
  return Unary<v1::ReformSurfaceRequest, v1::ReformSurfaceResponse>(
      &v1::ClearFlowService::Stub::ReformSurface, request);
}

absl::StatusOr<v1::SplitSurfaceResponse> ClearFlowClient::SplitSurface(
    const v1::SplitSurfaceRequest& request) {
  return Unary<v1::SplitSurfaceRequest, v1::SplitSurfaceResponse>(
      &v1::ClearFlowService::Stub::SplitSurface, request);
}

absl::StatusOr<v1::SeedSurfacesResponse> ClearFlowClient::SeedSurfaces(
    const v1::SeedSurfacesRequest& request) {
  return Unary<v1::SeedSurfacesRequest, v1::SeedSurfacesResponse>(
      &v1::ClearFlowService::Stub::SeedSurfaces, request);
}

absl::StatusOr<v1::ReformFamilyResponse> ClearFlowClient::ReformFamily(
    const v1::ReformFamilyRequest& request) {
  return Unary<v1::ReformFamilyRequest, v1::ReformFamilyResponse>(
      &v1::ClearFlowService::Stub::ReformFamily, request);
}

absl::StatusOr<v1::ComputeFamilyStatisticsResponse> ClearFlowClient::ComputeFamilyStatistics(
    const v1::ComputeFamilyStatisticsRequest& request) {
  return Unary<v1::ComputeFamilyStatisticsRequest, v1::ComputeFamilyStatisticsResponse>(
      &v1::ClearFlowService::Stub::ComputeFamilyStatistics, request);
}

std::unique_ptr<InteractStream> ClearFlowClient::Interact() {
  auto context = NewContext();
  auto stream = stub_->Interact(context.get());
  return std::make_unique<InteractStream>(std::move(context), std::move(stream));
}

absl::StatusOr<v1::ObjectInfo> ClearFlowClient::ImportObject(const std::string& session,
                                                             std::string vtp,
                                                             const std::string& dataset) {
  v1::ImportObjectRequest request;
  request.set_session(session);
  request.set_vtp(std::move(vtp));
  request.set_dataset(dataset);
  return Unary<v1::ImportObjectRequest, v1::ObjectInfo>(&v1::ClearFlowService::Stub::ImportObject,
                                                        request);
}

absl::Status InteractStream::Finish() {
  finished_ = true;
  return FromGrpcStatus(stream_->Finish());
}

InteractStream::~InteractStream() {
  if (finished_) return;
  // Finish on an unfinished stream would wait for the server; cancel first so it returns.
  context_->TryCancel();
  v1::Frame frame;
  while (stream_->Read(&frame)) {
  }
  stream_->Finish();
}

}  // namespace clearflow::client
