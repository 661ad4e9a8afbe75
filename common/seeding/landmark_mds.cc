#include "common/seeding/landmark_mds.h"

#include "absl/strings/str_cat.h"

namespace clearflow::seeding {

absl::StatusOr<MdsResult> LandmarkMds(const Eigen::MatrixXd& to_landmarks, std::span<const int64_t> landmarks,
                                      int k, int threads) {
  const int64_t n = to_landmarks.rows(), l = to_landmarks.cols();
  if (l < 2 || int64_t(landmarks.size()) != l)
    return absl::InvalidArgumentError(absl::StrCat("to_landmarks: needs >= 2 landmark columns, one per landmark row, got ",
                                                   l, " columns and ", landmarks.size(), " rows"));
  if (!to_landmarks.allFinite() || (to_landmarks.array() < 0).any())
    return absl::InvalidArgumentError("to_landmarks: distances must be finite and >= 0");
  for (int64_t c = 0; c < l; ++c)
    if (landmarks[size_t(c)] < 0 || landmarks[size_t(c)] >= n)
      return absl::InvalidArgumentError(
          absl::StrCat("to_landmarks: landmark ", c, " is row ", landmarks[size_t(c)], ", not in [0, ", n, ")"));
  Eigen::MatrixXd among(l, l);
  for (int64_t a = 0; a < l; ++a) among.row(a) = to_landmarks.row(landmarks[size_t(a)]);
  among = 0.5 * (among + among.transpose()).eval();  // exact already; guards the symmetry check
  absl::StatusOr<MdsResult> base = ClassicalMds(among, k, threads);
  if (!base.ok()) return base.status();
  MdsResult out = *base;
  const int dims = base->dimensions;
  const Eigen::ArrayXXd squared = among.array().square();
  const Eigen::RowVectorXd mean = squared.colwise().mean().matrix();
  // L#: row j = landmark coordinates column j / lambda_j (= v_j / sqrt(lambda_j)).
  Eigen::MatrixXd pinv(dims, l);
  for (int j = 0; j < dims; ++j) pinv.row(j) = base->coordinates.col(j).transpose() / base->eigenvalues(j);
  out.coordinates.resize(n, dims);
  for (int64_t a = 0; a < n; ++a) {
    const Eigen::RowVectorXd delta = to_landmarks.row(a).array().square().matrix() - mean;
    out.coordinates.row(a) = -0.5 * (pinv * delta.transpose()).transpose();
  }
  return out;
}

}  // namespace clearflow::seeding
