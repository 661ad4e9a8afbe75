#include "common/splitting/complexity.h"

#include <omp.h>

#include <cmath>

#include "common/visibility/ray_scene.h"

namespace clearflow::splitting {

absl::StatusOr<std::vector<double>> ComputeComplexity(const SurfacePiece& piece, const Eigen::Vector3d& pivot,
                                                      int threads) {
  if (!pivot.allFinite())
    return absl::InvalidArgumentError("pivot must be finite");
  mesh::PolyData geometry;
  geometry.points.reserve(piece.points.size());
  for (const Eigen::Vector3d& p : piece.points)
    geometry.points.push_back(p.cast<float>());
  geometry.triangles = piece.triangles;
  const visibility::SceneItem item{"surface", &geometry};
  visibility::SceneOptions options;
  options.curves = visibility::CurveMode::kSkip;
  absl::StatusOr<visibility::RayScene> scene = visibility::RayScene::Build({&item, 1}, options);
  if (!scene.ok())
    return scene.status();
  Eigen::Vector3d lo, hi;
  PieceBounds(piece, &lo, &hi);
  // The ray leaves p through p's own triangles at t = 0 (to float rounding); anything nearer than
  // this is taken for them. 1e-4 of the diagonal: 10x the scene's hit-merge distance, well below
  // the spacing of any two layers worth telling apart.
  const float own = float(1e-4 * (hi - lo).norm());
  // Every segment aims a hair (1e-5 of the diagonal, in a fixed direction with no rational ratios)
  // off the pivot: a segment that passes exactly through a vertex or along an edge (a mesh
  // symmetric about the pivot makes every segment do so) can slip between the triangles there in
  // Embree's float test, and would count no crossing at all.
  const Eigen::Vector3d nudge = Eigen::Vector3d(0.5377, 0.8186, 0.2020).normalized();
  const Eigen::Vector3f target = (pivot + 1e-5 * (hi - lo).norm() * nudge).cast<float>();
  std::vector<double> out(piece.points.size(), 0.0);
  const int64_t n = int64_t(piece.points.size());
  const int nt = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel num_threads(nt)
  {
    std::vector<visibility::Hit> hits;
#pragma omp for schedule(dynamic, 256)
    for (int64_t i = 0; i < n; ++i) {
      const Eigen::Vector3f p = geometry.points[size_t(i)];
      const Eigen::Vector3f d = target - p;
      const float length = d.norm();
      if (!(length > own))
        continue;
      view::Ray ray;
      ray.origin = p;
      ray.direction = d / length;
      ray.t_near = own;
      ray.t_far = length;
      scene->AllHits(ray, hits);
      double sum = 0;
      for (const visibility::Hit& h : hits)
        sum += std::abs(double(ray.direction.dot(h.normal)));
      out[size_t(i)] = sum;
    }
  }
  return out;
}

}  // namespace clearflow::splitting
