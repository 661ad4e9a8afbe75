#include "common/reform/family_stack.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "absl/strings/str_cat.h"
#include "common/reform/family_members.h"
#include "common/status/field_violation.h"

namespace clearflow::reform {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A reflection must halve the rotation's rms to count as "much better" (see the header).
constexpr double kMirrorGain = 0.5;
// Below this rms (relative to the layout's size) a rotation fit is exact and is kept, so rounding
// noise on a degenerate (collinear) member cannot trigger a mirror.
constexpr double kExactFit = 1e-9;

RigidFit2D Fit(std::span<const Eigen::Vector2d> moving, std::span<const Eigen::Vector2d> fixed,
               std::span<const uint8_t> use, bool reflection) {
  const size_t n = std::min(moving.size(), fixed.size());
  auto used = [&](size_t i) {
    return (use.empty() || (i < use.size() && use[i])) && moving[i].allFinite() &&
           fixed[i].allFinite();
  };
  RigidFit2D out;
  Eigen::Vector2d cm = Eigen::Vector2d::Zero(), cf = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < n; ++i) {
    if (!used(i)) continue;
    cm += moving[i];
    cf += fixed[i];
    ++out.used;
  }
  if (out.used == 0) {
    out.rms = kNaN;
    return out;
  }
  cm /= out.used;
  cf /= out.used;
  Eigen::Matrix2d h = Eigen::Matrix2d::Zero();  // H = sum m f^T over centred pairs
  for (size_t i = 0; i < n; ++i)
    if (used(i)) h += (moving[i] - cm) * (fixed[i] - cf).transpose();
  if (reflection) {
    const double a = std::atan2(h(0, 1) + h(1, 0), h(0, 0) - h(1, 1));
    out.rotation << std::cos(a), std::sin(a), std::sin(a), -std::cos(a);
  } else {
    const double a = std::atan2(h(0, 1) - h(1, 0), h(0, 0) + h(1, 1));
    out.rotation << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  }
  out.reflected = reflection;
  out.translation = cf - out.rotation * cm;
  double sum = 0;
  for (size_t i = 0; i < n; ++i)
    if (used(i)) sum += (out.rotation * moving[i] + out.translation - fixed[i]).squaredNorm();
  out.rms = std::sqrt(sum / out.used);
  return out;
}

std::vector<Eigen::Vector2d> PlanePoints(const mesh::PolyData& m) {
  std::vector<Eigen::Vector2d> out(m.points.size());
  for (size_t i = 0; i < out.size(); ++i) out[i] = m.points[i].head<2>().cast<double>();
  return out;
}

// 1 per point unless an `alive` array says 0.
std::vector<uint8_t> AliveMask(const mesh::PolyData& m) {
  std::vector<uint8_t> out(m.points.size(), 1);
  if (const mesh::DataArray* a = m.FindPointArray("alive"))
    for (size_t i = 0; i < out.size(); ++i) out[i] = a->values[i * size_t(a->components)] != 0;
  return out;
}

double LargestExtent(std::span<const mesh::PolyData> members) {
  double extent = 0;
  for (const mesh::PolyData& m : members) {
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector2d hi = -lo;
    for (const math::Vec3f& p : m.points) {
      const Eigen::Vector2d q = p.head<2>().cast<double>();
      if (!q.allFinite()) continue;
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    if (lo.x() <= hi.x()) extent = std::max(extent, (hi - lo).maxCoeff());
  }
  return extent;
}

// Turns the arrays that live in the uv plane with the member's placement.
void TurnPlaneArrays(const Eigen::Matrix2d& r, mesh::PolyData& m) {
  auto ends_with = [](const std::string& s, std::string_view tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
  };
  for (mesh::DataArray& a : m.point_data) {
    const bool reformed = ends_with(a.name, "_reformed");
    const size_t n = size_t(a.NumTuples());
    if (a.components == 3 && (reformed || a.name == "metric_e0" || a.name == "metric_e1")) {
      for (size_t i = 0; i < n; ++i) {
        const Eigen::Vector2d v = r * Eigen::Vector2d(a.values[3 * i], a.values[3 * i + 1]);
        a.values[3 * i] = float(v.x());
        a.values[3 * i + 1] = float(v.y());
      }
    } else if (a.components == 4 && reformed) {
      for (size_t i = 0; i < n; ++i) {
        Eigen::Matrix2d s;
        s << a.values[4 * i], a.values[4 * i + 1], a.values[4 * i + 2], a.values[4 * i + 3];
        const Eigen::Matrix2d t = r * s * r.transpose();
        for (int k = 0; k < 4; ++k) a.values[4 * i + size_t(k)] = float(t(k / 2, k % 2));
      }
    }
  }
}

absl::Status Validate(std::span<const mesh::PolyData> members, std::span<const double> times,
                      const StackParams& params) {
  if (!(params.spacing >= 0 && std::isfinite(params.spacing)))
    return status::InvalidField("params.spacing",
                                absl::StrCat("must be finite and >= 0, got ", params.spacing));
  if (!(params.spacing_per_time >= 0 && std::isfinite(params.spacing_per_time)))
    return status::InvalidField(
        "params.spacing_per_time",
        absl::StrCat("must be finite and >= 0, got ", params.spacing_per_time));
  if (!times.empty() && times.size() != members.size())
    return status::InvalidField(
        "times", absl::StrCat("must hold one time per member: got ", times.size(), " for ",
                              members.size(), " members"));
  if (params.spacing_per_time > 0 && times.size() != members.size())
    return status::InvalidField("times",
                                "must hold one time per member when "
                                "params.spacing_per_time > 0");
  for (size_t k = 0; k < times.size(); ++k)
    if (!std::isfinite(times[k]))
      return status::InvalidField(absl::StrCat("times[", k, "]"),
                                  absl::StrCat("must be finite, got ", times[k]));
  for (size_t k = 0; k < members.size(); ++k) {
    if (absl::Status s = CheckMemberPoints(k, members[k].points.size(), members[0].points.size());
        !s.ok())
      return s;
    if (const mesh::DataArray* a = members[k].FindPointArray("alive");
        a && (a->components < 1 || a->NumTuples() != members[k].NumPoints()))
      return status::InvalidField(absl::StrCat("members[", k, "].point_data['alive']"),
                                  "must hold one tuple per point");
  }
  return absl::OkStatus();
}

}  // namespace

RigidFit2D FitRigid2D(std::span<const Eigen::Vector2d> moving,
                      std::span<const Eigen::Vector2d> fixed, std::span<const uint8_t> use,
                      bool allow_reflection) {
  RigidFit2D best = Fit(moving, fixed, use, false);
  if (allow_reflection) {
    RigidFit2D mirrored = Fit(moving, fixed, use, true);
    if (mirrored.rms < best.rms) best = mirrored;
  }
  return best;
}

absl::StatusOr<StackedFamily> StackFamily(std::span<const mesh::PolyData> flat_members,
                                          std::span<const double> times,
                                          const StackParams& params) {
  if (absl::Status s = Validate(flat_members, times, params); !s.ok()) return s;
  StackedFamily out;
  if (flat_members.empty()) return out;
  const double scale = LargestExtent(flat_members);  // for the exact-fit threshold only

  // In the plane first: the default spacing is measured on the aligned members, so it does not
  // depend on how the layouts happened to be turned.
  std::vector<Eigen::Vector2d> placed = PlanePoints(flat_members[0]);
  std::vector<uint8_t> alive = AliveMask(flat_members[0]);
  for (size_t n = 0; n < flat_members.size(); ++n) {
    mesh::PolyData member = flat_members[n];
    if (n > 0) {
      const std::vector<Eigen::Vector2d> moving = PlanePoints(member);
      std::vector<uint8_t> use = AliveMask(member);
      for (size_t i = 0; i < use.size(); ++i) use[i] = use[i] && alive[i];
      alive = AliveMask(member);
      RigidFit2D fit = Fit(moving, placed, use, false);
      const RigidFit2D mirrored = Fit(moving, placed, use, true);
      if (mirrored.rms < kMirrorGain * fit.rms && fit.rms > kExactFit * scale) fit = mirrored;
      if (fit.used == 0) fit.rotation.setIdentity();  // keeps the uv placement
      for (size_t i = 0; i < moving.size(); ++i)
        placed[i] = fit.rotation * moving[i] + fit.translation;
      TurnPlaneArrays(fit.rotation, member);
      out.alignment_rms.push_back(fit.rms);
      out.mirrored.push_back(fit.reflected ? 1 : 0);
    } else {
      out.alignment_rms.push_back(0.0);
      out.mirrored.push_back(0);
    }
    for (size_t i = 0; i < placed.size(); ++i)
      member.points[i] = math::Vec3f(float(placed[i].x()), float(placed[i].y()), 0.f);
    out.members.push_back(std::move(member));
  }

  const double spacing = params.spacing > 0 ? params.spacing : 0.25 * LargestExtent(out.members);
  double z = 0;
  for (size_t n = 0; n < out.members.size(); ++n) {
    if (n > 0)
      z += params.spacing_per_time > 0 ? params.spacing_per_time * std::abs(times[n] - times[n - 1])
                                       : spacing;
    for (math::Vec3f& p : out.members[n].points) p.z() = float(z);
    out.heights.push_back(z);
  }
  return out;
}

}  // namespace clearflow::reform
