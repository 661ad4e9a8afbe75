#include "common/glyphs/glyph_layout.h"

#include <cmath>

#include <gtest/gtest.h>

#include "common/analytic/analytic_flow.h"
#include "common/analytic/sampling.h"
#include "common/glyphs/presets.h"

namespace clearflow::glyphs {
namespace {

std::shared_ptr<const field::Snapshot> Abc(int n) {
  return std::make_shared<field::Snapshot>(
      analytic::SampleAnalyticFlow(*analytic::FindAnalyticFlow("abc"), {n, n, n}, 0.0));
}

TransferFunction Tf(std::vector<ControlPoint> points) { return *TransferFunction::Make(points, "tf"); }

TEST(GlyphLayout, WithoutPruningEachGlyphsOpacityIsTheTransferFunctionAtItsSample) {
  derived::DerivedFields fields(Abc(20));
  const TransferFunction tf = Tf({{0.5, 0}, {1.5, 1}});
  GlyphLayoutParams params;
  params.threshold = 1;
  params.stride = 2;
  params.attributes = {{GlyphAttribute::kVelocity, {"velocity_magnitude"}, tf, CoherencyMeasure::kBoth}};
  auto layout = ComputeGlyphLayout(fields, params);
  ASSERT_TRUE(layout.ok()) << layout.status();
  ASSERT_EQ(layout->attributes.size(), 1u);
  const AttributeSummary& a = layout->attributes[0];
  EXPECT_EQ(a.samples, 10 * 10 * 10);
  EXPECT_GT(a.relevant, 0);
  EXPECT_LT(a.relevant, a.samples);
  EXPECT_EQ(a.glyphs, a.relevant);
  EXPECT_EQ(a.covered_samples, a.relevant);
  const field::UniformGrid& grid = fields.snapshot()->grid;
  const field::PointArray& u = **fields.snapshot()->Velocity();
  for (const Glyph& g : layout->glyphs) {
    // The glyph sits on a sampled grid point and shows exactly its value.
    const math::Vec3 index = (g.position - grid.origin).cwiseQuotient(grid.spacing);
    const int64_t p = grid.Index(std::lround(index.x()), std::lround(index.y()), std::lround(index.z()));
    const float* v = u.Tuple(p);
    const double speed = math::Vec3(v[0], v[1], v[2]).norm();
    EXPECT_NEAR(g.opacity, tf(speed), 1e-6);
    EXPECT_NEAR(g.relevance, tf(speed), 1e-6);
    EXPECT_GT(g.opacity, 0);
    EXPECT_NEAR(g.magnitude, speed, 1e-5);
    EXPECT_EQ(g.samples, 1);
    EXPECT_NEAR(g.radius, grid.spacing.minCoeff(), 1e-12);  // half a 2-point step
  }
}

TEST(GlyphLayout, PruningKeepsEveryRelevantSampleAndReducesTheCount) {
  derived::DerivedFields fields(Abc(32));
  auto preset = PresetLayout("box", math::Vec3::UnitX(), fields, 1);
  ASSERT_TRUE(preset.ok()) << preset.status();
  ASSERT_EQ(preset->size(), 3u);
  GlyphLayoutParams params;
  params.attributes = *preset;
  params.threshold = 1;
  auto grid_layout = ComputeGlyphLayout(fields, params);
  params.threshold = 0.8;
  auto pruned = ComputeGlyphLayout(fields, params);
  ASSERT_TRUE(grid_layout.ok() && pruned.ok());
  for (int a = 0; a < 3; ++a) {
    const AttributeSummary& g = grid_layout->attributes[a];
    const AttributeSummary& p = pruned->attributes[a];
    EXPECT_EQ(p.relevant, g.relevant);
    EXPECT_EQ(p.covered_samples, p.relevant);
    EXPECT_GT(p.relevant, 0) << a;
    EXPECT_LT(p.glyphs, g.glyphs / 4) << a;  // the point of the technique
  }
  // Box preset: vorticity where Q > 0 and strain where Q < 0 never share a sample.
  EXPECT_LE(pruned->attributes[1].relevant + pruned->attributes[2].relevant,
            pruned->attributes[1].samples);
  int64_t samples = 0;
  for (const Glyph& g : pruned->glyphs) {
    EXPECT_GE(g.coherency, 0.8 - 1e-12);
    EXPECT_GT(g.radius, 0);
    samples += g.samples;
  }
  int64_t relevant = 0;
  for (const auto& a : pruned->attributes) relevant += a.relevant;
  EXPECT_EQ(samples, relevant);
}

TEST(GlyphLayout, ManifoldVelocityIsShownWhereItOpposesTheMainFlow) {
  derived::DerivedFields fields(Abc(16));
  auto preset = PresetLayout("manifold", math::Vec3(0, 0, 2), fields, 1);
  ASSERT_TRUE(preset.ok()) << preset.status();
  GlyphLayoutParams params;
  params.attributes = {(*preset)[0]};
  params.threshold = 1;
  auto layout = ComputeGlyphLayout(fields, params);
  ASSERT_TRUE(layout.ok());
  ASSERT_GT(layout->glyphs.size(), 0u);
  for (const Glyph& g : layout->glyphs) EXPECT_LT(g.value[2], 0) << "w must oppose +z";
}

TEST(GlyphLayout, BadParametersNameTheirField) {
  derived::DerivedFields fields(Abc(8));
  const TransferFunction tf = Tf({{0, 1}});
  auto check = [&](GlyphLayoutParams params, absl::string_view field) {
    auto layout = ComputeGlyphLayout(fields, params);
    ASSERT_FALSE(layout.ok()) << field;
    EXPECT_EQ(layout.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_EQ(layout.status().message().find(field), 0u) << layout.status();
  };
  GlyphLayoutParams good;
  good.attributes = {{GlyphAttribute::kVelocity, {"q"}, tf, CoherencyMeasure::kBoth}};
  ASSERT_TRUE(ComputeGlyphLayout(fields, good).ok());
  for (double tau : {-0.1, 1.5, std::nan("")}) {
    GlyphLayoutParams p = good;
    p.threshold = tau;
    check(p, "threshold");
  }
  GlyphLayoutParams p = good;
  p.stride = 0;
  check(p, "stride");
  p = good;
  p.max_radius = 0;
  check(p, "max_radius");
  p = good;
  p.attributes[0].detector.name = "lambda3";
  check(p, "attributes[0].detector");
  p = good;
  p.attributes[0].detector.name = "vorticity";  // a vector, not a detector
  check(p, "attributes[0].detector");
  p = good;
  p.attributes[0].detector = {"velocity_along", math::Vec3::Zero()};
  check(p, "attributes[0].detector.direction");
  p = good;
  p.attributes.push_back(p.attributes[0]);
  check(p, "attributes[1].attribute");
  EXPECT_FALSE(PresetLayout("tunnel", math::Vec3::UnitX(), fields, 1).ok());
  auto no_flow = PresetLayout("manifold", math::Vec3::Zero(), fields, 1);
  ASSERT_FALSE(no_flow.ok());
  EXPECT_EQ(no_flow.status().message().find("main_flow"), 0u);
  EXPECT_FALSE(GlyphAttributeFromName("pressure", "attribute").ok());
}

}  // namespace
}  // namespace clearflow::glyphs
