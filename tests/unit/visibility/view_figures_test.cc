// The occlusion figures against closed forms: concentric spheres, planes face-on and tilted,
// stacks of planes, tubes; and the refusals of bad input.
#include "common/visibility/view_figures.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "Eigen/Geometry"
#include "common/view/line_widths.h"
#include "common/view/view_sphere.h"
#include "gtest/gtest.h"
#include "test_meshes.h"

namespace clearflow::visibility {
namespace {

using testing::Sphere;
using testing::Square;
constexpr double kPi = std::numbers::pi;
constexpr int kW = 1024, kH = 768;
// The stated error of visible_area_fraction (view_figures.h) for a sphere of >= 100 px radius:
// the grazing clamp's ~0.5% low plus the pixel sampling of the outline.
constexpr double kSphereError = 0.015;

RayScene Build(const std::vector<const mesh::PolyData*>& items, const SceneOptions& options = {}) {
  std::vector<SceneItem> scene_items;
  for (size_t i = 0; i < items.size(); ++i) scene_items.push_back({"item" + std::to_string(i), items[i]});
  auto scene = RayScene::Build(scene_items, options);
  EXPECT_TRUE(scene.ok()) << scene.status();
  return std::move(*scene);
}

view::Camera LookingAt(float azimuth, float elevation, float distance, view::Projection projection) {
  view::Camera c;
  c.pivot = Eigen::Vector3f::Zero();
  c.azimuth_deg = azimuth;
  c.elevation_deg = elevation;
  c.distance = distance;
  c.projection = projection;
  return c;
}

// Image-plane half extents (at unit distance) of the default 30-degree camera at 4:3.
double HalfHeight() { return std::tan(15.0 * kPi / 180.0); }
double HalfWidth() { return HalfHeight() * kW / kH; }

// Two concentric spheres from outside, perspective, on the view axis. The visible part of a
// sphere of radius r seen from distance d is the cap inside the tangent cone: its height is
// r - r^2/d, so its area 2 pi r (r - r^2 / d) is the fraction (1 - r / d) / 2 of the sphere.
TEST(ViewFigures, ConcentricSpheresMatchTheClosedForms) {
  const float r_out = 1.0f, r_in = 0.5f, d = 5.0f;
  const mesh::PolyData outer = Sphere(Eigen::Vector3f::Zero(), r_out, 200, 400);
  const mesh::PolyData inner = Sphere(Eigen::Vector3f::Zero(), r_in, 100, 200);
  const RayScene scene = Build({&outer, &inner});
  auto f = ComputeViewFigures(scene, LookingAt(30, 20, d, view::Projection::kPerspective), kW, kH);
  ASSERT_TRUE(f.ok()) << f.status();

  const double expected_outer = 0.5 * (1 - r_out / d);
  EXPECT_NEAR(f->items[0].visible_area_fraction, expected_outer, kSphereError * expected_outer);
  EXPECT_EQ(f->items[1].visible_area_fraction, 0.0);  // never a first hit
  EXPECT_EQ(f->items[1].first_hit_pixels, 0.0);
  // The inner sphere is behind the outer one wherever it is crossed; never the reverse.
  EXPECT_EQ(f->items[1].occluded_fraction, 1.0);
  EXPECT_EQ(f->items[1].occluded_by[0], 1.0);
  EXPECT_EQ(f->items[0].occluded_fraction, 0.0);
  EXPECT_EQ(f->items[0].occluded_by[1], 0.0);

  // A centred sphere projects to a disc of radius tan(asin(r / d)) on the unit image plane.
  auto disc_pixels = [&](double r) {
    const double rho = std::tan(std::asin(r / d));
    return kPi * rho * rho / (4 * HalfWidth() * HalfHeight()) * kW * kH;
  };
  const double outer_px = disc_pixels(r_out), inner_px = disc_pixels(r_in);
  const double outline_px = 2 * kPi * std::sqrt(outer_px / kPi);  // pixels along the outline
  EXPECT_NEAR(f->covered_pixels, outer_px, outline_px);
  EXPECT_NEAR(f->coverage, outer_px / (kW * kH), outline_px / (kW * kH));
  EXPECT_NEAR(f->items[1].covered_pixels, inner_px, 2 * kPi * std::sqrt(inner_px / kPi));
  // Each sphere adds 2 crossings: 4 through both, 2 through the outer only.
  EXPECT_EQ(f->depth_complexity_max, 4.0);
  const double mean = 2 + 2 * inner_px / outer_px;
  EXPECT_NEAR(f->depth_complexity_mean, mean, 0.01 * mean);
  ASSERT_EQ(f->depth_complexity_histogram.size(), 5u);
  EXPECT_EQ(f->depth_complexity_histogram[1], 0.0);  // a closed surface is crossed an even number of times
  EXPECT_EQ(f->depth_complexity_histogram[3], 0.0);
  EXPECT_NEAR(f->depth_complexity_histogram[4] * kW * kH, inner_px, 2 * kPi * std::sqrt(inner_px / kPi));
  EXPECT_NEAR(f->items[0].area, 4 * kPi * r_out * r_out, 1e-3 * 4 * kPi);
}

// The same sphere seen by an orthographic camera: exactly half of it is visible.
TEST(ViewFigures, OrthographicSphereShowsHalfItsArea) {
  const mesh::PolyData sphere = Sphere(Eigen::Vector3f(0.2f, -0.1f, 0.3f), 1.0f, 200, 400);
  const RayScene scene = Build({&sphere});
  view::Camera camera = LookingAt(-70, 35, 5, view::Projection::kOrthographic);
  camera.pivot = Eigen::Vector3f(0.2f, -0.1f, 0.3f);
  camera.ortho_height = 2.5f;
  auto f = ComputeViewFigures(scene, camera, kW, kH);
  ASSERT_TRUE(f.ok()) << f.status();
  EXPECT_NEAR(f->items[0].visible_area_fraction, 0.5, kSphereError * 0.5);
  const double disc_px = kPi / (2.5 * 2.5 * kW / kH) * kW * kH;
  EXPECT_NEAR(f->covered_pixels, disc_px, 2 * kPi * std::sqrt(disc_px / kPi));
}

// A square face-on: coverage is its projected area over the image's, one layer everywhere, and
// all of it is seen. The perspective footprint (solid angle * t^2, cos^3 off the axis) is what
// makes the area come out right away from the image centre.
TEST(ViewFigures, PlaneFaceOnCoversItsProjectedArea) {
  const float side = 2, d = 5;
  // In the xz plane; the camera at azimuth 90 looks at it along -y.
  const mesh::PolyData plane = Square(Eigen::Vector3f::Zero(), Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitZ(),
                                      side, 8);
  const RayScene scene = Build({&plane});
  for (auto projection : {view::Projection::kPerspective, view::Projection::kOrthographic}) {
    SCOPED_TRACE(projection == view::Projection::kPerspective ? "perspective" : "orthographic");
    view::Camera camera = LookingAt(90, 0, d, projection);
    camera.ortho_height = 3;
    auto f = ComputeViewFigures(scene, camera, kW, kH);
    ASSERT_TRUE(f.ok()) << f.status();
    // Projected area / image area, both on the unit image plane (perspective) or in world units.
    const double image = projection == view::Projection::kPerspective
                             ? 4 * HalfWidth() * HalfHeight()
                             : double(camera.ortho_height) * camera.ortho_height * kW / kH;
    const double projected = projection == view::Projection::kPerspective ? (side / d) * (side / d) : side * side;
    const double expected = projected / image;
    const double side_px = std::sqrt(expected * kW * kH);
    EXPECT_NEAR(f->coverage, expected, 4 * side_px / (kW * kH));  // one outline of pixels
    EXPECT_EQ(f->depth_complexity_max, 1.0);  // shared edges and vertices are one crossing
    EXPECT_EQ(f->depth_complexity_mean, 1.0);
    EXPECT_NEAR(f->items[0].visible_area_fraction, 1.0, 4 / side_px);
  }
}

// Tilted by 60 degrees, a plane still shows all its area: the 1 / cos(theta) of the footprint.
TEST(ViewFigures, TiltedPlaneShowsAllItsArea) {
  const float a = float(60 * kPi / 180);
  const Eigen::Vector3f u(std::cos(a), std::sin(a), 0);  // turned about z away from face-on
  const mesh::PolyData plane = Square(Eigen::Vector3f::Zero(), u, Eigen::Vector3f::UnitZ(), 2, 4);
  const RayScene scene = Build({&plane});
  for (auto projection : {view::Projection::kPerspective, view::Projection::kOrthographic}) {
    view::Camera camera = LookingAt(90, 0, 5, projection);
    camera.ortho_height = 3;
    auto f = ComputeViewFigures(scene, camera, kW, kH);
    ASSERT_TRUE(f.ok()) << f.status();
    EXPECT_NEAR(f->items[0].visible_area_fraction, 1.0, 0.01);
    EXPECT_EQ(f->depth_complexity_max, 1.0);
  }
}

// k equal parallel squares face-on (orthographic): every covered pixel crosses all k, only the
// front one is seen, and each is hidden by all those in front of it.
TEST(ViewFigures, StackOfPlanesHasDepthComplexityK) {
  const int k = 5;
  std::vector<mesh::PolyData> planes;
  for (int i = 0; i < k; ++i)  // the camera at +y: plane 0 (largest y) is in front
    planes.push_back(Square(Eigen::Vector3f(0, 0.4f - 0.2f * float(i), 0), Eigen::Vector3f::UnitX(),
                            Eigen::Vector3f::UnitZ(), 2, 3));
  std::vector<const mesh::PolyData*> items;
  for (const auto& p : planes) items.push_back(&p);
  const RayScene scene = Build(items);
  view::Camera camera = LookingAt(90, 0, 5, view::Projection::kOrthographic);
  camera.ortho_height = 3;
  auto f = ComputeViewFigures(scene, camera, kW, kH);
  ASSERT_TRUE(f.ok()) << f.status();
  EXPECT_EQ(f->depth_complexity_max, double(k));
  EXPECT_EQ(f->depth_complexity_mean, double(k));
  ASSERT_EQ(f->depth_complexity_histogram.size(), size_t(k + 1));
  EXPECT_NEAR(f->depth_complexity_histogram[0] + f->depth_complexity_histogram[k], 1.0, 1e-12);
  EXPECT_NEAR(f->items[0].visible_area_fraction, 1.0, 0.01);
  for (int i = 0; i < k; ++i) {
    SCOPED_TRACE(i);
    if (i > 0) {
      EXPECT_EQ(f->items[size_t(i)].visible_area_fraction, 0.0);
    }
    EXPECT_EQ(f->items[size_t(i)].occluded_fraction, i > 0 ? 1.0 : 0.0);
    for (int j = 0; j < k; ++j) EXPECT_EQ(f->items[size_t(i)].occluded_by[size_t(j)], j < i ? 1.0 : 0.0);
  }
}

// A straight curve counts as the 8-sided tube the renderer draws: its area is the prism's, a
// ray across it crosses 2 layers; skipped, it leaves the scene.
TEST(ViewFigures, CurvesCountAsTheRenderersTubes) {
  mesh::PolyData curve;
  for (int i = 0; i <= 10; ++i) curve.points.push_back(Eigen::Vector3f(-1 + 0.2f * float(i), 0, 0));
  std::vector<int64_t> ids(11);
  for (int i = 0; i <= 10; ++i) ids[size_t(i)] = i;
  curve.AddLine(ids);
  const mesh::PolyData plane = Square(Eigen::Vector3f(0, -0.5f, 0), Eigen::Vector3f::UnitX(),
                                      Eigen::Vector3f::UnitZ(), 2, 2);
  const RayScene scene = Build({&curve, &plane});
  const std::vector<const mesh::PolyData*> both{&curve, &plane};
  const float width = view::AutomaticTubeWidth(view::SceneDiagonal(both));
  EXPECT_FLOAT_EQ(scene.tube_width(), width);
  const double r = 0.5 * width;
  EXPECT_NEAR(scene.item_area(0), 8 * 2 * r * std::sin(kPi / 8) * 2.0, 1e-4 * scene.item_area(0));
  view::Camera camera = LookingAt(90, 0, 5, view::Projection::kOrthographic);
  camera.ortho_height = 0.5f;  // the tube is ~5 px wide
  auto f = ComputeViewFigures(scene, camera, kW, kH);
  ASSERT_TRUE(f.ok()) << f.status();
  EXPECT_EQ(f->depth_complexity_max, 3.0);  // in and out of the tube, then the plane
  EXPECT_GT(f->items[1].occluded_by[0], 0.0);
  EXPECT_EQ(f->items[0].occluded_fraction, 0.0);

  SceneOptions skip;
  skip.curves = CurveMode::kSkip;
  const mesh::PolyData* only_plane[] = {&plane};
  std::vector<SceneItem> skipped{{"plane", only_plane[0]}};
  auto without = RayScene::Build(skipped, skip);
  ASSERT_TRUE(without.ok());
  auto g = ComputeViewFigures(*without, camera, kW, kH);
  ASSERT_TRUE(g.ok());
  EXPECT_EQ(g->depth_complexity_max, 1.0);
}

// Views spread over the sphere around a fitted sphere: each sees (1 - r / d) / 2 of it.
TEST(ViewFigures, MeanOverFibonacciViews) {
  const mesh::PolyData sphere = Sphere(Eigen::Vector3f::Zero(), 1.0f, 120, 240);
  const RayScene scene = Build({&sphere});
  std::vector<ViewFigures> views;
  view::Camera camera;
  camera.FitToBounds(scene.fit_lo(), scene.fit_hi(), float(kW) / kH);
  for (const view::ViewAngles& a : view::FibonacciViews(6)) {
    camera.azimuth_deg = a.azimuth_deg;
    camera.elevation_deg = a.elevation_deg;
    auto f = ComputeViewFigures(scene, camera, kW, kH);
    ASSERT_TRUE(f.ok());
    views.push_back(*f);
  }
  const ViewFigures mean = MeanFigures(views);
  const double expected = 0.5 * (1 - 1.0 / camera.distance);
  EXPECT_NEAR(mean.items[0].visible_area_fraction, expected, kSphereError * expected);
  EXPECT_DOUBLE_EQ(mean.depth_complexity_max, 2.0);
  double coverage = 0;
  for (const auto& v : views) coverage += v.coverage / 6;
  EXPECT_DOUBLE_EQ(mean.coverage, coverage);
}

TEST(ViewFigures, CancelledControlStops) {
  const mesh::PolyData sphere = Sphere(Eigen::Vector3f::Zero(), 1.0f, 20, 40);
  const RayScene scene = Build({&sphere});
  OperationControl control;
  control.Cancel();
  auto f = ComputeViewFigures(scene, LookingAt(0, 0, 5, view::Projection::kPerspective), 64, 48, nullptr, &control);
  EXPECT_EQ(f.status().code(), absl::StatusCode::kCancelled);
}

TEST(ViewFigures, DepthImageHoldsEachPixelsCrossings) {
  std::vector<mesh::PolyData> planes;
  for (int i = 0; i < 3; ++i)
    planes.push_back(Square(Eigen::Vector3f(0, -0.1f * float(i), 0), Eigen::Vector3f::UnitX(),
                            Eigen::Vector3f::UnitZ(), 1.0f + float(i), 1));
  const RayScene scene = Build({&planes[0], &planes[1], &planes[2]});
  view::Camera camera = LookingAt(90, 0, 5, view::Projection::kOrthographic);
  camera.ortho_height = 4;
  std::vector<uint16_t> depth;
  auto f = ComputeViewFigures(scene, camera, 400, 400, &depth);
  ASSERT_TRUE(f.ok());
  ASSERT_EQ(depth.size(), 400u * 400u);
  EXPECT_EQ(depth[200 * 400 + 200], 3);  // the centre crosses all three
  EXPECT_EQ(depth[200 * 400 + 200 + 75], 2);  // 0.75 from the centre: outside the smallest
  EXPECT_EQ(depth[200 * 400 + 200 + 125], 1);
  EXPECT_EQ(depth[0], 0);
}

absl::Status BuildStatus(const mesh::PolyData& g, const SceneOptions& options = {}) {
  const SceneItem items[] = {{"obj", &g}};
  return RayScene::Build(items, options).status();
}

TEST(RayScene, RefusesBadItemsNamingTheField) {
  mesh::PolyData plane = Square(Eigen::Vector3f::Zero(), Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitZ(), 1, 1);
  mesh::PolyData nan = plane;
  nan.points[2].y() = NAN;
  absl::Status s = BuildStatus(nan);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("items[0].points[2] is not finite"), std::string::npos) << s;

  mesh::PolyData points_only;
  points_only.points = {Eigen::Vector3f::Zero(), Eigen::Vector3f::Ones()};
  s = BuildStatus(points_only);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("items[0] 'obj' holds only points"), std::string::npos) << s;

  s = BuildStatus(mesh::PolyData{});
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("items[0] 'obj' is empty"), std::string::npos) << s;

  mesh::PolyData bad_index = plane;
  bad_index.triangles[1][2] = 99;
  s = BuildStatus(bad_index);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("triangles[1] uses point 99"), std::string::npos) << s;

  mesh::PolyData curve;
  curve.points = {Eigen::Vector3f::Zero(), Eigen::Vector3f::UnitX()};
  const int64_t ids[] = {0, 1};
  curve.AddLine(ids);
  SceneOptions skip;
  skip.curves = CurveMode::kSkip;
  s = BuildStatus(curve, skip);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("has only curves, and curves are skipped"), std::string::npos) << s;
  curve.points[1].x() = INFINITY;
  s = BuildStatus(curve);
  EXPECT_NE(s.message().find("items[0].points[1] is not finite"), std::string::npos) << s;

  SceneOptions bad_width;
  bad_width.tube_width = -1;
  curve.points[1].x() = 1;
  s = BuildStatus(curve, bad_width);
  EXPECT_NE(s.message().find("line_width must be finite and > 0"), std::string::npos) << s;

  EXPECT_EQ(RayScene::Build({}).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(RayScene, AllHitsAreSortedAndNameTheirItem) {
  const mesh::PolyData a = Square(Eigen::Vector3f(0, 1, 0), Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitZ(), 1, 2);
  const mesh::PolyData b = Sphere(Eigen::Vector3f::Zero(), 0.5f, 16, 32);
  const RayScene scene = Build({&b, &a});
  view::Ray ray{Eigen::Vector3f(0.01f, 5, 0.02f), -Eigen::Vector3f::UnitY(), 0, 100};
  std::vector<Hit> hits;
  scene.AllHits(ray, hits);
  ASSERT_EQ(hits.size(), 3u);
  EXPECT_EQ(hits[0].item, 1);
  EXPECT_NEAR(hits[0].t, 4, 1e-5);
  EXPECT_NEAR(std::abs(hits[0].normal.y()), 1, 1e-6);
  EXPECT_EQ(hits[1].item, 0);
  EXPECT_EQ(hits[2].item, 0);
  EXPECT_NEAR(hits[1].t, 4.5, 0.01);
  EXPECT_NEAR(hits[2].t, 5.5, 0.01);
  ray.t_far = 4.8f;  // the segment ends inside the sphere
  scene.AllHits(ray, hits);
  EXPECT_EQ(hits.size(), 2u);
  // Through the square's centre vertex, shared by 6 of its triangles: one crossing.
  const view::Ray at_vertex{Eigen::Vector3f(0, 5, 0), -Eigen::Vector3f::UnitY(), 0, 4.2f};
  scene.AllHits(at_vertex, hits);
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_EQ(hits[0].item, 1);
  ASSERT_TRUE(scene.FirstHit(at_vertex).has_value());
  EXPECT_EQ(scene.FirstHit(at_vertex)->item, 1);
  EXPECT_FALSE(scene.FirstHit(view::Ray{Eigen::Vector3f(3, 5, 0), -Eigen::Vector3f::UnitY(), 0, 100}));
}

TEST(RayScene, HitsNameTheirTriangleAndEveryHitKeepsEachOne) {
  // A 1 x 1 square of 2 x 2 quads (8 triangles) in y = 1, and a curve whose tube lies behind it.
  const mesh::PolyData a = Square(Eigen::Vector3f(0, 1, 0), Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitZ(), 1, 2);
  mesh::PolyData curve;
  curve.points = {Eigen::Vector3f(0.3f, -1, -1), Eigen::Vector3f(0.3f, -1, 1)};
  const int64_t ids[] = {0, 1};
  curve.AddLine(ids);
  const RayScene scene = Build({&a, &curve});
  // Through the inside of one triangle: its index, checked against the triangle's own corners.
  const view::Ray inside{Eigen::Vector3f(0.3f, 5, 0.1f), -Eigen::Vector3f::UnitY(), 0, 100};
  std::vector<Hit> hits;
  scene.EveryHit(inside, hits);
  ASSERT_EQ(hits.size(), 3u);  // the square, then the tube's near and far sides
  ASSERT_GE(hits[0].primitive, 0);
  ASSERT_LT(hits[0].primitive, int64_t(a.triangles.size()));
  const auto& t = a.triangles[size_t(hits[0].primitive)];
  const Eigen::Vector3f p(0.3f, 1, 0.1f);
  const Eigen::Vector3f p0 = a.points[size_t(t[0])], p1 = a.points[size_t(t[1])], p2 = a.points[size_t(t[2])];
  // p inside the triangle: the three sub-triangles' areas add up to the triangle's.
  const float whole = (p1 - p0).cross(p2 - p0).norm();
  const float parts = (p1 - p).cross(p2 - p).norm() + (p2 - p).cross(p0 - p).norm() + (p0 - p).cross(p1 - p).norm();
  EXPECT_NEAR(parts, whole, 1e-5f);
  EXPECT_EQ(hits[1].item, 1);
  EXPECT_EQ(hits[1].primitive, -1);  // a tube triangle
  EXPECT_EQ(hits[2].primitive, -1);
  ASSERT_TRUE(scene.FirstHit(inside).has_value());
  EXPECT_EQ(scene.FirstHit(inside)->primitive, hits[0].primitive);
  scene.AllHits(inside, hits);
  ASSERT_FALSE(hits.empty());
  EXPECT_EQ(hits[0].item, 0);
  EXPECT_GE(hits[0].primitive, 0);
  // Through the centre vertex, shared by 6 triangles (the diagonals of the 4 quads meet at the
  // centre in 2 of them): Embree's watertight test names at least one of them, and EveryHit
  // each named one once, all of them triangles at the centre.
  const view::Ray at_vertex{Eigen::Vector3f(0, 5, 0), -Eigen::Vector3f::UnitY(), 0, 4.2f};
  scene.EveryHit(at_vertex, hits);
  std::vector<int64_t> seen;
  for (const Hit& h : hits) seen.push_back(h.primitive);
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(std::adjacent_find(seen.begin(), seen.end()), seen.end());
  int64_t at_centre = 0;
  for (const auto& tri : a.triangles)
    for (int64_t v : tri)
      if (a.points[size_t(v)].isApprox(Eigen::Vector3f(0, 1, 0))) ++at_centre;
  EXPECT_GE(hits.size(), 1u);
  EXPECT_LE(int64_t(hits.size()), at_centre);
  for (const Hit& h : hits) {
    ASSERT_GE(h.primitive, 0);
    const auto& tri = a.triangles[size_t(h.primitive)];
    EXPECT_TRUE(std::any_of(tri.begin(), tri.end(), [&](int64_t v) {
      return a.points[size_t(v)].isApprox(Eigen::Vector3f(0, 1, 0));
    }));
  }
  scene.AllHits(at_vertex, hits);
  EXPECT_EQ(hits.size(), 1u);
}

}  // namespace
}  // namespace clearflow::visibility
