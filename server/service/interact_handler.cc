// Interact: a bidirectional stream of requests (camera moves, scene changes, parameter
// changes of live objects) and frames. A live object is a compute request the stream keeps
// up to date: when its recipe changes (seed moved, seed count, time step ...) only it is
// recomputed (into the session, through the unary handlers), then the scene is rebuilt;
// a style change (colour map, array, opacity) only rebuilds the scene; a camera move only
// re-draws.
//
// Three parties per stream: gRPC's reactions (OnReadDone puts each request into a latest-wins
// mailbox and starts the next read at once, so reading never waits for rendering), the
// stream's worker thread (takes the newest request, rebuilds and uploads the scene only when
// the items changed, renders on the shared render thread, encodes, writes one Frame and waits
// for the write) and the render thread itself. The callback API is used because an error must
// end the stream with its status while a read is still outstanding, which the sync API cannot
// do. A stream's worker is a thread of its own, not a pool worker: a stream lasts as long as
// its client likes, and camera moves must not queue behind the session's compute calls.
//
// Who owns what, and when it ends:
//  - The service's StreamOwner (stream_owner.h) owns every InteractStream, the reactor, from
//    Interact() on. gRPC runs OnDone after Finish and after every operation it started
//    completed; the stream's last act there is StreamOwner::Done. The owner destroys it later
//    (when the next stream arrives, or at shutdown in WaitForStreams), never the stream itself.
//  - The stream owns its worker thread (worker_): its destructor joins it. The worker's last
//    act is the one Finish call, so that join is short. The worker uses the stream's state
//    under mu_ only, and nothing of it after Finish.
//  - The worker owns the uploaded scene (UploadedScene: a unique_ptr made, replaced and freed
//    by jobs on the render thread, whose GL context it lives in) and the live objects' session
//    objects; both are released before Finish.
//  - A live recomputation is a request of its own: ClearFlowServiceImpl::RunRequest, the path
//    of every pooled call (operation record "STREAM_ID:LIVE_ID" for WatchOperation and
//    CancelOperation, the pool on the session's strand, counted against --workers and
//    --max-queued, the log line); the worker waits for it, so it never outlives the stream.
//  - What a stream uses outlives it: gRPC's context until OnDone; the sessions, the renderer,
//    the pool and the service until WaitForStreams (main, after gRPC's Shutdown) or the
//    service's destructor, whose StreamOwner member goes first.
// Errors: every end of a stream is one absl::Status, logged as the stream's request line and
// turned into the gRPC status in one place (End); stray exceptions go through GuardedStatus.
// Shutdown: DrainStreams lets each stream answer the request in hand, then end with
// UNAVAILABLE; what still runs after --drain-seconds is cancelled by gRPC (OnCancel), which
// also stops a live computation.
#include <cctype>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <system_error>
#include <thread>

#include "absl/strings/str_cat.h"
#include "common/status/field_violation.h"
#include "common/status/status_macros.h"
#include "server/render/image.h"
#include "server/service/call.h"
#include "server/service/clearflow_service.h"
#include "server/service/guarded.h"
#include "server/service/latest_wins.h"
#include "server/service/request_log.h"
#include "server/service/scene_builder.h"
#include "server/service/status_convert.h"
#include "server/service/stream_owner.h"

namespace clearflow::server {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// `status` with `where` in front of its message; code and payloads (error details) kept.
absl::Status Prefixed(const absl::Status& status, absl::string_view where) {
  absl::Status out(status.code(), absl::StrCat(where, status.message()));
  status.ForEachPayload([&](absl::string_view type_url, const absl::Cord& payload) {
    out.SetPayload(type_url, payload);
  });
  return out;
}

// The LiveObject field that holds the recipe ("streamlines", ...): where a recipe's field paths
// sit in the InteractRequest.
std::string RecipeField(const v1::LiveObject& object) {
  switch (object.recipe_case()) {
    case v1::LiveObject::kStreamlines: return "streamlines";
    case v1::LiveObject::kStreamSurface: return "stream_surface";
    case v1::LiveObject::kPathlines: return "pathlines";
    case v1::LiveObject::kPathSurface: return "path_surface";
    case v1::LiveObject::kGlyphs: return "glyphs";
    case v1::LiveObject::kSplit: return "split";
    case v1::LiveObject::kSeedSurfaces: return "seed_surfaces";
    default: return "recipe";
  }
}

// Items name a live object as "live/ID".
constexpr char kLivePrefix[] = "live/";

// A coalesced-away request may have carried the scene or the size; the newer one inherits
// what it leaves unchanged (empty items, zero size), so no change is lost by dropping.
void MergeInteract(v1::InteractRequest& older, v1::InteractRequest& newer) {
  if (newer.items_size() == 0 && older.items_size() > 0) {
    newer.mutable_items()->Swap(older.mutable_items());
    if (newer.session().empty()) newer.set_session(older.session());
  }
  if (newer.width() == 0) newer.set_width(older.width());
  if (newer.height() == 0) newer.set_height(older.height());
  // Live-object changes the newer request does not override stay pending (oldest first).
  google::protobuf::RepeatedPtrField<v1::LiveObject> live;
  for (v1::LiveObject& o : *older.mutable_live()) {
    bool overridden = false;
    for (const v1::LiveObject& n : newer.live()) overridden = overridden || n.id() == o.id();
    if (!overridden) *live.Add() = std::move(o);
  }
  for (v1::LiveObject& n : *newer.mutable_live()) *live.Add() = std::move(n);
  newer.mutable_live()->Swap(&live);
  if (newer.session().empty()) newer.set_session(older.session());
}

// A live object's current state: the recipe it was computed from, its session object.
struct LiveState {
  std::string recipe;
  std::string object;
};
using LiveMap = std::map<std::string, LiveState>;

absl::Status CheckLiveId(const std::string& id) {
  if (id.empty() || id.size() > 64)
    return status::InvalidField("id",
                                absl::StrCat("must have 1 to 64 characters, got ", id.size()));
  for (char ch : id)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-'))
      return status::InvalidField(
          "id", "may only hold letters, digits, '_' and '-'",
          absl::StrCat("id '", id, "' may only hold letters, digits, '_' and '-'"));
  return absl::OkStatus();
}

// Items with "live/ID" objects pointed at the live objects' current session objects.
absl::StatusOr<RenderItems> ResolveLive(const RenderItems& items, const LiveMap& live) {
  RenderItems out = items;
  for (int i = 0; i < out.size(); ++i) {
    const std::string& name = out[i].object();
    if (name.rfind(kLivePrefix, 0) != 0) continue;
    auto it = live.find(name.substr(sizeof(kLivePrefix) - 1));
    if (it == live.end())
      return status::InvalidField(
          absl::StrCat("items[", i, "].object"),
          absl::StrCat("'", name, "' names no live object (send it in live first)"));
    out[i].set_object(it->second.object);
  }
  return out;
}

// A seed rake replaces the request's seeds: `count` points evenly spaced from start to end.
template <typename Request>
absl::Status ApplyRake(const v1::SeedRake& rake, Request& request) {
  constexpr uint32_t kMaxRakeSeeds = 100'000;
  if (rake.count() == 0) return absl::OkStatus();
  if (rake.count() > kMaxRakeSeeds)
    return status::InvalidField("rake.count",
                                absl::StrCat("must be <= ", kMaxRakeSeeds, ", got ", rake.count()));
  request.clear_seeds();
  const uint32_t n = rake.count();
  for (uint32_t k = 0; k < n; ++k) {
    const double f = n == 1 ? 0.0 : double(k) / double(n - 1);
    v1::Vec3* seed = request.add_seeds();
    seed->set_x(rake.start().x() + f * (rake.end().x() - rake.start().x()));
    seed->set_y(rake.start().y() + f * (rake.end().y() - rake.start().y()));
    seed->set_z(rake.start().z() + f * (rake.end().z() - rake.start().z()));
  }
  return absl::OkStatus();
}

// Computes a live object into `session` as request `id`, stopped when `cancelled` says so;
// returns the new session object's name.
using LiveCompute = std::function<absl::StatusOr<std::string>(
    const v1::LiveObject& object, const std::string& session, const std::string& id,
    OperationControl::CancelCheck cancelled)>;

// The stream's scene on the GPU. A PreparedScene holds GL objects of the render thread's
// context, so it is made, replaced and freed by jobs on that thread; this owns it in between.
class UploadedScene {
 public:
  explicit UploadedScene(render::RenderThread& renderer) : renderer_(renderer) {}
  ~UploadedScene() {
    if (scene_) renderer_.Post([this](render::Renderer&) { scene_.reset(); }).wait();
  }
  UploadedScene(const UploadedScene&) = delete;
  UploadedScene& operator=(const UploadedScene&) = delete;

  bool empty() const { return scene_ == nullptr; }
  const render::PreparedScene& get() const { return *scene_; }

  // Uploads `scene` and frees the previous one, in one job.
  absl::Status Replace(const render::Scene& scene) {
    return renderer_
        .Post([&](render::Renderer& r) -> absl::Status {
          ASSIGN_OR_RETURN(scene_, r.Prepare(scene));
          return absl::OkStatus();
        })
        .get();
  }

 private:
  render::RenderThread& renderer_;
  std::unique_ptr<render::PreparedScene> scene_;
};

class InteractStream final : public grpc::ServerBidiReactor<v1::InteractRequest, v1::Frame>,
                             public OwnedStream {
 public:
  // `renderer` may be null only when Start is given a refusal. `id` is the stream's
  // x-request-id ("" when the client's was refused).
  InteractStream(grpc::CallbackServerContext& context, std::string id, StreamOwner& owner,
                 SessionStore& sessions, render::RenderThread* renderer, LiveCompute compute)
      : context_(context),
        id_(std::move(id)),
        owner_(owner),
        sessions_(sessions),
        renderer_(renderer),
        compute_(std::move(compute)),
        box_(MergeInteract) {}
  ~InteractStream() override {
    if (worker_.joinable()) worker_.join();
  }

  // Once, after the owner took the stream: ends it at once with `refusal` when that is not
  // OK, else starts reading and the worker.
  void Start(const absl::Status& refusal) {
    if (!refusal.ok()) {
      End(refusal);
      return;
    }
    std::lock_guard<std::recursive_mutex> lock(mu_);
    StartRead(&incoming_);
    try {
      worker_ = std::thread([this] { Work(); });
    } catch (const std::system_error& e) {  // out of threads: refuse this stream, keep serving
      End(absl::ResourceExhaustedError(
          absl::StrCat("Interact: cannot start the stream's thread: ", e.what())));
    }
  }

  void Drain() override {
    std::lock_guard<std::recursive_mutex> lock(mu_);
    draining_ = true;
    box_.Close();  // the request in hand and a pending one are still answered
  }

  void OnReadDone(bool ok) override {
    std::lock_guard<std::recursive_mutex> lock(mu_);
    if (!ok) {  // half-close (WritesDone) or a broken stream: answer what is queued, then end
      half_closed_ = true;
      box_.Close();
      return;
    }
    box_.Put(std::move(incoming_));  // dropped when draining
    incoming_.Clear();
    if (!finished_) StartRead(&incoming_);
  }

  void OnWriteDone(bool ok) override {
    std::lock_guard<std::recursive_mutex> lock(mu_);
    write_pending_ = false;
    write_ok_ = ok;
    written_.notify_all();
  }

  void OnCancel() override {
    std::lock_guard<std::recursive_mutex> lock(mu_);
    cancelled_ = true;
    box_.Close(/*discard=*/true);
    written_.notify_all();
  }

  // gRPC is done with the stream: hand it back to the owner, which may destroy it from now on
  // (so nothing may follow this call).
  void OnDone() override { owner_.Done(this); }

 private:
  bool Cancelled() {
    std::lock_guard<std::recursive_mutex> lock(mu_);
    return cancelled_;
  }

  // The worker thread: serves requests, releases what it holds, ends the stream.
  void Work() {
    LiveMap live;
    absl::Status status;
    {
      UploadedScene scene(*renderer_);
      status = GuardedStatus("Interact", [&] { return AnswerRequests(scene, live); });
    }  // the scene is freed on the render thread here
    // The stream owns its live objects: they go with it (the session may be gone already).
    for (const auto& [id, entry] : live) sessions_.DeleteObject(entry.object).IgnoreError();
    End(status);
  }

  // The only Finish: the stream's log line, then its status. A client that cancelled (or went
  // away) gets CANCELLED; a stream that the shutdown ended before the client half-closed gets
  // UNAVAILABLE, so the client knows its later requests were not answered.
  void End(absl::Status status) {
    std::lock_guard<std::recursive_mutex> lock(mu_);
    if (cancelled_) {
      if (status.code() != absl::StatusCode::kCancelled)
        status = absl::CancelledError("the client cancelled the stream");
    } else if (status.ok() && draining_ && !half_closed_) {
      status = absl::UnavailableError(
          "the server is shutting down: the stream ended after the request in hand");
    }
    finished_ = true;
    box_.Close(/*discard=*/true);
    const Clock::duration lifetime = Clock::now() - start_;
    LogRequest(context_, {"Interact", session_, ""}, id_, status, {}, lifetime, lifetime,
               bytes_out_);
    Finish(ToGrpcStatus(status));
  }

  // Writes one frame and waits until gRPC took it; false when the client is gone.
  bool WriteAndWait(const v1::Frame& frame) {
    std::unique_lock<std::recursive_mutex> lock(mu_);
    if (finished_ || cancelled_) return false;
    write_pending_ = true;
    StartWrite(&frame);
    written_.wait(lock, [&] { return !write_pending_; });
    if (write_ok_) bytes_out_ += frame.ByteSizeLong();
    return write_ok_ && !cancelled_;
  }

  // Serves requests until the client half-closes or the server drains (OK), the client
  // cancels, or a request is bad.
  absl::Status AnswerRequests(UploadedScene& prepared, LiveMap& live) {
    render::RenderThread& renderer = *renderer_;
    std::string scene_key;  // the serialized items + session of the uploaded scene
    std::pair<render::Vec3f, render::Vec3f> bounds;
    uint32_t width = 0, height = 0;
    RenderItems items;  // the current scene, as the client named it ("live/ID" included)
    v1::Frame frame;
    while (std::optional<LatestWins<v1::InteractRequest>::Taken> taken = box_.Take()) {
      const v1::InteractRequest& request = taken->value;
      const uint64_t id = request.request_id();
      const std::string where = absl::StrCat("request ", id, ": ");
      if (request.width() != 0) width = request.width();
      if (request.height() != 0) height = request.height();
      ASSIGN_OR_RETURN(const auto size, ImageSize(width, height));
      const auto [w, h] = size;
      if (request.png_level() > 9)
        return status::InvalidField(
            "png_level", absl::StrCat("must be in [0, 9], got ", request.png_level()),
            absl::StrCat(where, "png_level must be in [0, 9], got ", request.png_level()));
      if (!request.session().empty()) {
        std::lock_guard<std::recursive_mutex> lock(mu_);  // End reads it for the log line
        session_ = request.session();
      }
      if (request.items_size() > 0) items = request.items();
      if (prepared.empty() && items.empty())
        return absl::InvalidArgumentError(
            absl::StrCat(where, "the first request must carry the items to draw"));

      const auto compute_start = Clock::now();
      // Parameter changes: recompute the live objects whose recipe changed, nothing else.
      std::vector<std::string> recomputed;
      for (int i = 0; i < request.live_size(); ++i) {
        const v1::LiveObject& object = request.live(i);
        const std::string live_where = absl::StrCat(where, "live[", i, "]");
        if (absl::Status c = CheckLiveId(object.id()); !c.ok())
          return status::PrefixFieldPaths(Prefixed(c, live_where + "."),
                                          absl::StrCat("live[", i, "]."));
        if (session_.empty())
          return absl::InvalidArgumentError(
              absl::StrCat(live_where, ": live objects need the stream's session"));
        std::string recipe = object.SerializeAsString();
        LiveState& state = live[object.id()];
        if (state.recipe == recipe) continue;
        absl::StatusOr<std::string> name =
            compute_(object, session_, absl::StrCat(id_, ":", object.id()),
                     [this] { return Cancelled(); });
        if (!name.ok())
          return status::PrefixFieldPaths(
              Prefixed(name.status(), absl::StrCat(live_where, " (", object.id(), "): ")),
              absl::StrCat("live[", i, "].", RecipeField(object), "."));
        if (!state.object.empty()) sessions_.DeleteObject(state.object).IgnoreError();
        state = {std::move(recipe), *name};
        recomputed.push_back(object.id());
      }
      bool rebuilt = !recomputed.empty();
      {
        absl::StatusOr<RenderItems> resolved = ResolveLive(items, live);
        if (!resolved.ok()) return Prefixed(resolved.status(), where);
        std::string key = session_;
        for (const v1::RenderItem& item : *resolved) key += item.SerializeAsString();
        if (key != scene_key) {
          absl::StatusOr<render::Scene> scene = BuildScene(sessions_, session_, *resolved);
          if (!scene.ok()) return Prefixed(scene.status(), where);
          bounds = render::SceneBounds(*scene);
          RETURN_IF_ERROR(prepared.Replace(*scene));
          scene_key = std::move(key);
          rebuilt = true;
        }
      }
      // Recomputation + scene build + upload; 0 when only the camera moved.
      const double compute_seconds = rebuilt ? SecondsSince(compute_start) : 0.0;
      absl::StatusOr<render::Camera> camera = BuildCamera(request.camera(), bounds, w, h);
      if (!camera.ok()) return Prefixed(camera.status(), where);
      render::RenderSettings settings;
      settings.width = w;
      settings.height = h;
      settings.silhouettes = request.silhouettes();

      const auto render_start = Clock::now();
      for (const v1::Pixel& p : request.pick())
        if (p.x() >= uint32_t(w) || p.y() >= uint32_t(h))
          return status::InvalidField("pick", absl::StrCat("pixel (", p.x(), ", ", p.y(), ") is outside the ", w, " x ", h,
                                                           " image"));
      std::vector<std::optional<Eigen::Vector3f>> picked;
      absl::StatusOr<render::Frame> image =
          renderer
              .Post([&](render::Renderer& r) {
                absl::StatusOr<render::Frame> drawn = r.Render(prepared.get(), *camera, settings);
                if (drawn.ok())
                  for (const v1::Pixel& p : request.pick()) picked.push_back(r.Pick(int(p.x()), int(p.y())));
                return drawn;
              })
              .get();
      const double render_seconds = SecondsSince(render_start);
      if (!image.ok()) return image.status();
      const auto encode_start = Clock::now();
      render::PngOptions png;
      png.compression_level = request.png_level() == 0 ? 1 : int(request.png_level());
      ASSIGN_OR_RETURN(std::vector<std::uint8_t> bytes, render::EncodePng(image->image, png));

      frame.Clear();
      frame.set_request_id(id);
      frame.set_dropped(taken->dropped);
      frame.set_png(std::string(bytes.begin(), bytes.end()));
      frame.set_width(uint32_t(w));
      frame.set_height(uint32_t(h));
      frame.set_compute_seconds(compute_seconds);
      frame.set_render_seconds(render_seconds);
      frame.set_encode_seconds(SecondsSince(encode_start));
      for (const std::string& r : recomputed) frame.add_recomputed(r);
      for (size_t k = 0; k < picked.size(); ++k) {
        v1::PickResult* out = frame.add_picks();
        *out->mutable_pixel() = request.pick(int(k));
        out->set_hit(picked[k].has_value());
        if (picked[k]) {
          out->mutable_point()->set_x(picked[k]->x());
          out->mutable_point()->set_y(picked[k]->y());
          out->mutable_point()->set_z(picked[k]->z());
        }
      }
      if (!WriteAndWait(frame)) return absl::CancelledError("the client went away");
    }
    return absl::OkStatus();
  }

  grpc::CallbackServerContext& context_;  // gRPC's, valid until OnDone
  const std::string id_;
  StreamOwner& owner_;
  SessionStore& sessions_;
  render::RenderThread* const renderer_;
  const LiveCompute compute_;
  const Clock::time_point start_ = Clock::now();

  LatestWins<v1::InteractRequest> box_;  // synchronizes itself
  v1::InteractRequest incoming_;  // the outstanding read's target (reads come one at a time)
  std::thread worker_;

  // The state the reactions and the worker share. Recursive because gRPC may run a reaction
  // inline on the thread that started the operation (which holds the lock).
  std::recursive_mutex mu_;
  std::condition_variable_any written_;
  bool finished_ = false;  // Finish was called: start nothing more
  bool write_pending_ = false;
  bool write_ok_ = true;
  bool cancelled_ = false;    // OnCancel: the client cancelled or went away
  bool half_closed_ = false;  // the client's WritesDone (or a broken stream)
  bool draining_ = false;     // the server is shutting down
  std::string session_;       // of the current scene and the live objects (the worker's)
  size_t bytes_out_ = 0;      // frames written
};

// The method (for the log line and the operation record) and dataset of a live object.
CallLabels LiveLabels(const v1::LiveObject& object, const std::string& session) {
  switch (object.recipe_case()) {
    case v1::LiveObject::kStreamlines:
      return {"InteractLiveStreamlines", session, object.streamlines().dataset()};
    case v1::LiveObject::kStreamSurface:
      return {"InteractLiveStreamSurface", session, object.stream_surface().dataset()};
    case v1::LiveObject::kPathlines:
      return {"InteractLivePathlines", session, object.pathlines().dataset()};
    case v1::LiveObject::kPathSurface:
      return {"InteractLivePathSurface", session, object.path_surface().dataset()};
    case v1::LiveObject::kGlyphs:
      return {"InteractLiveGlyphs", session, object.glyphs().dataset()};
    case v1::LiveObject::kSplit:
      return {"InteractLiveSplit", session, ""};
    case v1::LiveObject::kSeedSurfaces:
      return {"InteractLiveSeedSurfaces", session, object.seed_surfaces().dataset()};
    case v1::LiveObject::RECIPE_NOT_SET: break;
  }
  return {"InteractLive", session, ""};
}

}  // namespace

grpc::ServerBidiReactor<v1::InteractRequest, v1::Frame>* ClearFlowServiceImpl::Interact(
    grpc::CallbackServerContext* context) {
  absl::StatusOr<std::string> id = RequestIdOf(*context);
  if (id.ok()) context->AddInitialMetadata(kRequestIdKey, *id);
  // Live objects are computed by the same handlers as the unary calls (same validation and
  // messages), stored in the stream's session without sending geometry back.
  auto compute_here = [this](const v1::LiveObject& object, const std::string& session, Call& call,
                             const std::string& live_id) -> absl::StatusOr<std::string> {
    switch (object.recipe_case()) {
      case v1::LiveObject::kStreamlines: {
        v1::ComputeStreamlinesRequest request = object.streamlines();
        RETURN_IF_ERROR(ApplyRake(object.rake(), request));
        request.set_session(session);
        request.set_omit_geometry(true);
        v1::ComputeStreamlinesResponse response;
        RETURN_IF_ERROR(HandleStreamlines(request, response, &call));
        return response.object();
      }
      case v1::LiveObject::kStreamSurface: {
        v1::ComputeStreamSurfaceRequest request = object.stream_surface();
        request.set_session(session);
        request.set_omit_geometry(true);
        v1::ComputeStreamSurfaceResponse response;
        RETURN_IF_ERROR(HandleStreamSurface(request, response, &call));
        return response.object();
      }
      case v1::LiveObject::kPathlines: {
        v1::ComputePathlinesRequest request = object.pathlines();
        RETURN_IF_ERROR(ApplyRake(object.rake(), request));
        request.set_session(session);
        request.set_omit_geometry(true);
        v1::ComputeStreamlinesResponse response;
        RETURN_IF_ERROR(HandlePathlines(request, response, call.control()));
        return response.object();
      }
      case v1::LiveObject::kPathSurface: {
        v1::ComputePathSurfaceRequest request = object.path_surface();
        request.set_session(session);
        request.set_omit_geometry(true);
        v1::ComputeStreamSurfaceResponse response;
        RETURN_IF_ERROR(HandlePathSurface(request, response, call.control()));
        return response.object();
      }
      case v1::LiveObject::kGlyphs: {
        v1::ComputeGlyphsRequest request = object.glyphs();
        request.set_session(session);
        request.set_omit_geometry(true);
        request.set_clutter(false);
        v1::ComputeGlyphsResponse response;
        RETURN_IF_ERROR(HandleGlyphs(request, response, &call));
        return response.object();
      }
      case v1::LiveObject::kSplit: {
        v1::SplitSurfaceRequest request = object.split();
        if (SessionOfName(request.object()) != session)
          return status::InvalidField("split.object",
                                      absl::StrCat("'", request.object(), "' is not in the stream's session ", session));
        request.set_omit_geometry(true);
        request.set_skip_visibility(true);
        request.set_stages(false);
        v1::SplitSurfaceResponse response;
        RETURN_IF_ERROR(HandleSplit(request, response, &call));
        if (object.split_exploded()) return response.exploded_all();
        if (object.split_node() >= uint32_t(response.nodes_size()))
          return status::InvalidField("split_node", absl::StrCat("must name a node of the tree, [0, ",
                                                                 response.nodes_size() - 1, "], got ",
                                                                 object.split_node()));
        return response.nodes(int(object.split_node())).object();
      }
      case v1::LiveObject::kSeedSurfaces:
        return LiveSeeding(object, session, &call, live_id);
      case v1::LiveObject::RECIPE_NOT_SET: break;
    }
    return absl::InvalidArgumentError(
        "recipe is required: streamlines, stream_surface, pathlines, path_surface, glyphs, split or seed_surfaces");
  };
  // ... as a request of its own, on the worker pool on the session's strand (RunRequest): a
  // live recomputation waits for the unary calls of its session that came before it (and they
  // for it), counts against --workers and --max-queued like any compute call (a full queue ends
  // the stream with RESOURCE_EXHAUSTED), can be followed and cancelled by its request id and
  // has its log line. Ending the stream cancels it.
  LiveCompute compute = [this, context, compute_here = std::move(compute_here)](
                            const v1::LiveObject& object, const std::string& session,
                            const std::string& live_id,
                            OperationControl::CancelCheck cancelled) -> absl::StatusOr<std::string> {
    std::string name;
    RETURN_IF_ERROR(RunRequest(*context, LiveLabels(object, session), live_id,
                               std::move(cancelled), nullptr,
                               [&](Call& call) -> absl::Status {
                                 ASSIGN_OR_RETURN(name, compute_here(object, session, call, live_id));
                                 return absl::OkStatus();
                               },
                               Clock::now()));
    return name;
  };

  auto stream = std::make_unique<InteractStream>(*context, id.ok() ? *id : "", streams_,
                                                 sessions_, renderer_, std::move(compute));
  InteractStream* reactor = stream.get();
  const bool admitted = streams_.Add(std::move(stream), max_streams_);
  // The owner keeps `reactor` until its OnDone, which cannot come before Start.
  absl::Status refusal;
  if (!id.ok())
    refusal = id.status();
  else if (!admitted)
    refusal = status::QuotaExceeded(
        "--max-streams", absl::StrCat("the server has the maximum of ", max_streams_,
                                      " interactive streams open (--max-streams); close one"));
  else if (!renderer_)
    refusal = absl::UnavailableError(
        absl::StrCat("this server has no EGL renderer: ", renderer_error_));
  reactor->Start(refusal);
  return reactor;
}

}  // namespace clearflow::server
