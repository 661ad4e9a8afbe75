// RayScene: the surfaces of a set of items (mesh::PolyData) for ray queries, behind a small
// interface of ours over Intel Embree 3 (a SIMD CPU ray tracer: its BVH and traversal are far
// faster than a hand-written one). Pure geometry, no GL: the figures of common/visibility are the
// same whichever rasterizer (llvmpipe, a GPU) draws the picture.
//
// An item's surface is its triangles, and its polylines as the tubes the renderer draws
// (math::AppendTube: same radius, sides and frames) or nothing, as the caller chooses. Each item
// is one Embree geometry, so a hit names its item.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "common/mesh/poly_data.h"
#include "common/view/pixel_rays.h"

namespace clearflow::visibility {

// Curves (polylines) of an item: as tubes, or left out of the scene.
enum class CurveMode { kTubes, kSkip };

struct SceneOptions {
  CurveMode curves = CurveMode::kTubes;
  // Tube diameter in world units; 0 = the renderer's automatic width
  // (view::AutomaticTubeWidth of view::SceneDiagonal over all items).
  float tube_width = 0;
  int tube_sides = 8;  // as render::Polylines::tube_sides
};

struct SceneItem {
  std::string name;  // for error messages
  const mesh::PolyData* geometry = nullptr;
};

// One surface crossing along a ray.
struct Hit {
  float t = 0;                                      // distance along the ray
  int item = -1;                                    // index into the items given to Build
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();  // unit geometric normal of the triangle
  // The triangle hit: its index in the item's mesh::PolyData::triangles, or -1 for a triangle of
  // a tube built for the item's curves (tube triangles have no index of the caller's).
  int64_t primitive = -1;
};

// Scenes up to this many triangles (tubes included): the renderer's per-object limit.
inline constexpr size_t kMaxSceneTriangles = size_t{1} << 26;

class RayScene {
 public:
  // Validates and builds the BVH. InvalidArgument naming items[i] (and its name) for a
  // non-finite point used by a triangle or curve, a triangle index out of range, an item with no
  // points, one with points only (a point has no area to see or to hide), one whose curves are
  // all skipped and that has no triangles, a tube width that is not finite and > 0, or more than
  // kMaxSceneTriangles triangles; InvalidArgument when `items` is empty.
  static absl::StatusOr<RayScene> Build(std::span<const SceneItem> items, const SceneOptions& options = {});

  RayScene(RayScene&&) noexcept;
  RayScene& operator=(RayScene&&) noexcept;
  ~RayScene();

  int num_items() const { return int(item_area_.size()); }
  size_t num_triangles() const { return triangles_; }
  // Surface area of item i (its triangles and its tubes' sides), world units^2.
  double item_area(int i) const { return item_area_[size_t(i)]; }
  // The diameter of the tubes built for curves; 0 when there are none (skipped, or no curves).
  float tube_width() const { return tube_width_; }

  // The box a camera is fitted to, as render::SceneBounds has it for the same items drawn with
  // tubes: every point of an item with triangles, curve points padded by the tube radius.
  Eigen::Vector3f fit_lo() const { return fit_lo_; }
  Eigen::Vector3f fit_hi() const { return fit_hi_; }
  // The box of every vertex in the scene (tube vertices included), as the renderer's prepared
  // scene has it: what the clip planes are fitted to (view::FitDepthRange).
  Eigen::Vector3f vertex_lo() const { return vertex_lo_; }
  Eigen::Vector3f vertex_hi() const { return vertex_hi_; }

  // Every surface crossing of `ray` within [t_near, t_far], nearest first, into `hits` (cleared
  // first). Hits of one item closer than merge_distance() along the ray are one crossing: a ray
  // through an edge or a vertex shared by several triangles hits each of them. Thread-safe.
  void AllHits(const view::Ray& ray, std::vector<Hit>& hits) const;
  // Every triangle `ray` crosses within [t_near, t_far], each once, nearest first, with no merging:
  // a ray through an edge shared by two triangles of one item names both (what a triangle-pair
  // query needs, where AllHits' one-crossing-per-layer answer would drop a pair). A ray exactly
  // through a shared edge or vertex names at least one triangle there (Embree's watertight test),
  // not necessarily all of them. Thread-safe.
  void EveryHit(const view::Ray& ray, std::vector<Hit>& hits) const;
  // The nearest crossing of `ray` within [t_near, t_far], or none. Thread-safe.
  std::optional<Hit> FirstHit(const view::Ray& ray) const;
  // 1e-5 of the scene's diagonal: well above float rounding of t, well below any layer spacing
  // worth telling apart.
  float merge_distance() const { return merge_distance_; }

 private:
  struct Embree;
  RayScene();

  std::unique_ptr<Embree> embree_;
  std::vector<double> item_area_;
  std::vector<int64_t> item_triangles_;  // the item's own triangles (tubes' come after them)
  size_t triangles_ = 0;
  float tube_width_ = 0;
  float merge_distance_ = 0;
  Eigen::Vector3f fit_lo_, fit_hi_, vertex_lo_, vertex_hi_;
};

}  // namespace clearflow::visibility
