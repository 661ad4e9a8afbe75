#include "common/glyphs/coherent_regions.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace clearflow::glyphs {
namespace {

struct Offset {
  int32_t di, dj, dk;
  int64_t linear;  // the node index difference, for seeds whose sphere stays inside the lattice
};

// Lattice offsets within `radius` lattice steps (world distance radius * the smallest spacing)
// of the origin, the origin excluded.
std::vector<Offset> OffsetsWithin(const SampleLattice& lattice, double radius) {
  const math::Vec3& h = lattice.spacing;
  const double reach = radius * h.minCoeff() * (1 + 1e-12);
  const int32_t ri = int32_t(std::floor(reach / h.x())), rj = int32_t(std::floor(reach / h.y())),
                rk = int32_t(std::floor(reach / h.z()));
  std::vector<Offset> offsets;
  for (int32_t dk = -rk; dk <= rk; ++dk)
    for (int32_t dj = -rj; dj <= rj; ++dj)
      for (int32_t di = -ri; di <= ri; ++di)
        if ((di | dj | dk) != 0 && math::Vec3(di * h.x(), dj * h.y(), dk * h.z()).norm() <= reach)
          offsets.push_back({di, dj, dk, di + lattice.dims.x() * (dj + lattice.dims.y() * int64_t(dk))});
  return offsets;
}

// Squared distance (in lattice steps) from a node to the nearest node of the tiling lattice of
// spheres of radius r: spacing 2 r, offset r, so spheres tile the domain and none is centred
// on its faces.
double TilingDistance2(const math::Index3& index, double r) {
  double d2 = 0;
  for (int a = 0; a < 3; ++a) {
    const double x = double(index(a)) - r;
    const double nearest = 2 * r * std::round(x / (2 * r));
    d2 += (x - nearest) * (x - nearest);
  }
  return d2;
}

// The regular grid: one region per sample.
Partition GridPartition(int64_t n) {
  Partition out;
  out.region_of.resize(size_t(n));
  out.regions.reserve(size_t(n));
  for (int64_t s = 0; s < n; ++s) {
    out.region_of[size_t(s)] = s;
    out.regions.push_back({s, 0.0, 1.0, 1});
  }
  return out;
}

}  // namespace

RegionTree BuildRegionTree(const SampleLattice& lattice, const RelevantSamples& samples,
                           CoherencyMeasure measure, int max_radius, double split_below) {
  const int64_t n = int64_t(samples.nodes.size());
  RegionTree tree;
  tree.split_below = split_below;
  tree.deepest_of.assign(n, -1);
  if (n == 0) return tree;

  double scale = 0;
  for (const SampleFeature& f : samples.features) scale = std::max(scale, FeatureScale(f, samples.tensor));
  std::vector<int64_t> sample_at(lattice.NumNodes(), -1);
  for (int64_t s = 0; s < n; ++s) sample_at[samples.nodes[s]] = s;
  std::vector<math::Index3> index(n);
  for (int64_t s = 0; s < n; ++s) index[s] = lattice.IndexOf(samples.nodes[s]);
  std::vector<math::Vec3> position(n);
  for (int64_t s = 0; s < n; ++s) position[s] = index[s].cast<double>().cwiseProduct(lattice.spacing);

  std::vector<double> radii;  // lattice steps, coarse to fine
  for (double r = std::max(1, max_radius); r >= 1 - 1e-9; r /= std::sqrt(2.0)) radii.push_back(r);

  // owner[s]: the group of s at the level last built (-1: the root, before level 0).
  std::vector<int64_t> owner(n, -1);
  struct Pending {
    int64_t group;  // -1 for the root
    std::vector<int64_t> members;
  };
  std::vector<Pending> current(1);
  current[0].group = -1;
  current[0].members.resize(n);
  std::iota(current[0].members.begin(), current[0].members.end(), 0);

  auto add_group = [&](int64_t parent, int64_t seed, const std::vector<int64_t>& members) {
    RegionTree::Group g;
    g.seed = seed;
    g.samples = int64_t(members.size());
    CoherencyAccumulator acc(samples.tensor, measure, scale);
    for (const int64_t s : members) {
      acc.Add(samples.features[s]);
      g.radius = std::max(g.radius, (position[s] - position[seed]).norm());
    }
    g.coherency = acc.Value();
    tree.groups.push_back(g);
    tree.parent.push_back(parent);
    const int64_t id = int64_t(tree.groups.size()) - 1;
    for (const int64_t s : members) tree.deepest_of[s] = id;
    return id;
  };

  for (size_t level = 0; level <= radii.size(); ++level) {
    const bool leaves = level == radii.size();
    std::vector<Pending> next;
    const std::vector<Offset> offsets = leaves ? std::vector<Offset>{} : OffsetsWithin(lattice, radii[level]);
    for (Pending& parent : current) {
      // A group that meets split_below is a region for every cut the tree answers.
      if (parent.group >= 0 && tree.groups[parent.group].coherency >= split_below) continue;
      if (leaves) {
        for (const int64_t s : parent.members) add_group(parent.group, s, {s});
        continue;
      }
      std::vector<int64_t>& order = parent.members;
      const double r = radii[level];
      // Sort keys: the tiling distance (exact: a sum of squares of multiples of 1/2 when r is
      // an integer, else rounded to 1/1024 of a step^2), then relevance (rounded to 2^-20),
      // then the sample index.
      std::vector<std::pair<uint64_t, int64_t>> keyed(order.size());
      for (size_t m = 0; m < order.size(); ++m) {
        const int64_t sample = order[m];
        const uint64_t tiling = uint64_t(std::llround(TilingDistance2(index[sample], r) * 1024));
        const uint64_t relevance = uint64_t(std::llround((1 - samples.relevance[sample]) * (1 << 20)));
        keyed[m] = {(tiling << 21) | relevance, sample};
      }
      std::sort(keyed.begin(), keyed.end());
      int32_t reach[3];
      for (int a = 0; a < 3; ++a) {
        reach[a] = int32_t(std::floor(r * lattice.spacing.minCoeff() * (1 + 1e-12) / lattice.spacing(a)));
      }
      for (const auto& [key, seed] : keyed) {
        if (owner[seed] != parent.group) continue;  // taken by an earlier sphere of this level
        std::vector<int64_t> members = {seed};
        const math::Index3& c = index[seed];
        const int64_t node = samples.nodes[seed];
        const bool inside = c.x() >= reach[0] && c.y() >= reach[1] && c.z() >= reach[2] &&
                            c.x() + reach[0] < lattice.dims.x() && c.y() + reach[1] < lattice.dims.y() &&
                            c.z() + reach[2] < lattice.dims.z();
        for (const Offset& o : offsets) {
          int64_t at = node + o.linear;
          if (!inside) {
            const int64_t i = c.x() + o.di, j = c.y() + o.dj, k = c.z() + o.dk;
            if (i < 0 || j < 0 || k < 0 || i >= lattice.dims.x() || j >= lattice.dims.y() ||
                k >= lattice.dims.z()) {
              continue;
            }
            at = lattice.Node(i, j, k);
          }
          const int64_t t = sample_at[at];
          if (t >= 0 && owner[t] == parent.group) members.push_back(t);
        }
        const int64_t id = add_group(parent.group, seed, members);
        for (const int64_t s : members) owner[s] = id;
        next.push_back({id, std::move(members)});
      }
    }
    current = std::move(next);
  }
  return tree;
}

Partition CutRegionTree(const RegionTree& tree, double threshold) {
  Partition out;
  const int64_t n = int64_t(tree.deepest_of.size());
  out.region_of.assign(n, -1);
  if (threshold >= 1) return GridPartition(n);
  std::vector<int64_t> region_of_group(tree.groups.size(), -1);
  for (int64_t s = 0; s < n; ++s) {
    // The topmost group on the sample's path with coherency >= tau (a single sample's group,
    // at the bottom, always meets it).
    int64_t chosen = tree.deepest_of[s];
    for (int64_t g = tree.parent[chosen]; g >= 0; g = tree.parent[g]) {
      if (tree.groups[g].coherency >= threshold) chosen = g;
    }
    if (region_of_group[chosen] < 0) {
      const RegionTree::Group& g = tree.groups[chosen];
      region_of_group[chosen] = int64_t(out.regions.size());
      out.regions.push_back({g.seed, g.radius, g.coherency, g.samples});
    }
    out.region_of[s] = region_of_group[chosen];
  }
  return out;
}

Partition PruneIntoCoherentRegions(const SampleLattice& lattice, const RelevantSamples& samples,
                                   const PruningParams& params) {
  if (params.threshold >= 1) return GridPartition(int64_t(samples.nodes.size()));
  return CutRegionTree(
      BuildRegionTree(lattice, samples, params.measure, params.max_radius, params.threshold),
      params.threshold);
}

}  // namespace clearflow::glyphs
