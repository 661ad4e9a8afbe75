// NaN/Inf values, as solvers write them in blanked or solid regions: every reader loads the
// file, and the points holding them become invalid exactly as if `valid` were 0 there (mask
// cleared, values 0, counted in nonfinite_points), so derived fields, statistics and
// integration treat them like solid points.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/derived/derived_fields.h"
#include "common/derived/scalar_stats.h"
#include "common/field/trilinear_sampler.h"
#include "common/io/dataset_reader.h"
#include "common/io/vti_reader.h"
#include "common/io/vti_writer.h"
#include "tests/unit/io/io_test_util.h"

namespace clearflow::io {
namespace {

using testing::ScratchDir;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// Points other than `bad` keep their values and stay valid; `bad` is invalid with zeros.
void ExpectOnlyInvalid(const field::Snapshot& s, const std::string& array, int64_t bad,
                       const std::vector<float>& expected) {
  const field::PointArray* a = s.FindArray(array);
  ASSERT_NE(a, nullptr);
  ASSERT_EQ(a->values.size(), expected.size());
  EXPECT_EQ(s.nonfinite_points, 1);
  const int nc = a->components();
  for (int64_t p = 0; p < a->NumTuples(); ++p) {
    EXPECT_EQ(s.IsValid(p), p != bad) << p;
    for (int c = 0; c < nc; ++c)
      EXPECT_EQ(a->values[size_t(p * nc + c)], p == bad ? 0.0f : expected[size_t(p * nc + c)])
          << p << " " << c;
  }
}

TEST(NonFinite, EveryReaderLoadsAndMarksThePointsInvalid) {
  ScratchDir dir("nan");
  absl::StatusOr<field::Snapshot> vtk = ReadSnapshot(
      dir.Write("nan.vtk",
                "# vtk DataFile Version 2.0\nx\nASCII\nDATASET STRUCTURED_POINTS\n"
                "DIMENSIONS 2 2 1\nPOINT_DATA 4\nSCALARS p float\nLOOKUP_TABLE default\n"
                "1 2 nan 4\n"));
  ASSERT_TRUE(vtk.ok()) << vtk.status();
  ExpectOnlyInvalid(*vtk, "p", 2, {1, 2, 0, 4});
  // A double beyond float's range becomes Inf, in component 1 of point 1.
  absl::StatusOr<field::Snapshot> inf = ReadSnapshot(
      dir.Write("inf.vtk",
                "# vtk DataFile Version 2.0\nx\nASCII\nDATASET STRUCTURED_POINTS\n"
                "DIMENSIONS 2 1 1\nPOINT_DATA 2\nVECTORS velocity double\n7 8 9 1 1e300 1\n"));
  ASSERT_TRUE(inf.ok()) << inf.status();
  ExpectOnlyInvalid(*inf, "velocity", 1, {7, 8, 9, 0, 0, 0});

  field::Snapshot s;
  s.grid = field::UniformGrid::Make(math::Index3(5, 5, 1), math::Vec3::Zero(), math::Vec3::Ones());
  s.arrays.push_back({"p", field::ArrayKind::kScalar, std::vector<float>(25, 1.0f)});
  s.arrays[0].values[17] = kNaN;
  absl::StatusOr<field::Snapshot> vti = ReadSnapshot(dir.Write("nan.vti", VtiBytes(s)));
  ASSERT_TRUE(vti.ok()) << vti.status();
  std::vector<float> ones(25, 1.0f);
  ExpectOnlyInvalid(*vti, "p", 17, ones);

  std::string nrrd =
      "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 1 1\nendian: little\n"
      "encoding: raw\ncontent: temperature\n\n";
  const float v[2] = {3.f, -kInf};
  nrrd.append(reinterpret_cast<const char*>(v), 8);
  absl::StatusOr<field::Snapshot> n = ReadSnapshot(dir.Write("inf.nrrd", nrrd));
  ASSERT_TRUE(n.ok()) << n.status();
  ExpectOnlyInvalid(*n, "temperature", 1, {3, 0});
}

// A 6 x 5 x 4 field, linear so its gradient is known: u = (x + 2y, -y + z, 0.5 z), p = x - z.
field::Snapshot LinearField() {
  field::Snapshot s;
  s.grid = field::UniformGrid::Make(math::Index3(6, 5, 4), math::Vec3(0.0, 0.0, 0.0),
                                    math::Vec3(0.5, 0.5, 0.5));
  field::PointArray u{"velocity", field::ArrayKind::kVector, {}};
  field::PointArray p{"p", field::ArrayKind::kScalar, {}};
  field::PointArray valid{"valid", field::ArrayKind::kScalar, {}};
  for (int64_t k = 0; k < 4; ++k)
    for (int64_t j = 0; j < 5; ++j)
      for (int64_t i = 0; i < 6; ++i) {
        const math::Vec3 x = s.grid.Point(i, j, k);
        u.values.insert(u.values.end(),
                        {float(x.x() + 2 * x.y()), float(-x.y() + x.z()), float(0.5 * x.z())});
        p.values.push_back(float(x.x() - x.z()));
        valid.values.push_back(1.0f);
      }
  s.arrays = {u, p, valid};
  return s;
}

TEST(NonFinite, NaNPointsReadExactlyLikeValidZero) {
  ScratchDir dir("likevalid");
  // The same field twice: once with NaN/Inf at some points (valid = 1 everywhere), once with
  // zeros and valid = 0 at those points.
  field::Snapshot blanked = LinearField(), solid = LinearField();
  const std::vector<std::pair<int64_t, int>> bad = {{31, 0}, {32, 1}, {33, 2}, {61, 0}};
  const int64_t bad_pressure = 100;  // Inf in p only: invalid too
  for (const auto& [point, component] : bad) blanked.arrays[0].values[size_t(3 * point + component)] = kNaN;
  blanked.arrays[1].values[size_t(bad_pressure)] = kInf;
  for (int64_t point : {int64_t{31}, int64_t{32}, int64_t{33}, int64_t{61}, bad_pressure}) {
    for (int c = 0; c < 3; ++c) solid.arrays[0].values[size_t(3 * point + c)] = 0.0f;
    solid.arrays[1].values[size_t(point)] = 0.0f;
    solid.arrays[2].values[size_t(point)] = 0.0f;
  }
  absl::StatusOr<field::Snapshot> a = ReadVti(dir.Write("blanked.vti", VtiBytes(blanked)));
  absl::StatusOr<field::Snapshot> b = ReadVti(dir.Write("solid.vti", VtiBytes(solid)));
  ASSERT_TRUE(a.ok()) << a.status();
  ASSERT_TRUE(b.ok()) << b.status();
  EXPECT_EQ(a->nonfinite_points, 5);
  EXPECT_EQ(b->nonfinite_points, 0);
  EXPECT_EQ(a->valid, b->valid);
  ASSERT_EQ(a->arrays.size(), b->arrays.size());
  for (size_t i = 0; i < a->arrays.size(); ++i) {
    EXPECT_EQ(a->arrays[i].name, b->arrays[i].name);
    EXPECT_EQ(a->arrays[i].values, b->arrays[i].values) << a->arrays[i].name;
  }
  EXPECT_EQ(std::count(a->valid.begin(), a->valid.end(), uint8_t{0}), 5);

  // Statistics skip them, and the derived fields hold no NaN: the gradient of the linear field
  // is exact wherever the stencils avoid the invalid points.
  auto fields = std::make_shared<derived::DerivedFields>(
      std::make_shared<const field::Snapshot>(*std::move(a)));
  const field::Snapshot& snap = *fields->snapshot();
  auto speed = fields->Get(derived::Attribute::kVelocityMagnitude);
  ASSERT_TRUE(speed.ok()) << speed.status();
  const derived::ScalarStats st = derived::ComputeScalarStats(**speed, snap.valid);
  EXPECT_EQ(st.count, 6 * 5 * 4 - 5);
  EXPECT_TRUE(std::isfinite(st.mean) && std::isfinite(st.max));
  auto gradient = fields->Get(derived::Attribute::kGradient);
  ASSERT_TRUE(gradient.ok()) << gradient.status();
  for (float g : (*gradient)->values) ASSERT_TRUE(std::isfinite(g));
  const float* g0 = (*gradient)->Tuple(snap.grid.Index(1, 1, 3));  // far from every bad point
  const float expected[9] = {1, 2, 0, 0, -1, 1, 0, 0, 0.5};
  for (int c = 0; c < 9; ++c) EXPECT_NEAR(g0[c], expected[c], 1e-5) << c;

  // Interpolation in a cell touching a NaN point reports the invalid region; elsewhere inside.
  const field::TrilinearSampler sampler(snap, *snap.FindArray("velocity"));
  math::Vec3 out;
  const math::Vec3 near_bad = snap.grid.Point(1, 0, 1) + math::Vec3(0.1, 0.1, 0.1);  // point 31
  EXPECT_EQ(snap.grid.Index(1, 0, 1), 31);
  EXPECT_EQ(sampler.SampleVector(near_bad, &out), field::SampleOutcome::kInvalidRegion);
  EXPECT_EQ(sampler.SampleVector(snap.grid.Point(3, 3, 2) + math::Vec3(0.1, 0.1, 0.1), &out),
            field::SampleOutcome::kInside);
}

TEST(NonFinite, TheMaskOfAFileWithoutValidArraySurvivesExport) {
  ScratchDir dir("export");
  field::Snapshot s = LinearField();
  s.arrays.pop_back();  // no "valid" array
  s.arrays[0].values[size_t(3 * 45 + 2)] = kNaN;
  absl::StatusOr<field::Snapshot> in = ReadVti(dir.Write("in.vti", VtiBytes(s)));
  ASSERT_TRUE(in.ok()) << in.status();
  ASSERT_TRUE(in->HasMask());
  EXPECT_FALSE(in->IsValid(45));
  EXPECT_EQ(in->nonfinite_points, 1);
  // Written back, the mask becomes a "valid" array: the point stays invalid, now without NaN.
  absl::StatusOr<field::Snapshot> again = ReadVti(dir.Write("again.vti", VtiBytes(*in)));
  ASSERT_TRUE(again.ok()) << again.status();
  EXPECT_EQ(again->valid, in->valid);
  EXPECT_EQ(again->nonfinite_points, 0);
  EXPECT_EQ(again->FindArray("velocity")->values, in->FindArray("velocity")->values);
}

TEST(NonFinite, AFileWithoutNaNHasNoMaskAdded) {
  ScratchDir dir("clean");
  field::Snapshot s = LinearField();
  s.arrays.pop_back();
  absl::StatusOr<field::Snapshot> in = ReadVti(dir.Write("clean.vti", VtiBytes(s)));
  ASSERT_TRUE(in.ok()) << in.status();
  EXPECT_FALSE(in->HasMask());
  EXPECT_EQ(in->nonfinite_points, 0);
}

}  // namespace
}  // namespace clearflow::io
