// Camera: orbit (azimuth / elevation / distance around a pivot), look-at, fit-to-bounds,
// perspective or orthographic projection; produces OpenGL view / projection matrices. Pure math
// (Eigen only): the renderer draws with it and common/visibility casts its pixel rays from it.
#pragma once

#include "Eigen/Core"

namespace clearflow::view {

enum class Projection { kPerspective, kOrthographic };

struct Camera {
  Eigen::Vector3f pivot = Eigen::Vector3f::Zero();
  // Eye direction from the pivot: azimuth about +z from +x, elevation above the xy plane.
  float azimuth_deg = 30.0f;
  float elevation_deg = 25.0f;
  float distance = 3.0f;
  Eigen::Vector3f up = Eigen::Vector3f::UnitZ();  // world up; must not be parallel to the view
  Projection projection = Projection::kPerspective;
  float fov_y_deg = 30.0f;      // perspective
  float ortho_height = 2.0f;    // orthographic: world height of the view

  Eigen::Vector3f Eye() const;
  // Rotates the eye about the pivot (degrees), keeping the distance.
  void Orbit(float d_azimuth_deg, float d_elevation_deg);
  // Sets pivot / angles / distance from an eye and a target (up stays as given).
  void LookAt(const Eigen::Vector3f& eye, const Eigen::Vector3f& target, const Eigen::Vector3f& world_up);
  // Centres the pivot on the box and sets the distance (or ortho height) so its bounding sphere
  // fills the view with `margin` (1.1 = 10% slack), for the given width / height aspect.
  void FitToBounds(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, float aspect, float margin = 1.1f);

  Eigen::Matrix4f ViewMatrix() const;
  Eigen::Matrix4f ProjectionMatrix(float aspect, float z_near, float z_far) const;
};

// Near and far planes (view-space distances in front of the eye) for a scene in the box
// [lo, hi]: the box's depth extent with 2% slack, so depth precision follows the scene. What the
// renderer clips to, and so the segment a pixel ray of common/visibility covers.
struct DepthRange {
  float z_near = 0.1f;
  float z_far = 100.0f;
};
DepthRange FitDepthRange(const Camera& camera, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi);

}  // namespace clearflow::view
