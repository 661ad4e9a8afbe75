// A relevance transfer function (thesis ch. 4 sec. 1, Paper B): piecewise-linear control
// points from a feature detector's value to an opacity in [0, 1]. Below the first point and
// above the last the end opacities hold, so {(0, 0), (1, 1)} reads "irrelevant where the
// detector is negative, fully relevant from 1 up". A sample whose opacity is 0 gets no glyph.
#pragma once

#include "absl/strings/string_view.h"
#include <vector>

#include "absl/status/statusor.h"

namespace clearflow::glyphs {

struct ControlPoint {
  double value = 0;    // detector value
  double opacity = 0;  // in [0, 1]
};

class TransferFunction {
 public:
  // InvalidArgument naming `field` (e.g. "attributes[1].relevance") when the points are empty,
  // not strictly increasing in value, non-finite, or an opacity lies outside [0, 1].
  static absl::StatusOr<TransferFunction> Make(std::vector<ControlPoint> points,
                                               absl::string_view field);

  // Opacity at detector value x; a NaN detector value (an invalid point) is 0.
  double operator()(double x) const;
  const std::vector<ControlPoint>& points() const { return points_; }

 private:
  explicit TransferFunction(std::vector<ControlPoint> points) : points_(std::move(points)) {}
  std::vector<ControlPoint> points_;
};

}  // namespace clearflow::glyphs
