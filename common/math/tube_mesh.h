// The triangles of a tube around a polyline: what the renderer draws for a curve in tube style
// and what common/visibility casts its rays against, so both see the same surface.
#pragma once

#include <array>
#include <vector>

#include "common/math/vec3.h"

namespace clearflow::math {

// Tube of `radius` around a polyline with rotation-minimizing (parallel transport) frames, so it
// does not twist; one ring of `sides` (>= 3) vertices per polyline vertex, open ends. Appends to
// the outputs (normals: the ring's outward directions); scalars_out gets `scalars[i]` for ring i
// (or 0 when `scalars` is empty). A polyline of fewer than 2 vertices adds nothing.
void AppendTube(const std::vector<Vec3f>& line, const std::vector<float>& scalars, float radius, int sides,
                std::vector<Vec3f>& positions, std::vector<Vec3f>& normals, std::vector<float>& scalars_out,
                std::vector<std::array<unsigned, 3>>& triangles);

}  // namespace clearflow::math
