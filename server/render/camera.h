// The orbit camera lives in common/view (the ray queries of common/visibility use the same one,
// so a pixel's ray there is the pixel drawn here); the renderer keeps its old names for it.
#pragma once

#include "common/view/camera.h"

namespace clearflow::render {

using view::Camera;
using view::Projection;

}  // namespace clearflow::render
