// Occlusion figures of one camera view of a RayScene, and their mean over a view set: how much of
// the image the items cover, how many layers a pixel looks through, how much of each item's
// surface is seen, and who hides whom. One ray per pixel centre (view::PixelRays: the pixels the
// renderer draws), every crossing of its segment between the clip planes counted.
//
// Figures (per view):
//  coverage               covered pixels / all pixels; a pixel is covered when its ray crosses
//                         any surface.
//  depth_complexity_mean  crossings per covered pixel, averaged over the covered pixels; each
//  / _max / histogram     surface crossing counts once (a closed surface adds 2, a tube 2);
//                         histogram[k] = fraction of all pixels whose ray crosses k surfaces.
//  per item:
//   visible_area_fraction the item's area seen first by some camera ray over its whole area.
//                         The estimator: every pixel casts one more ray, through a point of the
//                         pixel drawn uniformly at random (fixed per pixel), and when its first
//                         hit is the item it adds the area the pixel covers there,
//                           A_p = F_p(t) / max(|cos theta|, kMinCosine),
//                         F_p(t) = pixel solid angle * t^2 (perspective) or pixel area (ortho)
//                         (PixelRays::FacingFootprint), theta the angle between the ray and the
//                         hit triangle's normal. Sum over pixels, divided by the item's area.
//                         Without the clamp this is unbiased (the expected A_p of a pixel is the
//                         area of the visible surface inside it); the random point matters: at
//                         pixel centres the lattice aliases against an outline, where 1 / cos
//                         theta grows without bound, and a centred sphere came out 2% low at
//                         768 px, 11% off at 96 px.
//                         Its error: (1) the clamp: surface seen at more than acos(kMinCosine) =
//                         89.4 deg from its normal (the rim of a curved surface) counts at most
//                         F_p / kMinCosine per pixel; on a smooth closed surface that band holds
//                         about kMinCosine of the visible area and about half of it is counted,
//                         so the estimate is ~kMinCosine / 2 = 0.5% low (0 for flat surfaces);
//                         (2) sampling noise, largest at outlines: measured on UV spheres of 38
//                         to 614 px radius (60 to 240 stacks), ortho and perspective, every
//                         estimate was within 1.5% of the closed form, and within 1.1% from
//                         150 px up (tests/unit/visibility checks 1.5%). Sub-pixel detail is
//                         seen or missed by chance: unbiased on average, noisy per view.
//   occluded_fraction     of the item's covered pixels (its surface crosses the ray), those
//                         where another item's crossing lies in front of the item's first one.
//   occluded_by[j]        the same for one other item j (the matrix item x item; 0 on the
//                         diagonal), so the overlap of several surfaces or glyph sets is a number.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "absl/status/statusor.h"
#include "common/status/operation_control.h"
#include "common/view/camera.h"
#include "common/visibility/ray_scene.h"

namespace clearflow::visibility {

// Lower bound of |cos theta| in the area estimator (see above).
inline constexpr double kMinCosine = 0.01;

struct ItemFigures {
  double area = 0;                   // the item's whole surface area
  double visible_area = 0;           // the estimate above
  double visible_area_fraction = 0;  // visible_area / area
  double covered_pixels = 0;         // pixels whose ray crosses the item
  double first_hit_pixels = 0;       // pixels whose first crossing is the item
  double occluded_fraction = 0;
  std::vector<double> occluded_by;   // one per item
};

struct ViewFigures {
  float azimuth_deg = 0;
  float elevation_deg = 0;
  double pixels = 0;
  double covered_pixels = 0;
  double coverage = 0;
  double depth_complexity_mean = 0;
  double depth_complexity_max = 0;
  std::vector<double> depth_complexity_histogram;  // [k], k = 0 .. max
  std::vector<ItemFigures> items;
};

// The figures of `camera` at width x height. With `depth_image`, also the crossings of every
// pixel (row 0 = top). Parallel over rows (OpenMP); CANCELLED when `control` is cancelled.
absl::StatusOr<ViewFigures> ComputeViewFigures(const RayScene& scene, const view::Camera& camera, int width,
                                               int height, std::vector<uint16_t>* depth_image = nullptr,
                                               const OperationControl* control = nullptr);

// Every figure averaged over the views, each view weighing the same (not weighted by pixels);
// an item's occluded_fraction and occluded_by, fractions of its covered pixels, are averaged
// over the views where it covers any. Azimuth and elevation are 0.
ViewFigures MeanFigures(std::span<const ViewFigures> views);

}  // namespace clearflow::visibility
