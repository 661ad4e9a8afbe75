// Frames along polylines, for tubes and stream ribbons. Eigen only.
//
// A tube or ribbon needs, at every vertex of its curve, a unit normal perpendicular to the
// tangent. Frenet frames flip at inflections and are undefined on straight runs; the
// rotation-minimizing (parallel-transport) frame turns only as much as the tangent does, so a tube
// built on it does not twist. A stream ribbon (thesis ch. 2; vtkStreamTracer's "Normals" for
// vtkRibbonFilter) should twist exactly as the fluid rotates about the streamline: the transported
// normal turned about the tangent by the angle the streamwise vorticity adds up to along the curve.
#pragma once

#include <span>
#include <vector>

#include "common/math/vec3.h"

namespace clearflow::math {

// Unit tangents: central differences, one-sided at the ends; +z where neighbours coincide.
std::vector<Vec3f> PolylineTangents(std::span<const Vec3f> line);

// Rotation-minimizing unit normals, each perpendicular to its tangent: from vertex to vertex the
// normal turns by the rotation that takes one tangent to the next. The first is `first` made
// perpendicular to the first tangent, or any perpendicular when `first` is zero or along it.
std::vector<Vec3f> TransportedNormals(std::span<const Vec3f> line, const Vec3f& first = Vec3f::Zero());

// Stream-ribbon normals: the transported normals turned about the tangent by
// theta(s) = integral of (omega . t) / (2 |u|) ds (a fluid element spins about t at half the
// streamwise vorticity; per unit arc length divide by the speed), trapezoidal between vertices;
// where the speed is below 1e-12 of the curve's largest, or a sample is not finite, the element
// is taken as not spinning.
// `velocity` and `vorticity` hold one vector per vertex (else the transported normals).
std::vector<Vec3f> StreamRibbonNormals(std::span<const Vec3f> line, std::span<const Vec3f> velocity,
                                       std::span<const Vec3f> vorticity);

}  // namespace clearflow::math
