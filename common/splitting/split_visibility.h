// Before / after figures of a split: how much of the surface an orbiting viewer sees, over a set of
// views spread evenly around it (26, as the visibility figures use elsewhere). Each surface (the
// root, or each exploded leaf) is one item of a ray scene; per view the camera is fitted to the
// whole scene as the renderer's default camera is, and visibility::ComputeViewFigures casts one ray
// per pixel. The figures are the means over the views.
#pragma once

#include <span>

#include "absl/status/statusor.h"
#include "common/mesh/poly_data.h"
#include "common/status/operation_control.h"

namespace clearflow::splitting {

struct VisibilitySummary {
  int views = 0;
  int width = 0, height = 0;
  double area = 0;  // all surfaces together
  // Sum over the surfaces of the area seen first by some pixel ray, over their whole area (the
  // per-item estimator of view_figures.h, items pooled by area).
  double visible_area_fraction = 0;
  double depth_complexity_mean = 0;  // crossings per covered pixel
  double depth_complexity_max = 0;   // mean over the views of each view's maximum
  double coverage = 0;               // covered pixels / pixels
  // Of the pixels where a surface is crossed, those where another surface lies in front of it:
  // every surface's occluded_fraction (view_figures.h) pooled by its covered pixels, so one
  // surface alone scores 0 (its self-occlusion is what depth_complexity measures).
  double occluded_fraction = 0;
};

// InvalidArgument for no surfaces, views outside [1, 1000] or a size outside [8, 4096].
absl::StatusOr<VisibilitySummary> MeasureVisibility(std::span<const mesh::PolyData> surfaces, int views = 26,
                                                    int width = 160, int height = 120,
                                                    const OperationControl* control = nullptr);

}  // namespace clearflow::splitting
