// Where to evaluate the lighting: per pixel, or per vertex with the colour interpolated. Where an
// object's triangles are about a pixel or two on screen, both give the same image (the lit colour
// cannot vary visibly inside a triangle that small), and per-vertex lighting is much cheaper on a
// software rasterizer (no normal varying to set up, a one-line fragment shader).
#pragma once

#include <cstddef>

#include "Eigen/Core"
#include "server/render/scene.h"

namespace clearflow::render {

// Applies to meshes; under kAuto not to tubes (their normal turns 360 / sides degrees across a
// triangle). Glyphs and lines are always lit per pixel: glyph unit
// shapes are coarse (4-10 sides), so the normal turns by 36-90 degrees across one triangle and
// per-vertex lighting changes the image however small the glyph is (tried on the 28^3 dense-arrow
// golden: PSNR 28 dB, 7% of the pixels off by > 24/255; 100k bench arrows: 26 dB). Isosurfaces and
// stream surfaces are fine: their normals barely turn across a pixel-sized triangle.
enum class Lighting {
  kAuto,      // per vertex where the mean projected triangle area is below kVertexLightingMaxPixels
  kPerPixel,  // always per fragment
  kPerVertex  // always per vertex
};

// Mean projected triangle area, in pixels, under which kAuto lights per vertex (triangles below
// ~3-4 px on a side). Measured, per-vertex vs per-pixel frame at 1024x768: the anchor's 1.02 M
// triangle isosurface (estimate ~1 px) differs in 14 of 786,432 pixels by more than 1/255 (PSNR
// 76 dB); the 146k-triangle speed = 2 contour (estimate 6.7 px) in 0.03% of the pixels (64 dB).
inline constexpr double kVertexLightingMaxPixels = 8.0;

// Pixels per world unit at the nearest point of the box [lo, hi] (the largest magnification any of
// its triangles gets): focal length in pixels / nearest view depth for a perspective projection,
// viewport height / ortho height for an orthographic one. `proj` is the GL projection matrix
// (proj(1, 1) = focal / (height / 2) for both kinds); `view` maps world to view space.
double PixelsPerUnit(const Vec3f& lo, const Vec3f& hi, const Eigen::Matrix4f& view, const Eigen::Matrix4f& proj,
                     int height);

// The decision: mean world-space triangle area times the squared magnification, against the limit.
bool UseVertexLighting(Lighting mode, double mean_triangle_area, double pixels_per_unit);

}  // namespace clearflow::render
