#include "common/seeding/seed_surfaces.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "Eigen/Geometry"
#include "absl/strings/str_cat.h"
#include "common/seeding/curve_surface.h"
#include "common/seeding/dense_streamlines.h"
#include "common/seeding/edmunds.h"
#include "common/seeding/hausdorff.h"
#include "common/seeding/landmark_mds.h"
#include "common/seeding/mds.h"
#include "common/seeding/similarity_curves.h"
#include "common/seeding/similarity_tensor.h"
#include "common/status/field_violation.h"
#include "common/status/status_macros.h"

namespace clearflow::seeding {
namespace {

using Clock = std::chrono::steady_clock;
double SecondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// The inputs that fix the first four stages, resolved (automatic values filled in).
struct SimilarityKey {
  const field::UniformGrid* field_grid = nullptr;  // the field's (SeedingCache::data_key names the values)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double half_side = 0, half_length = 0, seed_time = 0, streamline_step = 0;
  int grid = 0, matrix_points = 0, dimensions = 0, landmark_stride = 0;
  bool operator==(const SimilarityKey&) const = default;
};

absl::Status CheckParams(const SeedSurfacesParams& p) {
  if (!p.point.allFinite())
    return status::InvalidField("point", absl::StrCat("must be finite, got (", p.point.x(), ", ", p.point.y(), ", ",
                                                      p.point.z(), ")"));
  if (p.count < 1 || p.count > kMaxSeedSurfaces)
    return status::InvalidField("count", absl::StrCat("must be in [1, ", kMaxSeedSurfaces, "], got ", p.count));
  if (!(std::isfinite(p.width) && p.width > 0))
    return status::InvalidField("width", absl::StrCat("must be finite and > 0, got ", p.width));
  if (!(std::isfinite(p.length) && p.length > 0))
    return status::InvalidField("length", absl::StrCat("must be finite and > 0, got ", p.length));
  if (p.grid != 0 && (p.grid < kMinLatticeSize || p.grid > kMaxLatticeSize))
    return status::InvalidField("grid", absl::StrCat("must be in [", kMinLatticeSize, ", ", kMaxLatticeSize,
                                                     "] (0 = automatic), got ", p.grid));
  if (!(std::isfinite(p.plane_scale) && p.plane_scale >= 0 && p.plane_scale <= 100))
    return status::InvalidField("plane_scale", absl::StrCat("must be in [0, 100] (0 = ", kDefaultPlaneScale,
                                                            "), got ", p.plane_scale));
  for (const auto& [value, name] : {std::pair{p.streamline_step, "streamline_step"},
                                    std::pair{p.tensor_step, "tensor_step"},
                                    std::pair{p.surface_step, "surface_step"}})
    if (!(std::isfinite(value) && value >= 0))
      return status::InvalidField(name, absl::StrCat("must be finite and >= 0 (0 = automatic), got ", value));
  if (p.dimensions != 0 && (p.dimensions < 1 || p.dimensions > kMaxMdsDimensions))
    return status::InvalidField("dimensions", absl::StrCat("must be in [1, ", kMaxMdsDimensions,
                                                           "] (0 = ", kDefaultMdsDimensions, "), got ", p.dimensions));
  if (p.landmark_stride < 0 || p.landmark_stride > kMaxLatticeSize)
    return status::InvalidField("landmark_stride", absl::StrCat("must be in [0, ", kMaxLatticeSize,
                                                                "] (0 = automatic, 1 = none), got ", p.landmark_stride));
  if (p.matrix_points != 0 && (p.matrix_points < 2 || p.matrix_points > 100000))
    return status::InvalidField("matrix_points",
                                absl::StrCat("must be in [2, 100000] (0 = 64), got ", p.matrix_points));
  return absl::OkStatus();
}

// The velocity's component along the plane's normal at every node (NaN where there is none).
void AddNormalVelocity(const integrate::VelocitySource& source, const SeedingPlane& plane, double t,
                       mesh::PolyData& mesh) {
  if (mesh.NumPoints() != plane.NumNodes()) return;
  std::vector<float> values(size_t(plane.NumNodes()), NAN);
  const std::vector<Eigen::Vector3d> nodes = plane.Nodes();
  for (size_t k = 0; k < nodes.size(); ++k) {
    math::Vec3 u;
    if (source.Sample(nodes[k], t, &u) == field::SampleOutcome::kInside) values[k] = float(u.dot(plane.normal));
  }
  mesh.PointArray("u_dot_n", 1).values = std::move(values);
}

// log10 of lambda_min (NaN where undefined): the eigenvalues span orders of magnitude (a few
// streamlines that part at a wall dominate a linear colour scale), and the pattern boundaries
// the seeding curves keep away from are their ridges.
void AddLogEigenvalue(mesh::PolyData& mesh) {
  const mesh::DataArray* lambda = mesh.FindPointArray("lambda_min");
  if (!lambda) return;
  std::vector<float> values(lambda->values.size());
  for (size_t k = 0; k < values.size(); ++k)
    values[k] = std::isfinite(lambda->values[k]) ? float(std::log10(std::max(double(lambda->values[k]), 1e-12))) : NAN;
  mesh.PointArray("log10_lambda_min", 1).values = std::move(values);
}

constexpr int64_t kMinLandmarks = 16;

// The landmark stride: `requested` when set (1: none), else none up to kFullMatrixCurves curves and
// above them the stride that leaves about kLandmarksPerSide landmarks along each side.
int LandmarkStride(int requested, int lattice, int64_t curves) {
  if (requested > 0) return requested;
  if (curves <= kFullMatrixCurves) return 1;
  return std::max(2, (lattice + kLandmarksPerSide - 1) / kLandmarksPerSide);
}

// The curve rows of the lattice nodes (i, j) with i and j multiples of `stride` (and the last
// node of each side, so the landmarks span the whole plane) that have a curve.
std::vector<int64_t> LatticeLandmarks(const SeedingPlane& plane, std::span<const int64_t> node_row, int stride) {
  std::vector<int> along;
  for (int i = 0; i < plane.size; i += stride) along.push_back(i);
  if (along.back() != plane.size - 1) along.push_back(plane.size - 1);
  std::vector<int64_t> rows;
  for (const int j : along)
    for (const int i : along)
      if (const int64_t row = node_row[size_t(plane.Index(i, j))]; row >= 0) rows.push_back(row);
  return rows;
}

}  // namespace

struct SeedingCache::Entry {
  SimilarityKey key;
  SeedingPlane plane;
  DenseStreamlines dense;
  int dimensions = 0;
  int64_t landmarks = 0;
  SimilarityField field;
  mesh::PolyData plane_mesh;
  StageSeconds seconds;
};

SeedingCache::SeedingCache() = default;
SeedingCache::~SeedingCache() = default;
void SeedingCache::Clear() { entry_.reset(); }

std::string_view SeedingMethodName(SeedingMethod m) {
  switch (m) {
    case SeedingMethod::kSimilarity: return "similarity";
    case SeedingMethod::kEdmunds2011: return "edmunds2011";
    case SeedingMethod::kEdmunds2012: return "edmunds2012";
  }
  return "similarity";
}

absl::StatusOr<SeedingMethod> SeedingMethodFromName(std::string_view name) {
  for (const SeedingMethod m : {SeedingMethod::kSimilarity, SeedingMethod::kEdmunds2011, SeedingMethod::kEdmunds2012})
    if (name == SeedingMethodName(m)) return m;
  return status::InvalidField("method", absl::StrCat("must be similarity, edmunds2011 or edmunds2012, got \"",
                                                     absl::string_view(name.data(), name.size()), "\""));
}

absl::StatusOr<SeedSurfacesResult> SeedSurfaces(const integrate::VelocitySource& source,
                                                const SeedSurfacesParams& params, SeedingCache* cache,
                                                const OperationControl* control, const StageHook& on_stage) {
  RETURN_IF_ERROR(CheckParams(params));
  auto stage = [&](std::string_view name, double lo, double hi) -> absl::Status {
    if (IsCancelled(control)) return absl::CancelledError(absl::StrCat("cancelled before ", absl::string_view(name.data(), name.size())));
    return on_stage ? on_stage(name, lo, hi) : absl::OkStatus();
  };
  math::Vec3 velocity;
  switch (source.Sample(params.point, params.seed_time, &velocity)) {
    case field::SampleOutcome::kInside: break;
    case field::SampleOutcome::kOutsideDomain:
      return status::InvalidField("point", absl::StrCat("(", params.point.x(), ", ", params.point.y(), ", ",
                                                        params.point.z(), ") is outside the data"));
    default:
      return absl::FailedPreconditionError(
          "point: it lies in an invalid region (a solid, or non-finite velocities): no flow to seed from");
  }
  const field::UniformGrid& grid = source.Grid();
  const double h = grid.spacing.minCoeff();
  // "Zero" relative to the flow a grid spacing away: a stagnation point of interpolated float
  // data is rarely exactly 0, and a normal from rounding noise would orient the plane at random.
  double around = 0;
  for (int a = 0; a < 3; ++a)
    for (const double sign : {-1.0, 1.0}) {
      math::Vec3 u;
      if (source.Sample(params.point + sign * h * Eigen::Vector3d::Unit(a), params.seed_time, &u) ==
          field::SampleOutcome::kInside)
        around = std::max(around, u.norm());
    }
  if (!(velocity.norm() > 1e-6 * around))
    return absl::FailedPreconditionError(absl::StrCat(
        "point: the velocity there is ", velocity.norm(), " (", around,
        " a grid spacing away): a stagnation point has no flow direction for the seeding plane's normal"));
  SimilarityKey key;
  key.field_grid = &source.Grid();
  key.point = params.point;
  key.half_side = 0.5 * (params.plane_scale > 0 ? params.plane_scale : kDefaultPlaneScale) * params.width;
  key.half_length = 0.5 * params.length;
  key.seed_time = params.seed_time;
  key.streamline_step = params.streamline_step > 0 ? params.streamline_step : 0.25 * h;
  key.grid = params.grid > 0 ? params.grid
                             : int(std::clamp(std::round(2 * key.half_side / h) + 1, double(kDefaultMinLattice),
                                              double(kDefaultMaxLattice)));
  key.matrix_points = params.matrix_points > 0 ? params.matrix_points : kDefaultMatrixPoints;
  key.dimensions = params.dimensions > 0 ? params.dimensions : kDefaultMdsDimensions;
  key.landmark_stride = params.landmark_stride;

  SeedingCache local;
  SeedingCache& c = cache ? *cache : local;
  SeedSurfacesResult out;
  if (c.entry_ && c.entry_->key == key) {
    out.reused_similarity = true;
  } else {
    c.entry_.reset();
    auto entry = std::make_unique<SeedingCache::Entry>();
    entry->key = key;
    ASSIGN_OR_RETURN(entry->plane, MakeSeedingPlane(params.point, velocity, key.half_side, key.grid));

    RETURN_IF_ERROR(stage("streamlines", 0.0, 0.25));
    auto start = Clock::now();
    DenseParams dense;
    dense.half_length = key.half_length;
    dense.step = key.streamline_step;
    dense.matrix_points = key.matrix_points;
    dense.seed_time = params.seed_time;
    dense.threads = params.threads;
    ASSIGN_OR_RETURN(entry->dense, TraceDenseStreamlines(source, entry->plane, dense, control));
    entry->dense.traced = mesh::PolyData();  // the resampled curves are what later stages use
    entry->seconds.streamlines = SecondsSince(start);
    if (entry->dense.resampled.size() < 3)
      return absl::FailedPreconditionError(absl::StrCat(
          "point: only ", entry->dense.resampled.size(), " of the seeding plane's ", entry->plane.NumNodes(),
          " streamlines exist (the plane lies in solids or outside the data): increase the width or move the point"));

    RETURN_IF_ERROR(stage("hausdorff", 0.25, 0.45));
    start = Clock::now();
    int stride = LandmarkStride(key.landmark_stride, entry->plane.size, entry->dense.resampled.size());
    std::vector<int64_t> landmarks;
    if (stride > 1) landmarks = LatticeLandmarks(entry->plane, entry->dense.node_row, stride);
    if (int64_t(landmarks.size()) < kMinLandmarks) stride = 1;  // too few with a curve: the full matrix
    Eigen::MatrixXd distances;
    if (stride > 1) {
      ASSIGN_OR_RETURN(distances, HausdorffColumns(entry->dense.resampled, landmarks, params.threads));
    } else {
      ASSIGN_OR_RETURN(distances, HausdorffMatrix(entry->dense.resampled, params.threads));
    }
    entry->seconds.hausdorff = SecondsSince(start);

    RETURN_IF_ERROR(stage("mds", 0.45, 0.5));
    start = Clock::now();
    MdsResult mds;
    if (stride > 1) {
      ASSIGN_OR_RETURN(mds, LandmarkMds(distances, landmarks, key.dimensions, params.threads));
    } else {
      ASSIGN_OR_RETURN(mds, ClassicalMds(distances, key.dimensions, params.threads));
    }
    entry->dimensions = mds.dimensions;
    entry->landmarks = stride > 1 ? int64_t(landmarks.size()) : entry->dense.resampled.size();
    entry->seconds.mds = SecondsSince(start);

    RETURN_IF_ERROR(stage("tensor", 0.5, 0.55));
    start = Clock::now();
    ASSIGN_OR_RETURN(entry->field, ComputeSimilarityField(entry->plane, mds.coordinates, entry->dense.node_row));
    entry->plane_mesh = PlaneToPolyData(entry->plane, entry->field);
    AddNormalVelocity(source, entry->plane, params.seed_time, entry->plane_mesh);
    AddLogEigenvalue(entry->plane_mesh);
    entry->seconds.tensor = SecondsSince(start);
    c.entry_ = std::move(entry);
  }
  const SeedingCache::Entry& e = *c.entry_;
  out.plane = e.plane;
  out.plane_mesh = e.plane_mesh;
  out.streamline_count = e.dense.resampled.size();
  out.streamline_points = e.dense.traced_points;
  out.dimensions = e.dimensions;
  out.landmarks = e.landmarks;
  if (!out.reused_similarity) out.seconds = e.seconds;

  RETURN_IF_ERROR(stage("curves", 0.55, 0.6));
  auto start = Clock::now();
  if (params.method == SeedingMethod::kSimilarity) {
    SimilarityCurveParams curve_params;
    curve_params.count = params.count;
    curve_params.width = params.width;
    curve_params.step = params.tensor_step;
    ASSIGN_OR_RETURN(const SimilarityCurves curves, TraceSimilarityCurves(e.field, e.plane, curve_params));
    for (const std::vector<Eigen::Vector2d>& uv : curves.curves) {
      std::vector<Eigen::Vector3d> curve;
      for (const Eigen::Vector2d& p : uv) curve.push_back(e.plane.At(p));
      out.seed_curves.push_back(std::move(curve));
    }
  } else {
    BaselineParams baseline;
    baseline.count = params.count;
    baseline.width = params.width;
    baseline.seed_time = params.seed_time;
    ASSIGN_OR_RETURN(SeedCurves curves, params.method == SeedingMethod::kEdmunds2011
                                            ? Edmunds2011Curves(source, e.plane, baseline)
                                            : Edmunds2012Curves(source, e.plane, baseline));
    out.seed_curves = std::move(curves.curves);
  }
  out.seconds.curves = SecondsSince(start);
  if (out.seed_curves.empty())
    return absl::FailedPreconditionError(
        absl::StrCat("point: ", std::string(SeedingMethodName(params.method)), " found no seeding curve there"));

  RETURN_IF_ERROR(stage("surfaces", 0.6, 0.85));
  start = Clock::now();
  CurveSurfaceParams surface_params;
  surface_params.half_length = key.half_length;
  surface_params.step = params.surface_step > 0 ? params.surface_step : h;
  surface_params.seed_time = params.seed_time;
  surface_params.threads = params.threads;
  for (const std::vector<Eigen::Vector3d>& curve : out.seed_curves) {
    ASSIGN_OR_RETURN(mesh::PolyData surface, TwoWayStreamSurface(source, curve, surface_params, control));
    double area = 0;
    for (const auto& t : surface.triangles) {
      const Eigen::Vector3d a = surface.points[size_t(t[0])].cast<double>();
      area += 0.5 * (surface.points[size_t(t[1])].cast<double>() - a)
                        .cross(surface.points[size_t(t[2])].cast<double>() - a)
                        .norm();
    }
    out.surface_areas.push_back(area);
    out.surfaces.push_back(std::move(surface));
  }
  out.seconds.surfaces = SecondsSince(start);

  if (params.figures) {
    RETURN_IF_ERROR(stage("figures", 0.85, 1.0));
    start = Clock::now();
    FigureParams figure = params.figure;
    figure.half_length = key.half_length;
    figure.step = surface_params.step;
    figure.surface_width = params.width;
    figure.seed_time = params.seed_time;
    figure.threads = params.threads;
    ASSIGN_OR_RETURN(out.figures, MeasureSeeding(source, out.surfaces, out.seed_curves, figure, control));
    out.seconds.figures = SecondsSince(start);
  }
  return out;
}

}  // namespace clearflow::seeding
