// BuildScene / BuildCamera / ImageSize without a GL context: items resolve to their session
// objects (lines to polylines, triangles to meshes, in item order), the styles map as the proto
// documents them (opacity 0 = opaque, colour maps by name, flat colours, colour by a scalar or a
// vector's magnitude over the data range or the given one, legends, line styles and widths),
// ribbons take their normals from the flow (velocity + vorticity) before a normals array, and
// every bad item is refused naming items[i] and the field.
#include "server/service/scene_builder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "common/math/curve_frames.h"

namespace clearflow::server {
namespace {

using namespace std::chrono_literals;
using render::Vec3f;

void ExpectError(const absl::Status& s, absl::StatusCode code,
                 std::initializer_list<std::string> parts) {
  EXPECT_EQ(s.code(), code) << s;
  for (const std::string& part : parts)
    EXPECT_NE(s.message().find(part), std::string::npos) << "'" << part << "' not in: " << s;
}

// Writes `n` 3-vectors f(k) into a new point array of `g`.
template <typename F>
void AddVectors(mesh::PolyData& g, const char* name, F f) {
  mesh::DataArray& a = g.PointArray(name, 3);
  for (size_t k = 0; k < g.points.size(); ++k) {
    const Vec3f v = f(k);
    for (int c = 0; c < 3; ++c) a.values[3 * k + size_t(c)] = v[c];
  }
}

// Two curves: a helix-like one of 6 points and one of a single point (a seed outside the domain,
// which draws nothing); "speed" = 10 k, and the vector arrays as asked.
mesh::PolyData Curves(bool flow, bool normals) {
  mesh::PolyData g;
  for (int k = 0; k < 7; ++k)
    g.points.emplace_back(std::cos(0.5f * float(k)), std::sin(0.5f * float(k)), 0.3f * float(k));
  const int64_t first[] = {0, 1, 2, 3, 4, 5};
  const int64_t second[] = {6};
  g.AddLine(first);
  g.AddLine(second);
  mesh::DataArray& speed = g.PointArray("speed", 1);
  for (size_t k = 0; k < g.points.size(); ++k) speed.values[k] = 10.0f * float(k);
  if (flow) {
    AddVectors(g, "velocity", [](size_t k) { return Vec3f(-std::sin(0.5f * k), std::cos(0.5f * k), 0.6f); });
    AddVectors(g, "vorticity", [](size_t k) { return Vec3f(0.0f, 0.0f, 1.0f + float(k)); });
  }
  if (normals) AddVectors(g, "normals", [](size_t) { return Vec3f(0.0f, 0.0f, 1.0f); });
  return g;
}

// A unit square of two triangles, q = x + 2y per point, optional normals, a 3-vector "u".
mesh::PolyData Square(bool normals) {
  mesh::PolyData g;
  g.points = {Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(1, 1, 0), Vec3f(0, 1, 0)};
  g.triangles = {{0, 1, 2}, {0, 2, 3}};
  mesh::DataArray& q = g.PointArray("q", 1);
  for (size_t k = 0; k < 4; ++k) q.values[k] = g.points[k].x() + 2 * g.points[k].y();
  AddVectors(g, "u", [](size_t k) { return Vec3f(3.0f * float(k), 4.0f * float(k), 0.0f); });
  if (normals) AddVectors(g, "normals", [](size_t) { return Vec3f(0.0f, 0.0f, -1.0f); });
  return g;
}

class SceneBuilderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    session_ = store_.Create(0s)->name;
    curves_ = *store_.AddObject(session_, "streamlines", "builtin/abc", Curves(true, true));
    normals_only_ = *store_.AddObject(session_, "streamlines", "builtin/abc", Curves(false, true));
    bare_ = *store_.AddObject(session_, "streamlines", "builtin/abc", Curves(false, false));
    square_ = *store_.AddObject(session_, "imported", "", Square(true));
    square_no_normals_ = *store_.AddObject(session_, "imported", "", Square(false));
  }

  RenderItems Items(std::initializer_list<std::string> objects) {
    RenderItems items;
    for (const std::string& o : objects) items.Add()->set_object(o);
    return items;
  }
  absl::StatusOr<render::Scene> Build(const RenderItems& items) {
    return BuildScene(store_, session_, items);
  }
  // The one-item scene of `object` styled by `style`.
  template <typename Style>
  absl::StatusOr<render::Scene> BuildStyled(const std::string& object, Style style) {
    RenderItems items = Items({object});
    style(*items.Mutable(0));
    return Build(items);
  }

  SessionStore store_{SessionStore::Options{}};
  std::string session_, curves_, normals_only_, bare_, square_, square_no_normals_;
};

TEST_F(SceneBuilderTest, ItemsResolveToTheirObjects) {
  auto scene = Build(Items({curves_, square_}));
  ASSERT_TRUE(scene.ok()) << scene.status();
  ASSERT_EQ(scene->polylines.size(), 1u);
  ASSERT_EQ(scene->meshes.size(), 1u);
  const render::Polylines& lines = scene->polylines[0];
  EXPECT_EQ(lines.name, curves_);
  ASSERT_EQ(lines.lines.size(), 1u) << "the one-point curve draws nothing";
  const mesh::PolyData g = Curves(true, true);
  ASSERT_EQ(lines.lines[0].size(), 6u);
  for (size_t k = 0; k < 6; ++k) EXPECT_EQ(lines.lines[0][k], g.points[k]);
  EXPECT_EQ(lines.coloring.color_map, render::ColorMapId::kYlOrRd) << "lines' default map";
  EXPECT_EQ(lines.style, render::LineStyle::kTube) << "LINE_STYLE_UNSPECIFIED = tube";
  EXPECT_TRUE(lines.scalars.empty()) << "no color_by: flat";

  const render::TriangleMesh& mesh = scene->meshes[0];
  EXPECT_EQ(mesh.name, square_);
  EXPECT_EQ(mesh.positions, Square(true).points);
  ASSERT_EQ(mesh.triangles.size(), 2u);
  EXPECT_EQ(mesh.triangles[1], (std::array<unsigned, 3>{0, 2, 3}));
  EXPECT_EQ(mesh.coloring.color_map, render::ColorMapId::kYlGnBu) << "surfaces' default map";
  ASSERT_EQ(mesh.normals.size(), 4u) << "a mesh's normals array is used";
  EXPECT_EQ(mesh.normals[2], Vec3f(0, 0, -1));
  EXPECT_TRUE(scene->legends.empty());

  auto without = Build(Items({square_no_normals_}));
  ASSERT_TRUE(without.ok());
  EXPECT_TRUE(without->meshes[0].normals.empty()) << "no array: the renderer computes them";
}

TEST_F(SceneBuilderTest, UnknownAndForeignObjectsNameTheItem) {
  ExpectError(Build(RenderItems()).status(), absl::StatusCode::kInvalidArgument,
              {"items must name at least one object"});
  ExpectError(Build(Items({square_, session_ + "/objects/999"})).status(),
              absl::StatusCode::kNotFound, {"items[1].object: ", "not found"});
  ExpectError(Build(Items({"no-such-name"})).status(), absl::StatusCode::kInvalidArgument,
              {"items[0].object: ", "must look like"});
  const std::string other = store_.Create(0s)->name;
  const std::string theirs = *store_.AddObject(other, "imported", "", Square(false));
  ExpectError(Build(Items({square_, theirs})).status(), absl::StatusCode::kInvalidArgument,
              {"items[1].object '" + theirs + "' is not in session " + session_});
  // Without a session the request may draw objects of any session it names.
  EXPECT_TRUE(BuildScene(store_, "", Items({square_, theirs})).ok());
  ExpectError(Build(Items({bare_ + "x"})).status(), absl::StatusCode::kNotFound, {"items[0]"});
}

TEST_F(SceneBuilderTest, NothingDrawableIsRefused) {
  mesh::PolyData dot;
  dot.points.emplace_back(0.0f, 0.0f, 0.0f);
  const int64_t one[] = {0};
  dot.AddLine(one);
  const std::string lonely = *store_.AddObject(session_, "streamlines", "", dot);
  ExpectError(Build(Items({lonely})).status(), absl::StatusCode::kInvalidArgument,
              {"no drawable geometry"});
}

TEST_F(SceneBuilderTest, ColorByUnknownArrayNamesTheItemAndTheArraysItHas) {
  ExpectError(BuildStyled(curves_, [](v1::RenderItem& i) { i.set_color_by("pressure"); }).status(),
              absl::StatusCode::kInvalidArgument,
              {"items[0].color_by: object '" + curves_ + "' has no point array 'pressure'",
               "it has: speed, velocity, vorticity, normals"});
  RenderItems items = Items({square_, curves_});
  items.Mutable(1)->set_color_by("q");  // q is the square's, not the curves'
  ExpectError(Build(items).status(), absl::StatusCode::kInvalidArgument, {"items[1].color_by"});
}

TEST_F(SceneBuilderTest, ColorByScalarsUsesTheValuesOverTheirRange) {
  auto scene = BuildStyled(square_, [](v1::RenderItem& i) {
    i.set_color_by("q");
    i.set_legend(true);
  });
  ASSERT_TRUE(scene.ok()) << scene.status();
  const render::Coloring& c = scene->meshes[0].coloring;
  EXPECT_EQ(c.scalars, (std::vector<float>{0, 1, 3, 2}));
  EXPECT_EQ(c.range_min, 0.0f);
  EXPECT_EQ(c.range_max, 3.0f);
  ASSERT_EQ(scene->legends.size(), 1u);
  EXPECT_EQ(scene->legends[0].title, "q");
  EXPECT_EQ(scene->legends[0].range_min, 0.0f);
  EXPECT_EQ(scene->legends[0].range_max, 3.0f);

  // A vector array colours by its magnitude (|(3k, 4k, 0)| = 5k); a given range wins.
  auto by_vector = BuildStyled(square_, [](v1::RenderItem& i) {
    i.set_color_by("u");
    i.add_range(-1);
    i.add_range(7.5);
  });
  ASSERT_TRUE(by_vector.ok()) << by_vector.status();
  EXPECT_EQ(by_vector->meshes[0].coloring.scalars, (std::vector<float>{0, 5, 10, 15}));
  EXPECT_EQ(by_vector->meshes[0].coloring.range_min, -1.0f);
  EXPECT_EQ(by_vector->meshes[0].coloring.range_max, 7.5f);

  // Lines carry their scalars per curve, as the curve's points do.
  auto lines = BuildStyled(curves_, [](v1::RenderItem& i) { i.set_color_by("speed"); });
  ASSERT_TRUE(lines.ok());
  ASSERT_EQ(lines->polylines[0].scalars.size(), 1u);
  EXPECT_EQ(lines->polylines[0].scalars[0], (std::vector<float>{0, 10, 20, 30, 40, 50}));
  EXPECT_EQ(lines->polylines[0].coloring.range_max, 60.0f) << "the range is the object's";

  ExpectError(BuildStyled(square_, [](v1::RenderItem& i) {
                i.set_color_by("q");
                i.add_range(1);
              }).status(),
              absl::StatusCode::kInvalidArgument, {"items[0].range must have 2 entries, got 1"});
}

TEST_F(SceneBuilderTest, OpacityZeroIsOpaqueAndOutsideZeroOneIsRefused) {
  EXPECT_EQ(BuildStyled(square_, [](v1::RenderItem&) {})->meshes[0].opacity, 1.0f);
  EXPECT_EQ(BuildStyled(square_, [](v1::RenderItem& i) { i.set_opacity(0.25); })->meshes[0].opacity,
            0.25f);
  EXPECT_EQ(
      BuildStyled(curves_, [](v1::RenderItem& i) { i.set_opacity(0.5); })->polylines[0].opacity,
      0.5f);
  for (double bad : {1.5, -0.1, std::numeric_limits<double>::quiet_NaN()}) {
    RenderItems items = Items({curves_, square_});
    items.Mutable(1)->set_opacity(bad);
    ExpectError(Build(items).status(), absl::StatusCode::kInvalidArgument,
                {"items[1].opacity must be in (0, 1]"});
  }
}

TEST_F(SceneBuilderTest, ColorMapsAndFlatColorsMapByName) {
  for (int m = 0; m < render::kNumColorMaps; ++m) {
    const auto id = static_cast<render::ColorMapId>(m);
    const std::string name(render::ColorMapName(id));
    auto scene = BuildStyled(square_, [&](v1::RenderItem& i) { i.set_color_map(name); });
    ASSERT_TRUE(scene.ok()) << name << ": " << scene.status();
    EXPECT_EQ(scene->meshes[0].coloring.color_map, id) << name;
  }
  ExpectError(BuildStyled(square_, [](v1::RenderItem& i) { i.set_color_map("Rainbow"); }).status(),
              absl::StatusCode::kInvalidArgument,
              {"items[0].color_map 'Rainbow' is unknown; known: Blues, Greens", "RdYlBu"});
  // Names are exact.
  ExpectError(BuildStyled(square_, [](v1::RenderItem& i) { i.set_color_map("greys"); }).status(),
              absl::StatusCode::kInvalidArgument, {"'greys' is unknown"});

  auto flat = BuildStyled(curves_, [](v1::RenderItem& i) {
    i.add_color(0.25), i.add_color(0.5), i.add_color(1.0);
  });
  ASSERT_TRUE(flat.ok());
  EXPECT_EQ(flat->polylines[0].coloring.flat_color, render::Rgba(0.25f, 0.5f, 1.0f, 1.0f));
  ExpectError(BuildStyled(curves_, [](v1::RenderItem& i) {
                i.add_color(0.25), i.add_color(0.5);
              }).status(),
              absl::StatusCode::kInvalidArgument, {"items[0].color must have 3 entries (RGB), got 2"});
}

TEST_F(SceneBuilderTest, LineStylesAndWidths) {
  // The scene size (bounding-box diagonal) sets the automatic widths.
  const mesh::PolyData g = Curves(true, true);
  Eigen::Vector3f lo = g.points[0], hi = g.points[0];
  for (const Vec3f& p : g.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const float size = (hi - lo).norm();
  auto width = [&](v1::LineStyle style, double line_width) {
    auto scene = BuildStyled(curves_, [&](v1::RenderItem& i) {
      i.set_line_style(style);
      i.set_line_width(line_width);
    });
    EXPECT_TRUE(scene.ok()) << scene.status();
    return scene.ok() ? std::pair{scene->polylines[0].style, scene->polylines[0].width}
                      : std::pair{render::LineStyle::kTube, 0.0f};
  };
  EXPECT_EQ(width(v1::LINE_STYLE_TUBE, 0), std::pair(render::LineStyle::kTube, size / 300.0f));
  EXPECT_EQ(width(v1::LINE_STYLE_RIBBON, 0), std::pair(render::LineStyle::kRibbon, size / 60.0f));
  EXPECT_EQ(width(v1::LINE_STYLE_LINE, 0), std::pair(render::LineStyle::kLitLine, 2.0f))
      << "lines are 2 px";
  EXPECT_EQ(width(v1::LINE_STYLE_LINE, 5), std::pair(render::LineStyle::kLitLine, 5.0f));
  EXPECT_EQ(width(v1::LINE_STYLE_TUBE, 0.125), std::pair(render::LineStyle::kTube, 0.125f));
  ExpectError(BuildStyled(curves_, [](v1::RenderItem& i) { i.set_line_style(v1::LineStyle(7)); })
                  .status(),
              absl::StatusCode::kInvalidArgument,
              {"items[0].line_style 7 is not one of TUBE (1), LINE (2), RIBBON (3)"});
}

TEST_F(SceneBuilderTest, RibbonsTwistWithTheVorticityElseFollowTheNormals) {
  auto ribbon = [](v1::RenderItem& i) { i.set_line_style(v1::LINE_STYLE_RIBBON); };
  const mesh::PolyData g = Curves(true, true);
  std::vector<Vec3f> line, velocity, vorticity;
  const mesh::DataArray* u = g.FindPointArray("velocity");
  const mesh::DataArray* w = g.FindPointArray("vorticity");
  for (size_t k = 0; k < 6; ++k) {
    line.push_back(g.points[k]);
    velocity.emplace_back(u->values[3 * k], u->values[3 * k + 1], u->values[3 * k + 2]);
    vorticity.emplace_back(w->values[3 * k], w->values[3 * k + 1], w->values[3 * k + 2]);
  }
  const std::vector<Vec3f> spun = math::StreamRibbonNormals(line, velocity, vorticity);

  // velocity + vorticity win over a normals array: the ribbon spins with the flow.
  auto with_flow = BuildStyled(curves_, ribbon);
  ASSERT_TRUE(with_flow.ok()) << with_flow.status();
  ASSERT_EQ(with_flow->polylines[0].normals.size(), 1u);
  EXPECT_EQ(with_flow->polylines[0].normals[0], spun);
  bool turns = false;  // the vorticity grows along the curve, so the normals are not all +z
  for (const Vec3f& n : spun) turns = turns || (n - Vec3f(0, 0, 1)).norm() > 1e-3f;
  EXPECT_TRUE(turns) << "the test's flow must make the two sources differ";

  // Without the flow arrays the normals array is used as given.
  auto with_normals = BuildStyled(normals_only_, ribbon);
  ASSERT_TRUE(with_normals.ok());
  ASSERT_EQ(with_normals->polylines[0].normals.size(), 1u);
  EXPECT_EQ(with_normals->polylines[0].normals[0], std::vector<Vec3f>(6, Vec3f(0, 0, 1)));

  // Neither: no normals (the renderer makes rotation-minimizing ones); and only ribbons use them.
  auto bare = BuildStyled(bare_, ribbon);
  ASSERT_TRUE(bare.ok());
  EXPECT_TRUE(bare->polylines[0].normals.empty());
  auto tube = BuildStyled(curves_, [](v1::RenderItem&) {});
  ASSERT_TRUE(tube.ok());
  EXPECT_TRUE(tube->polylines[0].normals.empty());
}

TEST(SceneCameraTest, ImageSizeDefaultsAndLimits) {
  EXPECT_EQ(*ImageSize(0, 0), std::pair(1024, 768));
  EXPECT_EQ(*ImageSize(320, 0), std::pair(320, 768));
  EXPECT_EQ(*ImageSize(8192, 8192), std::pair(8192, 8192));
  ExpectError(ImageSize(8193, 100).status(), absl::StatusCode::kInvalidArgument,
              {"width and height must be in [1, 8192], got 8193x100"});
}

TEST(SceneCameraTest, CameraIsFittedThenTurnedAndZoomed) {
  const std::pair<Vec3f, Vec3f> box{Vec3f(0, 0, 0), Vec3f(2, 2, 2)};
  v1::Camera c;
  c.set_azimuth_deg(40);
  c.set_elevation_deg(-20);
  auto fitted = BuildCamera(c, box, 400, 300);
  ASSERT_TRUE(fitted.ok()) << fitted.status();
  EXPECT_EQ(fitted->azimuth_deg, 40.0f);
  EXPECT_EQ(fitted->elevation_deg, -20.0f);
  EXPECT_TRUE(fitted->pivot.isApprox(Vec3f(1, 1, 1))) << "the scene centre";
  EXPECT_EQ(fitted->projection, render::Projection::kPerspective);
  c.set_zoom(2);
  auto zoomed = BuildCamera(c, box, 400, 300);
  EXPECT_FLOAT_EQ(zoomed->distance, fitted->distance / 2) << "zoom 2 = twice as close";
  c.set_zoom(1);
  EXPECT_FLOAT_EQ(BuildCamera(c, box, 400, 300)->distance, fitted->distance) << "0 = 1";
  c.mutable_pivot()->set_x(5);
  EXPECT_EQ(BuildCamera(c, box, 400, 300)->pivot, Vec3f(5, 0, 0));

  v1::Camera bad;
  bad.set_elevation_deg(90);
  ExpectError(BuildCamera(bad, box, 400, 300).status(), absl::StatusCode::kInvalidArgument,
              {"camera.elevation_deg in (-90, 90)"});
  bad.set_elevation_deg(0);
  bad.set_azimuth_deg(std::numeric_limits<double>::infinity());
  ExpectError(BuildCamera(bad, box, 400, 300).status(), absl::StatusCode::kInvalidArgument,
              {"camera.azimuth_deg must be finite"});
  bad.set_azimuth_deg(0);
  bad.set_zoom(-1);
  ExpectError(BuildCamera(bad, box, 400, 300).status(), absl::StatusCode::kInvalidArgument,
              {"camera.zoom must be in [1e-06, 1e+06] (0 = 1), got -1"});
}

// Per-vertex opacity: the transfer function of opacity_by at each vertex (q = x + 2y: 0, 1, 3,
// 2), clamped at the end points; a vector's magnitude by NAME_magnitude; bad points are refused.
TEST_F(SceneBuilderTest, OpacityByGivesEachVertexTheTransferFunctionsValue) {
  auto scene = BuildStyled(square_, [](v1::RenderItem& item) {
    item.set_opacity_by("q");
    for (double v : {1.0, 0.2, 3.0, 1.0}) item.add_opacity_points(v);  // (1, 0.2), (3, 1)
  });
  ASSERT_TRUE(scene.ok()) << scene.status();
  const std::vector<float>& a = scene->meshes[0].alphas;
  ASSERT_EQ(a.size(), 4u);
  EXPECT_FLOAT_EQ(a[0], 0.2f);  // q = 0, below the first point
  EXPECT_FLOAT_EQ(a[1], 0.2f);  // q = 1
  EXPECT_FLOAT_EQ(a[2], 1.0f);  // q = 3
  EXPECT_FLOAT_EQ(a[3], 0.6f);  // q = 2, halfway
  auto magnitude = BuildStyled(square_, [](v1::RenderItem& item) {
    item.set_color_by("u_magnitude");
    item.set_opacity_by("u_magnitude");
    for (double v : {0.0, 0.0, 15.0, 1.0}) item.add_opacity_points(v);
  });
  ASSERT_TRUE(magnitude.ok()) << magnitude.status();
  EXPECT_FLOAT_EQ(magnitude->meshes[0].alphas[1], 5.0f / 15.0f);  // |u| = 5 k
  EXPECT_FLOAT_EQ(magnitude->meshes[0].coloring.scalars[2], 10.0f);
  auto odd = BuildStyled(square_, [](v1::RenderItem& item) {
    item.set_opacity_by("q");
    item.add_opacity_points(1.0);
  });
  ExpectError(odd.status(), absl::StatusCode::kInvalidArgument, {"items[0].opacity_points"});
  auto unknown = BuildStyled(square_, [](v1::RenderItem& item) {
    item.set_opacity_by("nope");
    for (double v : {0.0, 1.0}) item.add_opacity_points(v);
  });
  ExpectError(unknown.status(), absl::StatusCode::kInvalidArgument, {"items[0].opacity_by", "nope"});
}

// A statistics object draws as one box plot per glyph point, standing on the surface along its
// normal, coloured by the mean, with the documented params (world units of the statistic).
TEST_F(SceneBuilderTest, StatisticsDrawAsBoxPlots) {
  mesh::PolyData g;
  g.points = {Vec3f(0, 0, 0), Vec3f(1, 0, 0)};
  g.verts = {0, 1};
  const float mean[] = {1, 3}, median[] = {1.5f, 3}, sd[] = {0.5f, 1}, q1[] = {0.5f, 2},
              q3[] = {2, 4};
  for (const auto& [name, values] : {std::pair{"mean", mean}, std::pair{"median", median},
                                     std::pair{"std_dev", sd}, std::pair{"q1", q1},
                                     std::pair{"q3", q3}}) {
    mesh::DataArray& a = g.PointArray(name, 1);
    a.values = {values[0], values[1]};
  }
  AddVectors(g, "normals", [](size_t) { return Vec3f(0.0f, 1.0f, 0.0f); });
  const std::string stats = *store_.AddObject(session_, "statistics", "", g);
  auto scene = Build(Items({stats}));
  ASSERT_TRUE(scene.ok()) << scene.status();
  ASSERT_EQ(scene->glyphs.size(), 1u);
  const render::GlyphSet& set = scene->glyphs[0];
  EXPECT_EQ(set.kind, render::GlyphKind::kBoxPlot);
  ASSERT_EQ(set.instances.size(), 2u);
  EXPECT_EQ(set.scalars, (std::vector<float>{1, 3}));
  // Range of the statistic 0.5 .. 4 (q1 of point 0, mean + sd and q3 of point 1).
  const float k = (set.instances[1].params[0]) / 1.0f;  // world length per unit = sigma_1's
  EXPECT_GT(k, 0);
  EXPECT_NEAR(set.instances[0].params[0], 0.5f * k, 1e-6f);
  EXPECT_NEAR(set.instances[0].params[1], 0.5f * k, 1e-6f);   // median - mean
  EXPECT_NEAR(set.instances[0].params[2], -0.5f * k, 1e-6f);  // q1 - mean
  EXPECT_NEAR(set.instances[0].params[3], 1.0f * k, 1e-6f);   // q3 - mean
  // Both stand along +y, the higher mean higher above its point.
  const Vec3f up0 = set.instances[0].rotation * Vec3f::UnitZ();
  EXPECT_NEAR(up0.y(), 1.0f, 1e-5f);
  const float h0 = set.instances[0].position.y(), h1 = set.instances[1].position.y();
  EXPECT_NEAR(h1 - h0, (3.0f - 1.0f) * k, 1e-5f);
  mesh::PolyData bad = g;
  bad.point_data.erase(bad.point_data.begin());  // no "mean"
  const std::string broken = *store_.AddObject(session_, "statistics", "", bad);
  ExpectError(Build(Items({broken})).status(), absl::StatusCode::kInvalidArgument, {"mean"});
}

}  // namespace
}  // namespace clearflow::server
