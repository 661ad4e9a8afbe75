// Interact: a bidirectional stream of requests (camera moves, scene changes, parameter
// changes of live objects) and frames. A live object is a compute request the stream keeps
// up to date: when its recipe changes (seed moved, seed count, time step ...) only it is
// recomputed (into the session, through the unary handlers), then the scene is rebuilt;
// a style change (colour map, array, opacity) only rebuilds the scene; a camera move only
// re-draws.
//
// Three parties per stream: gRPC's reactions (OnReadDone puts each request into a latest-wins
// mailbox and starts the next read at once, so reading never waits for rendering), a worker
// thread (takes the newest request, rebuilds and uploads the scene only when the items
// changed, renders on the shared render thread, encodes, writes one Frame and waits for the
// write) and the render thread itself. A live object's recomputation runs on the worker pool, on
// the session's strand (see Interact below), and the server counts open streams (--max-streams).
// The callback API is used because an error must end the stream with its status while a read is
// still outstanding, which the sync API cannot do.
//
// Lifetimes: the reactor is deleted by OnDone, which gRPC runs only after Finish and after
// every started operation completed. The worker touches the reactor only under the shared
// state's lock and never after it called Finish; the state is shared_ptr-owned by both.
#include <atomic>
#include <cctype>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "absl/strings/str_cat.h"
#include "common/status/status_macros.h"
#include "server/render/image.h"
#include "server/service/call.h"
#include "server/service/clearflow_service.h"
#include "server/service/operation_registry.h"
#include "server/service/latest_wins.h"
#include "server/service/scene_builder.h"
#include "server/service/status_convert.h"

namespace clearflow::server {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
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
    return absl::InvalidArgumentError(
        absl::StrCat("id must have 1 to 64 characters, got ", id.size()));
  for (char ch : id)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-'))
      return absl::InvalidArgumentError(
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
      return absl::InvalidArgumentError(absl::StrCat(
          "items[", i, "].object '", name, "' names no live object (send it in live first)"));
    out[i].set_object(it->second.object);
  }
  return out;
}

// Computes a live object into `session`; returns the new object's name.
using LiveCompute = std::function<absl::StatusOr<std::string>(
    const v1::LiveObject& object, const std::string& session, const OperationControl* control)>;

// What the reactor and the worker share. The mutex is recursive because gRPC may run a
// reaction inline on the thread that started the operation (which holds the lock).
struct StreamState {
  explicit StreamState() : box(MergeInteract) {}
  LatestWins<v1::InteractRequest> box;
  std::recursive_mutex mu;
  std::condition_variable_any cv;
  bool finished = false;  // Finish was called: start nothing more
  bool write_pending = false;
  bool write_ok = true;
  bool cancelled = false;
};

class InteractStream final : public grpc::ServerBidiReactor<v1::InteractRequest, v1::Frame> {
 public:
  // `open` counts the server's open streams; `refusal`, when not OK, ends the stream at once.
  InteractStream(SessionStore& sessions, render::RenderThread* renderer,
                 const std::string& renderer_error, LiveCompute compute,
                 std::shared_ptr<std::atomic<size_t>> open, const grpc::Status& refusal)
      : state_(std::make_shared<StreamState>()), compute_(std::move(compute)), open_(std::move(open)) {
    if (!refusal.ok()) {
      state_->finished = true;
      Finish(refusal);
      return;
    }
    if (!renderer) {
      state_->finished = true;
      Finish(grpc::Status(grpc::StatusCode::UNAVAILABLE,
                          absl::StrCat("this server has no EGL renderer: ", renderer_error)));
      return;
    }
    StartRead(&incoming_);
    std::thread([state = state_, this, &sessions, renderer] {
      Worker(state, sessions, *renderer);
    }).detach();
  }

  void OnReadDone(bool ok) override {
    std::lock_guard<std::recursive_mutex> lock(state_->mu);
    if (!ok) {  // half-close (WritesDone) or a broken stream: answer what is queued, then end
      state_->box.Close();
      return;
    }
    state_->box.Put(std::move(incoming_));
    incoming_.Clear();
    if (!state_->finished) StartRead(&incoming_);
  }

  void OnWriteDone(bool ok) override {
    std::lock_guard<std::recursive_mutex> lock(state_->mu);
    state_->write_pending = false;
    state_->write_ok = ok;
    state_->cv.notify_all();
  }

  void OnCancel() override {
    std::lock_guard<std::recursive_mutex> lock(state_->mu);
    state_->cancelled = true;
    state_->box.Close(/*discard=*/true);
    state_->cv.notify_all();
  }

  void OnDone() override {
    open_->fetch_sub(1);
    delete this;
  }

 private:
  // Writes one frame and waits until gRPC took it; false when the client is gone.
  bool WriteAndWait(StreamState& s, const v1::Frame& frame) {
    std::unique_lock<std::recursive_mutex> lock(s.mu);
    if (s.finished || s.cancelled) return false;
    s.write_pending = true;
    StartWrite(&frame);
    s.cv.wait(lock, [&] { return !s.write_pending; });
    return s.write_ok && !s.cancelled;
  }

  void Worker(std::shared_ptr<StreamState> state, SessionStore& sessions,
              render::RenderThread& renderer) {
    render::PreparedScene* prepared = nullptr;  // owned; created and deleted on the render thread
    LiveMap live;
    absl::Status status;
    try {
      status = Loop(*state, sessions, renderer, prepared, live);
    } catch (const std::bad_alloc&) {
      status = absl::ResourceExhaustedError("Interact: out of memory");
    } catch (const std::exception& e) {
      status = absl::InternalError(absl::StrCat("Interact: ", e.what()));
    }
    // The stream owns its live objects: they go with it (the session may be gone already).
    for (const auto& [id, entry] : live) sessions.DeleteObject(entry.object).IgnoreError();
    if (prepared) renderer.Post([prepared](render::Renderer&) { delete prepared; }).wait();
    std::lock_guard<std::recursive_mutex> lock(state->mu);
    state->finished = true;
    state->box.Close(/*discard=*/true);
    grpc::Status end = state->cancelled ? grpc::Status(grpc::StatusCode::CANCELLED,
                                                       "the client cancelled the stream")
                                        : ToGrpcStatus(status);
    Finish(end);  // may delete `this` (OnDone) before returning; nothing below touches it
  }

  // Serves requests until the client half-closes (OK), cancels, or a request is bad.
  absl::Status Loop(StreamState& s, SessionStore& sessions, render::RenderThread& renderer,
                    render::PreparedScene*& prepared, LiveMap& live) {
    std::string scene_key;  // the serialized items + session of the uploaded scene
    std::pair<render::Vec3f, render::Vec3f> bounds;
    uint32_t width = 0, height = 0;
    RenderItems items;    // the current scene, as the client named it ("live/ID" included)
    std::string session;  // the session of the current scene and the live objects
    // Live computations stop when the stream is cancelled.
    const OperationControl control([&s] {
      std::lock_guard<std::recursive_mutex> lock(s.mu);
      return s.cancelled;
    }, nullptr);
    v1::Frame frame;
    while (std::optional<LatestWins<v1::InteractRequest>::Taken> taken = s.box.Take()) {
      const v1::InteractRequest& request = taken->value;
      const uint64_t id = request.request_id();
      if (request.width() != 0) width = request.width();
      if (request.height() != 0) height = request.height();
      ASSIGN_OR_RETURN(const auto size, ImageSize(width, height));
      const auto [w, h] = size;
      if (request.png_level() > 9)
        return absl::InvalidArgumentError(absl::StrCat(
            "request ", id, ": png_level must be in [0, 9], got ", request.png_level()));
      if (!request.session().empty()) session = request.session();
      if (request.items_size() > 0) items = request.items();
      if (!prepared && items.empty())
        return absl::InvalidArgumentError(
            absl::StrCat("request ", id, ": the first request must carry the items to draw"));

      const auto compute_start = Clock::now();
      // Parameter changes: recompute the live objects whose recipe changed, nothing else.
      std::vector<std::string> recomputed;
      for (int i = 0; i < request.live_size(); ++i) {
        const v1::LiveObject& object = request.live(i);
        const std::string where = absl::StrCat("request ", id, ": live[", i, "]");
        if (absl::Status c = CheckLiveId(object.id()); !c.ok())
          return absl::InvalidArgumentError(absl::StrCat(where, ".", c.message()));
        if (session.empty())
          return absl::InvalidArgumentError(
              absl::StrCat(where, ": live objects need the stream's session"));
        std::string recipe = object.SerializeAsString();
        LiveState& state = live[object.id()];
        if (state.recipe == recipe) continue;
        absl::StatusOr<std::string> name = compute_(object, session, &control);
        if (!name.ok())
          return absl::Status(name.status().code(), absl::StrCat(where, " (", object.id(),
                                                                 "): ", name.status().message()));
        if (!state.object.empty()) sessions.DeleteObject(state.object).IgnoreError();
        state = {std::move(recipe), *name};
        recomputed.push_back(object.id());
      }
      bool rebuilt = !recomputed.empty();
      {
        absl::StatusOr<RenderItems> resolved_or = ResolveLive(items, live);
        if (!resolved_or.ok())
          return absl::Status(resolved_or.status().code(),
                              absl::StrCat("request ", id, ": ", resolved_or.status().message()));
        const RenderItems& resolved = *resolved_or;
        std::string key = session;
        for (const v1::RenderItem& item : resolved) key += item.SerializeAsString();
        if (key != scene_key) {
          auto scene = BuildScene(sessions, session, resolved);
          if (!scene.ok())
            return absl::Status(scene.status().code(),
                                absl::StrCat("request ", id, ": ", scene.status().message()));
          bounds = render::SceneBounds(*scene);
          // Upload the new scene and free the old one in the same job, on the GL thread.
          absl::StatusOr<render::PreparedScene*> uploaded =
              renderer
                  .Post([&](render::Renderer& r) -> absl::StatusOr<render::PreparedScene*> {
                    ASSIGN_OR_RETURN(auto p, r.Prepare(*scene));
                    delete prepared;
                    return p.release();
                  })
                  .get();
          if (!uploaded.ok()) return uploaded.status();
          prepared = *uploaded;
          scene_key = std::move(key);
          rebuilt = true;
        }
      }
      // Recomputation + scene build + upload; 0 when only the camera moved.
      const double compute_seconds = rebuilt ? SecondsSince(compute_start) : 0.0;
      auto camera = BuildCamera(request.camera(), bounds, w, h);
      if (!camera.ok())
        return absl::Status(camera.status().code(),
                            absl::StrCat("request ", id, ": ", camera.status().message()));
      render::RenderSettings settings;
      settings.width = w;
      settings.height = h;
      settings.silhouettes = request.silhouettes();

      const auto render_start = Clock::now();
      const render::PreparedScene& scene = *prepared;
      absl::StatusOr<render::Frame> image =
          renderer.Post([&](render::Renderer& r) { return r.Render(scene, *camera, settings); })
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
      if (!WriteAndWait(s, frame)) return absl::CancelledError("the client went away");
    }
    return absl::OkStatus();
  }

  std::shared_ptr<StreamState> state_;
  LiveCompute compute_;
  std::shared_ptr<std::atomic<size_t>> open_;
  v1::InteractRequest incoming_;
};

// A seed rake replaces the request's seeds: `count` points evenly spaced from start to end.
template <typename Request>
absl::Status ApplyRake(const v1::SeedRake& rake, Request& request) {
  constexpr uint32_t kMaxRakeSeeds = 100'000;
  if (rake.count() == 0) return absl::OkStatus();
  if (rake.count() > kMaxRakeSeeds)
    return absl::InvalidArgumentError(absl::StrCat("rake.count must be <= ", kMaxRakeSeeds,
                                                   ", got ", rake.count()));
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

// The unary handlers take a Call (stage marks + the control they pass to the algorithms); a
// live object's Call polls the stream's control, which is cancelled when the stream ends.
OperationControl::CancelCheck LiveCancelCheck(const OperationControl* stream_control) {
  return [stream_control] { return IsCancelled(stream_control); };
}

}  // namespace

grpc::ServerBidiReactor<v1::InteractRequest, v1::Frame>* ClearFlowServiceImpl::Interact(
    grpc::CallbackServerContext*) {
  // Live objects are computed by the same handlers as the unary calls (same validation and
  // messages), stored in the stream's session without sending geometry back.
  LiveCompute compute_here = [this](const v1::LiveObject& object, const std::string& session,
                                    const OperationControl* control) -> absl::StatusOr<std::string> {
    switch (object.recipe_case()) {
      case v1::LiveObject::kStreamlines: {
        v1::ComputeStreamlinesRequest request = object.streamlines();
        RETURN_IF_ERROR(ApplyRake(object.rake(), request));
        request.set_session(session);
        request.set_omit_geometry(true);
        v1::ComputeStreamlinesResponse response;
        Operation operation("live", "InteractLiveStreamlines", LiveCancelCheck(control));
        Call call(operation);  // so that ending the stream stops the tracing too
        RETURN_IF_ERROR(HandleStreamlines(request, response, &call));
        return response.object();
      }
      case v1::LiveObject::kStreamSurface: {
        v1::ComputeStreamSurfaceRequest request = object.stream_surface();
        request.set_session(session);
        request.set_omit_geometry(true);
        v1::ComputeStreamSurfaceResponse response;
        Operation operation("live", "InteractLiveStreamSurface", LiveCancelCheck(control));
        Call call(operation);
        RETURN_IF_ERROR(HandleStreamSurface(request, response, &call));
        return response.object();
      }
      case v1::LiveObject::kPathlines: {
        v1::ComputePathlinesRequest request = object.pathlines();
        RETURN_IF_ERROR(ApplyRake(object.rake(), request));
        request.set_session(session);
        request.set_omit_geometry(true);
        v1::ComputeStreamlinesResponse response;
        RETURN_IF_ERROR(HandlePathlines(request, response, control));
        return response.object();
      }
      case v1::LiveObject::kPathSurface: {
        v1::ComputePathSurfaceRequest request = object.path_surface();
        request.set_session(session);
        request.set_omit_geometry(true);
        v1::ComputeStreamSurfaceResponse response;
        RETURN_IF_ERROR(HandlePathSurface(request, response, control));
        return response.object();
      }
      case v1::LiveObject::RECIPE_NOT_SET: break;
    }
    return absl::InvalidArgumentError(
        "recipe is required: streamlines, stream_surface, pathlines or path_surface");
  };
  // ... on the worker pool, on the session's strand: a live recomputation waits for the unary
  // calls of its session that came before it (and they for it), and counts against --workers and
  // --max-queued like any compute call (a full queue ends the stream with RESOURCE_EXHAUSTED).
  LiveCompute compute = [this, compute_here = std::move(compute_here)](
                            const v1::LiveObject& object, const std::string& session,
                            const OperationControl* control) -> absl::StatusOr<std::string> {
    absl::StatusOr<std::string> result = absl::UnknownError("live computation did not run");
    // (An exception in the job is rethrown here; the stream's worker turns it into a status.)
    RETURN_IF_ERROR(pool_.Run(session, [&] { result = compute_here(object, session, control); }));
    return result;
  };
  grpc::Status refusal = grpc::Status::OK;
  if (open_streams_->fetch_add(1) >= max_streams_)
    refusal = grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                           absl::StrCat("the server has the maximum of ", max_streams_,
                                        " interactive streams open (--max-streams); close one"));
  return new InteractStream(sessions_, renderer_, renderer_error_, std::move(compute),
                            open_streams_, refusal);
}

}  // namespace clearflow::server
