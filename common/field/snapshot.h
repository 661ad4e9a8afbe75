// One time step of a dataset: a grid, its point-data arrays and an optional validity mask.
//
// The mask marks points outside the fluid (solid regions of a CFD mesh, where velocity is 0).
// It comes from a scalar array named "valid" (1 = fluid, 0 = solid), as in ../shared/data, and
// from NaN/Inf values, which solvers write in blanked or solid regions; an interpolation
// touching an invalid point reports "outside" instead of mixing in the zeros.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "common/field/point_array.h"
#include "common/field/uniform_grid.h"

namespace clearflow::field {

inline constexpr std::string_view kValidArrayName = "valid";

struct Snapshot {
  UniformGrid grid;
  std::vector<PointArray> arrays;
  std::vector<uint8_t> valid;  // empty = every point valid; else one entry per point, 1 = fluid
  double time = 0.0;           // simulation time of this step
  int64_t nonfinite_points = 0;  // points MaskNonFinitePoints made invalid

  const PointArray* FindArray(std::string_view name) const;
  // The velocity: the vector array named "velocity" (or "U", OpenFOAM's name), else the first
  // vector array. FailedPrecondition when there is none.
  absl::StatusOr<const PointArray*> Velocity() const;
  bool IsValid(int64_t point) const { return valid.empty() || valid[point] != 0; }
  bool HasMask() const { return !valid.empty(); }

  // Builds `valid` from a scalar array named "valid" when there is one (nonzero = fluid).
  void DeriveMaskFromValidArray();
  // Points where any array holds NaN or Inf in any component become invalid, exactly as if
  // `valid` were 0 there: the mask is cleared (created if need be) and every array's values at
  // those points, the "valid" array's included, are set to 0, so code that does not consult
  // the mask (export, drawing, derivative stencils) never meets a NaN. One mask for all
  // arrays: a solver blanks a region in every field, and a point with a NaN pressure is no
  // trustworthy fluid point either. Sets and returns nonfinite_points. Arrays must have their
  // Validate() sizes.
  int64_t MaskNonFinitePoints();
  // Checks that every array has one tuple per grid point and the mask matches the grid.
  absl::Status Validate() const;
};

}  // namespace clearflow::field
