#include "common/glyphs/coherent_regions.h"

#include <cmath>
#include <map>
#include <set>

#include <gtest/gtest.h>

namespace clearflow::glyphs {
namespace {

constexpr int kN = 64;

// Three uniform balls (radius 5, different velocities) and a vortex (solid-body rotation about
// z, radius 10), far apart in an irrelevant (zero) background: the layout the pruning must
// reduce to one glyph per ball.
struct Blocks {
  SampleLattice lattice;
  RelevantSamples samples;
  std::vector<int> block;  // per sample: 0, 1, 2 the balls, 3 the vortex
};

Blocks MakeBlocks() {
  Blocks b;
  b.lattice.dims = {kN, kN, kN};
  const std::vector<math::Vec3> centres = {{16, 16, 16}, {48, 16, 16}, {16, 48, 48}, {48, 48, 48}};
  const std::vector<math::Vec3> velocity = {{1, 0, 0}, {0, 2, 0}, {0.6, 0.6, 0}};
  for (int k = 0; k < kN; ++k)
    for (int j = 0; j < kN; ++j)
      for (int i = 0; i < kN; ++i) {
        const math::Vec3 p(i, j, k);
        for (int c = 0; c < 4; ++c) {
          const math::Vec3 d = p - centres[c];
          const double radius = c < 3 ? 5 : 10;
          if (d.norm() > radius) continue;
          math::Vec3 v = c < 3 ? velocity[c] : math::Vec3(-d.y(), d.x(), 0) * 0.2;
          if (v.norm() == 0) continue;  // the vortex axis: no flow, irrelevant
          const float f[3] = {float(v.x()), float(v.y()), float(v.z())};
          b.samples.nodes.push_back(b.lattice.Node(i, j, k));
          b.samples.features.push_back(VectorFeature(f));
          b.samples.relevance.push_back(1.0);
          b.block.push_back(c);
        }
      }
  return b;
}

// The coherency of every region's samples, computed afresh.
std::vector<double> RegionCoherencies(const RelevantSamples& s, const Partition& p,
                                      CoherencyMeasure m) {
  double scale = 0;
  for (const auto& f : s.features) scale = std::max(scale, FeatureScale(f, s.tensor));
  std::vector<CoherencyAccumulator> acc(p.regions.size(), CoherencyAccumulator(s.tensor, m, scale));
  for (size_t i = 0; i < p.region_of.size(); ++i) acc[p.region_of[i]].Add(s.features[i]);
  std::vector<double> out;
  for (const auto& a : acc) out.push_back(a.Value());
  return out;
}

TEST(CoherentRegions, OneRegionPerUniformBlockAndNoneMixesBeyondTau) {
  const Blocks b = MakeBlocks();
  for (CoherencyMeasure m :
       {CoherencyMeasure::kMagnitude, CoherencyMeasure::kOrientation, CoherencyMeasure::kBoth}) {
    for (double tau : {0.3, 0.6, 0.9, 0.99}) {
      const Partition p = PruneIntoCoherentRegions(b.lattice, b.samples, {tau, m, 12});
      std::map<int, std::set<int64_t>> regions_of_block;
      for (size_t s = 0; s < p.region_of.size(); ++s) regions_of_block[b.block[s]].insert(p.region_of[s]);
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(regions_of_block[c].size(), 1u) << "ball " << c << " tau " << tau;
      }
      // The vortex turns through every direction: orientation splits it into many regions.
      if (m != CoherencyMeasure::kMagnitude && tau >= 0.9) {
        EXPECT_GT(regions_of_block[3].size(), 4u) << tau;
      }
      const std::vector<double> coherency = RegionCoherencies(b.samples, p, m);
      for (size_t r = 0; r < p.regions.size(); ++r) {
        EXPECT_GE(coherency[r], tau - 1e-12) << "region " << r;
        EXPECT_NEAR(p.regions[r].coherency, coherency[r], 1e-12);
      }
    }
  }
}

TEST(CoherentRegions, EveryRelevantSampleIsCoveredExactlyOnce) {
  const Blocks b = MakeBlocks();
  const Partition p = PruneIntoCoherentRegions(b.lattice, b.samples, {0.9, CoherencyMeasure::kBoth, 8});
  ASSERT_EQ(p.region_of.size(), b.samples.nodes.size());
  std::vector<int64_t> members(p.regions.size(), 0);
  for (const int64_t r : p.region_of) {
    ASSERT_GE(r, 0);
    ASSERT_LT(r, int64_t(p.regions.size()));
    ++members[r];
  }
  int64_t total = 0;
  for (size_t r = 0; r < p.regions.size(); ++r) {
    EXPECT_EQ(members[r], p.regions[r].samples);
    EXPECT_EQ(p.region_of[p.regions[r].seed], int64_t(r));  // the centre belongs to its region
    total += p.regions[r].samples;
  }
  EXPECT_EQ(total, int64_t(b.samples.nodes.size()));
}

TEST(CoherentRegions, RegionsAreSpheresAroundTheirSeed) {
  const Blocks b = MakeBlocks();
  const Partition p = PruneIntoCoherentRegions(b.lattice, b.samples, {0.8, CoherencyMeasure::kBoth, 8});
  auto position = [&](int64_t s) {
    const int64_t n = b.samples.nodes[s];
    return math::Vec3(double(n % kN), double((n / kN) % kN), double(n / (kN * kN)));
  };
  for (size_t s = 0; s < p.region_of.size(); ++s) {
    const Region& r = p.regions[p.region_of[s]];
    EXPECT_LE((position(s) - position(r.seed)).norm(), r.radius + 1e-9);
    EXPECT_LE(r.radius, 8.0 + 1e-9);
  }
}

TEST(CoherentRegions, RaisingTauNeverLowersTheCountAndTauOneIsTheGrid) {
  const Blocks b = MakeBlocks();
  for (CoherencyMeasure m :
       {CoherencyMeasure::kMagnitude, CoherencyMeasure::kOrientation, CoherencyMeasure::kBoth}) {
    size_t previous = 0;
    const RegionTree tree = BuildRegionTree(b.lattice, b.samples, m, 8);
    for (int step = 0; step <= 20; ++step) {
      const double tau = step / 20.0;
      const size_t count = CutRegionTree(tree, tau).regions.size();
      EXPECT_GE(count, previous) << "tau " << tau;
      previous = count;
    }
    EXPECT_EQ(previous, b.samples.nodes.size());  // tau = 1
  }
}

// A smooth field with every direction present (the ABC flow), sampled on a coarse lattice: the
// count must grow with tau there too, not only on the hand-made blocks.
TEST(CoherentRegions, CountGrowsWithTauOnASmoothField) {
  SampleLattice lattice;
  lattice.dims = {24, 24, 24};
  lattice.spacing = math::Vec3::Constant(2 * M_PI / 24);
  RelevantSamples s;
  for (int k = 0; k < 24; ++k)
    for (int j = 0; j < 24; ++j)
      for (int i = 0; i < 24; ++i) {
        const double x = i * lattice.spacing.x(), y = j * lattice.spacing.y(), z = k * lattice.spacing.z();
        const float v[3] = {float(std::sqrt(3.0) * std::sin(z) + std::cos(y)),
                            float(std::sqrt(2.0) * std::sin(x) + std::sqrt(3.0) * std::cos(z)),
                            float(std::sin(y) + std::sqrt(2.0) * std::cos(x))};
        s.nodes.push_back(lattice.Node(i, j, k));
        s.features.push_back(VectorFeature(v));
        s.relevance.push_back(1.0);
      }
  for (CoherencyMeasure m :
       {CoherencyMeasure::kMagnitude, CoherencyMeasure::kOrientation, CoherencyMeasure::kBoth}) {
    size_t previous = 0;
    const RegionTree tree = BuildRegionTree(lattice, s, m, 6);
    for (int step = 0; step <= 40; ++step) {
      const double tau = step / 40.0;
      const Partition cut = CutRegionTree(tree, tau);
      const size_t count = cut.regions.size();
      // A cut of the shared tree is the same as pruning afresh.
      if (step % 10 == 5) {
        EXPECT_EQ(count, PruneIntoCoherentRegions(lattice, s, {tau, m, 6}).regions.size());
      }
      EXPECT_GE(count, previous) << "tau " << tau;
      previous = count;
    }
  }
}

}  // namespace
}  // namespace clearflow::glyphs
