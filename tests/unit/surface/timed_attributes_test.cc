#include "common/surface/timed_attributes.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/unit/integrate/test_fields.h"

namespace clearflow::surface {
namespace {

// u(p, t) = (x + t y, 2 t, z): trilinear in space and linear in time, so sampling between the
// steps t = 0 and t = 2 must reproduce it exactly at any point and time in between.
math::Vec3 Field(const math::Vec3& p, double t) { return {p.x() + t * p.y(), 2 * t, p.z()}; }

struct TwoSteps {
  std::shared_ptr<field::Snapshot> s0 = testing::SampleField(
      {9, 9, 9}, {0, 0, 0}, {0.25, 0.25, 0.25}, [](const math::Vec3& p) { return Field(p, 0); }, 0);
  std::shared_ptr<field::Snapshot> s2 = testing::SampleField(
      {9, 9, 9}, {0, 0, 0}, {0.25, 0.25, 0.25}, [](const math::Vec3& p) { return Field(p, 2); }, 2);
  TimedAttribute Attribute() const {
    return {"velocity_t", {0.0, 2.0}, {s0.get(), s2.get()}, {&s0->arrays[0], &s2->arrays[0]}};
  }
};

mesh::PolyData Points(std::vector<math::Vec3f> points) {
  mesh::PolyData m;
  m.points = std::move(points);
  return m;
}

TEST(TimedAttributes, LinearInTimeBetweenSteps) {
  TwoSteps f;
  const TimedAttribute a = f.Attribute();
  ASSERT_TRUE(CheckTimedAttribute(a).ok());
  for (double t : {0.0, 0.5, 1.3, 2.0}) {
    mesh::PolyData m = Points({{0.3f, 0.7f, 1.1f}, {1.9f, 0.1f, 0.4f}, {5.f, 0.f, 0.f}});
    SampleTimedAttributes(std::span(&a, 1), t, &m);
    const mesh::DataArray* out = m.FindPointArray("velocity_t");
    ASSERT_NE(out, nullptr);
    ASSERT_EQ(out->components, 3);
    for (int v = 0; v < 2; ++v) {
      const math::Vec3 expect = Field(m.points[size_t(v)].cast<double>(), t);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(out->values[size_t(3 * v + c)], expect[c], 1e-5);
    }
    EXPECT_TRUE(std::isnan(out->values[6])) << "a point outside the grid reads NaN";
  }
}

TEST(TimedAttributes, PerVertexTimesAndOutsideTheSteps) {
  TwoSteps f;
  const TimedAttribute a = f.Attribute();
  mesh::PolyData m = Points({{1, 1, 1}, {1, 1, 1}, {1, 1, 1}});
  const std::vector<double> times = {0.25, 1.75, 2.5};
  SampleTimedAttributes(std::span(&a, 1), times, &m);
  const mesh::DataArray* out = m.FindPointArray("velocity_t");
  ASSERT_NE(out, nullptr);
  EXPECT_NEAR(out->values[1], 2 * 0.25, 1e-6);
  EXPECT_NEAR(out->values[4], 2 * 1.75, 1e-6);
  EXPECT_TRUE(std::isnan(out->values[7])) << "t = 2.5 lies after the last step";
}

TEST(TimedAttributes, ReplacesAnArrayOfTheSameName) {
  TwoSteps f;
  TimedAttribute a = f.Attribute();
  a.name = "velocity";
  mesh::PolyData m = Points({{1, 1, 1}});
  m.PointArray("velocity", 3);
  SampleTimedAttributes(std::span(&a, 1), 1.0, &m);
  ASSERT_EQ(m.point_data.size(), 1u);
  EXPECT_NEAR(m.point_data[0].values[1], 2.0, 1e-6);
}

TEST(TimedAttributes, RejectsInconsistentSteps) {
  TwoSteps f;
  TimedAttribute a = f.Attribute();
  a.times = {2.0, 0.0};
  EXPECT_EQ(CheckTimedAttribute(a).code(), absl::StatusCode::kInvalidArgument);
  a = f.Attribute();
  a.arrays.pop_back();
  EXPECT_EQ(CheckTimedAttribute(a).code(), absl::StatusCode::kInvalidArgument);
  a = f.Attribute();
  a.steps.clear();
  a.times.clear();
  a.arrays.clear();
  EXPECT_EQ(CheckTimedAttribute(a).code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace clearflow::surface
