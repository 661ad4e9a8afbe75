// proto_convert: request messages -> typed parameters. What goes in comes out (seed
// coordinates, explicit times, the ends of a start/end/count list, a seeding line's end
// points), zero fields take the documented defaults, and every bad value is refused with
// INVALID_ARGUMENT carrying a field violation at the field's path (what clients point at; the
// message says the same in English, and some checks below read it for the limit). (Not here: the
// kMaxSeeds limit; 10 million seed messages would take a gigabyte.)
#include "server/service/proto_convert.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "common/integrate/velocity_source.h"
#include "common/status/field_violation.h"
#include "common/surface/mesh_quality.h"
#include "common/surface/stream_surface.h"
#include "tests/unit/integrate/test_fields.h"

namespace clearflow::server {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

v1::Vec3 V(double x, double y, double z) {
  v1::Vec3 v;
  v.set_x(x), v.set_y(y), v.set_z(z);
  return v;
}

// The status is `code` and its message holds every one of `parts`.
void ExpectError(const absl::Status& s, absl::StatusCode code,
                 std::initializer_list<const char*> parts) {
  EXPECT_EQ(s.code(), code) << s;
  for (const char* part : parts)
    EXPECT_NE(s.message().find(part), std::string::npos) << "'" << part << "' not in: " << s;
}

// The status is INVALID_ARGUMENT and its (first) field violation names `field`.
void ExpectViolation(const absl::Status& s, const std::string& field) {
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
  const std::vector<status::FieldViolation> violations = status::FieldViolationsOf(s);
  ASSERT_EQ(violations.size(), 1u) << s;
  EXPECT_EQ(violations[0].field, field) << s;
  EXPECT_FALSE(violations[0].description.empty()) << s;
}

TEST(ProtoConvertTest, Vec3KeepsItsCoordinatesAndNamesTheFieldWhenNotFinite) {
  auto p = FromProto(V(1.25, -3.5, 1e-300), "seed_start");
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_EQ(p->x(), 1.25);
  EXPECT_EQ(p->y(), -3.5);
  EXPECT_EQ(p->z(), 1e-300);
  ExpectViolation(FromProto(V(kNaN, 0, 0), "seeds[3]").status(), "seeds[3].x");
  ExpectViolation(FromProto(V(0, kInf, 0), "seeds[3]").status(), "seeds[3].y");
  ExpectViolation(FromProto(V(0, 0, -kInf), "seeds[3]").status(), "seeds[3].z");
  ExpectError(FromProto(V(kNaN, 0, 0), "seeds[3]").status(), absl::StatusCode::kInvalidArgument,
              {"seeds[3]", "finite"});
}

TEST(ProtoConvertTest, ZeroIntegrationParamsAreTheDefaults) {
  auto p = FromProto(v1::IntegrationParams());
  ASSERT_TRUE(p.ok()) << p.status();
  const integrate::CurveParams defaults;
  EXPECT_EQ(p->integrator.method, integrate::Method::kRK4) << "INTEGRATOR_UNSPECIFIED = RK4";
  EXPECT_EQ(p->integrator.step_unit, integrate::StepUnit::kTime);
  EXPECT_EQ(p->direction, integrate::Direction::kForward);
  EXPECT_EQ(p->integrator.step_size, defaults.integrator.step_size);
  EXPECT_EQ(p->integrator.max_steps, defaults.integrator.max_steps);
  EXPECT_EQ(p->integrator.max_length, defaults.integrator.max_length);
  EXPECT_EQ(p->integrator.max_time, defaults.integrator.max_time);
  EXPECT_EQ(p->integrator.terminal_speed, defaults.integrator.terminal_speed);
}

TEST(ProtoConvertTest, IntegrationParamsArePassedThrough) {
  v1::IntegrationParams in;
  in.set_integrator(v1::INTEGRATOR_RK45);
  in.set_step_unit(v1::STEP_UNIT_LENGTH);
  in.set_direction(v1::DIRECTION_BOTH);
  in.set_step_size(0.02);
  in.set_max_steps(123);
  in.set_max_length(7.5);
  in.set_max_time(3.25);
  in.set_terminal_speed(1e-9);
  in.set_abs_tolerance(1e-8);
  in.set_rel_tolerance(1e-7);
  in.set_min_step_size(1e-4);
  in.set_max_step_size(0.25);
  auto p = FromProto(in);
  ASSERT_TRUE(p.ok()) << p.status();
  const integrate::IntegratorParams& ip = p->integrator;
  EXPECT_EQ(ip.method, integrate::Method::kRK45);
  EXPECT_EQ(ip.step_unit, integrate::StepUnit::kLength);
  EXPECT_EQ(p->direction, integrate::Direction::kBoth);
  EXPECT_EQ(ip.step_size, 0.02);
  EXPECT_EQ(ip.max_steps, 123);
  EXPECT_EQ(ip.max_length, 7.5);
  EXPECT_EQ(ip.max_time, 3.25);
  EXPECT_EQ(ip.terminal_speed, 1e-9);
  EXPECT_EQ(ip.abs_tolerance, 1e-8);
  EXPECT_EQ(ip.rel_tolerance, 1e-7);
  EXPECT_EQ(ip.min_step_size, 1e-4);
  EXPECT_EQ(ip.max_step_size, 0.25);

  in.set_direction(v1::DIRECTION_BACKWARD);
  EXPECT_EQ(FromProto(in)->direction, integrate::Direction::kBackward);
}

TEST(ProtoConvertTest, Rk45DefaultStepBoundsMakeRoomForTheInitialStep) {
  // An initial step outside the default [1e-5, 0.5] moves the default bound, not the step.
  v1::IntegrationParams in;
  in.set_integrator(v1::INTEGRATOR_RK45);
  in.set_step_size(2.0);
  auto big = FromProto(in);
  ASSERT_TRUE(big.ok()) << big.status();
  EXPECT_EQ(big->integrator.step_size, 2.0);
  EXPECT_GE(big->integrator.max_step_size, 2.0);
  in.set_step_size(1e-7);
  auto small = FromProto(in);
  ASSERT_TRUE(small.ok()) << small.status();
  EXPECT_LE(small->integrator.min_step_size, 1e-7);
  // A bound the client set is kept, and a step outside it is an error naming params.
  in.set_min_step_size(1e-3);
  ExpectError(FromProto(in).status(), absl::StatusCode::kInvalidArgument, {"params"});
}

TEST(ProtoConvertTest, BadIntegrationParamsNameTheField) {
  struct Case {
    void (*set)(v1::IntegrationParams&);
    const char* field;
  };
  const Case cases[] = {
      {[](v1::IntegrationParams& p) { p.set_step_size(-0.1); }, "params.step_size"},
      {[](v1::IntegrationParams& p) { p.set_step_size(kNaN); }, "params.step_size"},
      {[](v1::IntegrationParams& p) { p.set_max_length(-1); }, "params.max_length"},
      {[](v1::IntegrationParams& p) { p.set_max_time(kInf); }, "params.max_time"},
      {[](v1::IntegrationParams& p) { p.set_terminal_speed(-1e-3); }, "params.terminal_speed"},
      {[](v1::IntegrationParams& p) { p.set_abs_tolerance(kNaN); }, "params.abs_tolerance"},
      {[](v1::IntegrationParams& p) { p.set_rel_tolerance(-1); }, "params.rel_tolerance"},
      {[](v1::IntegrationParams& p) { p.set_min_step_size(-1); }, "params.min_step_size"},
      {[](v1::IntegrationParams& p) { p.set_max_step_size(kNaN); }, "params.max_step_size"},
      {[](v1::IntegrationParams& p) { p.set_integrator(v1::Integrator(99)); }, "params.integrator"},
      {[](v1::IntegrationParams& p) { p.set_step_unit(v1::StepUnit(7)); }, "params.step_unit"},
      {[](v1::IntegrationParams& p) { p.set_direction(v1::Direction(-2)); }, "params.direction"},
  };
  for (const Case& c : cases) {
    v1::IntegrationParams p;
    c.set(p);
    ExpectViolation(FromProto(p).status(), c.field);
  }
  v1::IntegrationParams unknown;
  unknown.set_integrator(v1::Integrator(99));
  ExpectError(FromProto(unknown).status(), absl::StatusCode::kInvalidArgument,
              {"params.integrator has unknown value 99"});
  v1::IntegrationParams rk45;  // an RK45 step outside [min, max]: Validate() names step_size
  rk45.set_integrator(v1::INTEGRATOR_RK45);
  rk45.set_step_size(0.1);
  rk45.set_max_step_size(0.05);
  ExpectViolation(FromProto(rk45).status(), "params.step_size");
  v1::IntegrationParams too_many;
  too_many.set_max_steps(uint32_t(integrate::kMaxStepsLimit) + 1);
  ExpectError(FromProto(too_many).status(), absl::StatusCode::kInvalidArgument,
              {"params.max_steps must be <= 1000000", "1000001"});
  ExpectViolation(FromProto(too_many).status(), "params.max_steps");
  too_many.set_max_steps(uint32_t(integrate::kMaxStepsLimit));
  EXPECT_TRUE(FromProto(too_many).ok()) << "the limit itself is allowed";
}

TEST(ProtoConvertTest, SeedsComeOutAsTheyWentIn) {
  google::protobuf::RepeatedPtrField<v1::Vec3> seeds;
  for (int i = 0; i < 5; ++i) *seeds.Add() = V(i * 0.1, -i * 1e10, 1.0 / (i + 1));
  auto out = SeedsFromProto(seeds, "seeds");
  ASSERT_TRUE(out.ok()) << out.status();
  ASSERT_EQ(out->size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ((*out)[size_t(i)].x(), seeds[i].x());
    EXPECT_EQ((*out)[size_t(i)].y(), seeds[i].y());
    EXPECT_EQ((*out)[size_t(i)].z(), seeds[i].z());
  }
}

TEST(ProtoConvertTest, BadSeedsNameTheFieldAndTheIndex) {
  google::protobuf::RepeatedPtrField<v1::Vec3> seeds;
  ExpectError(SeedsFromProto(seeds, "seeds").status(), absl::StatusCode::kInvalidArgument,
              {"seeds must hold at least 1 point"});
  for (int i = 0; i < 4; ++i) *seeds.Add() = V(0, 0, i == 2 ? kNaN : 0);
  ExpectViolation(SeedsFromProto(seeds, "rake").status(), "rake[2].z");
}

TEST(ProtoConvertTest, SeedTimeDefaultsToTheStartAndStaysInTheRange) {
  const TimeRange unsteady{2.0, 5.0, false};
  EXPECT_EQ(*SeedTime(false, 0.0, unsteady), 2.0) << "unset: the dataset's first time";
  EXPECT_EQ(*SeedTime(true, 3.5, unsteady), 3.5);
  EXPECT_EQ(*SeedTime(true, 5.0, unsteady), 5.0) << "the range is closed";
  ExpectError(SeedTime(true, 5.5, unsteady).status(), absl::StatusCode::kInvalidArgument,
              {"seed_time = 5.5", "outside", "[2, 5]"});
  ExpectError(SeedTime(true, kNaN, unsteady).status(), absl::StatusCode::kInvalidArgument,
              {"seed_time must be finite"});
  ExpectViolation(SeedTime(true, 5.5, unsteady).status(), "seed_time");
  const TimeRange steady{0.0, 0.0, true};
  EXPECT_EQ(*SeedTime(true, -40.0, steady), -40.0) << "a steady field answers any time";
  EXPECT_FALSE(SeedTime(true, kInf, steady).ok());
}

TEST(ProtoConvertTest, ExplicitTimesComeOutAsTheyWentIn) {
  const TimeRange range{0.0, 10.0, false};
  v1::TimeList list;
  for (double t : {0.0, 0.5, 3.25, 10.0}) list.add_times(t);
  auto times = TimesFromProto(list, "output_times", range);
  ASSERT_TRUE(times.ok()) << times.status();
  EXPECT_EQ(*times, (std::vector<double>{0.0, 0.5, 3.25, 10.0}));
}

TEST(ProtoConvertTest, StartEndCountIsEvenlySpacedAndEndsExactlyAtTheEnd) {
  const TimeRange range{0.1, 0.7, false};
  v1::TimeList list;
  list.set_start(0.1);
  list.set_end(0.7);
  list.set_count(7);
  auto times = TimesFromProto(list, "release_times", range);
  ASSERT_TRUE(times.ok()) << times.status();
  ASSERT_EQ(times->size(), 7u);
  EXPECT_EQ(times->front(), 0.1);
  EXPECT_EQ(times->back(), 0.7) << "exactly the end: no rounding past the range";
  for (size_t k = 0; k < times->size(); ++k) EXPECT_NEAR((*times)[k], 0.1 + 0.1 * double(k), 1e-12);
  list.set_count(1);
  list.set_end(0.1);
  EXPECT_EQ(*TimesFromProto(list, "release_times", range), std::vector<double>{0.1});
}

TEST(ProtoConvertTest, BadTimeListsNameTheFieldPath) {
  const TimeRange range{0.0, 1.0, false};
  {
    v1::TimeList both;
    both.add_times(0.5);
    both.set_count(3);
    ExpectError(TimesFromProto(both, "output_times", range).status(),
                absl::StatusCode::kInvalidArgument, {"output_times: give either times"});
  }
  {
    v1::TimeList none;
    ExpectError(TimesFromProto(none, "release_times", range).status(),
                absl::StatusCode::kInvalidArgument, {"release_times is required"});
  }
  {
    v1::TimeList not_increasing;
    for (double t : {0.1, 0.3, 0.3}) not_increasing.add_times(t);
    ExpectError(TimesFromProto(not_increasing, "output_times", range).status(),
                absl::StatusCode::kInvalidArgument,
                {"output_times must increase", "output_times[2] = 0.3"});
    ExpectViolation(TimesFromProto(not_increasing, "output_times", range).status(),
                    "output_times[2]");
  }
  {
    v1::TimeList outside;
    for (double t : {0.1, 1.5}) outside.add_times(t);
    ExpectError(TimesFromProto(outside, "output_times", range).status(),
                absl::StatusCode::kInvalidArgument, {"output_times[1] = 1.5", "outside"});
  }
  {
    v1::TimeList nan_time;
    nan_time.add_times(kNaN);
    ExpectError(TimesFromProto(nan_time, "output_times", range).status(),
                absl::StatusCode::kInvalidArgument, {"output_times[0] must be finite"});
  }
  {
    v1::TimeList backwards;
    backwards.set_start(0.8);
    backwards.set_end(0.2);
    backwards.set_count(3);
    ExpectError(TimesFromProto(backwards, "output_times", range).status(),
                absl::StatusCode::kInvalidArgument,
                {"output_times.end must be > output_times.start"});
    ExpectViolation(TimesFromProto(backwards, "output_times", range).status(), "output_times.end");
  }
  {
    v1::TimeList late_start;
    late_start.set_start(-1);
    late_start.set_end(0.5);
    late_start.set_count(3);
    ExpectError(TimesFromProto(late_start, "output_times", range).status(),
                absl::StatusCode::kInvalidArgument, {"output_times.start = -1", "outside"});
    ExpectViolation(TimesFromProto(late_start, "output_times", range).status(),
                    "output_times.start");
  }
  {
    v1::TimeList too_many;
    too_many.set_start(0);
    too_many.set_end(1);
    too_many.set_count(kMaxFamilyTimes + 1);
    ExpectError(TimesFromProto(too_many, "output_times", range).status(),
                absl::StatusCode::kInvalidArgument, {"output_times.count must be <= 10000"});
    v1::TimeList long_list;
    for (int i = 0; i <= kMaxFamilyTimes; ++i) long_list.add_times(double(i) / 20000.0);
    ExpectError(TimesFromProto(long_list, "output_times", range).status(),
                absl::StatusCode::kInvalidArgument, {"above the limit of 10000"});
    ExpectViolation(TimesFromProto(long_list, "output_times", range).status(),
                    "output_times.times");
  }
  EXPECT_TRUE(CheckOutputsAfter({0.5, 0.6}, 0.5, "release_times[0]").ok());
  ExpectError(CheckOutputsAfter({0.4, 0.6}, 0.5, "release_times[0]"),
              absl::StatusCode::kInvalidArgument, {"output_times[0] = 0.4", "release_times[0] = 0.5"});
}

TEST(ProtoConvertTest, SeedLineIsSampledFromStartToEnd) {
  auto line = SeedLineFromProto(V(1, 2, 3), V(4, 2, 3), 4);
  ASSERT_TRUE(line.ok()) << line.status();
  ASSERT_EQ(line->points.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(line->points[size_t(i)].x(), 1.0 + i, 1e-12);
    EXPECT_EQ(line->points[size_t(i)].y(), 2.0);
    EXPECT_EQ(line->points[size_t(i)].z(), 3.0);
  }
  EXPECT_NEAR(line->curve.Length(), 3.0, 1e-12);
  EXPECT_EQ(SeedLineFromProto(V(0, 0, 0), V(1, 0, 0), 0)->points.size(), 100u)
      << "0 = the default of 100 particles (surfaces then fit it: FitSeedLineToFronts)";
}

TEST(ProtoConvertTest, BadSeedLinesNameTheField) {
  ExpectViolation(SeedLineFromProto(V(kNaN, 0, 0), V(1, 0, 0), 10).status(), "seed_start.x");
  ExpectViolation(SeedLineFromProto(V(0, 0, 0), V(1, kInf, 0), 10).status(), "seed_end.y");
  ExpectError(SeedLineFromProto(V(0, 0, 0), V(1, 0, 0), 1).status(),
              absl::StatusCode::kInvalidArgument, {"seed_points must be in [2, 1000000], got 1"});
  ExpectViolation(SeedLineFromProto(V(0, 0, 0), V(1, 0, 0), 2'000'000).status(), "seed_points");
  ExpectError(SeedLineFromProto(V(1, 1, 1), V(1, 1, 1), 10).status(),
              absl::StatusCode::kInvalidArgument, {"seed_start and seed_end must differ"});
  ExpectViolation(SeedLineFromProto(V(1, 1, 1), V(1, 1, 1), 10).status(), "seed_end");
}

FrontExtent ArcLength(double amount) {
  v1::ComputeStreamSurfaceRequest request;
  request.set_arc_length(amount);
  return FrontExtentOf(request);
}
FrontExtent IntegrationTime(double amount) {
  v1::ComputePathSurfaceRequest request;
  request.set_integration_time(amount);
  return FrontExtentOf(request);
}

TEST(ProtoConvertTest, FrontParamsFollowTheFrontExtent) {
  auto line = SeedLineFromProto(V(0, 0, 0), V(1, 0, 0), 11);
  ASSERT_TRUE(line.ok());
  v1::IntegrationParams params;
  auto arc = FrontParams(params, ArcLength(2.5), line->curve);
  ASSERT_TRUE(arc.ok()) << arc.status();
  EXPECT_EQ(arc->front_advance, surface::FrontAdvance::kArcLength);
  EXPECT_EQ(arc->front_step_length, 0.05) << "step 0 = 0.05";
  EXPECT_EQ(arc->max_length, 2.5);
  EXPECT_EQ(arc->integrator.step_unit, integrate::StepUnit::kLength);
  EXPECT_NEAR(arc->max_edge_length, 0.1, 1e-12) << "the seeding line's initial spacing";

  params.set_step_size(0.2);
  auto time = FrontParams(params, IntegrationTime(4.0), line->curve);
  ASSERT_TRUE(time.ok()) << time.status();
  EXPECT_EQ(time->front_advance, surface::FrontAdvance::kTime);
  EXPECT_EQ(time->front_step_time, 0.2);
  EXPECT_EQ(time->max_time, 4.0);
  EXPECT_EQ(time->integrator.step_size, 0.2);
}

TEST(ProtoConvertTest, BadFrontParamsNameTheField) {
  auto line = SeedLineFromProto(V(0, 0, 0), V(1, 0, 0), 11);
  ASSERT_TRUE(line.ok());
  v1::IntegrationParams params;
  for (double amount : {0.0, -1.0, kNaN, kInf}) {
    ExpectViolation(FrontParams(params, IntegrationTime(amount), line->curve).status(),
                    "integration_time");
    ExpectViolation(FrontParams(params, ArcLength(amount), line->curve).status(), "arc_length");
  }
  ExpectError(FrontParams(params, ArcLength(-1), line->curve).status(),
              absl::StatusCode::kInvalidArgument, {"arc_length (how far the front advances)"});
  ExpectViolation(
      FrontParams(params, FrontExtentOf(v1::ComputeStreamSurfaceRequest()), line->curve).status(),
      "arc_length");  // neither member of the oneof set
  // 2e6 / 0.05 fronts: above the limit.
  ExpectViolation(FrontParams(params, ArcLength(2e6), line->curve).status(), "arc_length");
  params.set_direction(v1::DIRECTION_BOTH);
  ExpectViolation(FrontParams(params, IntegrationTime(1.0), line->curve).status(),
                  "params.direction");
  params.set_direction(v1::DIRECTION_FORWARD);
  params.set_step_size(-3);
  ExpectViolation(FrontParams(params, IntegrationTime(1.0), line->curve).status(),
                  "params.step_size");
}

TEST(ProtoConvertTest, DefaultSeedPointsMakeTheSeedSpacingTheFrontSpacing) {
  EXPECT_EQ(SeedPointsForSpacing(0.016, 0.001), 17);
  EXPECT_EQ(SeedPointsForSpacing(1.0, 0.3), 4) << "round(3.33) + 1";
  EXPECT_EQ(SeedPointsForSpacing(10.0, 0.001), kMaxAutoSeedPoints) << "capped";
  EXPECT_EQ(SeedPointsForSpacing(1e-6, 0.05), 2) << "at least the two ends";
  for (double bad : {0.0, -1.0, kNaN, kInf})
    EXPECT_EQ(SeedPointsForSpacing(1.0, bad), kDefaultSeedPoints) << bad;
}

// A square duct |y|, |z| <= 0.01 with the laminar-like profile u = (1 - (y/a)^2)(1 - (z/a)^2)
// along x, on a 0.001 grid (the nodes carry the profile exactly in float32 to 1e-7).
integrate::SteadyVelocitySource Duct() {
  constexpr double a = 0.01;
  auto s = testing::SampleField({51, 21, 21}, {0, -a, -a}, {0.001, 0.001, 0.001},
                                [](const math::Vec3& p) {
                                  const double y = p.y() / a, z = p.z() / a;
                                  return math::Vec3((1 - y * y) * (1 - z * z), 0, 0);
                                });
  return *integrate::SteadyVelocitySource::Make(std::move(s));
}

// The duct's seeding line across the flow, 0.016 long, fronts 0.001 apart: with 100
// particles the median smallest angle is 4.6 degrees (3.3 in a real duct flow); fitted, 17
// particles make square cells, two 45-degree triangles each (measured: median 45, 1st
// percentile 26.6).
TEST(ProtoConvertTest, FittedSeedLinesGiveNearSquareCells) {
  const integrate::SteadyVelocitySource duct = Duct();
  const v1::Vec3 a = V(0.002, -0.008, 0), b = V(0.002, 0.008, 0);
  v1::IntegrationParams step;
  step.set_step_size(0.001);
  double median_angle[2] = {0, 0};  // 100 particles, fitted
  for (int fitted = 0; fitted < 2; ++fitted) {
    auto line = SeedLineFromProto(a, b, fitted ? 0 : 100);
    ASSERT_TRUE(line.ok()) << line.status();
    auto params = FrontParams(step, ArcLength(0.04), line->curve);
    ASSERT_TRUE(params.ok()) << params.status();
    auto used = FitSeedLineToFronts(fitted ? 0 : 100, duct, &*line, &*params);
    ASSERT_TRUE(used.ok()) << used.status();
    EXPECT_EQ(*used, fitted ? 17 : 100);
    EXPECT_EQ(line->curve.Samples(), *used);
    EXPECT_EQ(line->points.size(), size_t(*used));
    EXPECT_NEAR(params->max_edge_length, fitted ? 0.001 : 0.016 / 99, 1e-12)
        << "the target edge is the seed spacing";
    auto s = surface::StreamSurface(duct, line->curve, *params);
    ASSERT_TRUE(s.ok()) << s.status();
    const surface::MeshQuality q = surface::ComputeQuality(s->mesh, params->max_edge_length);
    median_angle[fitted] = q.angle_median_deg;
    if (fitted) {
      EXPECT_GT(q.angle_median_deg, 35.0);
      EXPECT_GT(q.angle_p01_deg, 25.0);
    }
  }
  EXPECT_LT(median_angle[0], 6.0) << "the slivers a fixed 100 gave";
}

// Time fronts: the front spacing is the step times the median speed along the line. On the
// duct's line y = -0.008 + 0.0005 i (i = 0..32), the median of 1 - (y/a)^2 is at |y| = 0.004:
// 0.84, so 0.016 / 0.00084 + 1 = 20 particles.
TEST(ProtoConvertTest, TimeFrontsFitTheSeedLineToTheMedianSpeed) {
  const integrate::SteadyVelocitySource duct = Duct();
  const v1::Vec3 a = V(0.002, -0.008, 0), b = V(0.002, 0.008, 0);
  v1::IntegrationParams step;
  step.set_step_size(0.001);
  auto line = SeedLineFromProto(a, b, 0);
  ASSERT_TRUE(line.ok());
  auto params = FrontParams(step, IntegrationTime(0.03), line->curve);
  ASSERT_TRUE(params.ok()) << params.status();
  EXPECT_NEAR(FrontSpacing(*params, line->curve, duct), 0.001 * 0.84, 1e-9);
  auto used = FitSeedLineToFronts(0, duct, &*line, &*params);
  ASSERT_TRUE(used.ok());
  EXPECT_EQ(*used, 20);
  EXPECT_NEAR(params->max_edge_length, 0.016 / 19, 1e-12);
  // A line outside the data has no speeds: the fixed default.
  const v1::Vec3 c = V(5, 5, 5), d = V(6, 5, 5);
  auto outside = SeedLineFromProto(c, d, 0);
  ASSERT_TRUE(outside.ok());
  EXPECT_TRUE(std::isnan(FrontSpacing(*params, outside->curve, duct)));
  auto fallback = FitSeedLineToFronts(0, duct, &*outside, &*params);
  ASSERT_TRUE(fallback.ok());
  EXPECT_EQ(*fallback, kDefaultSeedPoints);
  // An explicit count is kept, and so is the target edge.
  auto explicit_line = SeedLineFromProto(a, b, 7);
  ASSERT_TRUE(explicit_line.ok());
  params->max_edge_length = 0.123;
  auto kept = FitSeedLineToFronts(7, duct, &*explicit_line, &*params);
  ASSERT_TRUE(kept.ok());
  EXPECT_EQ(*kept, 7);
  EXPECT_EQ(explicit_line->points.size(), 7u);
  EXPECT_EQ(params->max_edge_length, 0.123);
}

TEST(ProtoConvertTest, PatchKeepsItsVectorsAndDefaultsTheResolution) {
  v1::ComputeTimeSurfacesRequest r;
  *r.mutable_origin() = V(1, 2, 3);
  *r.mutable_edge_p() = V(0.5, 0, 0);
  *r.mutable_edge_q() = V(0, 0, 2);
  r.set_res_q(7);
  auto patch = PatchFromProto(r);
  ASSERT_TRUE(patch.ok()) << patch.status();
  EXPECT_EQ(patch->origin, math::Vec3(1, 2, 3));
  EXPECT_EQ(patch->edge_p, math::Vec3(0.5, 0, 0));
  EXPECT_EQ(patch->edge_q, math::Vec3(0, 0, 2));
  EXPECT_EQ(patch->res_p, 20) << "0 = 20";
  EXPECT_EQ(patch->res_q, 7);
}

TEST(ProtoConvertTest, BadPatchesNameTheField) {
  auto good = [] {
    v1::ComputeTimeSurfacesRequest r;
    *r.mutable_edge_p() = V(1, 0, 0);
    *r.mutable_edge_q() = V(0, 1, 0);
    return r;
  };
  v1::ComputeTimeSurfacesRequest r = good();
  r.mutable_origin()->set_y(kNaN);
  ExpectViolation(PatchFromProto(r).status(), "origin.y");
  r = good();
  r.mutable_edge_q()->set_z(kInf);
  ExpectViolation(PatchFromProto(r).status(), "edge_q.z");
  r = good();
  r.set_res_p(1);
  ExpectError(PatchFromProto(r).status(), absl::StatusCode::kInvalidArgument,
              {"res_p must be in [2, 1000000] (or 0 for 20), got 1"});
  r = good();
  r.set_res_q(1'000'001);
  ExpectViolation(PatchFromProto(r).status(), "res_q");
  r = good();
  *r.mutable_edge_q() = V(2, 0, 0);  // parallel to edge_p: no patch
  ExpectError(PatchFromProto(r).status(), absl::StatusCode::kInvalidArgument, {"seeding patch"});
}

TEST(ProtoConvertTest, SeedCurveIsAPolylineSampledByArcLength) {
  google::protobuf::RepeatedPtrField<v1::Vec3> curve;
  for (const v1::Vec3& p : {V(0, 0, 0), V(1, 0, 0), V(1, 1, 0)}) *curve.Add() = p;
  auto line = SeedCurveFromProto(curve, nullptr, nullptr, 5);
  ASSERT_TRUE(line.ok()) << line.status();
  ASSERT_EQ(line->points.size(), 5u);
  EXPECT_NEAR((line->points[2] - math::Vec3(1, 0, 0)).norm(), 0, 1e-12) << "the middle of the arc length is the corner";
  EXPECT_NEAR((line->points[3] - math::Vec3(1, 0.5, 0)).norm(), 0, 1e-12);
  EXPECT_EQ(line->polyline.size(), 3u);
  const v1::Vec3 start = V(0, 0, 0);
  ExpectViolation(SeedCurveFromProto(curve, &start, nullptr, 5).status(), "seed_curve");
  google::protobuf::RepeatedPtrField<v1::Vec3> one;
  *one.Add() = V(0, 0, 0);
  ExpectViolation(SeedCurveFromProto(one, nullptr, nullptr, 5).status(), "seed_curve");
  *one.Add() = V(kNaN, 0, 0);
  ExpectViolation(SeedCurveFromProto(one, nullptr, nullptr, 5).status(), "seed_curve[1].x");
  google::protobuf::RepeatedPtrField<v1::Vec3> still;
  *still.Add() = V(1, 1, 1);
  *still.Add() = V(1, 1, 1);
  ExpectViolation(SeedCurveFromProto(still, nullptr, nullptr, 5).status(), "seed_curve");
  // Without a curve it is the straight line, as before.
  const v1::Vec3 end = V(2, 0, 0);
  auto straight = SeedCurveFromProto({}, &start, &end, 3);
  ASSERT_TRUE(straight.ok()) << straight.status();
  EXPECT_NEAR((straight->points[1] - math::Vec3(1, 0, 0)).norm(), 0, 1e-12);
}

}  // namespace
}  // namespace clearflow::server
