// Renderer: draws a Scene with OpenGL 4.5 core into an offscreen FBO and returns RGBA8 pixels.
// Opaque geometry -> optional MSAA resolve -> silhouette edges -> weighted blended OIT layers ->
// read-back -> legends (CPU overlay). See README.md for the OIT choice and measurements.
//
// Threading: the GL context is current on the thread that called Create(); every method (and the
// destruction of a Renderer or PreparedScene) must run on that thread. RenderThread wraps this.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "server/render/camera.h"
#include "server/render/egl_context.h"
#include "server/render/image.h"
#include "server/render/scene.h"
#include "server/render/shading_rate.h"

namespace clearflow::render {

// Largest accepted image side; the GL limit (GL_MAX_RENDERBUFFER_SIZE / GL_MAX_TEXTURE_SIZE) may
// lower it. Larger images are refused rather than risking a multi-GB allocation.
inline constexpr int kMaxImageSide = 8192;
// Per-object element limits, checked before anything is allocated on the GPU.
inline constexpr size_t kMaxVertices = size_t{1} << 26;    // 67 M
inline constexpr size_t kMaxTriangles = size_t{1} << 26;
inline constexpr size_t kMaxGlyphInstances = size_t{1} << 24;  // 16.7 M

struct RenderSettings {
  int width = 1024;
  int height = 768;
  Rgba background_top = Rgba(0.98f, 0.98f, 0.99f, 1);     // vertical gradient
  Rgba background_bottom = Rgba(0.82f, 0.85f, 0.89f, 1);
  // 0 or 1 = off; clamped to GL_MAX_SAMPLES. Off by default: on llvmpipe 4x MSAA made a 1M-triangle
  // 1024x768 frame 3.4x slower (bench "msaa" case); on a GPU 4 is nearly free and recommended.
  int msaa_samples = 0;
  bool silhouettes = false;
  int silhouette_px = 1;
  float silhouette_threshold = 0.03f;  // relative linear-depth jump
  Rgba silhouette_color = Rgba(0.08f, 0.08f, 0.1f, 0.9f);
  float ambient = 0.22f, specular = 0.35f, shininess = 48.0f;
  // Per-pixel or per-vertex lighting of meshes and glyphs; kAuto lights per vertex only objects
  // whose triangles are below ~8 px on screen (shading_rate.h), where the images agree.
  Lighting lighting = Lighting::kAuto;
  bool read_depth = false;
  // Arrows as ray-cast impostors (glyph_geometry.h): kAuto for dense sets (>= 20,000 arrows) whose
  // mean arrow is <= kImpostorMaxPixels long on screen, always or never.
  enum class Impostors { kAuto, kAlways, kNever };
  Impostors glyph_impostors = Impostors::kAuto;
  // On a software rasterizer, impostors of dense sets of short arrows (the kAuto ones) take the
  // depth the rasterizer interpolates over the quad (the axis depth less the shaft radius: within an
  // arrow's length of the exact one, within a head radius at ~95% of the pixels), so that it can
  // reject hidden pixels before the ray cast (~1.5x faster frames there); true ray-casts their
  // exact depth too (exact intersections between arrows). GPUs always get the exact depth.
  bool exact_impostor_depth = false;
  // Skip the triangles of large meshes that cover no pixel centre (subpixel_cull.h): the same
  // image, cheaper on a software rasterizer. Off only to measure it; not with MSAA.
  bool subpixel_culling = true;
  // On a software rasterizer, draws go out in chunks of about this many triangles with a flush
  // after each, so that its rasterizer threads work on one chunk while the next is binned
  // (renderer.cc DrawElements); the same bytes. 0: one draw per object (to measure it).
  size_t software_flush_triangles = 16384;
  // Near / far planes come from the scene bounds; objects behind the eye are clipped.
};

struct Frame {
  Image image;
  std::vector<float> depth;  // if read_depth: window depth in [0, 1] (1 = background), top row first
  Eigen::Matrix4f view = Eigen::Matrix4f::Identity();
  Eigen::Matrix4f projection = Eigen::Matrix4f::Identity();
  size_t culled_triangles = 0;  // mesh triangles not drawn because they cover no pixel centre
};

// A scene uploaded to GPU buffers, re-rendered cheaply under new cameras / settings.
class PreparedScene {
 public:
  virtual ~PreparedScene() = default;
  Vec3f bounds_min() const { return lo_; }
  Vec3f bounds_max() const { return hi_; }
  size_t triangle_count() const { return triangles_; }

 protected:
  Vec3f lo_ = Vec3f::Zero(), hi_ = Vec3f::Zero();
  size_t triangles_ = 0;
};

class Renderer {
 public:
  // Creates the EGL context (current on the calling thread) and compiles all shaders.
  static absl::StatusOr<std::unique_ptr<Renderer>> Create();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  const RendererInfo& info() const;
  int max_image_side() const;

  // Validates (NaN / Inf, index ranges, array sizes, limits) and uploads. Errors name the object
  // ("mesh 2 'wall'") and the offending vertex / triangle / instance index.
  absl::StatusOr<std::unique_ptr<PreparedScene>> Prepare(const Scene& scene);
  absl::StatusOr<Frame> Render(const PreparedScene& scene, const Camera& camera, const RenderSettings& settings);
  // Prepare + Render; legends come from the scene.
  absl::StatusOr<Frame> Render(const Scene& scene, const Camera& camera, const RenderSettings& settings);

  // World point under pixel (x, y) (top-left origin) of the last frame, from its opaque depth;
  // nullopt for background, transparent-only pixels, or outside the image.
  std::optional<Eigen::Vector3f> Pick(int x, int y);

  struct Impl;

 private:
  explicit Renderer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Union of all vertex / instance positions (glyph extents included roughly); for FitToBounds.
std::pair<Vec3f, Vec3f> SceneBounds(const Scene& scene);

}  // namespace clearflow::render
