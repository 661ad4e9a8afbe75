#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "common/splitting/complexity.h"
#include "common/splitting/cut_search.h"
#include "common/splitting/exploded_view.h"
#include "common/splitting/iso_cut.h"
#include "common/splitting/split_tree.h"
#include "common/splitting/split_visibility.h"
#include "tests/unit/splitting/test_surfaces.h"

namespace clearflow::splitting {
namespace {

using testing::FlatSheet;
using testing::JoinedCylinders;
using testing::Scroll;

double Radius(const Eigen::Vector3d& p) {
  return std::hypot(p.x(), p.y());
}

// The area-weighted mean radius of a piece.
double MeanRadius(const SurfacePiece& piece) {
  std::vector<double> r;
  for (const Eigen::Vector3d& p : piece.points)
    r.push_back(Radius(p));
  return AreaMean(piece, r);
}

// A UV sphere about the origin (closed), with q and time arrays so it can be a piece.
mesh::PolyData Sphere(double radius, int stacks = 40, int slices = 80) {
  mesh::PolyData m;
  for (int i = 0; i <= stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      const double th = std::numbers::pi * i / stacks, ph = 2 * std::numbers::pi * j / slices;
      m.points.push_back(math::Vec3f(float(radius * std::sin(th) * std::cos(ph)),
                                     float(radius * std::sin(th) * std::sin(ph)),
                                     float(radius * std::cos(th))));
    }
  for (int i = 0; i < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      const int64_t a = i * slices + j, b = i * slices + (j + 1) % slices,
                    c = (i + 1) * slices + (j + 1) % slices, d = (i + 1) * slices + j;
      if (i > 0)
        m.triangles.push_back({a, b, c});
      if (i + 1 < stacks)
        m.triangles.push_back({a, c, d});
    }
  return m;
}

TEST(Complexity, ConcentricSpheres) {
  // Outer points see the inner sphere between them and the centre once, head on (weight ~1); inner
  // points have nothing between them and the centre.
  mesh::PolyData both = Sphere(1.0);
  const mesh::PolyData inner = Sphere(0.5);
  const int64_t offset = both.NumPoints();
  both.points.insert(both.points.end(), inner.points.begin(), inner.points.end());
  for (auto t : inner.triangles)
    both.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  absl::StatusOr<SurfacePiece> piece = PieceFromPolyData(both, "spheres");
  ASSERT_TRUE(piece.ok()) << piece.status();
  absl::StatusOr<std::vector<double>> c = ComputeComplexity(*piece, Eigen::Vector3d::Zero());
  ASSERT_TRUE(c.ok()) << c.status();
  for (size_t i = 0; i < c->size(); ++i) {
    const double r = piece->points[i].norm();
    if (r > 0.75) {
      EXPECT_NEAR((*c)[i], 1.0, 0.01) << "outer point " << i;
    } else {
      EXPECT_EQ((*c)[i], 0.0) << "inner point " << i;
    }
  }
}

TEST(Complexity, FlatSheetHidesNothingFromItsCentre) {
  absl::StatusOr<SplitTree> tree = SplitSurface(FlatSheet(), SplitParams{});
  ASSERT_TRUE(tree.ok()) << tree.status();
  ASSERT_EQ(tree->nodes.size(), 1u);
  EXPECT_EQ(tree->nodes[0].own_complexity, 0.0);
  EXPECT_NE(tree->nodes[0].stop, StopReason::kSplit);
  EXPECT_EQ(tree->leaves, std::vector<int>{0});
}

TEST(CutSearch, ScoresAreExactOnAPlane) {
  // A unit square in the xz plane, time = x, q = z; complexity = z (linear): the iso-line time = c
  // has length 1 and mean complexity 1/2, the area below is c.
  absl::StatusOr<SurfacePiece> piece = PieceFromPolyData(FlatSheet(11), "sheet");
  ASSERT_TRUE(piece.ok());
  std::vector<double> z;
  for (const auto& p : piece->points)
    z.push_back(p.z());
  const std::vector<CutCandidate> c = ScoreCuts(*piece, CutKind::kTimeline, z, {0.25, 0.5, 0.83, 0.3});
  const double values[] = {0.25, 0.5, 0.83, 0.3};
  for (size_t k = 0; k < c.size(); ++k) {
    EXPECT_EQ(c[k].value, values[k]);
    EXPECT_NEAR(c[k].area_below, values[k],
                1e-6);  // float points: 1e-7 off the grid
    EXPECT_NEAR(c[k].area_below + c[k].area_above, PieceArea(*piece), 1e-12);
    EXPECT_NEAR(c[k].length, 1.0, 1e-6);
    EXPECT_NEAR(c[k].mean_complexity, 0.5, 1e-6);
    const double ratio = std::min(values[k], 1 - values[k]) / std::max(values[k], 1 - values[k]);
    EXPECT_NEAR(c[k].score, 0.5 * ratio, 1e-6);
  }
  // 0.5 is exactly a column of vertices: the iso-line runs along edges and counts once.
  EXPECT_NEAR(c[1].length, 1.0, 1e-6);
}

TEST(CutSearch, TiesGoToTheStreamlineThenTheSmallerValue) {
  // time == q: both kinds score every value alike.
  mesh::PolyData m = Scroll(0.2, 1.0, 2.0, 200, 20);
  auto& t = m.point_data[1].values;
  t = m.point_data[0].values;
  absl::StatusOr<SurfacePiece> piece = PieceFromPolyData(m, "scroll");
  ASSERT_TRUE(piece.ok());
  const std::vector<double> ones(piece->points.size(), 1.0);
  const CutSearch s = FindBestCut(*piece, ones, true, true, 64);
  EXPECT_EQ(s.best.kind, CutKind::kStreamline);
  // Constant complexity: the score is the area ratio, largest at the median value 0.5; the
  // candidates either side of it tie and the smaller wins.
  EXPECT_NEAR(s.best.value, 0.5, 1.0 / 64);
  EXPECT_LE(s.best.value, 0.5);
}

void ExpectExactCut(const SurfacePiece& parent, const IsoCut& cut, const char* array, double c) {
  const double a = PieceArea(parent), b = PieceArea(cut.below), d = PieceArea(cut.above);
  EXPECT_NEAR((b + d) / a, 1.0, 1e-12);
  EXPECT_GT(b, 0);
  EXPECT_GT(d, 0);
  const std::vector<double>& fb = cut.below.arrays[size_t(cut.below.Find(array))].values;
  const std::vector<double>& fa = cut.above.arrays[size_t(cut.above.Find(array))].values;
  for (double v : fb)
    EXPECT_LE(v, c);
  for (double v : fa)
    EXPECT_GE(v, c);
  // Every array survives, one value per point.
  for (const SurfacePiece* p : {&cut.below, &cut.above}) {
    ASSERT_EQ(p->arrays.size(), parent.arrays.size());
    for (const PieceArray& arr : p->arrays)
      EXPECT_EQ(arr.values.size(), p->points.size() * size_t(arr.components));
    for (const auto& t : p->triangles)
      for (int64_t v : t) {
        ASSERT_GE(v, 0);
        ASSERT_LT(v, p->NumPoints());
      }
  }
  // The cut curve lies on both pieces: each of its points is a vertex of each, bit for bit, and the
  // cut array is exactly c there.
  auto keys = [](const SurfacePiece& p) {
    std::set<std::array<double, 3>> s;
    for (const auto& x : p.points)
      s.insert({x.x(), x.y(), x.z()});
    return s;
  };
  const auto kb = keys(cut.below), ka = keys(cut.above);
  ASSERT_FALSE(cut.polylines.empty());
  const std::vector<double>& fc = cut.curve_points.arrays[size_t(cut.curve_points.Find(array))].values;
  for (size_t i = 0; i < cut.curve_points.points.size(); ++i) {
    const auto& x = cut.curve_points.points[i];
    EXPECT_TRUE(kb.count({x.x(), x.y(), x.z()})) << i;
    EXPECT_TRUE(ka.count({x.x(), x.y(), x.z()})) << i;
    EXPECT_NEAR(fc[i], c, 1e-7 * std::max(1.0, std::abs(c)));
  }
}

TEST(IsoCut, PiecesTileTheParentExactly) {
  absl::StatusOr<SurfacePiece> piece = PieceFromPolyData(Scroll(), "scroll");
  ASSERT_TRUE(piece.ok());
  // Through triangles (generic values) and exactly along a column of vertices (q = 1/29 * 10).
  for (const auto& [array, c] :
       std::vector<std::pair<const char*, double>>{{"time", 7.3}, {"q", 0.4321}, {"q", float(10.0 / 29.0)}}) {
    absl::StatusOr<IsoCut> cut = CutAlongIsoLine(*piece, array, c);
    ASSERT_TRUE(cut.ok()) << cut.status();
    SCOPED_TRACE(std::string(array) + " = " + std::to_string(c));
    ExpectExactCut(*piece, *cut, array, c);
    // No triangle lost or duplicated: an uncut parent triangle is in exactly one piece, and the
    // counts add up (each cut triangle becomes three: a triangle and a quad's two).
    const size_t t = piece->triangles.size();
    const size_t split = cut->below.triangles.size() + cut->above.triangles.size() - t;
    EXPECT_EQ(split % 2, 0u);
  }
  // A streamline cut of a stream surface is one curve of the surface's height... its length: the
  // scroll's path length (time spans it) for a q cut.
  absl::StatusOr<IsoCut> q_cut = CutAlongIsoLine(*piece, "q", 0.4321);
  ASSERT_TRUE(q_cut.ok());
  double tmax = 0;
  for (double v : piece->arrays[size_t(piece->Find("time"))].values)
    tmax = std::max(tmax, v);
  EXPECT_NEAR(q_cut->length, tmax, 1e-4 * tmax);
  EXPECT_EQ(q_cut->polylines.size(), 1u);
}

TEST(IsoCut, BadArrayOrValue) {
  absl::StatusOr<SurfacePiece> piece = PieceFromPolyData(FlatSheet(), "sheet");
  ASSERT_TRUE(piece.ok());
  EXPECT_EQ(CutAlongIsoLine(*piece, "speed", 0.5).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(CutAlongIsoLine(*piece, "q", NAN).status().code(), absl::StatusCode::kInvalidArgument);
}

// The first cut of a scroll: a time line between the inner turns and the outer ones.
void ExpectInnerOuterSplit(const mesh::PolyData& surface, bool whole_turns) {
  SplitParams p;
  p.levels = 1;
  absl::StatusOr<SplitTree> tree = SplitSurface(surface, p);
  ASSERT_TRUE(tree.ok()) << tree.status();
  ASSERT_EQ(tree->nodes.size(), 3u);
  const SplitNode& root = tree->nodes[0];
  ASSERT_TRUE(root.cut.has_value());
  EXPECT_EQ(root.cut->candidate.kind, CutKind::kTimeline);
  const SplitNode& inner = tree->nodes[size_t(root.children[0])];  // time below the cut: inside
  const SplitNode& outer = tree->nodes[size_t(root.children[1])];
  EXPECT_LT(MeanRadius(inner.piece), MeanRadius(outer.piece));
  if (whole_turns) {
    // The radius grows along the spiral: a time line leaves every inner turn inside.
    double inner_max = 0, outer_min = HUGE_VAL;
    for (const auto& x : inner.piece.points)
      inner_max = std::max(inner_max, Radius(x));
    for (const auto& x : outer.piece.points)
      outer_min = std::min(outer_min, Radius(x));
    EXPECT_LE(inner_max, outer_min + 1e-6);
  }
  // Points of the outer layers have the inner layers behind them: they induce more occlusion.
  EXPECT_LT(inner.mean_complexity, outer.mean_complexity);
  EXPECT_NEAR((inner.area + outer.area) / root.area, 1.0, 1e-9);
  // A piece alone hides no more than it did inside its parent (up to the cut's new points,
  // interpolated in the parent's field and traced in their own).
  EXPECT_LE(inner.own_complexity, inner.mean_complexity * (1 + 1e-3));
  EXPECT_LE(outer.own_complexity, outer.mean_complexity * (1 + 1e-3));
  EXPECT_LT(outer.own_complexity, outer.mean_complexity * 0.9) << "the inner layers are gone";
  EXPECT_EQ(tree->leaves, (std::vector<int>{1, 2}));
}

TEST(SplitSurface, ScrollFirstCutSeparatesInnerTurnsFromOuter) {
  ExpectInnerOuterSplit(Scroll(), true);
}
// The area ratio puts this cut where the two pieces' areas balance, a little into the outer
// cylinder (whose points all have the inner one behind them): the inner piece is the inner cylinder
// and the start of the outer one.
TEST(SplitSurface, JoinedCylindersFirstCutSeparatesInnerFromOuter) {
  ExpectInnerOuterSplit(JoinedCylinders(), false);
}

TEST(SplitSurface, TreeInvariants) {
  SplitParams p;
  p.levels = 3;
  p.min_complexity = 0;
  absl::StatusOr<SplitTree> tree = SplitSurface(Scroll(), p);
  ASSERT_TRUE(tree.ok()) << tree.status();
  ASSERT_GE(tree->nodes.size(), 5u);
  for (const SplitNode& n : tree->nodes) {
    EXPECT_EQ(n.id, &n - tree->nodes.data());
    EXPECT_LE(n.depth, 3);
    EXPECT_GE(n.piece.Find("q"), 0);
    EXPECT_GE(n.piece.Find("time"), 0);
    EXPECT_GE(n.piece.Find("complexity"), 0);
    if (n.parent >= 0) {
      EXPECT_GE(n.piece.Find("parent_complexity"), 0);
    }
    if (n.children[0] < 0) {
      EXPECT_FALSE(n.cut.has_value());
      continue;
    }
    ASSERT_TRUE(n.cut.has_value());
    EXPECT_GT(n.cut->candidate.score, 0);
    const SplitNode& a = tree->nodes[size_t(n.children[0])];
    const SplitNode& b = tree->nodes[size_t(n.children[1])];
    EXPECT_EQ(a.parent, n.id);
    EXPECT_EQ(b.depth, n.depth + 1);
    EXPECT_NEAR((a.area + b.area) / n.area, 1.0, 1e-9);
    const IsoCut redo =
        *CutAlongIsoLine(n.piece, CutArrayName(n.cut->candidate.kind), n.cut->candidate.value);
    ExpectExactCut(n.piece, redo, CutArrayName(n.cut->candidate.kind), n.cut->candidate.value);
  }
  double leaves = 0;
  for (int l : tree->leaves)
    leaves += tree->nodes[size_t(l)].area;
  EXPECT_NEAR(leaves / tree->nodes[0].area, 1.0, 1e-9);
}

TEST(SplitSurface, ExplodedLeavesAreSeenMoreThanTheRoot) {
  SplitParams p;
  p.levels = 2;
  absl::StatusOr<SplitTree> tree = SplitSurface(Scroll(), p);
  ASSERT_TRUE(tree.ok()) << tree.status();
  const ExplodedView view = ExplodeTree(*tree, 1.0);
  ASSERT_EQ(view.leaves.size(), tree->leaves.size());
  ASSERT_EQ(view.cuts.size(), tree->nodes.size() - tree->leaves.size());
  const mesh::PolyData root = PieceToPolyData(tree->nodes[0].piece);
  absl::StatusOr<VisibilitySummary> before = MeasureVisibility({&root, 1});
  absl::StatusOr<VisibilitySummary> after = MeasureVisibility(view.leaves);
  ASSERT_TRUE(before.ok() && after.ok());
  EXPECT_NEAR(after->area / before->area, 1.0, 1e-5);
  EXPECT_GT(after->visible_area_fraction, before->visible_area_fraction + 0.1)
      << before->visible_area_fraction << " -> " << after->visible_area_fraction;
  EXPECT_LT(after->depth_complexity_mean, before->depth_complexity_mean);
  // No two leaves overlap: the cut at their common ancestor pushed their sides apart until they
  // were a gap apart along some direction, so every pair of points is at least that far.
  Eigen::Vector3d lo, hi;
  PieceBounds(tree->nodes[0].piece, &lo, &hi);
  const double gap = kExplodeGap * (hi - lo).norm();
  for (size_t i = 0; i < view.leaves.size(); ++i)
    for (size_t j = i + 1; j < view.leaves.size(); ++j) {
      double nearest = HUGE_VAL;
      for (size_t a = 0; a < view.leaves[i].points.size(); a += 3)
        for (size_t b = 0; b < view.leaves[j].points.size(); b += 3)
          nearest = std::min(nearest, double((view.leaves[i].points[a] - view.leaves[j].points[b]).norm()));
      EXPECT_GE(nearest, 0.999 * gap) << "leaves " << i << " and " << j;
    }
  // explode 0 moves nothing.
  const ExplodedView still = ExplodeTree(*tree, 0.0);
  for (const auto& o : still.offsets)
    EXPECT_EQ(o.norm(), 0.0);
}

TEST(SplitSurface, BadInput) {
  SplitParams p;
  p.levels = 17;
  absl::StatusOr<SplitTree> t = SplitSurface(Scroll(), p, "object");
  EXPECT_EQ(t.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(t.status().message().find("levels"), std::string::npos) << t.status();
  p.levels = -1;
  EXPECT_EQ(SplitSurface(Scroll(), p).status().code(), absl::StatusCode::kInvalidArgument);
  mesh::PolyData no_q = Scroll();
  no_q.point_data.erase(no_q.point_data.begin());
  t = SplitSurface(no_q, SplitParams{}, "object");
  EXPECT_EQ(t.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(t.status().message().find("'q'"), std::string::npos) << t.status();
  EXPECT_NE(t.status().message().find("object"), std::string::npos) << t.status();
  // Time lines only need no q.
  SplitParams timelines;
  timelines.streamlines = false;
  EXPECT_TRUE(SplitSurface(no_q, timelines).ok());
  mesh::PolyData nan_time = Scroll();
  nan_time.point_data[1].values[5] = NAN;
  EXPECT_EQ(SplitSurface(nan_time, SplitParams{}).status().code(), absl::StatusCode::kInvalidArgument);
  mesh::PolyData empty;
  EXPECT_EQ(SplitSurface(empty, SplitParams{}).status().code(), absl::StatusCode::kInvalidArgument);
  SplitParams bad_pivot;
  bad_pivot.pivot = Eigen::Vector3d(NAN, 0, 0);
  EXPECT_EQ(SplitSurface(Scroll(), bad_pivot).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(SplitSurface, LevelsZeroAndTinySurfaces) {
  SplitParams p;
  p.levels = 0;
  absl::StatusOr<SplitTree> t = SplitSurface(Scroll(), p);
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->nodes.size(), 1u);
  EXPECT_EQ(t->nodes[0].stop, StopReason::kLevels);
  EXPECT_GT(t->nodes[0].own_complexity,
            0.5);  // the root's field is computed all the same
  // One triangle: nothing to cut.
  mesh::PolyData tri;
  tri.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  tri.triangles = {{0, 1, 2}};
  tri.PointArray("q", 1).values = {0, 1, 0};
  tri.PointArray("time", 1).values = {0, 0, 1};
  t = SplitSurface(tri, SplitParams{});
  ASSERT_TRUE(t.ok()) << t.status();
  EXPECT_EQ(t->nodes.size(), 1u);
}

}  // namespace
}  // namespace clearflow::splitting
