// Expressive seeding (Paper E) end to end, per stage, and what resampling the streamlines for the
// Hausdorff matrix costs against the matrix of the curves as traced.
//   build/bin/seeding_bench [DATASET POINT_X POINT_Y POINT_Z WIDTH LENGTH COUNT GRID]
// Default: the case, ../shared/data/box/box.vtk around (0.35, 0.5, 0.3), width 0.3,
// length 2, 5 surfaces, a 45 x 45 lattice (2,025 streamlines of ~500 points), all threads, every
// method; the figures stage is timed apart (it is not part of the interactive loop).
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "common/io/dataset_reader.h"
#include "common/seeding/dense_streamlines.h"
#include "common/seeding/hausdorff.h"
#include "common/seeding/seed_surfaces.h"

namespace {

using namespace clearflow;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

int main(int argc, char** argv) {
  std::string path = std::string(CLEARFLOW_SHARED_DIR) + "/data/box/box.vtk";
  seeding::SeedSurfacesParams p;
  p.point = {0.35, 0.5, 0.3};
  p.width = 0.3;
  p.length = 2;
  p.count = 5;
  p.grid = 45;
  if (argc == 9) {
    path = argv[1];
    p.point = {std::stod(argv[2]), std::stod(argv[3]), std::stod(argv[4])};
    p.width = std::stod(argv[5]);
    p.length = std::stod(argv[6]);
    p.count = std::stoi(argv[7]);
    p.grid = std::stoi(argv[8]);
  }
  absl::StatusOr<field::Snapshot> snapshot = io::ReadSnapshot(path);
  if (!snapshot.ok()) {
    std::printf("%s: %s\n", path.c_str(), std::string(snapshot.status().message()).c_str());
    return 1;
  }
  auto source = integrate::SteadyVelocitySource::Make(std::make_shared<field::Snapshot>(std::move(*snapshot)));
  if (!source.ok()) return 1;
  std::printf("seeding_bench: %s, point (%g, %g, %g), width %g, length %g, %d surfaces, grid %d, %d threads\n",
              path.c_str(), p.point.x(), p.point.y(), p.point.z(), p.width, p.length, p.count, p.grid,
              omp_get_max_threads());
  for (const seeding::SeedingMethod m : {seeding::SeedingMethod::kSimilarity, seeding::SeedingMethod::kEdmunds2011,
                                         seeding::SeedingMethod::kEdmunds2012}) {
    p.method = m;
    std::vector<double> totals;
    seeding::SeedSurfacesResult last;
    for (int run = 0; run < 3; ++run) {
      p.figures = false;
      const auto start = Clock::now();
      absl::StatusOr<seeding::SeedSurfacesResult> r = seeding::SeedSurfaces(*source, p);
      if (!r.ok()) {
        std::printf("%s: %s\n", std::string(seeding::SeedingMethodName(m)).c_str(),
                    std::string(r.status().message()).c_str());
        return 1;
      }
      totals.push_back(Seconds(start));
      last = std::move(*r);
    }
    std::sort(totals.begin(), totals.end());
    const seeding::StageSeconds& s = last.seconds;
    std::printf(
        "%-12s end to end %.3f s (median of 3; without figures): streamlines %.3f, hausdorff %.3f, mds %.4f, "
        "tensor %.4f, curves %.4f, surfaces %.3f; %lld streamlines, %lld traced points, %zu surfaces\n",
        std::string(seeding::SeedingMethodName(m)).c_str(), totals[1], s.streamlines, s.hausdorff, s.mds, s.tensor,
        s.curves, s.surfaces, static_cast<long long>(last.streamline_count),
        static_cast<long long>(last.streamline_points), last.surfaces.size());
    p.figures = true;
    const auto start = Clock::now();
    absl::StatusOr<seeding::SeedSurfacesResult> r = seeding::SeedSurfaces(*source, p);
    if (r.ok())
      std::printf("%-12s figures %.3f s: depth complexity %.3f, visible area %.3f, occluded %.3f, "
                  "self-intersections %lld, mutual %lld, redundancy %.4f (total with figures %.3f s)\n",
                  "", r->seconds.figures, r->figures.depth_complexity_mean, r->figures.visible_area_fraction,
                  r->figures.occluded_fraction, static_cast<long long>(r->figures.self_intersections),
                  static_cast<long long>(r->figures.mutual_intersections), r->figures.redundancy, Seconds(start));
  }

  // The defaults (landmark MDS, 64 points a curve) against the full matrix of 256-point curves:
  // time, and how far the seeding curves move.
  for (const int stride : {1, 0}) {
    p.method = seeding::SeedingMethod::kSimilarity;
    p.figures = false;
    p.landmark_stride = stride;
    p.matrix_points = stride == 1 ? 256 : 0;
    const auto start = Clock::now();
    absl::StatusOr<seeding::SeedSurfacesResult> r = seeding::SeedSurfaces(*source, p);
    if (!r.ok()) return 1;
    static std::vector<std::vector<Eigen::Vector3d>> full_curves;
    double worst = 0;
    if (stride == 1) {
      full_curves = r->seed_curves;
    } else {
      for (size_t k = 0; k < std::min(full_curves.size(), r->seed_curves.size()); ++k) {
        seeding::CurveSet pair;
        pair.Add(full_curves[k]);
        pair.Add(r->seed_curves[k]);
        worst = std::max(worst, (*seeding::HausdorffMatrix(pair))(0, 1));
      }
    }
    std::printf("%s: %.3f s (hausdorff %.3f, mds %.4f), %lld landmarks%s\n",
                stride == 1 ? "full matrix, 256 points a curve" : "defaults (landmarks, 64 points)", Seconds(start), r->seconds.hausdorff, r->seconds.mds,
                static_cast<long long>(r->landmarks),
                stride == 1 ? "" : absl::StrCat(", seeding curves within ", worst, " of the full matrix's (Hausdorff)").c_str());
  }
  p.landmark_stride = 0;
  p.matrix_points = 0;

  // The resampling's cost: the matrix of the resampled curves against that of the traced ones.
  absl::StatusOr<seeding::SeedingPlane> plane = [&]() -> absl::StatusOr<seeding::SeedingPlane> {
    math::Vec3 u;
    source->Sample(p.point, 0, &u);
    return seeding::MakeSeedingPlane(p.point, u, p.width, p.grid);
  }();
  if (!plane.ok()) return 1;
  seeding::DenseParams dense;
  dense.half_length = p.length / 2;
  dense.step = 0.25 * source->Grid().spacing.minCoeff();
  dense.matrix_points = 128;
  absl::StatusOr<seeding::DenseStreamlines> lines = seeding::TraceDenseStreamlines(*source, *plane, dense);
  if (!lines.ok()) return 1;
  seeding::CurveSet traced;
  std::vector<Eigen::Vector3d> points;
  for (int64_t l = 0; l < lines->traced.NumLines(); ++l) {
    if (lines->node_row[size_t(l)] < 0) continue;
    points.clear();
    for (int64_t k = lines->traced.line_offsets[size_t(l)]; k < lines->traced.line_offsets[size_t(l) + 1]; ++k)
      points.push_back(lines->traced.points[size_t(lines->traced.line_connectivity[size_t(k)])].cast<double>());
    traced.Add(points);
  }
  auto start = Clock::now();
  absl::StatusOr<Eigen::MatrixXd> exact = seeding::HausdorffMatrix(traced);
  const double exact_seconds = Seconds(start);
  for (const int m : {64, 128, 256}) {
    seeding::CurveSet resampled;
    const double spacing = p.length / double(m - 1);
    for (int64_t i = 0; i < traced.size(); ++i) resampled.Add(seeding::ResampleByArcLength(traced.Curve(i), spacing));
    start = Clock::now();
    absl::StatusOr<Eigen::MatrixXd> approx = seeding::HausdorffMatrix(resampled);
    const double seconds = Seconds(start);
    if (!exact.ok() || !approx.ok()) return 1;
    const Eigen::MatrixXd diff = (*approx - *exact).cwiseAbs();
    std::printf("matrix of %lld curves: traced (%lld points) %.3f s; resampled to %d points a full curve "
                "(spacing %.4f): %.3f s, %.1fx faster, max |error| %.5f (mean %.6f, exact mean %.4f; grid spacing "
                "%.4f)\n",
                static_cast<long long>(traced.size()), static_cast<long long>(traced.points.size()), exact_seconds, m,
                spacing, seconds, exact_seconds / seconds, diff.maxCoeff(), diff.mean(), exact->mean(),
                source->Grid().spacing.minCoeff());
  }
  return 0;
}
