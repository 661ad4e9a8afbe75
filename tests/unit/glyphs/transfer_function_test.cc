#include "common/glyphs/transfer_function.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "common/status/field_violation.h"

namespace clearflow::glyphs {
namespace {

TEST(TransferFunction, PiecewiseLinearWithHeldEnds) {
  auto tf = TransferFunction::Make({{-1, 0.2}, {0, 0}, {2, 1}}, "tf");
  ASSERT_TRUE(tf.ok()) << tf.status();
  EXPECT_DOUBLE_EQ((*tf)(-5), 0.2);
  EXPECT_DOUBLE_EQ((*tf)(-1), 0.2);
  EXPECT_DOUBLE_EQ((*tf)(-0.5), 0.1);
  EXPECT_DOUBLE_EQ((*tf)(0), 0.0);
  EXPECT_DOUBLE_EQ((*tf)(0.5), 0.25);
  EXPECT_DOUBLE_EQ((*tf)(2), 1.0);
  EXPECT_DOUBLE_EQ((*tf)(100), 1.0);
  EXPECT_DOUBLE_EQ((*tf)(std::nan("")), 0.0);  // an invalid point is irrelevant
  auto one = TransferFunction::Make({{3, 0.7}}, "tf");
  ASSERT_TRUE(one.ok());
  EXPECT_DOUBLE_EQ((*one)(-1e9), 0.7);
}

TEST(TransferFunction, BadControlPointsNameTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    std::vector<ControlPoint> points;
    std::string field;
  };
  const std::vector<Case> cases = {
      {{}, "attributes[0].relevance"},
      {{{0, 0}, {0, 1}}, "attributes[0].relevance.points[1].value"},
      {{{1, 0}, {0, 1}}, "attributes[0].relevance.points[1].value"},
      {{{nan, 0}}, "attributes[0].relevance.points[0].value"},
      {{{0, 0}, {1, 1.5}}, "attributes[0].relevance.points[1].opacity"},
      {{{0, -0.1}}, "attributes[0].relevance.points[0].opacity"},
      {{{0, nan}}, "attributes[0].relevance.points[0].opacity"},
  };
  for (const Case& c : cases) {
    auto tf = TransferFunction::Make(c.points, "attributes[0].relevance");
    ASSERT_FALSE(tf.ok()) << c.field;
    EXPECT_EQ(tf.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_EQ(tf.status().message().find(c.field), 0u) << tf.status();
    const auto violations = status::FieldViolationsOf(tf.status());
    ASSERT_EQ(violations.size(), 1u) << tf.status();
    EXPECT_EQ(violations[0].field, c.field);
  }
}

}  // namespace
}  // namespace clearflow::glyphs
