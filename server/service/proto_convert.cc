#include "server/service/proto_convert.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "common/status/field_violation.h"
#include "common/status/status_macros.h"
#include "server/service/enum_convert.h"

namespace clearflow::server {
namespace {

// Proto3 cannot tell "unset" from 0, so 0 means "default"; negatives and NaN are errors.
absl::Status TakePositive(double value, const char* field, double* out) {
  if (value == 0.0) return absl::OkStatus();
  if (!std::isfinite(value) || value < 0.0)
    return status::InvalidField(
        absl::StrCat("params.", field),
        absl::StrCat("must be finite and > 0 (or 0 for the default), got ", value));
  *out = value;
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<math::Vec3> FromProto(const v1::Vec3& v, const std::string& field) {
  const math::Vec3 p(v.x(), v.y(), v.z());
  static constexpr const char* kAxes[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(p[a]))
      return status::InvalidField(
          absl::StrCat(field, ".", kAxes[a]), absl::StrCat("must be finite, got ", p[a]),
          absl::StrCat(field, " must have finite coordinates (", kAxes[a], " = ", p[a], ")"));
  return p;
}

absl::StatusOr<integrate::CurveParams> FromProto(const v1::IntegrationParams& params) {
  integrate::CurveParams out;
  integrate::IntegratorParams& ip = out.integrator;
  switch (params.integrator()) {
    case v1::INTEGRATOR_UNSPECIFIED:
    case v1::INTEGRATOR_RK4: ip.method = integrate::Method::kRK4; break;
    case v1::INTEGRATOR_RK45: ip.method = integrate::Method::kRK45; break;
    default:
      return status::InvalidField("params.integrator",
                                  absl::StrCat("has unknown value ", params.integrator()));
  }
  switch (params.step_unit()) {
    case v1::STEP_UNIT_UNSPECIFIED:
    case v1::STEP_UNIT_TIME: ip.step_unit = integrate::StepUnit::kTime; break;
    case v1::STEP_UNIT_LENGTH: ip.step_unit = integrate::StepUnit::kLength; break;
    default:
      return status::InvalidField("params.step_unit",
                                  absl::StrCat("has unknown value ", params.step_unit()));
  }
  switch (params.direction()) {
    case v1::DIRECTION_UNSPECIFIED:
    case v1::DIRECTION_FORWARD: out.direction = integrate::Direction::kForward; break;
    case v1::DIRECTION_BACKWARD: out.direction = integrate::Direction::kBackward; break;
    case v1::DIRECTION_BOTH: out.direction = integrate::Direction::kBoth; break;
    default:
      return status::InvalidField("params.direction",
                                  absl::StrCat("has unknown value ", params.direction()));
  }
  if (absl::Status s = TakePositive(params.step_size(), "step_size", &ip.step_size); !s.ok())
    return s;
  if (params.max_steps() > 0) {
    if (params.max_steps() > uint32_t(integrate::kMaxStepsLimit))
      return status::InvalidField(
          "params.max_steps",
          absl::StrCat("must be <= ", integrate::kMaxStepsLimit, ", got ", params.max_steps()));
    ip.max_steps = params.max_steps();
  }
  if (absl::Status s = TakePositive(params.max_length(), "max_length", &ip.max_length); !s.ok())
    return s;
  if (absl::Status s = TakePositive(params.max_time(), "max_time", &ip.max_time); !s.ok())
    return s;
  if (absl::Status s = TakePositive(params.terminal_speed(), "terminal_speed", &ip.terminal_speed);
      !s.ok())
    return s;
  if (absl::Status s = TakePositive(params.abs_tolerance(), "abs_tolerance", &ip.abs_tolerance);
      !s.ok())
    return s;
  if (absl::Status s = TakePositive(params.rel_tolerance(), "rel_tolerance", &ip.rel_tolerance);
      !s.ok())
    return s;
  if (absl::Status s = TakePositive(params.min_step_size(), "min_step_size", &ip.min_step_size);
      !s.ok())
    return s;
  if (absl::Status s = TakePositive(params.max_step_size(), "max_step_size", &ip.max_step_size);
      !s.ok())
    return s;
  if (ip.method == integrate::Method::kRK45) {
    // Keep the defaults consistent with a user-chosen initial step.
    if (params.min_step_size() == 0.0) ip.min_step_size = std::min(ip.min_step_size, ip.step_size);
    if (params.max_step_size() == 0.0) ip.max_step_size = std::max(ip.max_step_size, ip.step_size);
  }
  // Validate() names the members, which are the proto's field names under params.
  if (absl::Status s = out.Validate(); !s.ok()) return status::WithFieldPrefix(s, "params.");
  return out;
}

}  // namespace clearflow::server

// --- time-dependent requests ---------------------------------------------------------------

namespace clearflow::server {

absl::StatusOr<std::vector<math::Vec3>> SeedsFromProto(
    const google::protobuf::RepeatedPtrField<v1::Vec3>& seeds, const std::string& field) {
  if (seeds.empty()) return status::InvalidField(field, "must hold at least 1 point");
  if (seeds.size() > integrate::kMaxSeeds)
    return status::QuotaExceeded(
        field, absl::StrCat(field, " holds ", seeds.size(), " points, above the limit of ",
                            integrate::kMaxSeeds));
  std::vector<math::Vec3> out;
  out.reserve(size_t(seeds.size()));
  for (int i = 0; i < seeds.size(); ++i) {
    absl::StatusOr<math::Vec3> p = FromProto(seeds[i], absl::StrCat(field, "[", i, "]"));
    if (!p.ok()) return p.status();
    out.push_back(*p);
  }
  return out;
}

TimeRange RangeOf(const field::TimeSeries& series) {
  return {series.StartTime(), series.EndTime(), series.IsSteady()};
}

namespace {

absl::Status CheckTime(double t, const std::string& field, const TimeRange& range) {
  if (!std::isfinite(t))
    return status::InvalidField(field, absl::StrCat("must be finite, got ", t));
  if (!range.steady && (t < range.start || t > range.end))
    return status::InvalidField(
        field, absl::StrCat("= ", t, " is outside the dataset's time range [", range.start, ", ",
                            range.end, "]"));
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<double> SeedTime(bool has_value, double value, const TimeRange& range) {
  const double t = has_value ? value : range.start;
  if (absl::Status s = CheckTime(t, "seed_time", range); !s.ok()) return s;
  return t;
}

absl::StatusOr<std::vector<double>> TimesFromProto(const v1::TimeList& list,
                                                   const std::string& field,
                                                   const TimeRange& range) {
  std::vector<double> out;
  if (list.times_size() > 0) {
    if (list.count() != 0 || list.start() != 0 || list.end() != 0)
      return status::InvalidField(
          field, "gives both times and start/end/count: give one",
          absl::StrCat(field, ": give either times or start/end/count, not both"));
    if (list.times_size() > kMaxFamilyTimes)
      return status::InvalidField(
          absl::StrCat(field, ".times"),
          absl::StrCat("holds ", list.times_size(), " times, above the limit of ", kMaxFamilyTimes),
          absl::StrCat(field, " holds ", list.times_size(), " times, above the limit of ",
                       kMaxFamilyTimes));
    out.assign(list.times().begin(), list.times().end());
  } else {
    if (list.count() == 0)
      return status::InvalidField(
          field, "is required: a list of times, or start/end/count with count >= 1");
    if (list.count() > uint32_t(kMaxFamilyTimes))
      return status::InvalidField(
          absl::StrCat(field, ".count"),
          absl::StrCat("must be <= ", kMaxFamilyTimes, ", got ", list.count()));
    if (absl::Status s = CheckTime(list.start(), field + ".start", range); !s.ok()) return s;
    if (absl::Status s = CheckTime(list.end(), field + ".end", range); !s.ok()) return s;
    if (list.count() > 1 && !(list.end() > list.start()))
      return status::InvalidField(
          absl::StrCat(field, ".end"),
          absl::StrCat("must be > ", field, ".start when count > 1, got start ", list.start(),
                       ", end ", list.end()));
    const int n = int(list.count());
    for (int k = 0; k < n; ++k)
      out.push_back(k + 1 == n && n > 1
                        ? list.end()  // exactly the end, no rounding past the range
                        : list.start() + (list.end() - list.start()) * double(k) /
                                             double(std::max(1, n - 1)));
  }
  for (size_t i = 0; i < out.size(); ++i) {
    if (absl::Status s = CheckTime(out[i], absl::StrCat(field, "[", i, "]"), range); !s.ok())
      return s;
    if (i > 0 && !(out[i] > out[i - 1]))
      return status::InvalidField(
          absl::StrCat(field, "[", i, "]"),
          absl::StrCat("= ", out[i], " follows ", out[i - 1], ": the times must increase"),
          absl::StrCat(field, " must increase: ", field, "[", i, "] = ", out[i], " follows ",
                       out[i - 1]));
  }
  return out;
}

absl::Status CheckOutputsAfter(const std::vector<double>& outputs, double first,
                               const std::string& first_field) {
  if (!outputs.empty() && outputs.front() < first)
    return status::InvalidField(
        "output_times[0]",
        absl::StrCat("= ", outputs.front(), " must be >= ", first_field, " = ", first));
  return absl::OkStatus();
}

namespace {

absl::StatusOr<SeedLine> SampledSeedLine(std::vector<math::Vec3> polyline, uint32_t seed_points) {
  const int n = seed_points == 0 ? kDefaultSeedPoints
                                 : int(std::min<uint32_t>(seed_points, 1u << 30));
  if (n < 2 || n > surface::kMaxSeedSamples)
    return status::InvalidField(
        "seed_points",
        absl::StrCat("must be in [2, ", surface::kMaxSeedSamples, "], got ", seed_points));
  absl::StatusOr<surface::SeedingCurve> curve = surface::SeedingCurve::FromPolyline(polyline, n);
  if (!curve.ok()) return curve.status();
  SeedLine line{*curve, {}, std::move(polyline)};
  line.points.reserve(size_t(n));
  for (int i = 0; i < n; ++i) line.points.push_back(line.curve.At(double(i) / double(n - 1)));
  return line;
}

}  // namespace

absl::StatusOr<SeedLine> SeedLineFromProto(const v1::Vec3& start, const v1::Vec3& end,
                                           uint32_t seed_points) {
  absl::StatusOr<math::Vec3> a = FromProto(start, "seed_start");
  if (!a.ok()) return a.status();
  absl::StatusOr<math::Vec3> b = FromProto(end, "seed_end");
  if (!b.ok()) return b.status();
  if ((*b - *a).norm() == 0.0)
    return status::InvalidField("seed_end", "must differ from seed_start (a zero-length line)",
                                "seed_start and seed_end must differ (a zero-length line)");
  return SampledSeedLine({*a, *b}, seed_points);
}

absl::StatusOr<SeedLine> SeedCurveFromProto(const google::protobuf::RepeatedPtrField<v1::Vec3>& curve,
                                            const v1::Vec3* start, const v1::Vec3* end,
                                            uint32_t seed_points) {
  if (curve.empty()) return SeedLineFromProto(start ? *start : v1::Vec3(), end ? *end : v1::Vec3(), seed_points);
  if (start || end)
    return status::InvalidField("seed_curve", "and seed_start / seed_end are exclusive: give one seeding curve",
                                "seed_curve and seed_start / seed_end are exclusive: give one seeding curve");
  if (curve.size() < 2 || curve.size() > kMaxSeedCurveVertices)
    return status::InvalidField("seed_curve", absl::StrCat("must have 2 to ", kMaxSeedCurveVertices,
                                                           " vertices, got ", curve.size()));
  std::vector<math::Vec3> polyline;
  double length = 0;
  for (int i = 0; i < curve.size(); ++i) {
    ASSIGN_OR_RETURN(math::Vec3 p, FromProto(curve[i], absl::StrCat("seed_curve[", i, "]")));
    if (!polyline.empty()) length += (p - polyline.back()).norm();
    polyline.push_back(p);
  }
  if (!(length > 0)) return status::InvalidField("seed_curve", "has zero length (all its vertices coincide)");
  return SampledSeedLine(std::move(polyline), seed_points);
}

absl::StatusOr<surface::StreamSurfaceParams> FrontParams(const v1::IntegrationParams& proto,
                                                         const FrontExtent& extent,
                                                         const surface::SeedingCurve& curve) {
  if (extent.field.empty())
    return status::InvalidField(
        "arc_length", "or integration_time is required: how far the front advances",
        "arc_length or integration_time is required (how far the front advances)");
  if (!(std::isfinite(extent.amount) && extent.amount > 0))
    return status::InvalidField(extent.field,
                                absl::StrCat("(how far the front advances) must be finite and "
                                             "> 0, got ",
                                             extent.amount));
  ASSIGN_OR_RETURN(integrate::CurveParams curve_params, FromProto(proto));
  if (curve_params.direction == integrate::Direction::kBoth)
    return status::InvalidField("params.direction", "must be forward or backward for a surface");
  surface::StreamSurfaceParams params;
  params.integrator = curve_params.integrator;
  params.direction = curve_params.direction;
  // Fronts are spaced by the step; the sub-steps of a front use the same size and unit.
  const double front_step = proto.step_size() > 0 ? proto.step_size() : 0.05;
  if (extent.amount / front_step > double(surface::kMaxFronts))
    return status::InvalidField(extent.field,
                                absl::StrCat("/ params.step_size = ", extent.amount / front_step,
                                             " fronts, above the limit of ", surface::kMaxFronts));
  params.front_advance = extent.advance;
  if (extent.advance == surface::FrontAdvance::kArcLength) {
    params.front_step_length = front_step;
    params.max_length = extent.amount;
    params.integrator.step_unit = integrate::StepUnit::kLength;
  } else {
    params.front_step_time = front_step;
    params.max_time = extent.amount;
  }
  params.integrator.step_size = front_step;
  params.max_edge_length = curve.Length() / double(curve.Samples() - 1);
  if (absl::Status s = params.Validate(); !s.ok()) return status::WithFieldPrefix(s, "params.");
  return params;
}

double FrontSpacing(const surface::StreamSurfaceParams& params,
                    const surface::SeedingCurve& curve, const integrate::VelocitySource& source) {
  if (params.front_advance == surface::FrontAdvance::kArcLength) return params.front_step_length;
  std::vector<double> speeds;
  speeds.reserve(kFrontSpeedSamples);
  for (int i = 0; i < kFrontSpeedSamples; ++i) {
    math::Vec3 u;
    if (source.Sample(curve.At(double(i) / double(kFrontSpeedSamples - 1)), params.seed_time,
                      &u) == field::SampleOutcome::kInside)
      speeds.push_back(u.norm());
  }
  if (speeds.empty()) return NAN;
  auto mid = speeds.begin() + std::ptrdiff_t(speeds.size() / 2);
  std::nth_element(speeds.begin(), mid, speeds.end());
  return params.front_step_time * *mid;
}

int SeedPointsForSpacing(double length, double spacing) {
  if (!(std::isfinite(spacing) && spacing > 0.0)) return kDefaultSeedPoints;
  const double n = std::round(length / spacing) + 1.0;
  return int(std::clamp(n, 2.0, double(kMaxAutoSeedPoints)));  // NaN-free: length is finite
}

absl::StatusOr<int> FitSeedLineToFronts(uint32_t seed_points, const integrate::VelocitySource& source,
                                        SeedLine* line, surface::StreamSurfaceParams* params) {
  if (seed_points != 0) return line->curve.Samples();
  const double length = line->curve.Length();
  const int n = SeedPointsForSpacing(length, FrontSpacing(*params, line->curve, source));
  ASSIGN_OR_RETURN(*line, SampledSeedLine(line->polyline, uint32_t(n)));
  params->max_edge_length = length / double(n - 1);
  return n;
}

absl::StatusOr<surface::SeedingPatch> PatchFromProto(const v1::ComputeTimeSurfacesRequest& r) {
  surface::SeedingPatch patch;
  absl::StatusOr<math::Vec3> origin = FromProto(r.origin(), "origin");
  if (!origin.ok()) return origin.status();
  absl::StatusOr<math::Vec3> edge_p = FromProto(r.edge_p(), "edge_p");
  if (!edge_p.ok()) return edge_p.status();
  absl::StatusOr<math::Vec3> edge_q = FromProto(r.edge_q(), "edge_q");
  if (!edge_q.ok()) return edge_q.status();
  const uint32_t limit = uint32_t(surface::kMaxSeedSamples);
  for (const auto& [value, name] : {std::pair{r.res_p(), "res_p"}, std::pair{r.res_q(), "res_q"}})
    if (value == 1 || value > limit)
      return status::InvalidField(
          name, absl::StrCat("must be in [2, ", limit, "] (or 0 for 20), got ", value));
  patch.origin = *origin;
  patch.edge_p = *edge_p;
  patch.edge_q = *edge_q;
  patch.res_p = r.res_p() == 0 ? 20 : int(r.res_p());
  patch.res_q = r.res_q() == 0 ? 20 : int(r.res_q());
  if (absl::Status s = patch.Validate(); !s.ok())
    return status::InvalidField("edge_q", std::string(s.message()),
                                absl::StrCat("seeding patch: ", s.message()));
  return patch;
}

void AddTerminationCounts(const mesh::PolyData& poly, v1::ComputeStreamlinesResponse& response) {
  std::map<v1::TerminationReason, uint64_t> counts;
  for (const mesh::DataArray& a : poly.cell_data) {
    if (a.name != "termination" && a.name != "termination_backward") continue;
    for (float v : a.values) {
      const auto t = static_cast<integrate::Termination>(int(v));
      if (t != integrate::Termination::kNone) ++counts[ToProto(t)];
    }
  }
  for (const auto& [reason, count] : counts) {
    v1::TerminationCount* t = response.add_terminations();
    t->set_reason(reason);
    t->set_count(count);
  }
}

void ToProto(const SessionObject& object, v1::ObjectInfo& out) {
  out.set_name(object.name);
  out.set_kind(ObjectKindFromName(object.kind));
  out.set_dataset(object.dataset);
  out.set_points(uint64_t(object.geometry.NumPoints()));
  out.set_lines(uint64_t(object.geometry.NumLines()));
  out.set_triangles(object.geometry.triangles.size());
  for (const auto& a : object.geometry.point_data) out.add_point_arrays(a.name);
  out.set_bytes(object.bytes);
  out.set_family(object.family);
}

}  // namespace clearflow::server
