// The per-pixel depth complexity of a view (surface crossings per pixel ray, from
// common/visibility) as a picture: a sequential colour map with a legend, so a user sees where
// the clutter is. CPU only (no GL): the counts come from the ray queries, not the rasterizer.
#pragma once

#include <cstdint>
#include <vector>

#include "server/render/image.h"

namespace clearflow::render {

// `counts` holds width x height crossings (row 0 = top). Pixels crossing nothing get the
// renderer's background grey; 1 .. max crossings run over YlOrRd (light = few layers, dark red =
// many), with a legend "layers" from 1 to max on the right.
Image DepthComplexityImage(const std::vector<uint16_t>& counts, int width, int height);

}  // namespace clearflow::render
