// Render: session objects + styles + camera -> render::Scene, drawn on the render thread; the
// PNG is encoded here so the render thread is free for the next frame.
#include <chrono>

#include "absl/strings/str_cat.h"
#include "common/status/field_violation.h"
#include "common/status/status_macros.h"
#include "server/render/image.h"
#include "server/service/clearflow_service.h"
#include "server/service/guarded.h"
#include "server/service/request_checks.h"
#include "server/service/scene_builder.h"

namespace clearflow::server {
namespace {

using Clock = std::chrono::steady_clock;

struct RenderJobResult {
  absl::StatusOr<render::Frame> frame;
  std::vector<std::optional<Eigen::Vector3f>> picks;
};

}  // namespace

grpc::Status ClearFlowServiceImpl::Render(grpc::ServerContext* context,
                                          const v1::RenderRequest* request,
                                          v1::RenderResponse* response) {
  return Serve(context, {"Render", request->session(), ""}, response,
               [&](Call& call) { return HandleRender(*request, *response, &call); });
}

absl::Status ClearFlowServiceImpl::HandleRender(const v1::RenderRequest& request,
                                                v1::RenderResponse& response, Call* call) {
  ASSIGN_OR_RETURN(const auto size, CheckRenderRequest(request));
  const auto [width, height] = size;

  RETURN_IF_ERROR(Stage(call, "scene", 0, 0.2));
  ASSIGN_OR_RETURN(render::Scene scene, BuildScene(sessions_, request.session(), request.items()));
  ASSIGN_OR_RETURN(render::Camera camera, BuildCamera(request.camera(), render::SceneBounds(scene),
                                                      width, height));
  render::RenderSettings settings;
  settings.width = width;
  settings.height = height;
  settings.silhouettes = request.silhouettes();
  std::vector<std::pair<int, int>> picks;
  for (const v1::Pixel& p : request.pick()) picks.emplace_back(int(p.x()), int(p.y()));
  // Checked after the request: a bad request names its field whether or not this server draws.
  if (!renderer_)
    return absl::UnavailableError(absl::StrCat("this server has no EGL renderer: ",
                                               renderer_error_));

  RETURN_IF_ERROR(Stage(call, "render", 0.2, 0.8));
  const auto start = Clock::now();
  std::future<RenderJobResult> job =
      renderer_->Post([&scene, &camera, &settings, &picks](render::Renderer& r) {
        RenderJobResult result{r.Render(scene, camera, settings), {}};
        if (result.frame.ok())
          for (const auto& [x, y] : picks) result.picks.push_back(r.Pick(x, y));
        return result;
      });
  RenderJobResult result = job.get();
  const double render_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (!result.frame.ok()) return result.frame.status();
  RETURN_IF_ERROR(Stage(call, "encode", 0.8, 1));
  const auto encode_start = Clock::now();
  render::PngOptions png;
  png.compression_level = request.png_level() == 0 ? 1 : int(request.png_level());
  ASSIGN_OR_RETURN(std::vector<std::uint8_t> bytes, render::EncodePng(result.frame->image, png));
  response.set_png(std::string(bytes.begin(), bytes.end()));
  response.set_width(uint32_t(width));
  response.set_height(uint32_t(height));
  response.set_gl_renderer(renderer_->info().gl_renderer);
  response.set_render_seconds(render_seconds);
  response.set_encode_seconds(
      std::chrono::duration<double>(Clock::now() - encode_start).count());
  for (size_t i = 0; i < picks.size(); ++i) {
    v1::PickResult* p = response.add_picks();
    p->mutable_pixel()->set_x(uint32_t(picks[i].first));
    p->mutable_pixel()->set_y(uint32_t(picks[i].second));
    p->set_hit(result.picks[i].has_value());
    if (result.picks[i]) {
      p->mutable_point()->set_x(result.picks[i]->x());
      p->mutable_point()->set_y(result.picks[i]->y());
      p->mutable_point()->set_z(result.picks[i]->z());
    }
  }
  return absl::OkStatus();
}

}  // namespace clearflow::server
