#include "common/visibility/ray_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>

#include <embree3/rtcore.h>

#include "Eigen/Geometry"

#include "absl/strings/str_cat.h"
#include "common/math/tube_mesh.h"
#include "common/status/status_macros.h"
#include "common/view/line_widths.h"

namespace clearflow::visibility {
namespace {

// One Embree device for the process: devices are thread-safe, and each one starts its own task
// scheduler threads, so a device per scene would spawn threads per request.
RTCDevice SharedDevice() {
  static RTCDevice device = [] {
    RTCDevice d = rtcNewDevice("verbose=0");
    return d;
  }();
  return device;
}

std::string DeviceError(RTCDevice device, const char* what) {
  const RTCError e = rtcGetDeviceError(device);
  return e == RTC_ERROR_NONE ? std::string() : absl::StrCat(what, ": Embree error ", int(e));
}

// The intersection context of AllHits: Embree hands the address of its first member back to the
// filter, which records every candidate hit and rejects it, so traversal goes on to the next one
// and one query visits every crossing of the segment (Embree's "collect all hits" pattern).
struct CollectContext {
  RTCIntersectContext context;
  std::vector<Hit>* hits;
};

// Embree's primID indexes the item's own triangles first, then its tubes' (Build's order).
void MapPrimitives(const std::vector<int64_t>& item_triangles, std::vector<Hit>& hits) {
  for (Hit& h : hits)
    if (h.primitive >= item_triangles[size_t(h.item)]) h.primitive = -1;
}

void CollectAndReject(const RTCFilterFunctionNArguments* args) {
  auto* collect = reinterpret_cast<CollectContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    Hit hit;
    hit.t = RTCRayN_tfar(args->ray, args->N, i);  // a candidate's distance is in the ray's tfar
    hit.item = int(RTCHitN_geomID(args->hit, args->N, i));
    hit.primitive = int64_t(RTCHitN_primID(args->hit, args->N, i));  // raw: mapped by the caller
    const Eigen::Vector3f n(RTCHitN_Ng_x(args->hit, args->N, i), RTCHitN_Ng_y(args->hit, args->N, i),
                            RTCHitN_Ng_z(args->hit, args->N, i));
    const float length = n.norm();
    hit.normal = length > 0 ? Eigen::Vector3f(n / length) : Eigen::Vector3f::Zero();
    collect->hits->push_back(hit);
    args->valid[i] = 0;
  }
}

struct Box {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f hi = Eigen::Vector3f::Constant(std::numeric_limits<float>::lowest());
  void Add(const Eigen::Vector3f& p, float pad = 0) {
    lo = lo.cwiseMin(p - Eigen::Vector3f::Constant(pad));
    hi = hi.cwiseMax(p + Eigen::Vector3f::Constant(pad));
  }
  bool Empty() const { return lo.x() > hi.x(); }
};

// The triangles of one item (its own and its tubes'), validated.
struct ItemMesh {
  std::vector<math::Vec3f> positions;
  std::vector<std::array<unsigned, 3>> triangles;
};

// Point p as used by element `element` of `kind` ("triangles", "lines"): in range and finite.
// The message is only formatted on failure: this runs for every corner of every triangle.
absl::Status CheckPoint(const mesh::PolyData& g, int64_t p, const std::string& label, const char* kind,
                        size_t element) {
  if (p < 0 || p >= g.NumPoints())
    return absl::InvalidArgumentError(absl::StrCat(label, ": ", kind, "[", element, "] uses point ", p,
                                                   ", outside [0, ", g.NumPoints(), ")"));
  if (!g.points[size_t(p)].allFinite())
    return absl::InvalidArgumentError(absl::StrCat(label, ".points[", p, "] is not finite (NaN or Inf), used by ",
                                                   kind, "[", element, "]"));
  return absl::OkStatus();
}

// Everything Build refuses about one item, before anything is built.
absl::Status ValidateItem(const SceneItem& item, size_t i, bool tubes) {
  const mesh::PolyData& g = *item.geometry;
  const std::string label = absl::StrCat("items[", i, "]");
  const std::string named = absl::StrCat(label, " '", item.name, "'");
  auto with_name = [&](const absl::Status& s) {
    return absl::InvalidArgumentError(absl::StrCat(s.message(), " (", item.name, ")"));
  };
  if (g.points.empty()) return absl::InvalidArgumentError(absl::StrCat(named, " is empty (no points)"));
  if (g.triangles.empty() && g.NumLines() == 0)
    return absl::InvalidArgumentError(absl::StrCat(
        named, " holds only points (", g.NumPoints(),
        ", no triangles or curves): a point has no area, so it can neither be seen nor hide anything"));
  if (g.triangles.empty() && !tubes)
    return absl::InvalidArgumentError(absl::StrCat(named, " has only curves, and curves are skipped (curves = SKIP)"));
  if (g.NumPoints() >= int64_t(std::numeric_limits<unsigned>::max()))
    return absl::InvalidArgumentError(absl::StrCat(named, " has ", g.NumPoints(), " points, above the limit of ",
                                                   std::numeric_limits<unsigned>::max() - 1));
  for (size_t t = 0; t < g.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      if (absl::Status s = CheckPoint(g, g.triangles[t][size_t(k)], label, "triangles", t); !s.ok())
        return with_name(s);
  bool any_curve = false;
  if (tubes)
    for (int64_t l = 0; l < g.NumLines(); ++l) {
      const int64_t b = g.line_offsets[size_t(l)], e = g.line_offsets[size_t(l) + 1];
      if (e - b < 2) continue;  // an empty curve (seed outside the domain): the renderer draws nothing
      any_curve = true;
      for (int64_t k = b; k < e; ++k)
        if (absl::Status s = CheckPoint(g, g.line_connectivity[size_t(k)], label, "lines", size_t(l)); !s.ok())
          return with_name(s);
    }
  if (g.triangles.empty() && !any_curve)
    return absl::InvalidArgumentError(
        absl::StrCat(named, " has no surface: no triangles, and every curve has fewer than 2 points"));
  return absl::OkStatus();
}

}  // namespace

struct RayScene::Embree {
  RTCScene scene = nullptr;
  ~Embree() {
    if (scene) rtcReleaseScene(scene);
  }
};

RayScene::RayScene() : embree_(std::make_unique<Embree>()) {}
RayScene::RayScene(RayScene&&) noexcept = default;
RayScene& RayScene::operator=(RayScene&&) noexcept = default;
RayScene::~RayScene() = default;

absl::StatusOr<RayScene> RayScene::Build(std::span<const SceneItem> items, const SceneOptions& options) {
  if (items.empty()) return absl::InvalidArgumentError("items must name at least one object");
  const bool tubes = options.curves == CurveMode::kTubes;
  for (size_t i = 0; i < items.size(); ++i) RETURN_IF_ERROR(ValidateItem(items[i], i, tubes));
  std::vector<const mesh::PolyData*> geometries;
  for (const SceneItem& item : items) geometries.push_back(item.geometry);
  const float tube_width =
      options.tube_width == 0 ? view::AutomaticTubeWidth(view::SceneDiagonal(geometries)) : options.tube_width;
  if (tubes && !(std::isfinite(tube_width) && tube_width > 0))
    return absl::InvalidArgumentError(absl::StrCat("line_width must be finite and > 0, got ", tube_width));
  const float radius = 0.5f * tube_width;

  RayScene out;
  Box fit, vertices;
  std::vector<ItemMesh> meshes(items.size());
  size_t total = 0;
  for (size_t i = 0; i < items.size(); ++i) {
    const mesh::PolyData& g = *items[i].geometry;
    ItemMesh& m = meshes[i];
    m.triangles.reserve(g.triangles.size());
    for (const auto& t : g.triangles) m.triangles.push_back({unsigned(t[0]), unsigned(t[1]), unsigned(t[2])});
    if (!g.triangles.empty()) {
      m.positions = g.points;
      for (const auto& p : g.points)
        if (p.allFinite()) fit.Add(p), vertices.Add(p);
    }
    if (tubes) {
      std::vector<math::Vec3f> normals;  // AppendTube's shading normals, unused here
      std::vector<float> scalars;
      for (int64_t l = 0; l < g.NumLines(); ++l) {
        const int64_t b = g.line_offsets[size_t(l)], e = g.line_offsets[size_t(l) + 1];
        if (e - b < 2) continue;
        std::vector<math::Vec3f> line;
        for (int64_t k = b; k < e; ++k) {
          line.push_back(g.points[size_t(g.line_connectivity[size_t(k)])]);
          fit.Add(line.back(), radius);
        }
        const size_t first = m.positions.size();
        math::AppendTube(line, {}, radius, options.tube_sides, m.positions, normals, scalars, m.triangles);
        out.tube_width_ = tube_width;
        for (size_t v = first; v < m.positions.size(); ++v) vertices.Add(m.positions[v]);
      }
    }
    total += m.triangles.size();
    if (total > kMaxSceneTriangles)
      return absl::InvalidArgumentError(absl::StrCat("items[0..", i, "] hold ", total,
                                                     " triangles (tubes included), above the limit of ",
                                                     kMaxSceneTriangles));
    double area = 0;
    for (const auto& t : m.triangles) {
      const Eigen::Vector3d a = m.positions[t[0]].cast<double>(), b = m.positions[t[1]].cast<double>(),
                            c = m.positions[t[2]].cast<double>();
      area += 0.5 * (b - a).cross(c - a).norm();
    }
    out.item_area_.push_back(area);
    out.item_triangles_.push_back(int64_t(g.triangles.size()));
  }
  out.triangles_ = total;
  out.fit_lo_ = fit.lo, out.fit_hi_ = fit.hi, out.vertex_lo_ = vertices.lo, out.vertex_hi_ = vertices.hi;
  out.merge_distance_ = 1e-5f * std::max((vertices.hi - vertices.lo).norm(), 1e-30f);

  RTCDevice device = SharedDevice();
  if (device == nullptr) return absl::InternalError("Embree: rtcNewDevice failed");
  // Robust traversal: the fast mode may let a ray slip between two triangles sharing an edge,
  // which would drop a layer from the count.
  out.embree_->scene = rtcNewScene(device);
  RTCScene scene = out.embree_->scene;
  rtcSetSceneFlags(scene, RTCSceneFlags(RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION));
  for (size_t i = 0; i < meshes.size(); ++i) {
    ItemMesh& m = meshes[i];
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), m.positions.size()));
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned), m.triangles.size()));
    if (v == nullptr || idx == nullptr) {
      rtcReleaseGeometry(geometry);
      return absl::ResourceExhaustedError(DeviceError(device, "Embree: vertex / index buffers"));
    }
    for (size_t p = 0; p < m.positions.size(); ++p)
      for (int k = 0; k < 3; ++k) v[3 * p + size_t(k)] = m.positions[p][k];
    for (size_t t = 0; t < m.triangles.size(); ++t)
      for (int k = 0; k < 3; ++k) idx[3 * t + size_t(k)] = m.triangles[t][size_t(k)];
    m = ItemMesh();  // Embree holds its own copy now
    rtcCommitGeometry(geometry);
    rtcAttachGeometryByID(scene, geometry, unsigned(i));
    rtcReleaseGeometry(geometry);
  }
  rtcCommitScene(scene);
  if (std::string e = DeviceError(device, "Embree: building the scene"); !e.empty())
    return absl::ResourceExhaustedError(e);
  return out;
}

namespace {

RTCRayHit EmbreeRay(const view::Ray& ray) {
  RTCRayHit rh;
  rh.ray.org_x = ray.origin.x(), rh.ray.org_y = ray.origin.y(), rh.ray.org_z = ray.origin.z();
  rh.ray.dir_x = ray.direction.x(), rh.ray.dir_y = ray.direction.y(), rh.ray.dir_z = ray.direction.z();
  rh.ray.tnear = std::max(ray.t_near, 0.0f);
  rh.ray.tfar = ray.t_far;
  rh.ray.time = 0;
  rh.ray.mask = std::numeric_limits<unsigned>::max();
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

// Every crossing Embree offers along the ray (each rejected so that traversal goes on), unsorted,
// with raw primitive ids: what AllHits and EveryHit each reduce in their own way.
void CollectOffers(RTCScene scene, const view::Ray& ray, std::vector<Hit>& hits) {
  hits.clear();
  CollectContext collect;
  rtcInitIntersectContext(&collect.context);
  collect.context.filter = CollectAndReject;
  collect.hits = &hits;
  RTCRayHit rh = EmbreeRay(ray);
  rtcIntersect1(scene, &collect.context, &rh);
}

}  // namespace

void RayScene::AllHits(const view::Ray& ray, std::vector<Hit>& hits) const {
  CollectOffers(embree_->scene, ray, hits);
  MapPrimitives(item_triangles_, hits);
  if (hits.size() < 2) return;
  std::sort(hits.begin(), hits.end(), [](const Hit& a, const Hit& b) { return a.t < b.t; });
  // Merge the hits of one item that lie within merge_distance of an earlier kept one.
  size_t kept = 0;
  for (size_t h = 0; h < hits.size(); ++h) {
    bool duplicate = false;
    for (size_t k = kept; k-- > 0 && hits[h].t - hits[k].t <= merge_distance_;)
      if (hits[k].item == hits[h].item) {
        duplicate = true;
        break;
      }
    if (!duplicate) hits[kept++] = hits[h];
  }
  hits.resize(kept);
}

void RayScene::EveryHit(const view::Ray& ray, std::vector<Hit>& hits) const {
  CollectOffers(embree_->scene, ray, hits);
  // Embree may offer one triangle more than once (a primitive referenced from two BVH leaves):
  // keep its nearest offer. Raw primIDs still tell tube triangles apart here.
  std::sort(hits.begin(), hits.end(), [](const Hit& a, const Hit& b) {
    return a.item != b.item ? a.item < b.item : a.primitive != b.primitive ? a.primitive < b.primitive : a.t < b.t;
  });
  hits.erase(std::unique(hits.begin(), hits.end(),
                         [](const Hit& a, const Hit& b) { return a.item == b.item && a.primitive == b.primitive; }),
             hits.end());
  std::sort(hits.begin(), hits.end(), [](const Hit& a, const Hit& b) { return a.t < b.t; });
  MapPrimitives(item_triangles_, hits);
}

std::optional<Hit> RayScene::FirstHit(const view::Ray& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);  // no filter: Embree keeps the nearest hit
  RTCRayHit rh = EmbreeRay(ray);
  rtcIntersect1(embree_->scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  Hit hit;
  hit.t = rh.ray.tfar;
  hit.item = int(rh.hit.geomID);
  hit.primitive = int64_t(rh.hit.primID) < item_triangles_[rh.hit.geomID] ? int64_t(rh.hit.primID) : -1;
  const Eigen::Vector3f n(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
  const float length = n.norm();
  hit.normal = length > 0 ? Eigen::Vector3f(n / length) : Eigen::Vector3f::Zero();
  return hit;
}

}  // namespace clearflow::visibility
