// Coherency measures (thesis ch. 4 sec. 1, Paper B): how alike a set of samples is in one
// flow attribute, a number in [0, 1] where 1 means all equal. The pruning grows a region while
// its coherency stays at least the user's threshold tau.
//
// Vectors (velocity, vorticity), for samples v_1..v_n:
//   magnitude    C_m = 1 - (max_i |v_i| - min_i |v_i|) / s, s = the attribute's largest |v|
//                over the relevant samples (so C_m = 1 - the normalized spread of magnitudes);
//   orientation  C_o = |sum_i u_i| / m, the mean resultant length of the unit directions
//                u_i = v_i / |v_i| of the m samples with |v_i| > 0 (zero vectors have no
//                direction and do not count; m <= 1 gives 1);
// Strain rate tensor (symmetric), eigenvalues l1 >= l2 >= l3, major / minor eigenvectors e1, e3:
//   magnitude    C_m = 1 - max_k (max_i l_k,i - min_i l_k,i) / s, s = the largest |l| over the
//                relevant samples (the spread of each eigenvalue, the worst of the three);
//   orientation  eigenvectors have no sign, so directions are compared as axes: for e1 the mean
//                dyad D = sum_i e1_i e1_i^T / m has largest eigenvalue mu in [1/3, 1] (1/3 for
//                axes spread evenly, 1 for one axis) and C = (3 mu - 1) / 2; the same for e3;
//                C_o is the smaller (e2 follows from e1 and e3). Isotropic samples (l1 - l3 below
//                1e-9 s) have no principal directions and do not count.
// both           min(C_m, C_o): coherent in magnitude and in orientation.
// Every measure is 1 for a single sample.
#pragma once

#include <array>
#include <cstdint>

#include "common/math/vec3.h"

namespace clearflow::glyphs {

enum class CoherencyMeasure { kMagnitude, kOrientation, kBoth };

// What the measures read of one sample, computed once per sample.
struct SampleFeature {
  std::array<double, 3> magnitudes{};  // vector: {|v|, 0, 0}; tensor: {l1, l2, l3}
  math::Vec3 axis_a = math::Vec3::Zero();  // vector: unit direction; tensor: e1 (zero: none)
  math::Vec3 axis_b = math::Vec3::Zero();  // tensor: e3
  bool directional = false;  // counts for the orientation measure
};

SampleFeature VectorFeature(const float* v);
// `t` is a row-major 3x3 tensor; only its symmetric part is read. `isotropy_floor`: below this
// eigenvalue spread the sample has no principal directions (1e-9 of the attribute's scale).
SampleFeature TensorFeature(const float* t, double isotropy_floor);
// The scale s of the magnitude measure for one sample: |v| or max |l_k|.
double FeatureScale(const SampleFeature& f, bool tensor);

// The running coherency of a growing set of samples; copying it is cheap (a few doubles), so
// the pruning tries a shell on a copy and keeps the copy only when the shell passes.
class CoherencyAccumulator {
 public:
  CoherencyAccumulator(bool tensor, CoherencyMeasure measure, double scale)
      : tensor_(tensor), measure_(measure), scale_(scale) {}

  void Add(const SampleFeature& f);
  double Value() const;
  int64_t count() const { return count_; }

 private:
  double MagnitudeValue() const;
  double OrientationValue() const;

  bool tensor_;
  CoherencyMeasure measure_;
  double scale_;
  int64_t count_ = 0;
  int64_t directional_ = 0;
  std::array<double, 3> min_{}, max_{};
  math::Vec3 sum_a_ = math::Vec3::Zero();  // vectors: sum of unit directions
  math::Mat3 dyad_a_ = math::Mat3::Zero(), dyad_b_ = math::Mat3::Zero();  // tensors
};

}  // namespace clearflow::glyphs
