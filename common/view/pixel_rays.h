// The rays of a camera's image: one through the centre of every pixel, the segment the
// rasterizer would draw (between the near and far planes), and the area a pixel covers on a
// surface it hits. common/visibility casts these, so a pixel's figures belong to the pixel the
// renderer shades at the same (x, y) (Renderer::Pick inverts the same matrices).
#pragma once

#include "Eigen/Core"
#include "common/view/camera.h"

namespace clearflow::view {

struct Ray {
  Eigen::Vector3f origin;
  Eigen::Vector3f direction;  // unit
  float t_near = 0;           // the segment [t_near, t_far] lies between the clip planes
  float t_far = 0;
};

class PixelRays {
 public:
  // `camera` at width x height pixels (aspect width / height), clipped to `depth`.
  PixelRays(const Camera& camera, int width, int height, const DepthRange& depth);

  int width() const { return width_; }
  int height() const { return height_; }
  bool perspective() const { return perspective_; }

  // Through the centre of pixel (x, y): x from the left, y from the top (as Renderer::Pick and
  // the PNG rows), i.e. normalized device coordinates (2 (x + 0.5) / w - 1, 1 - 2 (y + 0.5) / h).
  Ray At(int x, int y) const { return At(x, y, 0.5f, 0.5f); }
  // Through the point (x + sx, y + sy) of the image, sx and sy in [0, 1) inside pixel (x, y).
  Ray At(int x, int y, float sx, float sy) const;

  // Area of the patch a pixel covers on a surface that faces `ray` (one of these rays) at
  // distance t; a surface whose normal makes angle theta with the ray gets this / |cos theta|.
  // Perspective: the pixel's solid angle (sx sy cos^3 alpha for a pixel of sx x sy on the image
  // plane at unit distance, alpha the ray's angle off the view axis) times t^2. Orthographic: the
  // pixel's area in world units (t plays no part).
  double FacingFootprint(const Ray& ray, float t) const;

 private:

  int width_, height_;
  bool perspective_;
  Eigen::Vector3f eye_, right_, up_, forward_;  // view basis (rows of the view matrix)
  // Half extent of the image: on the plane at unit distance (perspective) or in world units.
  float half_w_, half_h_;
  DepthRange depth_;
};

}  // namespace clearflow::view
