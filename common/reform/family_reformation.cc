#include "common/reform/family_reformation.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "common/reform/family_members.h"
#include "common/reform/reformed_surface.h"
#include "common/status/field_violation.h"

namespace clearflow::reform {
namespace {

mesh::PolyData StackMesh(const std::vector<mesh::PolyData>& placed, std::span<const double> times) {
  mesh::PolyData stack;
  if (placed.empty()) return stack;
  const size_t n = placed[0].points.size();
  stack.points.reserve(n * placed.size());
  for (const mesh::PolyData& m : placed) {
    const int64_t base = int64_t(stack.points.size());
    stack.points.insert(stack.points.end(), m.points.begin(), m.points.end());
    for (const auto& t : m.triangles)
      stack.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  for (const mesh::DataArray& a : placed[0].point_data) {
    bool everywhere = true;
    for (const mesh::PolyData& m : placed) {
      const mesh::DataArray* b = m.FindPointArray(a.name);
      everywhere = everywhere && b && b->components == a.components && b->NumTuples() == int64_t(n);
    }
    if (!everywhere) continue;
    mesh::DataArray out{a.name, a.components, {}};
    out.values.reserve(a.values.size() * placed.size());
    for (const mesh::PolyData& m : placed) {
      const mesh::DataArray* b = m.FindPointArray(a.name);
      out.values.insert(out.values.end(), b->values.begin(), b->values.end());
    }
    stack.point_data.push_back(std::move(out));
  }
  mesh::DataArray member{"member", 1, {}}, member_time{"member_time", 1, {}};
  for (size_t m = 0; m < placed.size(); ++m) {
    member.values.insert(member.values.end(), n, float(m));
    member_time.values.insert(member_time.values.end(), n, float(times[m]));
  }
  stack.point_data.push_back(std::move(member));
  stack.point_data.push_back(std::move(member_time));
  return stack;
}

}  // namespace

absl::StatusOr<SurfaceReformation> ReformWithFigures(const mesh::PolyData& surface,
                                                     const ReformParams& params) {
  SurfaceReformation out;
  auto reformation = ReformPlanar(surface, params);
  if (!reformation.ok()) return reformation.status();
  out.reformation = std::move(*reformation);
  out.distortion = MeasureDistortion(surface, out.reformation.uv);
  auto flat = ReformedSurface(surface, out.reformation.uv);
  if (!flat.ok()) return flat.status();
  out.flat = std::move(*flat);
  // The flat surface faces +z: the source's 3D `normals` (copied with its other arrays) would
  // shade it as if it were still curved, so they are kept as `source_normals`.
  for (mesh::DataArray& a : out.flat.point_data)
    if (a.name == "normals") a.name = "source_normals";
  mesh::DataArray& up = out.flat.PointArray("normals", 3);
  for (size_t p = 0; p < out.flat.points.size(); ++p) up.values[3 * p + 2] = 1.0f;
  return out;
}

absl::StatusOr<FamilyReformation> ReformFamilyMembers(std::span<const mesh::PolyData* const> members,
                                                      std::span<const double> times,
                                                      const ReformParams& params,
                                                      const StackParams& stack) {
  if (members.empty()) return absl::InvalidArgumentError("members: a family needs one or more");
  if (times.size() != members.size())
    return absl::InvalidArgumentError(absl::StrCat("times: ", times.size(), " for ",
                                                   members.size(), " members"));
  for (size_t k = 1; k < members.size(); ++k)
    if (absl::Status s = CheckMemberPoints(k, members[k]->points.size(), members[0]->points.size());
        !s.ok())
      return s;
  ReformParams one = params;
  one.num_threads = 1;
  std::vector<absl::StatusOr<SurfaceReformation>> done(members.size(),
                                                       absl::UnknownError("not run"));
#pragma omp parallel for schedule(dynamic, 1)
  for (size_t k = 0; k < members.size(); ++k) done[k] = ReformWithFigures(*members[k], one);
  FamilyReformation out;
  std::vector<mesh::PolyData> flats;
  for (size_t k = 0; k < members.size(); ++k) {
    if (!done[k].ok()) {
      const std::string message(done[k].status().message());
      const std::string field = absl::StrCat("members[", k, "]");
      if (done[k].status().code() == absl::StatusCode::kInvalidArgument)
        return status::InvalidField(field, message, absl::StrCat(field, ": ", message));
      return absl::Status(done[k].status().code(), absl::StrCat(field, ": ", message));
    }
    out.members.push_back(std::move(*done[k]));
  }
  std::vector<double> stack_times(times.begin(), times.end());
  for (size_t k = 0; k < stack_times.size(); ++k)
    if (!std::isfinite(stack_times[k])) stack_times[k] = double(k);
  // StackFamily wants the flat members side by side: lend them and take them back.
  flats.reserve(members.size());
  for (SurfaceReformation& m : out.members) flats.push_back(std::move(m.flat));
  auto stacked = StackFamily(flats, stack_times, stack);
  for (size_t k = 0; k < flats.size(); ++k) out.members[k].flat = std::move(flats[k]);
  if (!stacked.ok()) return stacked.status();
  out.stacked = std::move(*stacked);
  out.stack = StackMesh(out.stacked.members, stack_times);
  return out;
}

}  // namespace clearflow::reform
