// Coherency-based pruning (thesis ch. 4 sec. 1, Paper B): the relevant samples of one
// attribute are partitioned into compact spherical regions whose coherency is at least tau;
// each region becomes one glyph at its centre, scaled by its radius.
//
// Samples sit on a lattice (the grid points, or every `stride`-th). The regions are cut from
// a hierarchy of spherical groups that does not depend on tau:
//   level 0 groups the relevant samples into spheres of radius max_radius (lattice steps) around
//   seeds: each seed, in turn, takes the still ungrouped samples within that radius; every
//   group is split the same way into spheres of radius / sqrt(2) from its own samples, and so
//   on down to radius 1; below that every sample is a group of its own (a leaf).
// Seeds are taken so that the spheres tile the domain: first the samples nearest the nodes of a
// lattice of spacing 2 r offset by r (r the level's radius), then the more relevant, then by
// index. A uniform block is thus covered by few large spheres centred inside it.
// The cut for tau walks the hierarchy from the top: a group whose coherency is >= tau is a
// region, otherwise its children are tried. Hence, by construction:
//   - every relevant sample lies in exactly one region (leaves, coherency 1, end every path);
//   - a region's samples lie within its radius of its seed (a compact sphere);
//   - raising tau never lowers the count: the cut for a higher tau refines the one for a lower;
//   - tau = 1 is the regular grid of the thesis' Fig. 4.4a: one region per relevant sample,
//     even where neighbours are equal (the baseline the pruning is compared with).
// The pruning never reads an irrelevant sample (relevance decides first; thesis:
// "interactive execution times even on a single CPU core"), and a new tau is only a new cut of
// the same hierarchy. A greedy growth of spheres until the coherency fails would fit radii
// more closely, but the count it gives is not monotone in tau (seen on the ABC flow: 86
// regions at tau 0.325, 84 at 0.35).
// Offsets on the lattice replace a k-d tree here: the samples are grid nodes, so a sphere's
// members are found by index arithmetic, exactly and without a search structure.
#pragma once

#include <cstdint>
#include <vector>

#include "common/glyphs/coherency.h"
#include "common/math/vec3.h"

namespace clearflow::glyphs {

struct SampleLattice {
  math::Index3 dims = math::Index3::Zero();  // nodes per axis
  math::Vec3 spacing = math::Vec3::Ones();   // world distance between neighbouring nodes
  int64_t NumNodes() const { return dims.x() * dims.y() * dims.z(); }
  int64_t Node(int64_t i, int64_t j, int64_t k) const { return i + dims.x() * (j + dims.y() * k); }
  math::Index3 IndexOf(int64_t node) const {
    return {node % dims.x(), (node / dims.x()) % dims.y(), node / (dims.x() * dims.y())};
  }
};

// The relevant samples of one attribute: sample s sits at lattice node nodes[s].
struct RelevantSamples {
  std::vector<int64_t> nodes;
  std::vector<SampleFeature> features;
  std::vector<double> relevance;  // > 0
  bool tensor = false;
};

struct PruningParams {
  double threshold = 0.9;  // tau in [0, 1]
  CoherencyMeasure measure = CoherencyMeasure::kBoth;
  int max_radius = 8;      // radius of the top level's spheres, in lattice steps, >= 1
};

// The tau-independent hierarchy of spherical groups, with every group's coherency. It may be
// built only down to the groups a cut can reach: a group whose coherency is >= `split_below`
// is not split, so the tree answers every cut with tau <= split_below exactly as the whole
// hierarchy would (the cut never descends below a group that meets tau), at a fraction of the
// cost when regions are large.
struct RegionTree {
  struct Group {
    int64_t seed = 0;       // a sample index: the sphere's centre
    double radius = 0;      // world distance from the seed to its farthest sample
    double coherency = 1;   // of the group's samples
    int64_t samples = 0;
  };
  std::vector<Group> groups;
  std::vector<int64_t> parent;      // per group, -1 for level 0
  std::vector<int64_t> deepest_of;  // per sample: the deepest group holding it
  double split_below = 1;           // cuts with tau <= this are exact
};

// split_below in [0, 1]: 1 builds the whole hierarchy down to single samples.
RegionTree BuildRegionTree(const SampleLattice& lattice, const RelevantSamples& samples,
                           CoherencyMeasure measure, int max_radius, double split_below = 1);

struct Region {
  int64_t seed = 0;        // a sample index: the sphere's centre
  double radius = 0;       // world distance from the seed to its farthest sample
  double coherency = 1;    // of the region's samples
  int64_t samples = 0;
};

struct Partition {
  std::vector<Region> regions;
  std::vector<int64_t> region_of;  // per sample
};

// The regions for `threshold` in [0, tree.split_below] (the caller checks [0, 1] and names the
// field); threshold 1 gives one region per sample whatever the tree.
Partition CutRegionTree(const RegionTree& tree, double threshold);

// BuildRegionTree + CutRegionTree; max_radius >= 1.
Partition PruneIntoCoherentRegions(const SampleLattice& lattice, const RelevantSamples& samples,
                                   const PruningParams& params);

}  // namespace clearflow::glyphs
