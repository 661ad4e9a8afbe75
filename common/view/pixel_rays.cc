#include "common/view/pixel_rays.h"

#include <cmath>
#include <numbers>

namespace clearflow::view {

PixelRays::PixelRays(const Camera& camera, int width, int height, const DepthRange& depth)
    : width_(width),
      height_(height),
      perspective_(camera.projection == Projection::kPerspective),
      depth_(depth) {
  // The view matrix's rows are the eye's right, up and backward axes (camera.cc ViewMatrix), so
  // these rays invert exactly what the renderer projects.
  const Eigen::Matrix4f view = camera.ViewMatrix();
  right_ = view.block<1, 3>(0, 0).transpose();
  up_ = view.block<1, 3>(1, 0).transpose();
  forward_ = -view.block<1, 3>(2, 0).transpose();
  eye_ = camera.Eye();
  const float aspect = float(width) / float(height);
  if (perspective_) {
    half_h_ = std::tan(0.5f * camera.fov_y_deg * std::numbers::pi_v<float> / 180.0f);
  } else {
    half_h_ = 0.5f * camera.ortho_height;
  }
  half_w_ = half_h_ * aspect;
}

Ray PixelRays::At(int x, int y, float sx, float sy) const {
  const Eigen::Vector2f ndc(2.0f * (float(x) + sx) / float(width_) - 1.0f,
                            1.0f - 2.0f * (float(y) + sy) / float(height_));
  const Eigen::Vector3f offset = ndc.x() * half_w_ * right_ + ndc.y() * half_h_ * up_;
  Ray ray;
  if (perspective_) {
    const Eigen::Vector3f d = forward_ + offset;  // on the plane at unit distance
    const float length = d.norm();
    ray.origin = eye_;
    ray.direction = d / length;
    // View depth z is t * cos(alpha) = t / length.
    ray.t_near = depth_.z_near * length;
    ray.t_far = depth_.z_far * length;
  } else {
    // Start on the near plane (it may lie behind the eye in orthographic views), so t >= 0.
    ray.origin = eye_ + offset + depth_.z_near * forward_;
    ray.direction = forward_;
    ray.t_near = 0;
    ray.t_far = depth_.z_far - depth_.z_near;
  }
  return ray;
}

double PixelRays::FacingFootprint(const Ray& ray, float t) const {
  const double pixel = (2.0 * half_w_ / width_) * (2.0 * half_h_ / height_);
  if (!perspective_) return pixel;
  const double cos_alpha = double(ray.direction.dot(forward_));
  return pixel * cos_alpha * cos_alpha * cos_alpha * double(t) * double(t);
}

}  // namespace clearflow::view
