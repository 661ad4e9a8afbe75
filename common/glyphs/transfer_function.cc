#include "common/glyphs/transfer_function.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "common/status/field_violation.h"

namespace clearflow::glyphs {

absl::StatusOr<TransferFunction> TransferFunction::Make(std::vector<ControlPoint> points,
                                                        absl::string_view field) {
  if (points.empty()) {
    return status::InvalidField(std::string(field), absl::StrCat("a transfer function needs at least one control point"));
  }
  for (size_t i = 0; i < points.size(); ++i) {
    const ControlPoint& p = points[i];
    if (!std::isfinite(p.value)) {
      return status::InvalidField(absl::StrCat(field, ".points[", i, "].value"), absl::StrCat("must be finite, got ", p.value));
    }
    if (!(p.opacity >= 0 && p.opacity <= 1)) {
      return status::InvalidField(absl::StrCat(field, ".points[", i, "].opacity"),
                                  absl::StrCat("must lie in [0, 1], got ", p.opacity));
    }
    if (i > 0 && !(p.value > points[i - 1].value)) {
      return status::InvalidField(absl::StrCat(field, ".points[", i, "].value"), absl::StrCat("control points must be strictly increasing (", p.value,
          " after ", points[i - 1].value, ")"));
    }
  }
  return TransferFunction(std::move(points));
}

double TransferFunction::operator()(double x) const {
  if (std::isnan(x)) return 0;
  if (x <= points_.front().value) return points_.front().opacity;
  if (x >= points_.back().value) return points_.back().opacity;
  const auto upper = std::upper_bound(points_.begin(), points_.end(), x,
                                      [](double v, const ControlPoint& p) { return v < p.value; });
  const ControlPoint& b = *upper;
  const ControlPoint& a = *(upper - 1);
  const double t = (x - a.value) / (b.value - a.value);
  return a.opacity + t * (b.opacity - a.opacity);
}

}  // namespace clearflow::glyphs
