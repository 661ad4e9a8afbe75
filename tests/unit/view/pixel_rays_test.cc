// Pixel rays invert the renderer's view and projection matrices: a point on the ray through a
// pixel projects to that pixel's centre, and the segment ends on the near and far planes.
#include "common/view/pixel_rays.h"

#include <cmath>

#include "Eigen/Geometry"

#include "common/view/view_sphere.h"
#include "gtest/gtest.h"

namespace clearflow::view {
namespace {

// Window coordinates (x from the left, y from the top, depth in [-1, 1]) of a world point, as
// OpenGL maps clip space for a w x h viewport (Renderer::Pick undoes the same).
Eigen::Vector3f Project(const Camera& camera, const DepthRange& depth, int w, int h, const Eigen::Vector3f& p) {
  const Eigen::Matrix4f m = camera.ProjectionMatrix(float(w) / float(h), depth.z_near, depth.z_far) *
                            camera.ViewMatrix();
  const Eigen::Vector4f clip = m * p.homogeneous();
  const Eigen::Vector3f ndc = clip.head<3>() / clip.w();
  return Eigen::Vector3f((ndc.x() + 1) * 0.5f * float(w), (1 - ndc.y()) * 0.5f * float(h), ndc.z());
}

TEST(PixelRays, EveryRayProjectsOntoItsPixelCentreBetweenTheClipPlanes) {
  for (auto projection : {Projection::kPerspective, Projection::kOrthographic}) {
    Camera camera;
    camera.pivot = Eigen::Vector3f(1, -2, 0.5f);
    camera.azimuth_deg = 123;
    camera.elevation_deg = -37;
    camera.distance = 7;
    camera.ortho_height = 3;
    camera.projection = projection;
    const int w = 320, h = 200;
    const DepthRange depth = FitDepthRange(camera, Eigen::Vector3f(-1, -4, -1), Eigen::Vector3f(3, 0, 2));
    const PixelRays rays(camera, w, h, depth);
    const Ray inside = rays.At(17, 150, 0.25f, 0.9f);  // a point inside the pixel
    const Eigen::Vector3f p = Project(camera, depth, w, h, inside.origin + inside.t_far * inside.direction);
    EXPECT_NEAR(p.x(), 17.25f, 2e-3);
    EXPECT_NEAR(p.y(), 150.9f, 2e-3);
    for (const auto& [x, y] : std::vector<std::pair<int, int>>{{0, 0}, {319, 199}, {160, 100}, {17, 150}}) {
      const Ray ray = rays.At(x, y);
      EXPECT_NEAR(ray.direction.norm(), 1, 1e-6);
      for (float s : {0.0f, 0.3f, 1.0f}) {
        const float t = ray.t_near + s * (ray.t_far - ray.t_near);
        const Eigen::Vector3f q = Project(camera, depth, w, h, ray.origin + t * ray.direction);
        EXPECT_NEAR(q.x(), x + 0.5f, 2e-3) << x << "," << y;
        EXPECT_NEAR(q.y(), y + 0.5f, 2e-3) << x << "," << y;
        if (s == 0) {
          EXPECT_NEAR(q.z(), -1, 1e-4);  // on the near plane
        }
        if (s == 1) {
          EXPECT_NEAR(q.z(), 1, 1e-4);  // on the far plane
        }
      }
    }
  }
}

// The footprints of all pixels add up to the image's area: the unit image plane's for
// perspective (solid angle * t^2 on the plane z = 1 is the plane's area element), the view's
// world area for orthographic.
TEST(PixelRays, FootprintsTileTheImage) {
  Camera camera;
  camera.fov_y_deg = 50;
  const int w = 200, h = 100;
  double sum = 0;
  const PixelRays rays(camera, w, h, DepthRange{});
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      // Distance along the ray to the plane at unit view depth, with the plane facing the
      // ray at angle alpha: footprint / cos(alpha).
      const Ray r = rays.At(x, y);
      const Eigen::Vector3f forward = (camera.pivot - camera.Eye()).normalized();
      const float cos_alpha = r.direction.dot(forward);
      sum += rays.FacingFootprint(r, 1 / cos_alpha) / cos_alpha;
    }
  const double half_h = std::tan(25 * M_PI / 180);
  EXPECT_NEAR(sum, 4 * half_h * half_h * 2, 1e-4 * sum);
  camera.projection = Projection::kOrthographic;
  const PixelRays ortho(camera, w, h, DepthRange{});
  EXPECT_NEAR(ortho.FacingFootprint(ortho.At(3, 4), 10) * w * h, camera.ortho_height * camera.ortho_height * 2, 1e-6);
}

TEST(ViewSphere, FibonacciViewsAreSpreadEvenly) {
  const int n = 26;
  const std::vector<ViewAngles> views = FibonacciViews(n);
  ASSERT_EQ(views.size(), size_t(n));
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int upper = 0;
  double nearest_min = 10;
  std::vector<Eigen::Vector3d> dirs;
  for (const ViewAngles& v : views) {
    EXPECT_GT(v.elevation_deg, -90);
    EXPECT_LT(v.elevation_deg, 90);
    EXPECT_GE(v.azimuth_deg, 0);
    EXPECT_LT(v.azimuth_deg, 360);
    const double az = v.azimuth_deg * M_PI / 180, el = v.elevation_deg * M_PI / 180;
    dirs.emplace_back(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    sum += dirs.back();
    upper += v.elevation_deg > 0;
  }
  EXPECT_LT(sum.norm() / n, 0.05);  // no side of the sphere favoured
  EXPECT_EQ(upper, n / 2);          // equal areas: half the views above the equator
  for (size_t i = 0; i < dirs.size(); ++i) {
    double nearest = 10;
    for (size_t j = 0; j < dirs.size(); ++j)
      if (i != j) nearest = std::min(nearest, (dirs[i] - dirs[j]).norm());
    nearest_min = std::min(nearest_min, nearest);
  }
  // 26 directions spread evenly are ~0.7 apart (sqrt(4 pi / 26)); none nearly coincide.
  EXPECT_GT(nearest_min, 0.45);
  EXPECT_TRUE(FibonacciViews(0).empty());
}

}  // namespace
}  // namespace clearflow::view
