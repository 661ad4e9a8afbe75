// The gRPC front end: translates requests into calls on the registry and common/ algorithms
// and results back into messages. No algorithm lives here.
#pragma once

#include <chrono>
#include <functional>
#include <list>
#include <memory>
#include <mutex>

#include "clearflow/v1/clearflow_service.grpc.pb.h"
#include "common/seeding/seed_surfaces.h"
#include "common/status/operation_control.h"
#include "server/dataset/dataset_registry.h"
#include "server/render/render_thread.h"
#include "server/service/call.h"
#include "server/service/operation_registry.h"
#include "server/service/stream_owner.h"
#include "server/service/worker_pool.h"
#include "server/service/glyph_clutter_cache.h"
#include "server/session/session_store.h"

namespace clearflow::server {

// Interact is served through the callback API (see interact_handler.cc), all else is sync.
// The seeding caches of live seed_surfaces objects, by live id ("{stream}:{object id}"), the
// kCapacity most recently used (an entry holds the resampled streamlines and the tensor field:
// ~10 MB for 2,000 streamlines; a stream that ended leaves its entry until it falls out).
class LiveSeedingCaches {
 public:
  static constexpr size_t kCapacity = 8;
  std::shared_ptr<seeding::SeedingCache> Get(const std::string& live_id);

 private:
  std::mutex mu_;
  std::list<std::pair<std::string, std::shared_ptr<seeding::SeedingCache>>> entries_;
};

class ClearFlowServiceImpl final
    : public v1::ClearFlowService::WithCallbackMethod_Interact<v1::ClearFlowService::Service> {
 public:
  // `renderer` may be null (no EGL on this machine): Render then answers UNAVAILABLE with
  // `renderer_error`. Compute and render jobs run on `pool`.
  ClearFlowServiceImpl(DatasetRegistry& registry, SessionStore& sessions, WorkerPool& pool,
                       render::RenderThread* renderer, std::string renderer_error = "")
      : registry_(registry),
        sessions_(sessions),
        pool_(pool),
        renderer_(renderer),
        renderer_error_(std::move(renderer_error)) {}

  grpc::Status ListDatasets(grpc::ServerContext* context, const v1::ListDatasetsRequest* request,
                            v1::ListDatasetsResponse* response) override;
  grpc::Status GetDataset(grpc::ServerContext* context, const v1::GetDatasetRequest* request,
                          v1::Dataset* response) override;
  grpc::Status ComputeAttributeStats(grpc::ServerContext* context,
                                     const v1::ComputeAttributeStatsRequest* request,
                                     v1::AttributeStats* response) override;
  grpc::Status ExportField(grpc::ServerContext* context, const v1::ExportFieldRequest* request,
                           grpc::ServerWriter<v1::FileChunk>* writer) override;
  grpc::Status ComputeStreamlines(grpc::ServerContext* context,
                                  const v1::ComputeStreamlinesRequest* request,
                                  v1::ComputeStreamlinesResponse* response) override;
  grpc::Status ComputeStreamSurface(grpc::ServerContext* context,
                                    const v1::ComputeStreamSurfaceRequest* request,
                                    v1::ComputeStreamSurfaceResponse* response) override;
  grpc::Status CreateSession(grpc::ServerContext* context, const v1::CreateSessionRequest* request,
                             v1::Session* response) override;
  grpc::Status GetSession(grpc::ServerContext* context, const v1::GetSessionRequest* request,
                          v1::Session* response) override;
  grpc::Status DeleteSession(grpc::ServerContext* context, const v1::DeleteSessionRequest* request,
                             v1::DeleteResponse* response) override;
  grpc::Status ListObjects(grpc::ServerContext* context, const v1::ListObjectsRequest* request,
                           v1::ListObjectsResponse* response) override;
  grpc::Status GetObjectGeometry(grpc::ServerContext* context,
                                 const v1::GetObjectGeometryRequest* request,
                                 grpc::ServerWriter<v1::FileChunk>* writer) override;
  grpc::Status DeleteObject(grpc::ServerContext* context, const v1::DeleteObjectRequest* request,
                            v1::DeleteResponse* response) override;
  grpc::Status Render(grpc::ServerContext* context, const v1::RenderRequest* request,
                      v1::RenderResponse* response) override;
  // interact_handler.cc. A callback (reactor) method: the stream reads, renders and writes
  // concurrently, and an error can end it while a read is still outstanding.
  grpc::ServerBidiReactor<v1::InteractRequest, v1::Frame>* Interact(
      grpc::CallbackServerContext* context) override;
  // import_handler.cc
  grpc::Status ImportObject(grpc::ServerContext* context, const v1::ImportObjectRequest* request,
                            v1::ObjectInfo* response) override;
  // family_handlers.cc: path lines, path surfaces and the families (one mesh per time).
  grpc::Status ComputePathlines(grpc::ServerContext* context,
                                const v1::ComputePathlinesRequest* request,
                                v1::ComputeStreamlinesResponse* response) override;
  grpc::Status ComputePathSurface(grpc::ServerContext* context,
                                  const v1::ComputePathSurfaceRequest* request,
                                  v1::ComputeStreamSurfaceResponse* response) override;
  grpc::Status ComputeStreaklines(grpc::ServerContext* context,
                                  const v1::ComputeStreaklinesRequest* request,
                                  v1::ComputeFamilyResponse* response) override;
  grpc::Status ComputeTimelines(grpc::ServerContext* context,
                                const v1::ComputeTimelinesRequest* request,
                                v1::ComputeFamilyResponse* response) override;
  grpc::Status ComputeStreakSurfaces(grpc::ServerContext* context,
                                     const v1::ComputeStreakSurfacesRequest* request,
                                     v1::ComputeFamilyResponse* response) override;
  grpc::Status ComputeTimeSurfaces(grpc::ServerContext* context,
                                   const v1::ComputeTimeSurfacesRequest* request,
                                   v1::ComputeFamilyResponse* response) override;
  // visibility_handler.cc: occlusion figures of session objects (common/visibility).
  grpc::Status ComputeVisibility(grpc::ServerContext* context,
                                 const v1::ComputeVisibilityRequest* request,
                                 v1::ComputeVisibilityResponse* response) override;
  // glyph_handler.cc: multi-aspect glyphs (common/glyphs).
  grpc::Status ComputeGlyphs(grpc::ServerContext* context, const v1::ComputeGlyphsRequest* request,
                             v1::ComputeGlyphsResponse* response) override;
  // reform_handler.cc: planar reformation of surfaces and families (common/reform).
  grpc::Status ReformSurface(grpc::ServerContext* context, const v1::ReformSurfaceRequest* request,
                             v1::ReformSurfaceResponse* response) override;
  grpc::Status ReformFamily(grpc::ServerContext* context, const v1::ReformFamilyRequest* request,
                            v1::ReformFamilyResponse* response) override;
  grpc::Status ComputeFamilyStatistics(grpc::ServerContext* context,
                                       const v1::ComputeFamilyStatisticsRequest* request,
                                       v1::ComputeFamilyStatisticsResponse* response) override;
  // split_handler.cc: hierarchical splitting of a session surface (common/splitting).
  grpc::Status SplitSurface(grpc::ServerContext* context, const v1::SplitSurfaceRequest* request,
                            v1::SplitSurfaceResponse* response) override;
  // seeding_handler.cc: expressive seeding of stream surfaces and its baselines (common/seeding).
  grpc::Status SeedSurfaces(grpc::ServerContext* context, const v1::SeedSurfacesRequest* request,
                            v1::SeedSurfacesResponse* response) override;
  // operation_handlers.cc. Served on gRPC's threads, not the pool: a watcher must not wait
  // behind the job it watches.
  grpc::Status WatchOperation(grpc::ServerContext* context,
                              const v1::WatchOperationRequest* request,
                              grpc::ServerWriter<v1::OperationProgress>* writer) override;
  grpc::Status CancelOperation(grpc::ServerContext* context,
                               const v1::CancelOperationRequest* request,
                               v1::OperationProgress* response) override;

  OperationRegistry& operations() { return operations_; }
  // Interact streams open at once; one more is refused with RESOURCE_EXHAUSTED naming
  // --max-streams (each stream holds a thread and an uploaded scene).
  void set_max_streams(size_t n) { max_streams_ = n; }
  // Shutdown, in this order: DrainStreams when the drain begins (each Interact stream answers
  // the request in hand, then ends with UNAVAILABLE), WaitForStreams once gRPC's Shutdown
  // returned (joins the streams' threads; before the pool, the sessions and the renderer they
  // use go). The destructor waits too.
  void DrainStreams() { streams_.DrainAll(); }
  void WaitForStreams() { streams_.WaitAll(); }

 private:
  // Runs one request (serve.cc): takes or makes its x-request-id, registers it for
  // WatchOperation/CancelOperation, runs `handler` on the pool (on the session's strand when
  // labels.session is set) with a Call whose control() is cancelled when the client cancels,
  // disconnects or passes its deadline, turns exceptions into statuses, and writes the
  // request's log line. `response` (null for streams) is measured for bytes_out.
  // Family and other long handlers use it as
  //   return Serve(context, {"ComputeX", request->session(), request->dataset()}, response,
  //                [&](Call& call) { return HandleX(*request, *response, call.control()); });
  grpc::Status Serve(grpc::ServerContext* context, const CallLabels& labels,
                     const google::protobuf::Message* response,
                     const std::function<absl::Status(Call&)>& handler);
  // Serve past the request id (serve.cc): request `id` of the call `context`, cancelled when
  // `cancelled` says so; also the path of an Interact stream's live objects.
  absl::Status RunRequest(const grpc::ServerContextBase& context, const CallLabels& labels,
                          const std::string& id, OperationControl::CancelCheck cancelled,
                          const google::protobuf::Message* response,
                          const std::function<absl::Status(Call&)>& handler,
                          std::chrono::steady_clock::time_point start);
  // The whole body of an RPC whose handler takes (request, response, control): Serve, labelled
  // with the request's session and dataset.
  template <typename Request, typename Response>
  grpc::Status ServeWithControl(const char* method, grpc::ServerContext* context,
                                const Request& request, Response& response,
                                absl::Status (ClearFlowServiceImpl::*handler)(
                                    const Request&, Response&, const OperationControl*)) {
    return Serve(context, {method, request.session(), request.dataset()}, &response,
                 [&](Call& call) { return (this->*handler)(request, response, call.control()); });
  }
  absl::Status HandleGetDataset(const v1::GetDatasetRequest& request, v1::Dataset& response,
                                Call* call = nullptr);
  absl::Status HandleStats(const v1::ComputeAttributeStatsRequest& request,
                           v1::AttributeStats& response, Call* call = nullptr);
  absl::Status HandleExportField(const v1::ExportFieldRequest& request,
                                 grpc::ServerWriter<v1::FileChunk>& writer,
                                 Call* call = nullptr);
  absl::Status HandleStreamlines(const v1::ComputeStreamlinesRequest& request,
                                 v1::ComputeStreamlinesResponse& response,
                                 Call* call = nullptr);
  absl::Status HandleStreamSurface(const v1::ComputeStreamSurfaceRequest& request,
                                   v1::ComputeStreamSurfaceResponse& response,
                                   Call* call = nullptr);
  absl::Status HandleRender(const v1::RenderRequest& request, v1::RenderResponse& response,
                            Call* call = nullptr);
  absl::Status HandleVisibility(const v1::ComputeVisibilityRequest& request,
                                v1::ComputeVisibilityResponse& response, Call* call = nullptr);
  // SplitSurface's work, also run by Interact for a live split (call may be null).
  absl::Status HandleSplit(const v1::SplitSurfaceRequest& request, v1::SplitSurfaceResponse& response, Call* call);
  // SeedSurfaces' work, also run by Interact for live seeding (call may be null; `cache` keeps
  // the streamlines, matrix, MDS and tensor of the last run for a re-run that changes only the
  // count or the method, and may be null).
  absl::Status HandleSeedSurfaces(const v1::SeedSurfacesRequest& request, v1::SeedSurfacesResponse& response,
                                  Call* call, seeding::SeedingCache* cache = nullptr);
  // The request translated (into *params) and run on its dataset's field.
  absl::StatusOr<seeding::SeedSurfacesResult> RunSeeding(const v1::SeedSurfacesRequest& request, Call* call,
                                                         seeding::SeedingCache* cache,
                                                         seeding::SeedSurfacesParams* params);
  // A live seed_surfaces object: the surfaces (or the plane) and the seeding curves as one object
  // of `session` (point array "surface"), reusing the live object's cache (live_seeding_).
  absl::StatusOr<std::string> LiveSeeding(const v1::LiveObject& object, const std::string& session, Call* call,
                                          const std::string& live_id);
  absl::Status HandleGlyphs(const v1::ComputeGlyphsRequest& request, v1::ComputeGlyphsResponse& response,
                            Call* call = nullptr);
  // family_handlers.cc; `control` may be null.
  absl::Status HandlePathlines(const v1::ComputePathlinesRequest& request,
                               v1::ComputeStreamlinesResponse& response,
                               const OperationControl* control);
  absl::Status HandlePathSurface(const v1::ComputePathSurfaceRequest& request,
                                 v1::ComputeStreamSurfaceResponse& response,
                                 const OperationControl* control);
  absl::Status HandleStreaklines(const v1::ComputeStreaklinesRequest& request,
                                 v1::ComputeFamilyResponse& response,
                                 const OperationControl* control);
  absl::Status HandleTimelines(const v1::ComputeTimelinesRequest& request,
                               v1::ComputeFamilyResponse& response,
                               const OperationControl* control);
  absl::Status HandleStreakSurfaces(const v1::ComputeStreakSurfacesRequest& request,
                                    v1::ComputeFamilyResponse& response,
                                    const OperationControl* control);
  absl::Status HandleTimeSurfaces(const v1::ComputeTimeSurfacesRequest& request,
                                  v1::ComputeFamilyResponse& response,
                                  const OperationControl* control);
  // Keeps `geometry` in `session` when the request named one; returns the object name ("" when
  // no session was named).
  absl::StatusOr<std::string> MaybeStore(const std::string& session, const char* kind,
                                         const std::string& dataset, mesh::PolyData geometry);

  DatasetRegistry& registry_;
  SessionStore& sessions_;
  WorkerPool& pool_;
  OperationRegistry operations_;
  render::RenderThread* renderer_;
  std::string renderer_error_;
  size_t max_streams_ = 64;
  GlyphClutterCache glyph_clutter_;  // glyph_handler.cc
  LiveSeedingCaches live_seeding_;   // seeding_handler.cc
  // Last, so that it goes first: the streams use everything above (interact_handler.cc).
  StreamOwner streams_;
};

}  // namespace clearflow::server
