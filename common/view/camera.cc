#include "common/view/camera.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "Eigen/Geometry"

namespace clearflow::view {
namespace {
constexpr float kDeg = std::numbers::pi_v<float> / 180.0f;
}  // namespace

Eigen::Vector3f Camera::Eye() const {
  // Orbit frame: "up" is the world up, the azimuth reference is any vector orthogonal to it.
  const Eigen::Vector3f u = up.normalized();
  Eigen::Vector3f ref = (std::abs(u.x()) < 0.9f ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitY());
  ref = (ref - ref.dot(u) * u).normalized();
  const Eigen::Vector3f side = u.cross(ref);
  const float az = azimuth_deg * kDeg, el = elevation_deg * kDeg;
  const Eigen::Vector3f dir = std::cos(el) * (std::cos(az) * ref + std::sin(az) * side) + std::sin(el) * u;
  return pivot + distance * dir;
}

void Camera::Orbit(float d_azimuth_deg, float d_elevation_deg) {
  azimuth_deg = std::fmod(azimuth_deg + d_azimuth_deg, 360.0f);
  // Stop short of the poles, where the view's up vector would flip.
  elevation_deg = std::clamp(elevation_deg + d_elevation_deg, -89.0f, 89.0f);
}

void Camera::LookAt(const Eigen::Vector3f& eye, const Eigen::Vector3f& target,
                    const Eigen::Vector3f& world_up) {
  up = world_up.normalized();
  pivot = target;
  const Eigen::Vector3f d = eye - target;
  distance = std::max(d.norm(), 1e-6f);
  const Eigen::Vector3f dir = d / distance;
  Eigen::Vector3f ref = (std::abs(up.x()) < 0.9f ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitY());
  ref = (ref - ref.dot(up) * up).normalized();
  const Eigen::Vector3f side = up.cross(ref);
  elevation_deg = std::asin(std::clamp(dir.dot(up), -1.0f, 1.0f)) / kDeg;
  azimuth_deg = std::atan2(dir.dot(side), dir.dot(ref)) / kDeg;
}

void Camera::FitToBounds(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, float aspect, float margin) {
  pivot = 0.5f * (lo + hi);
  const float radius = std::max(0.5f * (hi - lo).norm(), 1e-6f) * margin;
  const float half_fov_y = 0.5f * fov_y_deg * kDeg;
  // The sphere must fit the narrower of the two view angles.
  const float half_fov_x = std::atan(std::tan(half_fov_y) * aspect);
  const float half_fov = std::min(half_fov_y, half_fov_x);
  distance = radius / std::sin(half_fov);
  ortho_height = 2.0f * radius / std::min(1.0f, aspect);
}

Eigen::Matrix4f Camera::ViewMatrix() const {
  const Eigen::Vector3f eye = Eye();
  const Eigen::Vector3f f = (pivot - eye).normalized();
  Eigen::Vector3f s = f.cross(up.normalized());
  if (s.squaredNorm() < 1e-12f) s = f.unitOrthogonal();
  s.normalize();
  const Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::Matrix4f Camera::ProjectionMatrix(float aspect, float z_near, float z_far) const {
  Eigen::Matrix4f p = Eigen::Matrix4f::Zero();
  if (projection == Projection::kPerspective) {  // gluPerspective
    const float f = 1.0f / std::tan(0.5f * fov_y_deg * kDeg);
    p(0, 0) = f / aspect;
    p(1, 1) = f;
    p(2, 2) = (z_far + z_near) / (z_near - z_far);
    p(2, 3) = 2.0f * z_far * z_near / (z_near - z_far);
    p(3, 2) = -1.0f;
  } else {  // glOrtho
    const float h = 0.5f * ortho_height, w = h * aspect;
    p(0, 0) = 1.0f / w;
    p(1, 1) = 1.0f / h;
    p(2, 2) = -2.0f / (z_far - z_near);
    p(2, 3) = -(z_far + z_near) / (z_far - z_near);
    p(3, 3) = 1.0f;
  }
  return p;
}

DepthRange FitDepthRange(const Camera& camera, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  const Eigen::Matrix4f view = camera.ViewMatrix();
  float zmin = std::numeric_limits<float>::max(), zmax = std::numeric_limits<float>::lowest();
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3f p((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), (c & 4) ? hi.z() : lo.z());
    const float d = -(view * p.homogeneous()).z();
    zmin = std::min(zmin, d);
    zmax = std::max(zmax, d);
  }
  // A flat scene seen face-on (a slice, a reformed surface, a band) has no depth extent: the
  // planes then keep 1% of the scene's size between them (with 1e-6 of the distance the near and
  // far planes rounded onto the geometry and clipped all of it).
  const float diagonal = (hi - lo).norm();
  const float span = std::max({zmax - zmin, 0.01f * diagonal, 1e-6f * std::max(1.0f, std::abs(zmax))});
  DepthRange r;
  if (camera.projection == Projection::kPerspective) {
    r.z_far = std::max(zmax + 0.02f * span, 1e-4f);
    r.z_near = std::max(zmin - 0.02f * span, r.z_far * 1e-4f);
  } else {
    r.z_near = zmin - 0.02f * span;
    r.z_far = zmax + 0.02f * span;
  }
  return r;
}

}  // namespace clearflow::view
