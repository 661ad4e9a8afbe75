#include "common/seeding/surface_intersections.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "Eigen/Geometry"
#include "absl/strings/str_cat.h"
#include "common/status/field_violation.h"
#include "common/visibility/ray_scene.h"

namespace clearflow::seeding {
namespace {

using Triangle = std::array<Eigen::Vector3d, 3>;

// Where segment p -> q meets the closed triangle t, given the signed distances dp, dq of its ends
// to t's plane (unit normal n): the segment crosses or touches the plane (dp and dq not of one
// strict sign, not both 0: a segment in the plane is the coplanar case), and the point where it
// does lies inside t or on its boundary.
bool SegmentMeetsTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& q, double dp, double dq,
                          const Triangle& t, const Eigen::Vector3d& n) {
  if ((dp > 0 && dq > 0) || (dp < 0 && dq < 0) || (dp == 0 && dq == 0)) return false;
  const Eigen::Vector3d x = p + (dp / (dp - dq)) * (q - p);
  // x is inside when it is on the inner side of all three edges; the slack (relative to the
  // edge lengths) keeps a point on an edge, rounded a hair outside, a contact.
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d& a = t[size_t(k)];
    const Eigen::Vector3d& b = t[size_t((k + 1) % 3)];
    const Eigen::Vector3d e = b - a;
    if (e.cross(x - a).dot(n) < -1e-12 * e.squaredNorm()) return false;
  }
  return true;
}

// Signed distances of a's vertices to b's plane; false for a degenerate b (no plane).
bool PlaneDistances(const Triangle& a, const Triangle& b, std::array<double, 3>* d,
                    Eigen::Vector3d* n) {
  const Eigen::Vector3d m = (b[1] - b[0]).cross(b[2] - b[0]);
  const double length = m.norm();
  if (!(length > 0)) return false;
  *n = m / length;
  for (int k = 0; k < 3; ++k) (*d)[size_t(k)] = n->dot(a[size_t(k)] - b[0]);
  return true;
}

bool Coplanar(const std::array<double, 3>& d, double tolerance) {
  return std::abs(d[0]) <= tolerance && std::abs(d[1]) <= tolerance && std::abs(d[2]) <= tolerance;
}

// Triangles with a vertex position in common (within the weld tolerance): mesh neighbours.
bool ShareVertex(const Triangle& a, const Triangle& b, double tolerance_sq) {
  for (const Eigen::Vector3d& p : a)
    for (const Eigen::Vector3d& q : b)
      if ((p - q).squaredNorm() <= tolerance_sq) return true;
  return false;
}

Triangle TriangleOf(const mesh::PolyData& g, size_t t) {
  Triangle out;
  for (int k = 0; k < 3; ++k)
    out[size_t(k)] = g.points[size_t(g.triangles[t][size_t(k)])].cast<double>();
  return out;
}

absl::Status Validate(std::span<const mesh::PolyData> surfaces, const IntersectionOptions& o) {
  if (int64_t(surfaces.size()) > kMaxIntersectionSurfaces)
    return status::InvalidField(
        "surfaces", absl::StrCat("must hold at most ", kMaxIntersectionSurfaces, " surfaces, got ",
                                 surfaces.size()));
  if (!(std::isfinite(o.weld_tolerance) && o.weld_tolerance >= 0))
    return status::InvalidField("weld_tolerance",
                                absl::StrCat("must be finite and >= 0, got ", o.weld_tolerance));
  for (size_t i = 0; i < surfaces.size(); ++i) {
    const mesh::PolyData& g = surfaces[i];
    for (size_t t = 0; t < g.triangles.size(); ++t)
      for (int64_t v : g.triangles[t]) {
        if (v < 0 || v >= g.NumPoints())
          return status::InvalidField(
              absl::StrCat("surfaces[", i, "].triangles[", t, "]"),
              absl::StrCat("uses point ", v, ", outside [0, ", g.NumPoints(), ")"));
        if (!g.points[size_t(v)].allFinite())
          return status::InvalidField(absl::StrCat("surfaces[", i, "].triangles[", t, "]"),
                                      absl::StrCat("uses point ", v, ", which is not finite"));
      }
  }
  return absl::OkStatus();
}

}  // namespace

bool TrianglesIntersect(const Triangle& a, const Triangle& b, double plane_tolerance) {
  std::array<double, 3> da, db;
  Eigen::Vector3d na, nb;
  if (!PlaneDistances(a, b, &da, &nb) || !PlaneDistances(b, a, &db, &na)) return false;
  if (Coplanar(da, plane_tolerance) || Coplanar(db, plane_tolerance)) return false;
  // Two non-coplanar triangles meet iff an edge of one meets the other: each end of the segment
  // where they overlap is where an edge of one of them leaves the other.
  for (int k = 0; k < 3; ++k) {
    const size_t i = size_t(k), j = size_t((k + 1) % 3);
    if (SegmentMeetsTriangle(a[i], a[j], da[i], da[j], b, nb)) return true;
    if (SegmentMeetsTriangle(b[i], b[j], db[i], db[j], a, na)) return true;
  }
  return false;
}

absl::StatusOr<IntersectionCounts> CountIntersections(std::span<const mesh::PolyData> surfaces,
                                                      const IntersectionOptions& options) {
  if (absl::Status s = Validate(surfaces, options); !s.ok()) return s;
  const size_t n = surfaces.size();
  IntersectionCounts out;
  out.per_surface_self.assign(n, 0);
  out.pairwise.assign(n * n, 0);

  // The scene holds the surfaces with triangles; a global triangle id is offset[s] + t.
  std::vector<visibility::SceneItem> items;
  std::vector<int> surface_of_item;
  std::vector<int64_t> offset(n + 1, 0);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(HUGE_VAL), hi = -lo;
  for (size_t s = 0; s < n; ++s) {
    const mesh::PolyData& g = surfaces[s];
    offset[s + 1] = offset[s] + int64_t(g.triangles.size());
    if (g.triangles.empty()) continue;
    items.push_back({absl::StrCat("surfaces[", s, "]"), &g});
    surface_of_item.push_back(int(s));
    for (const auto& t : g.triangles)
      for (int64_t v : t) {
        lo = lo.cwiseMin(g.points[size_t(v)].cast<double>());
        hi = hi.cwiseMax(g.points[size_t(v)].cast<double>());
      }
  }
  if (items.empty()) return out;
  visibility::SceneOptions scene_options;
  scene_options.curves = visibility::CurveMode::kSkip;
  absl::StatusOr<visibility::RayScene> scene = visibility::RayScene::Build(items, scene_options);
  if (!scene.ok()) return scene.status();

  const double diagonal = (hi - lo).norm();
  const double weld = options.weld_tolerance > 0 ? options.weld_tolerance : 1e-6 * diagonal;
  const double weld_sq = weld * weld;
  // Surface of a global triangle id, for the candidates' lookups.
  auto surface_of = [&](int64_t id) {
    return int(std::upper_bound(offset.begin(), offset.end(), id) - offset.begin()) - 1;
  };
  const int64_t total = offset[n];
  std::vector<std::pair<int64_t, int64_t>> pairs;
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
#pragma omp parallel num_threads(threads)
  {
    std::vector<std::pair<int64_t, int64_t>> local;
    std::vector<visibility::Hit> hits;
#pragma omp for schedule(dynamic, 1024)
    for (int64_t id = 0; id < total; ++id) {
      const int s = surface_of(id);
      const mesh::PolyData& g = surfaces[size_t(s)];
      const size_t t = size_t(id - offset[size_t(s)]);
      const Triangle a = TriangleOf(g, t);
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3f p = g.points[size_t(g.triangles[t][size_t(k)])];
        const Eigen::Vector3f q = g.points[size_t(g.triangles[t][size_t((k + 1) % 3)])];
        const float length = (q - p).norm();
        if (!(length > 0)) continue;
        const view::Ray ray{p, (q - p) / length, 0, length};
        scene->EveryHit(ray, hits);
        for (const visibility::Hit& h : hits) {
          const int other = surface_of_item[size_t(h.item)];
          const int64_t other_id = offset[size_t(other)] + h.primitive;
          if (h.primitive < 0 || other_id == id) continue;
          const Triangle b = TriangleOf(surfaces[size_t(other)], size_t(h.primitive));
          if (ShareVertex(a, b, weld_sq) || !TrianglesIntersect(a, b, weld)) continue;
          local.emplace_back(std::min(id, other_id), std::max(id, other_id));
        }
      }
    }
#pragma omp critical
    pairs.insert(pairs.end(), local.begin(), local.end());
  }
  // Each pair is found from up to six edges, on any thread: one sorted, unique list.
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  for (const auto& [first, second] : pairs) {
    const int i = surface_of(first), j = surface_of(second);
    ++out.pairwise[size_t(i) * n + size_t(j)];
    if (i != j) {
      ++out.pairwise[size_t(j) * n + size_t(i)];
      ++out.mutual;
    } else {
      ++out.per_surface_self[size_t(i)];
      ++out.self;
    }
  }
  return out;
}

}  // namespace clearflow::seeding
