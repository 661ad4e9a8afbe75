// Attributes sampled at the vertices of time-dependent integral surfaces (time, streak and path
// surfaces): a vertex that stands for a particle at time t reads the attribute at t, blended
// linearly between the dataset's two steps around t, as the unsteady velocity is
// (integrate::UnsteadyVelocitySource). Steady attributes (surface_attributes.h) read one step.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "common/field/point_array.h"
#include "common/field/snapshot.h"
#include "common/mesh/poly_data.h"

namespace clearflow::surface {

// One attribute on consecutive time steps of one series: arrays[k] lives on steps[k]'s grid.
// Steps (with their times) must be increasing; a single step means a steady attribute.
struct TimedAttribute {
  std::string name;                        // the point array written, e.g. "vorticity"
  std::vector<double> times;               // strictly increasing
  std::vector<const field::Snapshot*> steps;
  std::vector<const field::PointArray*> arrays;
};

// InvalidArgument when an attribute has no steps, mismatching lists, decreasing times, an array
// of another size than its step's grid, or steps of different component counts.
absl::Status CheckTimedAttribute(const TimedAttribute& attribute);

// Adds one point array per attribute, every vertex read at `time` (NaN where a vertex lies
// outside the grid, in a masked cell, or where `time` is outside the attribute's steps).
void SampleTimedAttributes(std::span<const TimedAttribute> attributes, double time,
                           mesh::PolyData* mesh);
// The same with a time per vertex (a path surface's `time` array: each particle at its own
// integration time). `vertex_times` has one entry per point.
void SampleTimedAttributes(std::span<const TimedAttribute> attributes,
                           std::span<const double> vertex_times, mesh::PolyData* mesh);

}  // namespace clearflow::surface
