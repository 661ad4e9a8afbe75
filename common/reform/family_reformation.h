// The whole of Paper D's family pipeline on plain meshes: every member of a family laid flat
// (ReformPlanar, one member per thread), its distortion figures and reformed surface with the
// transformed attributes, and the members stacked (StackFamily) into one mesh. The service and
// the benchmark both run this.
#pragma once

#include <span>
#include <vector>

#include "absl/status/statusor.h"
#include "common/mesh/poly_data.h"
#include "common/reform/arap_reformation.h"
#include "common/reform/distortion.h"
#include "common/reform/family_stack.h"

namespace clearflow::reform {

struct SurfaceReformation {
  Reformation reformation;
  DistortionFigures distortion;
  mesh::PolyData flat;  // ReformedSurface(surface, reformation.uv)
};

// ReformPlanar, MeasureDistortion and ReformedSurface of one surface; their errors.
absl::StatusOr<SurfaceReformation> ReformWithFigures(const mesh::PolyData& surface,
                                                     const ReformParams& params);

struct FamilyReformation {
  std::vector<SurfaceReformation> members;
  StackedFamily stacked;
  // Every placed member in one mesh: vertex k of member m is m * n + k; the point arrays all
  // members have, plus `member` (0, 1, ...) and `member_time`.
  mesh::PolyData stack;
};

// Reforms every member (in parallel over members, each solve on one thread: a family is many
// small surfaces), then stacks them. `times` holds one time per member (NaN: its index).
// InvalidArgument naming "members[k]" for a member that cannot be reformed or whose point
// count differs from member 0's; StackFamily's errors.
absl::StatusOr<FamilyReformation> ReformFamilyMembers(std::span<const mesh::PolyData* const> members,
                                                      std::span<const double> times,
                                                      const ReformParams& params,
                                                      const StackParams& stack);

}  // namespace clearflow::reform
