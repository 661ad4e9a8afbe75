// How a statistics object (kind "statistics", common/reform/point_statistics.h: vertex cells at
// a reference surface's points with mean, median, std_dev, q1, q3 and normals) is drawn: the
// thesis' 3D box plots (Fig. 4.10, bottom left), one per glyph point, standing on the surface
// along its normal. Along the box plot's axis one world length stands for the same statistic
// difference everywhere: the statistic's whole range (min of mean - sigma and q1 to max of
// mean + sigma and q3 over the set) spans 15% of the scene, and the mean's sphere sits that high
// above the surface as the mean is above the range's bottom. Coloured by the mean.
#pragma once

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "common/mesh/poly_data.h"
#include "server/render/scene.h"

namespace clearflow::server {

// Appends one kBoxPlot glyph set named `name` (and with `legend` its legend, titled "mean").
// InvalidArgument when an array the box plots need is missing or has the wrong size.
absl::Status AddBoxPlots(const mesh::PolyData& statistics, absl::string_view name, float opacity,
                         bool legend, float scene_size, render::Scene& scene);

}  // namespace clearflow::server
