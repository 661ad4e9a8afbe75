// Expressive seeding of several stream surfaces around a point of interest (Paper E, thesis
// ch. 4 sec. 3), end to end, and the Edmunds et al. baselines it is compared with (ch. 5 sec. 5),
// on the same inputs and with the same output: the user gives a point, a count, a width and a
// length; everything else is derived (overrides for experts).
//
// Stages (each timed):
//  streamlines  the seeding plane at the point (normal along the velocity, side
//               plane_scale x width) and a streamline from each of its K x K lattice nodes, both
//               ways, length / 2 each (dense_streamlines.h);
//  hausdorff    the exact symmetric Hausdorff matrix of the resampled curves (hausdorff.h), or
//               above kFullMatrixCurves curves its columns of a sub-lattice of landmarks;
//  mds          classical MDS of the matrix into `dimensions` dimensions (mds.h), or landmark
//               MDS from the columns (landmark_mds.h);
//  tensor       the Jacobian of plane -> R^k and the similarity tensor J^T J (similarity_tensor.h);
//  curves       the method's seeding curves: tensor lines (similarity_curves.h) or the baselines'
//               iso-lines / curvature-field curves (edmunds.h);
//  surfaces     a two-way stream surface from each curve (curve_surface.h);
//  figures      visibility, intersections and redundancy (seeding_figures.h).
// The first four run for every method: the plane and its tensor field are an output of each (a
// baseline's curves drawn on the similarity field show where they cross patterns), and a live
// view that switches methods reuses them. SeedingCache keeps them for a caller that changes only
// the count, the method or the curves' parameters.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "common/integrate/velocity_source.h"
#include "common/mesh/poly_data.h"
#include "common/seeding/seeding_figures.h"
#include "common/seeding/seeding_plane.h"
#include "common/status/operation_control.h"

namespace clearflow::seeding {

enum class SeedingMethod { kSimilarity, kEdmunds2011, kEdmunds2012 };
std::string_view SeedingMethodName(SeedingMethod m);  // "similarity", "edmunds2011", "edmunds2012"
absl::StatusOr<SeedingMethod> SeedingMethodFromName(std::string_view name);

inline constexpr double kDefaultPlaneScale = 2.0;
inline constexpr int64_t kFullMatrixCurves = 1024;
inline constexpr int kLandmarksPerSide = 16;
inline constexpr int kDefaultMinLattice = 16, kDefaultMaxLattice = 64;

struct SeedSurfacesParams {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  int count = 3;          // [1, kMaxSeedSurfaces]
  double width = 0.1;     // of each seeding curve (length units)
  double length = 1;      // of each surface along the flow, half upstream and half downstream
  SeedingMethod method = SeedingMethod::kSimilarity;
  double seed_time = 0;
  // Overrides; 0 = automatic.
  int grid = 0;             // K; auto: round(plane side / smallest grid spacing) + 1 in [16, 64]
  double plane_scale = 0;   // plane side / width; auto kDefaultPlaneScale
  double streamline_step = 0;  // auto: a quarter of the smallest grid spacing
  int matrix_points = 0;    // points of a full-length resampled curve; auto kDefaultMatrixPoints
  int dimensions = 0;       // MDS k; auto kDefaultMdsDimensions (5, mds.h)
  // Landmark MDS (landmark_mds.h) on every stride-th lattice node each way: 0 = automatic (the
  // full matrix up to kFullMatrixCurves streamlines, above it a stride making ~16 x 16
  // landmarks), 1 = the full matrix always, s > 1 = that stride.
  int landmark_stride = 0;
  double tensor_step = 0;   // auto: a quarter of the lattice spacing
  double surface_step = 0;  // front spacing; auto: the smallest grid spacing
  bool figures = true;
  FigureParams figure;      // views and image size (the rest is filled in from the above)
  int threads = 0;
};

struct StageSeconds {
  double streamlines = 0, hausdorff = 0, mds = 0, tensor = 0, curves = 0, surfaces = 0, figures = 0;
};

struct SeedSurfacesResult {
  SeedingPlane plane;
  // The plane as triangles with "lambda_min" (and "log10_lambda_min"), "lambda_max", "e_min", "e_max", "valid" and
  // "u_dot_n" (the velocity's component along the normal: edmunds2011's scalar).
  mesh::PolyData plane_mesh;
  int64_t streamline_count = 0;  // lattice nodes with a curve
  int64_t streamline_points = 0;  // points of the dense streamlines as traced
  int dimensions = 0;            // MDS dimensions kept
  int64_t landmarks = 0;         // streamlines the MDS was fitted to (all of them without landmarks)
  std::vector<std::vector<Eigen::Vector3d>> seed_curves;  // curve k seeded surface k
  std::vector<mesh::PolyData> surfaces;
  std::vector<double> surface_areas;
  SeedingFigures figures;
  StageSeconds seconds;
  bool reused_similarity = false;  // the cache answered the first four stages
};

// Called as each stage begins with its name and the share [lo, hi] of the whole it takes (the
// service turns it into WatchOperation progress; `control` then reports within the stage). A
// non-OK status (a cancelled call) ends the computation with it.
using StageHook = std::function<absl::Status(std::string_view stage, double lo, double hi)>;

// What the first four stages computed, for the inputs that determine them.
class SeedingCache {
 public:
  SeedingCache();
  ~SeedingCache();
  void Clear();
  // The caller's name for the data the cache answers for (a dataset and time step): SeedSurfaces
  // compares the field's grid, not its values, so a caller that may hand it another field on the
  // same grid clears the cache when this name changes.
  std::string data_key;

 private:
  friend absl::StatusOr<SeedSurfacesResult> SeedSurfaces(const integrate::VelocitySource&,
                                                         const SeedSurfacesParams&, SeedingCache*,
                                                         const OperationControl*, const StageHook&);
  struct Entry;
  std::unique_ptr<Entry> entry_;
};

// Errors name the field: InvalidArgument "point" (not finite, or outside the data: no velocity
// there), "count", "width", "length", "grid", "dimensions", ...; FailedPrecondition "point" when
// the velocity there is zero (the plane has no normal) or the similarity tensor is undefined at
// it. CANCELLED through `control`. `cache` may be null.
absl::StatusOr<SeedSurfacesResult> SeedSurfaces(const integrate::VelocitySource& source,
                                                const SeedSurfacesParams& params, SeedingCache* cache = nullptr,
                                                const OperationControl* control = nullptr,
                                                const StageHook& on_stage = {});

}  // namespace clearflow::seeding
