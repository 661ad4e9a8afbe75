#include "common/splitting/split_visibility.h"

#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "common/view/camera.h"
#include "common/view/view_sphere.h"
#include "common/visibility/view_figures.h"

namespace clearflow::splitting {

absl::StatusOr<VisibilitySummary> MeasureVisibility(std::span<const mesh::PolyData> surfaces, int views,
                                                    int width, int height, const OperationControl* control) {
  if (surfaces.empty())
    return absl::InvalidArgumentError("no surfaces to measure");
  if (views < 1 || views > 1000)
    return absl::InvalidArgumentError(absl::StrCat("views must be in [1, 1000], got ", views));
  if (width < 8 || width > 4096 || height < 8 || height > 4096)
    return absl::InvalidArgumentError(
        absl::StrCat("width and height must be in [8, 4096], got ", width, "x", height));
  std::vector<std::string> names;
  std::vector<visibility::SceneItem> items;
  for (size_t i = 0; i < surfaces.size(); ++i)
    names.push_back(absl::StrCat("surface ", i));
  for (size_t i = 0; i < surfaces.size(); ++i)
    items.push_back({names[i], &surfaces[i]});
  visibility::SceneOptions options;
  options.curves = visibility::CurveMode::kSkip;
  absl::StatusOr<visibility::RayScene> scene = visibility::RayScene::Build(items, options);
  if (!scene.ok())
    return scene.status();
  std::vector<visibility::ViewFigures> figures;
  for (const view::ViewAngles& a : view::FibonacciViews(views)) {
    view::Camera camera;
    camera.azimuth_deg = a.azimuth_deg;
    camera.elevation_deg = a.elevation_deg;
    camera.FitToBounds(scene->fit_lo(), scene->fit_hi(), float(width) / float(height));
    absl::StatusOr<visibility::ViewFigures> f =
        visibility::ComputeViewFigures(*scene, camera, width, height, nullptr, control);
    if (!f.ok())
      return f.status();
    figures.push_back(std::move(*f));
  }
  const visibility::ViewFigures mean = visibility::MeanFigures(figures);
  VisibilitySummary out;
  out.views = views;
  out.width = width;
  out.height = height;
  double seen = 0, covered = 0, occluded = 0;
  for (const visibility::ItemFigures& item : mean.items) {
    out.area += item.area;
    seen += item.visible_area;
    covered += item.covered_pixels;
    occluded += item.occluded_fraction * item.covered_pixels;
  }
  out.occluded_fraction = covered > 0 ? occluded / covered : 0.0;
  out.visible_area_fraction = out.area > 0 ? seen / out.area : 0.0;
  out.depth_complexity_mean = mean.depth_complexity_mean;
  out.depth_complexity_max = mean.depth_complexity_max;
  out.coverage = mean.coverage;
  return out;
}

}  // namespace clearflow::splitting
