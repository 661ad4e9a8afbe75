// ABC streamlines compared point by point with vtkStreamTracer's output (VTK 9.1,
// ../shared/anchors/vtk/reference): RK4, 0.05 length-unit steps, float32 samples.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "common/integrate/integral_curves.h"
#include "tests/unit/integrate/test_fields.h"

namespace clearflow::integrate {
namespace {

using math::Vec3;

struct RefPoint {
  Vec3 x;
  double time;
};

std::vector<std::vector<double>> ReadCsv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<double>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::strtod(cell.c_str(), nullptr));
    rows.push_back(row);
  }
  return rows;
}

TEST(VtkReference, AbcRk4StreamlinesMatchVtkPointByPoint) {
  const std::string dir = std::string(CLEARFLOW_SHARED_DIR) + "/anchors/vtk/reference/";
  const auto seeds_rows = ReadCsv(dir + "streamlines_rk4_20seeds_vtk9.1.0_seeds.csv");
  const auto ref_rows = ReadCsv(dir + "streamlines_rk4_20seeds_vtk9.1.0.csv");
  ASSERT_EQ(seeds_rows.size(), 20u) << "missing " << dir;
  std::vector<Vec3> seeds;
  for (const auto& r : seeds_rows) seeds.emplace_back(r[1], r[2], r[3]);
  std::map<int, std::vector<RefPoint>> ref;
  for (const auto& r : ref_rows) ref[int(r[0])].push_back({Vec3(r[2], r[3], r[4]), r[5]});

  absl::StatusOr<SteadyVelocitySource> src = SteadyVelocitySource::Make(testing::AbcField(128));
  ASSERT_TRUE(src.ok());
  CurveParams p;  // bench_streamtracer.py's PARAMS
  p.integrator.step_unit = StepUnit::kLength;
  p.integrator.length_time = LengthModeTime::kVtkStartSpeed;  // VTK's time rule
  p.integrator.step_size = 0.05;
  p.integrator.max_length = 20.0;
  p.integrator.max_steps = 2000;
  p.integrator.terminal_speed = 1e-12;
  p.integrator.end_on_boundary = false;
  absl::StatusOr<CurveSet> vtk_mode = TraceStreamlines(*src, seeds, p);
  p.integrator.end_on_boundary = true;
  absl::StatusOr<CurveSet> ours = TraceStreamlines(*src, seeds, p);
  ASSERT_TRUE(vtk_mode.ok() && ours.ok());
  const Vec3 hi = src->Grid().BoundsMax();
  double max_dev = 0.0;
  for (int s = 0; s < 20; ++s) {
    std::vector<RefPoint> r = ref[s];
    const Curve& c = vtk_mode->curves[size_t(s)];
    // VTK's image-data cell search accepts points up to sqrt(1e-8) x the box diagonal
    // (1.1e-3 here) outside the box, so it may keep one more point just outside it.
    if (r.size() == c.vertices.size() + 1) {
      const Vec3 last = r.back().x;
      const double outside = std::max((-last).maxCoeff(), (last - hi).maxCoeff());
      EXPECT_GT(outside, 0.0) << "seed " << s;
      EXPECT_LT(outside, 1.1e-3) << "seed " << s;
      r.pop_back();
    }
    ASSERT_EQ(c.vertices.size(), r.size()) << "seed " << s;
    EXPECT_EQ(c.termination_forward, Termination::kOutOfDomain);
    for (size_t i = 0; i < r.size(); ++i) {
      max_dev = std::max(max_dev, (c.vertices[i].position - r[i].x).norm());
      EXPECT_LT((c.vertices[i].position - r[i].x).norm(), 2e-6) << "seed " << s << " point " << i;
      EXPECT_NEAR(c.vertices[i].time, r[i].time, 2e-6 * (1 + r[i].time));
    }
    // Ending on the boundary: the same points, plus a last one on a face of the box (none
    // when VTK's last point already lies within the tolerance of the face).
    const Curve& b = ours->curves[size_t(s)];
    ASSERT_GE(b.vertices.size(), r.size());
    ASSERT_LE(b.vertices.size(), r.size() + 1);
    EXPECT_EQ(b.vertices[r.size() - 1].position, c.vertices.back().position);
    const Vec3 e = b.vertices.back().position;
    const double to_face = std::min(e.minCoeff(), (hi - e).minCoeff());
    EXPECT_LT(std::abs(to_face), 1e-5) << "seed " << s;
    EXPECT_LT((e - c.vertices.back().position).norm(), 0.05 + 1e-9);
  }
  RecordProperty("max_deviation_vs_vtk", std::to_string(max_dev));
  // The default time rule (the time integrated with the position) leaves the positions as
  // they are and corrects VTK's first-order times by far more than the tolerance above.
  p.integrator.end_on_boundary = false;
  p.integrator.length_time = LengthModeTime::kQuadrature;
  absl::StatusOr<CurveSet> quad = TraceStreamlines(*src, seeds, p);
  ASSERT_TRUE(quad.ok());
  double max_time_change = 0.0;
  for (int s = 0; s < 20; ++s) {
    const Curve& c = vtk_mode->curves[size_t(s)];
    const Curve& q = quad->curves[size_t(s)];
    ASSERT_EQ(q.vertices.size(), c.vertices.size());
    for (size_t i = 0; i < c.vertices.size(); ++i) {
      ASSERT_EQ(q.vertices[i].position, c.vertices[i].position);
      max_time_change =
          std::max(max_time_change, std::abs(q.vertices[i].time - c.vertices[i].time));
    }
  }
  EXPECT_GT(max_time_change, 1e-3);
  RecordProperty("max_time_change_vs_vtk_rule", std::to_string(max_time_change));
}

}  // namespace
}  // namespace clearflow::integrate
