#include "common/derived/attributes.h"

#include <algorithm>
#include <array>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "common/derived/eigen_batch.h"
#include "common/memory/large_vector.h"
#include "common/derived/pointwise.h"

namespace clearflow::derived {
namespace {

constexpr std::array<std::string_view, kNumAttributes> kNames = {
    "velocity_magnitude", "vorticity_magnitude", "strain_norm", "q",
    "lambda2",            "shear",               "helicity",    "normalized_helicity",
    "vorticity",          "gradient",            "strain_rate", "rotation"};

// Applies batch(g, count, out) to consecutive chunks of points in parallel, then zeros the
// invalid points.
template <typename Batch>
void ForEachChunk(int64_t n, const float* g, const uint8_t* valid, float* out, Batch batch) {
  constexpr int64_t kChunk = 4096;
  const int64_t chunks = (n + kChunk - 1) / kChunk;
#pragma omp parallel for schedule(static)
  for (int64_t c = 0; c < chunks; ++c) {
    const int64_t lo = c * kChunk, count = std::min(kChunk, n - lo);
    batch(g + 9 * lo, count, out + lo);
  }
  if (!valid) return;
#pragma omp parallel for schedule(static)
  for (int64_t p = 0; p < n; ++p)
    if (!valid[p]) out[p] = 0.0f;
}

// Applies fn(u, g, out) at every point (3 velocity floats, 9 gradient floats, `components`
// output floats), then writes zeros at invalid points. The compute loop has no branch on the
// mask so that it vectorizes; fn is a template argument so it inlines.
template <typename Fn>
void ForEachPoint(int64_t n, const float* u, const float* g, const uint8_t* valid,
                  int components, float* out, Fn fn) {
#pragma omp parallel for simd schedule(static)
  for (int64_t p = 0; p < n; ++p) fn(u + 3 * p, g + 9 * p, out + p * components);
  if (!valid) return;
#pragma omp parallel for schedule(static)
  for (int64_t p = 0; p < n; ++p) {
    if (valid[p]) continue;
    for (int c = 0; c < components; ++c) out[p * components + c] = 0.0f;
  }
}

}  // namespace

std::string_view AttributeName(Attribute attribute) { return kNames[size_t(attribute)]; }

absl::StatusOr<Attribute> AttributeFromName(std::string_view name) {
  for (size_t i = 0; i < kNames.size(); ++i)
    if (kNames[i] == name) return Attribute(i);
  // Debian's abseil takes no std::string_view in StrCat, hence the std::string copies.
  return absl::NotFoundError(absl::StrCat("unknown attribute '", std::string(name),
                                          "'; valid names: ", absl::StrJoin(AttributeNames(), ", ")));
}

const std::vector<std::string>& AttributeNames() {
  static const auto* names = new std::vector<std::string>(kNames.begin(), kNames.end());
  return *names;
}

field::ArrayKind AttributeKind(Attribute attribute) {
  switch (attribute) {
    case Attribute::kVorticity: return field::ArrayKind::kVector;
    case Attribute::kGradient:
    case Attribute::kStrainRate:
    case Attribute::kRotation: return field::ArrayKind::kTensor;
    default: return field::ArrayKind::kScalar;
  }
}

field::PointArray ComputeAttribute(Attribute attribute, const field::PointArray& velocity,
                                   const std::vector<float>& gradient,
                                   const std::vector<uint8_t>& valid) {
  field::PointArray result{std::string(AttributeName(attribute)), AttributeKind(attribute), {}};
  const int64_t n = velocity.NumTuples();
  if (velocity.kind != field::ArrayKind::kVector || int64_t(gradient.size()) != 9 * n ||
      (!valid.empty() && int64_t(valid.size()) != n))
    return result;
  const int nc = result.components();
  result.values = memory::LargeVector<float>(size_t(n) * nc);
  const float* u = velocity.values.data();
  const float* g = gradient.data();
  const uint8_t* m = valid.empty() ? nullptr : valid.data();
  float* out = result.values.data();
  switch (attribute) {
    case Attribute::kVelocityMagnitude:
      ForEachPoint(n, u, g, m, nc, out, [](const float* v, const float*, float* o) {
        o[0] = float(Norm3(v));
      });
      break;
    case Attribute::kVorticityMagnitude:
      ForEachPoint(n, u, g, m, nc, out, [](const float*, const float* j, float* o) {
        double w[3];
        Vorticity(j, w);
        o[0] = float(Norm3(w));
      });
      break;
    case Attribute::kStrainNorm:
      ForEachPoint(n, u, g, m, nc, out,
                   [](const float*, const float* j, float* o) { o[0] = float(StrainNorm(j)); });
      break;
    case Attribute::kQ:
      ForEachPoint(n, u, g, m, nc, out,
                   [](const float*, const float* j, float* o) { o[0] = float(QCriterion(j)); });
      break;
    case Attribute::kLambda2:
      ForEachChunk(n, g, m, out, internal::Lambda2Batch);
      break;
    case Attribute::kShear:
      ForEachChunk(n, g, m, out, internal::ShearBatch);
      break;
    case Attribute::kHelicity:
      ForEachPoint(n, u, g, m, nc, out, [](const float* v, const float* j, float* o) {
        double w[3];
        Vorticity(j, w);
        o[0] = float(Helicity(v, w));
      });
      break;
    case Attribute::kNormalizedHelicity:
      ForEachPoint(n, u, g, m, nc, out, [](const float* v, const float* j, float* o) {
        double w[3];
        Vorticity(j, w);
        o[0] = float(NormalizedHelicity(v, w));
      });
      break;
    case Attribute::kVorticity:
      ForEachPoint(n, u, g, m, nc, out, [](const float*, const float* j, float* o) {
        o[0] = j[7] - j[5];
        o[1] = j[2] - j[6];
        o[2] = j[3] - j[1];
      });
      break;
    case Attribute::kGradient:
      ForEachPoint(n, u, g, m, nc, out, [](const float*, const float* j, float* o) {
        for (int c = 0; c < 9; ++c) o[c] = j[c];
      });
      break;
    case Attribute::kStrainRate:
    case Attribute::kRotation: {
      const float sign = attribute == Attribute::kStrainRate ? 1.0f : -1.0f;
      ForEachPoint(n, u, g, m, nc, out, [sign](const float*, const float* j, float* o) {
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) o[3 * r + c] = 0.5f * (j[3 * r + c] + sign * j[3 * c + r]);
      });
      break;
    }
  }
  return result;
}

}  // namespace clearflow::derived
