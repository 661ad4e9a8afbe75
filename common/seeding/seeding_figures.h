// The figures that compare seeding strategies (Paper E against Edmunds et al. 2011 and 2012, thesis
// ch. 5 sec. 5), measured on what each strategy produced, never claimed:
//  - visibility over `views` views spread around the surfaces (splitting::MeasureVisibility, the
//    same estimators as the splitting figures): depth_complexity_mean (surface crossings per
//    covered pixel), visible_area_fraction (area seen first by some ray / all area) and
//    occluded_fraction (of the pixels where a surface is crossed, those where another surface
//    lies in front of it);
//  - self_intersections: triangle pairs of one surface that cross each other (summed over the
//    surfaces), and mutual_intersections between two surfaces (surface_intersections.h);
//  - redundancy: how far apart the surfaces' flows are. From every seeding curve
//    `streamlines_per_curve` streamlines are traced (evenly along the curve, both ways, the
//    surfaces' length), and redundancy is the mean, over pairs of surfaces, of the mean
//    symmetric Hausdorff distance between a streamline of one and a streamline of the other
//    (length units). LARGER IS LESS REDUNDANT: two surfaces that show the same motion stay
//    close to each other everywhere. redundancy_relative divides it by the requested width.
//    With one surface there is no pair: both are 0.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "common/integrate/velocity_source.h"
#include "common/mesh/poly_data.h"
#include "common/status/operation_control.h"

namespace clearflow::seeding {

struct FigureParams {
  int views = 26;
  int width = 160, height = 120;     // pixels per view
  int streamlines_per_curve = 9;
  double half_length = 1;            // of the redundancy streamlines, each way
  double step = 0.01;                // their RK4 step
  double surface_width = 0.1;        // the request's width (for redundancy_relative)
  double seed_time = 0;
  int threads = 0;
};

struct SeedingFigures {
  double depth_complexity_mean = 0;
  double visible_area_fraction = 0;
  double occluded_fraction = 0;
  int64_t self_intersections = 0;
  int64_t mutual_intersections = 0;
  double redundancy = 0;
  double redundancy_relative = 0;
  int views = 0;
};

// `surfaces[k]` was grown from `curves[k]`. Surfaces without triangles are left out of the
// visibility figures (InvalidArgument when none has any).
absl::StatusOr<SeedingFigures> MeasureSeeding(const integrate::VelocitySource& source,
                                              std::span<const mesh::PolyData> surfaces,
                                              std::span<const std::vector<Eigen::Vector3d>> curves,
                                              const FigureParams& params,
                                              const OperationControl* control = nullptr);

}  // namespace clearflow::seeding
