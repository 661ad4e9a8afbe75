// The feature detector a relevance transfer function reads (thesis ch. 4 sec. 1): a scalar
// attribute the server derives (`q`, `lambda2`, `shear`, `velocity_magnitude`, ...), a scalar
// array of the dataset itself (e.g. `p`), or `velocity_along`: the velocity component along a
// user direction, u . d / |d| (the manifold case of ch. 5 sec. 2, "velocity pointing against
// the main flow", is `velocity_along` with the main-flow direction and relevance for negative
// values).
#pragma once

#include <limits>
#include <memory>
#include <string>
#include "absl/strings/string_view.h"

#include "absl/status/statusor.h"
#include "common/derived/derived_fields.h"
#include "common/math/vec3.h"

namespace clearflow::glyphs {

inline constexpr absl::string_view kVelocityAlong = "velocity_along";

struct Detector {
  std::string name;                        // an attribute name, a dataset scalar, or kVelocityAlong
  math::Vec3 direction = math::Vec3::UnitX();  // kVelocityAlong only; need not be unit length
};

// A detector bound to one snapshot's arrays: its value at any grid point.
class DetectorField {
 public:
  // InvalidArgument naming `field` for an unknown name (the message lists the valid ones), a
  // non-scalar attribute, or a zero / non-finite direction for kVelocityAlong.
  static absl::StatusOr<DetectorField> Bind(const Detector& detector,
                                            const derived::DerivedFields& fields,
                                            absl::string_view field);

  // NaN at invalid points (masked or blanked), so a transfer function maps them to 0.
  double At(int64_t point) const {
    if (!snapshot_->IsValid(point)) return std::numeric_limits<double>::quiet_NaN();
    const float* v = values_->Tuple(point);
    if (!along_) return v[0];
    return v[0] * direction_.x() + v[1] * direction_.y() + v[2] * direction_.z();
  }

 private:
  std::shared_ptr<const field::PointArray> values_;  // scalar, or the velocity when along_
  std::shared_ptr<const field::Snapshot> snapshot_;
  bool along_ = false;
  math::Vec3 direction_ = math::Vec3::UnitX();  // unit
};

}  // namespace clearflow::glyphs
