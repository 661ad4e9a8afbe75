// request_checks: what a Render / ComputeStreamlines message can get wrong on its own. Each
// bound the fuzzers showed missing (tests/fuzz/regressions/render_request) is refused with
// INVALID_ARGUMENT naming the field and the limit; the values just inside pass.
#include "server/service/request_checks.h"

#include <gtest/gtest.h>

#include "common/status/field_violation.h"

#include <functional>
#include <limits>
#include <string>

namespace clearflow::server {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

v1::RenderRequest Request(const std::function<void(v1::RenderRequest&)>& edit) {
  v1::RenderRequest r;
  r.add_items()->set_object("s/streamlines");
  edit(r);
  return r;
}

// OK, or INVALID_ARGUMENT whose message holds `part`.
void Expect(const v1::RenderRequest& r, const std::string& part) {
  const absl::Status s = CheckRenderRequest(r).status();
  if (part.empty()) {
    EXPECT_TRUE(s.ok()) << s;
    return;
  }
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
  EXPECT_NE(s.message().find(part), std::string::npos) << "'" << part << "' not in: " << s;
}

TEST(RequestChecksTest, ZoomIsZeroOrWithinItsBounds) {
  for (double ok : {0.0, kMinZoom, 1.0, 37.5, kMaxZoom})
    Expect(Request([&](auto& r) { r.mutable_camera()->set_zoom(ok); }), "");
  for (double bad : {-1.0, 1e-7, 1e7, 1e300, kInf, kNaN})
    Expect(Request([&](auto& r) { r.mutable_camera()->set_zoom(bad); }),
           "camera.zoom must be in [1e-06, 1e+06] (0 = 1), got ");
}

TEST(RequestChecksTest, PivotMustBeFiniteAndWithinRange) {
  Expect(Request([](auto& r) { r.mutable_camera()->mutable_pivot()->set_x(-1e30); }), "");
  for (double bad : {1e31, -kInf, kNaN})
    Expect(Request([&](auto& r) { r.mutable_camera()->mutable_pivot()->set_z(bad); }),
           "camera.pivot must have finite coordinates within +-1e+30");
}

TEST(RequestChecksTest, LineWidthIsZeroOrWithinItsBounds) {
  for (double ok : {0.0, kMinLineWidth, 0.01, 5.0, kMaxLineWidth})
    Expect(Request([&](auto& r) { r.mutable_items(0)->set_line_width(ok); }), "");
  for (double bad : {-1.0, 1e-13, 1e13, kInf, kNaN})
    Expect(Request([&](auto& r) { r.mutable_items(0)->set_line_width(bad); }),
           "items[0].line_width must be 0 (automatic) or in [1e-12, 1e+12], got ");
}

TEST(RequestChecksTest, ColourEntriesLieInZeroOne) {
  Expect(Request([](auto& r) {
           for (double c : {0.0, 0.5, 1.0}) r.mutable_items(0)->add_color(c);
         }),
         "");
  for (double bad : {-0.01, 1.5, kNaN})
    Expect(Request([&](auto& r) {
             for (double c : {0.0, bad, 1.0}) r.mutable_items(0)->add_color(c);
           }),
           "items[0].color[1] must be in [0, 1], got ");
}

TEST(RequestChecksTest, RangeEndsAreFiniteAndWithinRange) {
  Expect(Request([](auto& r) {
           r.mutable_items(0)->add_range(-1e30), r.mutable_items(0)->add_range(1e30);
         }),
         "");
  for (double bad : {1e40, kInf, kNaN})
    Expect(Request([&](auto& r) {
             r.mutable_items(0)->add_range(0), r.mutable_items(0)->add_range(bad);
           }),
           "items[0].range[1] must be finite and within +-1e+30, got ");
}

TEST(RequestChecksTest, OpacityStyleAndMapAreCheckedWithoutTheObject) {
  Expect(Request([](auto& r) { r.mutable_items(0)->set_opacity(kNaN); }),
         "items[0].opacity must be in (0, 1]");
  Expect(Request([](auto& r) { r.mutable_items(0)->set_line_style(v1::LineStyle(9)); }),
         "items[0].line_style 9 is not one of");
  Expect(Request([](auto& r) { r.mutable_items(0)->set_color_map("Jet"); }),
         "items[0].color_map 'Jet' is unknown");
  Expect(Request([](auto& r) { r.clear_items(); }), "items must name at least one object");
  Expect(Request([](auto& r) { r.set_png_level(10); }), "png_level must be in [0, 9]");
  Expect(Request([](auto& r) { r.set_width(9000); }), "width and height must be in [1, 8192]");
}

TEST(RequestChecksTest, PicksAreLimited) {
  Expect(Request([](auto& r) {
           for (int i = 0; i < kMaxPicks; ++i) r.add_pick();
         }),
         "");
  Expect(Request([](auto& r) {
           for (int i = 0; i <= kMaxPicks; ++i) r.add_pick();
         }),
         "pick holds 4097 pixels, above the limit of 4096");
}

TEST(RequestChecksTest, StreamlinesNeedFiniteSeedsAndValidParams) {
  v1::ComputeStreamlinesRequest r;
  EXPECT_EQ(CheckStreamlinesRequest(r).status().message(), "seeds must hold at least 1 point");
  v1::Vec3* seed = r.add_seeds();
  seed->set_x(1);
  absl::StatusOr<StreamlinesInput> in = CheckStreamlinesRequest(r);
  ASSERT_TRUE(in.ok()) << in.status();
  EXPECT_EQ(in->seeds.size(), 1u);
  EXPECT_EQ(in->seeds[0].x(), 1.0);
  seed->set_y(kNaN);
  const absl::Status nan_seed = CheckStreamlinesRequest(r).status();
  ASSERT_EQ(status::FieldViolationsOf(nan_seed).size(), 1u) << nan_seed;
  EXPECT_EQ(status::FieldViolationsOf(nan_seed)[0].field, "seeds[0].y") << nan_seed;
  seed->set_y(0);
  r.mutable_params()->set_step_size(-1);
  EXPECT_EQ(CheckStreamlinesRequest(r).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace clearflow::server
