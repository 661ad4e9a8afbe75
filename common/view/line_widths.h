// Automatic widths of curves (RenderItem.line_width = 0): one rule for the renderer's scene
// builder and for common/visibility, which intersects the same tubes the renderer draws.
#pragma once

#include <span>

#include "common/mesh/poly_data.h"

namespace clearflow::view {

// Diagonal of the box around every point of every item (1 when there is no finite point): the
// scene size the automatic widths scale with.
float SceneDiagonal(std::span<const mesh::PolyData* const> items);

// Tube diameter in world units: 1/300 of the scene size, thin enough for dense line sets and
// still a few pixels wide at a fitted 1024x768 view.
inline float AutomaticTubeWidth(float scene_diagonal) { return scene_diagonal / 300.0f; }
// Stream ribbon band width: 1/60 of the scene size, wide enough to show the twist.
inline float AutomaticRibbonWidth(float scene_diagonal) { return scene_diagonal / 60.0f; }
// Illuminated lines are drawn in screen space, this many pixels wide.
inline constexpr float kAutomaticLitLinePixels = 2.0f;

}  // namespace clearflow::view
