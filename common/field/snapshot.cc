#include "common/field/snapshot.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace clearflow::field {

const PointArray* Snapshot::FindArray(std::string_view name) const {
  for (const PointArray& a : arrays)
    if (a.name == name) return &a;
  return nullptr;
}

absl::StatusOr<const PointArray*> Snapshot::Velocity() const {
  for (std::string_view preferred : {"velocity", "U"}) {
    const PointArray* a = FindArray(preferred);
    if (a && a->kind == ArrayKind::kVector) return a;
  }
  for (const PointArray& a : arrays)
    if (a.kind == ArrayKind::kVector) return &a;
  return absl::FailedPreconditionError("dataset has no vector point array to use as velocity");
}

void Snapshot::DeriveMaskFromValidArray() {
  const PointArray* a = FindArray(kValidArrayName);
  if (!a || a->kind != ArrayKind::kScalar) return;
  valid.resize(a->values.size());
  for (size_t i = 0; i < valid.size(); ++i) valid[i] = a->values[i] != 0.0f ? 1 : 0;
}

int64_t Snapshot::MaskNonFinitePoints() {
  const int64_t n = grid.NumPoints();
  std::vector<uint8_t> bad;  // allocated at the first non-finite value: most files have none
  for (const PointArray& a : arrays) {
    const float* v = a.values.data();
    const int64_t count = int64_t(a.values.size());
    int64_t first = count;
#pragma omp parallel for reduction(min : first) schedule(static)
    for (int64_t i = 0; i < count; ++i)
      if (!std::isfinite(v[i]) && i < first) first = i;
    if (first == count) continue;
    if (bad.empty()) bad.assign(size_t(n), 0);
    const int nc = a.components();
    for (int64_t i = first; i < count; ++i)
      if (!std::isfinite(v[i])) bad[size_t(i / nc)] = 1;
  }
  nonfinite_points = 0;
  if (bad.empty()) return 0;
  if (valid.empty()) valid.assign(size_t(n), 1);
  for (int64_t p = 0; p < n; ++p) {
    if (!bad[size_t(p)]) continue;
    ++nonfinite_points;
    valid[size_t(p)] = 0;
    for (PointArray& a : arrays)
      std::fill_n(a.values.data() + p * a.components(), a.components(), 0.0f);
  }
  return nonfinite_points;
}

absl::Status Snapshot::Validate() const {
  if (absl::Status s = grid.Validate(); !s.ok()) return s;
  const int64_t n = grid.NumPoints();
  for (const PointArray& a : arrays) {
    if (a.NumTuples() != n || int64_t(a.values.size()) != n * a.components())
      return absl::InvalidArgumentError(absl::StrCat("array '", a.name, "' has ", a.values.size(),
                                                     " values, expected ", n * a.components()));
  }
  if (!valid.empty() && int64_t(valid.size()) != n)
    return absl::InvalidArgumentError(
        absl::StrCat("validity mask has ", valid.size(), " entries, expected ", n));
  return absl::OkStatus();
}

}  // namespace clearflow::field
