// An exact cut of a surface along an iso-line of one of its scalar point arrays (a streamline q = c
// or a time line time = c of a stream surface). The array is linear over each triangle, so the
// iso-line is straight inside it: every edge it crosses gets one new vertex (shared by the edge's
// two triangles), every crossed triangle is split into a triangle and a quad (or two triangles when
// the line passes through a corner), and the two pieces share the new vertices. Nothing is moved or
// dropped: the pieces' triangles tile the parent's exactly, so their areas add up to the parent's
// (to double rounding), and every point array is interpolated linearly onto the new vertices (the
// cut array takes exactly c there; "normals" are renormalized).
#pragma once

#include <string_view>

#include "absl/status/statusor.h"
#include "common/splitting/surface_piece.h"

namespace clearflow::splitting {

struct IsoCut {
  SurfacePiece below;  // the triangles where the array is <= c
  SurfacePiece above;  // where it is >= c
  // The cut curve: the segments both pieces share, chained into polylines (several when the
  // iso-line has several components), its points with every array of the surface.
  SurfacePiece curve_points;                    // points and arrays only (no triangles)
  std::vector<std::vector<int64_t>> polylines;  // indices into curve_points
  double length = 0;
};

// InvalidArgument when `array` is not a scalar point array of the piece, or c is not finite. A c
// outside the array's range leaves one piece empty.
absl::StatusOr<IsoCut> CutAlongIsoLine(const SurfacePiece& piece, std::string_view array, double c);

}  // namespace clearflow::splitting
