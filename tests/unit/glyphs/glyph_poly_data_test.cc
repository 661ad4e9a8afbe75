#include "common/glyphs/glyph_poly_data.h"

#include <gtest/gtest.h>

#include "common/io/vtp_reader.h"
#include "common/io/vtp_writer.h"

namespace clearflow::glyphs {
namespace {

std::vector<Glyph> ThreeGlyphs() {
  Glyph velocity;
  velocity.attribute = GlyphAttribute::kVelocity;
  velocity.position = {1, 2, 3};
  velocity.value = {0, 3, 4};
  velocity.magnitude = 5;
  velocity.radius = 0.5;
  velocity.opacity = 0.25;
  velocity.relevance = 0.3;
  velocity.coherency = 0.9;
  velocity.samples = 7;
  Glyph vorticity = velocity;
  vorticity.attribute = GlyphAttribute::kVorticity;
  vorticity.value = {0, 0, -2};
  Glyph strain = velocity;
  strain.attribute = GlyphAttribute::kStrain;
  strain.value = {1, 0, 0, 0, 3, 0, 0, 0, -4};  // major axis y
  return {velocity, vorticity, strain};
}

TEST(GlyphPolyData, OneVertexPerGlyphWithTheDocumentedArrays) {
  const mesh::PolyData poly = GlyphPolyData(ThreeGlyphs());
  ASSERT_EQ(poly.points.size(), 3u);
  EXPECT_EQ(poly.verts, (std::vector<int64_t>{0, 1, 2}));
  const mesh::DataArray* value = poly.FindPointArray("value");
  ASSERT_NE(value, nullptr);
  EXPECT_EQ(value->components, 9);  // strain present
  EXPECT_FLOAT_EQ(value->values[1], 3);
  EXPECT_FLOAT_EQ(value->values[9 + 2], -2);
  EXPECT_FLOAT_EQ(value->values[9 + 3], 0);  // a vector's padding
  const mesh::DataArray* direction = poly.FindPointArray("direction");
  ASSERT_NE(direction, nullptr);
  EXPECT_NEAR(direction->values[1], 0.6, 1e-6);
  EXPECT_NEAR(direction->values[5], -1, 1e-6);
  EXPECT_NEAR(std::abs(direction->values[7]), 1, 1e-6);  // strain: the major axis, y
  for (const char* name : {"attribute", "magnitude", "radius", "opacity", "relevance", "coherency", "samples"}) {
    ASSERT_NE(poly.FindPointArray(name), nullptr) << name;
    EXPECT_EQ(poly.FindPointArray(name)->components, 1) << name;
  }
  // Vectors only: 3 components.
  std::vector<Glyph> vectors = ThreeGlyphs();
  vectors.pop_back();
  EXPECT_EQ(GlyphPolyData(vectors).FindPointArray("value")->components, 3);
}

TEST(GlyphPolyData, RoundTripsThroughAVtpFile) {
  const std::vector<Glyph> glyphs = ThreeGlyphs();
  const std::string bytes = io::VtpBytes(GlyphPolyData(glyphs));
  EXPECT_NE(bytes.find("NumberOfVerts=\"3\""), std::string::npos);
  EXPECT_NE(bytes.find("<Verts>"), std::string::npos);
  auto poly = io::ParseVtp(bytes, "glyphs.vtp");
  ASSERT_TRUE(poly.ok()) << poly.status();
  EXPECT_EQ(poly->verts, (std::vector<int64_t>{0, 1, 2}));
  auto back = GlyphsFromPolyData(*poly);
  ASSERT_TRUE(back.ok()) << back.status();
  ASSERT_EQ(back->size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ((*back)[i].attribute, glyphs[i].attribute);
    EXPECT_EQ((*back)[i].value, glyphs[i].value);
    EXPECT_EQ((*back)[i].samples, 7);
    EXPECT_NEAR((*back)[i].opacity, 0.25, 1e-7);
    EXPECT_TRUE((*back)[i].position.isApprox(math::Vec3(1, 2, 3)));
  }
}

TEST(GlyphPolyData, AMissingArrayIsNamed) {
  mesh::PolyData poly = GlyphPolyData(ThreeGlyphs());
  poly.point_data.erase(poly.point_data.begin() + 1);  // "value"
  auto back = GlyphsFromPolyData(poly);
  ASSERT_FALSE(back.ok());
  EXPECT_NE(back.status().message().find("'value'"), std::string::npos);
}

}  // namespace
}  // namespace clearflow::glyphs
