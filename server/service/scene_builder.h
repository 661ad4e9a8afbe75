// Turns the scene part of a request (session objects + per-item styles + camera) into a
// render::Scene and render::Camera. Shared by Render (one frame) and Interact (a stream), so
// both accept and refuse exactly the same requests with the same messages.
#pragma once

#include <string>
#include <utility>

#include "absl/status/statusor.h"
#include "clearflow/v1/clearflow_service.pb.h"
#include "server/render/camera.h"
#include "server/render/scene.h"
#include "server/service/request_checks.h"  // ImageSize, CheckRenderItem, CheckCamera
#include "server/session/session_store.h"

namespace clearflow::server {

using RenderItems = google::protobuf::RepeatedPtrField<v1::RenderItem>;

// The items' objects (all in `session` when it is non-empty) styled as the items say.
// InvalidArgument naming items[i] for a bad style (CheckRenderItem) or array, or when nothing
// is drawable; NotFound for unknown objects.
absl::StatusOr<render::Scene> BuildScene(SessionStore& sessions, const std::string& session,
                                         const RenderItems& items);

// The camera fitted to `bounds` at width / height, then turned, zoomed and pivoted as `camera`
// says. InvalidArgument for what CheckCamera refuses.
absl::StatusOr<render::Camera> BuildCamera(const v1::Camera& camera,
                                           const std::pair<render::Vec3f, render::Vec3f>& bounds,
                                           int width, int height);


}  // namespace clearflow::server
