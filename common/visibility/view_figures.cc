#include "common/visibility/view_figures.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include <omp.h>

#include "absl/strings/str_cat.h"

namespace clearflow::visibility {
namespace {

// What one thread adds up over its rows.
struct Tally {
  explicit Tally(int items)
      : n(items), covered(size_t(items)), first(size_t(items)),
        occluded(size_t(items)), in_front(size_t(items) * size_t(items)) {}
  int n;
  int64_t covered_pixels = 0, crossings = 0, max_crossings = 0;
  std::vector<int64_t> histogram;
  std::vector<int64_t> covered, first, occluded;
  std::vector<int64_t> in_front;  // [i * n + j]: pixels where j crosses in front of i's first crossing

  void Add(const Tally& o) {
    covered_pixels += o.covered_pixels;
    crossings += o.crossings;
    max_crossings = std::max(max_crossings, o.max_crossings);
    if (histogram.size() < o.histogram.size()) histogram.resize(o.histogram.size());
    for (size_t k = 0; k < o.histogram.size(); ++k) histogram[k] += o.histogram[k];
    for (int i = 0; i < n; ++i) {
      covered[size_t(i)] += o.covered[size_t(i)];
      first[size_t(i)] += o.first[size_t(i)];
      occluded[size_t(i)] += o.occluded[size_t(i)];
    }
    for (size_t k = 0; k < in_front.size(); ++k) in_front[k] += o.in_front[k];
  }
};

// A point of pixel (x, y) in [0, 1)^2, uniform and fixed per pixel (a hash of its position), so
// the figures are reproducible.
std::pair<float, float> JitterInPixel(int x, int y) {
  uint64_t h = (uint64_t(uint32_t(x)) << 32) ^ uint64_t(uint32_t(y));
  h += 0x9E3779B97F4A7C15ull;  // splitmix64
  h = (h ^ (h >> 30)) * 0xBF58476D1CE4E5B9ull;
  h = (h ^ (h >> 27)) * 0x94D049BB133111EBull;
  h ^= h >> 31;
  return {float(h >> 40) * 0x1p-24f, float((h >> 16) & 0xFFFFFF) * 0x1p-24f};
}

}  // namespace

absl::StatusOr<ViewFigures> ComputeViewFigures(const RayScene& scene, const view::Camera& camera, int width,
                                               int height, std::vector<uint16_t>* depth_image,
                                               const OperationControl* control) {
  if (width < 1 || height < 1)
    return absl::InvalidArgumentError(absl::StrCat("width and height must be >= 1, got ", width, "x", height));
  const view::PixelRays rays(camera, width, height,
                             view::FitDepthRange(camera, scene.vertex_lo(), scene.vertex_hi()));
  const int n = scene.num_items();
  if (depth_image) depth_image->assign(size_t(width) * size_t(height), 0);
  Tally total(n);
  // Areas per row, added in row order afterwards: the same sum whichever thread took a row.
  std::vector<double> row_area(size_t(height) * size_t(n), 0.0);
  std::atomic<bool> cancelled{false};
#pragma omp parallel
  {
    Tally mine(n);
    std::vector<Hit> hits;
    std::vector<float> first_t(size_t(n), std::numeric_limits<float>::infinity());
    std::vector<int> seen;  // items crossed by the current ray
#pragma omp for schedule(dynamic, 4)
    for (int y = 0; y < height; ++y) {
      if (cancelled.load(std::memory_order_relaxed)) continue;
      if (IsCancelled(control)) {
        cancelled.store(true, std::memory_order_relaxed);
        continue;
      }
      for (int x = 0; x < width; ++x) {
        // The area estimate samples a point of the pixel at random (see the header: a pixel
        // centre lattice aliases against outlines, where 1 / cos theta is large).
        const auto [sx, sy] = JitterInPixel(x, y);
        const view::Ray jittered = rays.At(x, y, sx, sy);
        if (const std::optional<Hit> seen_first = scene.FirstHit(jittered)) {
          const double cosine = std::max(double(std::abs(seen_first->normal.dot(jittered.direction))), kMinCosine);
          row_area[size_t(y) * size_t(n) + size_t(seen_first->item)] +=
              rays.FacingFootprint(jittered, seen_first->t) / cosine;
        }
        const view::Ray ray = rays.At(x, y);
        scene.AllHits(ray, hits);
        const int64_t k = int64_t(hits.size());
        if (mine.histogram.size() <= size_t(k)) mine.histogram.resize(size_t(k) + 1);
        ++mine.histogram[size_t(k)];
        if (depth_image)
          (*depth_image)[size_t(y) * size_t(width) + size_t(x)] =
              uint16_t(std::min<int64_t>(k, std::numeric_limits<uint16_t>::max()));
        if (k == 0) continue;
        ++mine.covered_pixels;
        mine.crossings += k;
        mine.max_crossings = std::max(mine.max_crossings, k);
        const Hit& front = hits[0];
        ++mine.first[size_t(front.item)];
        // Each item's first crossing (hits are sorted by t), then who lies in front of whom.
        seen.clear();
        for (const Hit& h : hits)
          if (first_t[size_t(h.item)] == std::numeric_limits<float>::infinity()) {
            first_t[size_t(h.item)] = h.t;
            seen.push_back(h.item);
          }
        for (int i : seen) {
          ++mine.covered[size_t(i)];
          if (i != front.item) ++mine.occluded[size_t(i)];
          for (int j : seen)
            if (j != i && first_t[size_t(j)] < first_t[size_t(i)]) ++mine.in_front[size_t(i) * size_t(n) + size_t(j)];
        }
        for (int i : seen) first_t[size_t(i)] = std::numeric_limits<float>::infinity();
      }
    }
#pragma omp critical(clearflow_visibility_tally)
    total.Add(mine);
  }
  if (cancelled.load()) return CancelledDuring("visibility rays");
  std::vector<double> visible_area(size_t(n), 0.0);
  for (int y = 0; y < height; ++y)
    for (int i = 0; i < n; ++i) visible_area[size_t(i)] += row_area[size_t(y) * size_t(n) + size_t(i)];

  ViewFigures f;
  f.azimuth_deg = camera.azimuth_deg;
  f.elevation_deg = camera.elevation_deg;
  f.pixels = double(width) * double(height);
  f.covered_pixels = double(total.covered_pixels);
  f.coverage = f.covered_pixels / f.pixels;
  f.depth_complexity_mean = total.covered_pixels ? double(total.crossings) / double(total.covered_pixels) : 0;
  f.depth_complexity_max = double(total.max_crossings);
  for (int64_t c : total.histogram) f.depth_complexity_histogram.push_back(double(c) / f.pixels);
  for (int i = 0; i < n; ++i) {
    ItemFigures item;
    item.area = scene.item_area(i);
    item.visible_area = visible_area[size_t(i)];
    item.visible_area_fraction = item.area > 0 ? item.visible_area / item.area : 0;
    item.covered_pixels = double(total.covered[size_t(i)]);
    item.first_hit_pixels = double(total.first[size_t(i)]);
    const double covered = item.covered_pixels;
    item.occluded_fraction = covered > 0 ? double(total.occluded[size_t(i)]) / covered : 0;
    for (int j = 0; j < n; ++j)
      item.occluded_by.push_back(covered > 0 ? double(total.in_front[size_t(i) * size_t(n) + size_t(j)]) / covered
                                             : 0);
    f.items.push_back(std::move(item));
  }
  return f;
}

ViewFigures MeanFigures(std::span<const ViewFigures> views) {
  ViewFigures mean;
  if (views.empty()) return mean;
  const double count = double(views.size());
  const size_t n = views[0].items.size();
  mean.items.resize(n);
  std::vector<double> covering_views(n, 0);  // views where item i covers a pixel
  for (const ViewFigures& v : views) {
    mean.pixels += v.pixels / count;
    mean.covered_pixels += v.covered_pixels / count;
    mean.coverage += v.coverage / count;
    mean.depth_complexity_mean += v.depth_complexity_mean / count;
    mean.depth_complexity_max += v.depth_complexity_max / count;
    if (mean.depth_complexity_histogram.size() < v.depth_complexity_histogram.size())
      mean.depth_complexity_histogram.resize(v.depth_complexity_histogram.size());
    for (size_t k = 0; k < v.depth_complexity_histogram.size(); ++k)
      mean.depth_complexity_histogram[k] += v.depth_complexity_histogram[k] / count;
    for (size_t i = 0; i < n; ++i) {
      const ItemFigures& a = v.items[i];
      ItemFigures& m = mean.items[i];
      m.area = a.area;
      m.visible_area += a.visible_area / count;
      m.visible_area_fraction += a.visible_area_fraction / count;
      m.covered_pixels += a.covered_pixels / count;
      m.first_hit_pixels += a.first_hit_pixels / count;
      if (m.occluded_by.size() < a.occluded_by.size()) m.occluded_by.resize(a.occluded_by.size());
      if (a.covered_pixels > 0) {
        covering_views[i] += 1;
        m.occluded_fraction += a.occluded_fraction;
        for (size_t j = 0; j < a.occluded_by.size(); ++j) m.occluded_by[j] += a.occluded_by[j];
      }
    }
  }
  // Occlusion is a fraction of an item's covered pixels: averaged over the views that see it.
  for (size_t i = 0; i < n; ++i) {
    if (covering_views[i] == 0) continue;
    mean.items[i].occluded_fraction /= covering_views[i];
    for (double& o : mean.items[i].occluded_by) o /= covering_views[i];
  }
  return mean;
}

}  // namespace clearflow::visibility
