#include "common/glyphs/detector.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "common/status/field_violation.h"
#include "absl/strings/str_join.h"

namespace clearflow::glyphs {
namespace {

std::string ValidNames(const field::Snapshot& snapshot) {
  std::vector<std::string> names;
  for (const std::string& a : derived::AttributeNames()) {
    auto attribute = derived::AttributeFromName(a);
    if (attribute.ok() && derived::AttributeKind(*attribute) == field::ArrayKind::kScalar) {
      names.push_back(a);
    }
  }
  for (const field::PointArray& array : snapshot.arrays) {
    if (array.kind == field::ArrayKind::kScalar && array.name != "valid") names.push_back(array.name);
  }
  names.emplace_back(kVelocityAlong);
  return absl::StrJoin(names, ", ");
}

}  // namespace

absl::StatusOr<DetectorField> DetectorField::Bind(const Detector& detector,
                                                  const derived::DerivedFields& fields,
                                                  absl::string_view field) {
  const field::Snapshot& snapshot = *fields.snapshot();
  DetectorField bound;
  bound.snapshot_ = fields.snapshot();
  if (detector.name == kVelocityAlong) {
    const double length = detector.direction.norm();
    if (!std::isfinite(length) || length == 0) {
      return status::InvalidField(absl::StrCat(field, ".direction"),
                                  "velocity_along needs a finite, non-zero direction (the main flow)");
    }
    auto velocity = snapshot.Velocity();
    if (!velocity.ok()) return velocity.status();
    // Aliasing constructor: the array lives as long as the snapshot that owns it.
    bound.values_ = std::shared_ptr<const field::PointArray>(fields.snapshot(), *velocity);
    bound.along_ = true;
    bound.direction_ = detector.direction / length;
    return bound;
  }
  if (auto attribute = derived::AttributeFromName(detector.name); attribute.ok()) {
    if (derived::AttributeKind(*attribute) != field::ArrayKind::kScalar) {
      return status::InvalidField(std::string(field), absl::StrCat("'", detector.name, "' is not a scalar; detectors are one of ",
                       ValidNames(snapshot)));
    }
    auto values = fields.Get(*attribute);
    if (!values.ok()) return values.status();
    bound.values_ = *values;
    return bound;
  }
  if (const field::PointArray* array = snapshot.FindArray(detector.name);
      array != nullptr && array->kind == field::ArrayKind::kScalar) {
    bound.values_ = std::shared_ptr<const field::PointArray>(fields.snapshot(), array);
    return bound;
  }
  return status::InvalidField(std::string(field), absl::StrCat("unknown detector '", detector.name,
                                                 "'; one of ", ValidNames(snapshot)));
}

}  // namespace clearflow::glyphs
