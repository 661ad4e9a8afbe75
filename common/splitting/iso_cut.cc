#include "common/splitting/iso_cut.h"

#include <cmath>
#include <map>
#include <unordered_map>

#include "absl/strings/str_cat.h"

namespace clearflow::splitting {
namespace {

// The parent's points followed by the crossings, with every array extended alike.
struct Extended {
  SurfacePiece points;                             // no triangles
  std::unordered_map<uint64_t, int64_t> crossing;  // edge key -> new point
  int64_t n0 = 0;

  int64_t Crossing(int64_t a, int64_t b, const std::vector<double>& f, double c, int cut_array) {
    if (a > b)
      std::swap(a, b);
    const uint64_t key = uint64_t(a) * uint64_t(n0) + uint64_t(b);
    auto [it, fresh] = crossing.emplace(key, 0);
    if (!fresh)
      return it->second;
    // a and b lie strictly on opposite sides, so s is in (0, 1).
    const double s = (c - f[size_t(a)]) / (f[size_t(b)] - f[size_t(a)]);
    const int64_t id = int64_t(points.points.size());
    points.points.push_back((1 - s) * points.points[size_t(a)] + s * points.points[size_t(b)]);
    for (size_t k = 0; k < points.arrays.size(); ++k) {
      PieceArray& arr = points.arrays[k];
      const int m = arr.components;
      for (int j = 0; j < m; ++j) {
        const double va = arr.values[size_t(a * m + j)], vb = arr.values[size_t(b * m + j)];
        arr.values.push_back(int(k) == cut_array ? c : (1 - s) * va + s * vb);
      }
      if (arr.name == "normals" && m == 3) {
        double* v = &arr.values[size_t(id * 3)];
        const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        if (len > 0)
          for (int j = 0; j < 3; ++j)
            v[j] /= len;
      }
    }
    it->second = id;
    return id;
  }
};

// Fan- (or shorter-diagonal-) triangulates a convex polygon of 3 or 4 points in order.
void AddPolygon(const std::vector<int64_t>& poly, const SurfacePiece& pts,
                std::vector<std::array<int64_t, 3>>* out) {
  if (poly.size() < 3)
    return;
  if (poly.size() == 3) {
    out->push_back({poly[0], poly[1], poly[2]});
    return;
  }
  const auto& P = pts.points;
  const double d02 = (P[size_t(poly[0])] - P[size_t(poly[2])]).squaredNorm();
  const double d13 = (P[size_t(poly[1])] - P[size_t(poly[3])]).squaredNorm();
  if (d02 <= d13) {
    out->push_back({poly[0], poly[1], poly[2]});
    out->push_back({poly[0], poly[2], poly[3]});
  } else {
    out->push_back({poly[0], poly[1], poly[3]});
    out->push_back({poly[1], poly[2], poly[3]});
  }
}

// The piece made of `triangles` over the extended points: used points only, in order.
SurfacePiece Compact(const SurfacePiece& ext, const std::vector<std::array<int64_t, 3>>& triangles) {
  std::vector<int64_t> remap(ext.points.size(), -1);
  for (const auto& t : triangles)
    for (int64_t v : t)
      remap[size_t(v)] = 0;
  SurfacePiece out;
  int64_t next = 0;
  for (size_t v = 0; v < remap.size(); ++v)
    if (remap[v] == 0) {
      remap[v] = next++;
      out.points.push_back(ext.points[v]);
    }
  out.triangles.reserve(triangles.size());
  for (const auto& t : triangles)
    out.triangles.push_back({remap[size_t(t[0])], remap[size_t(t[1])], remap[size_t(t[2])]});
  for (const PieceArray& a : ext.arrays) {
    PieceArray b{a.name, a.components, {}};
    b.values.reserve(size_t(next) * size_t(a.components));
    for (size_t v = 0; v < remap.size(); ++v)
      if (remap[v] >= 0)
        for (int j = 0; j < a.components; ++j)
          b.values.push_back(a.values[v * size_t(a.components) + size_t(j)]);
    out.arrays.push_back(std::move(b));
  }
  return out;
}

}  // namespace

absl::StatusOr<IsoCut> CutAlongIsoLine(const SurfacePiece& piece, std::string_view array, double c) {
  const int index = piece.Find(array);
  if (index < 0 || piece.arrays[size_t(index)].components != 1)
    return absl::InvalidArgumentError(
        absl::StrCat("the surface has no scalar point array '", std::string(array), "'"));
  if (!std::isfinite(c))
    return absl::InvalidArgumentError(absl::StrCat("cut value must be finite, got ", c));
  const std::vector<double>& f = piece.arrays[size_t(index)].values;
  const int64_t n = piece.NumPoints();
  auto side = [&](int64_t v) { return f[size_t(v)] < c ? -1 : (f[size_t(v)] > c ? 1 : 0); };

  Extended ext;
  ext.points.points = piece.points;
  ext.points.arrays = piece.arrays;
  ext.n0 = n;
  std::vector<std::array<int64_t, 3>> below, above;
  std::vector<std::array<int64_t, 2>> segments;
  // Edges lying on the iso-line (both ends at c): on the cut only where a triangle of each side
  // meets there, so each is kept once, and never along the surface's own boundary.
  std::map<std::pair<int64_t, int64_t>, int> on_edges;  // bit 1: below side, bit 2: above side
  for (const auto& tri : piece.triangles) {
    const int s[3] = {side(tri[0]), side(tri[1]), side(tri[2])};
    const bool has_below = s[0] < 0 || s[1] < 0 || s[2] < 0;
    const bool has_above = s[0] > 0 || s[1] > 0 || s[2] > 0;
    if (!(has_below && has_above)) {
      const bool to_above = has_above;
      (to_above ? above : below).push_back(tri);
      for (int k = 0; k < 3; ++k) {
        const int64_t a = tri[size_t(k)], b = tri[size_t((k + 1) % 3)];
        if (s[k] == 0 && s[(k + 1) % 3] == 0 && (has_below || has_above))
          on_edges[{std::min(a, b), std::max(a, b)}] |= to_above ? 2 : 1;
      }
      continue;
    }
    // The triangle's boundary with its crossings inserted, in order; then each side's polygon.
    std::vector<int64_t> ring;
    std::vector<int> ring_side;
    for (int k = 0; k < 3; ++k) {
      const int64_t a = tri[size_t(k)], b = tri[size_t((k + 1) % 3)];
      ring.push_back(a);
      ring_side.push_back(s[k]);
      if (s[k] * s[(k + 1) % 3] < 0) {
        ring.push_back(ext.Crossing(a, b, f, c, index));
        ring_side.push_back(0);
      }
    }
    std::vector<int64_t> lo_poly, hi_poly, on;
    for (size_t k = 0; k < ring.size(); ++k) {
      if (ring_side[k] <= 0)
        lo_poly.push_back(ring[k]);
      if (ring_side[k] >= 0)
        hi_poly.push_back(ring[k]);
      if (ring_side[k] == 0)
        on.push_back(ring[k]);
    }
    AddPolygon(lo_poly, ext.points, &below);
    AddPolygon(hi_poly, ext.points, &above);
    if (on.size() == 2)
      segments.push_back({on[0], on[1]});
  }
  for (const auto& [edge, sides] : on_edges)
    if (sides == 3)
      segments.push_back({edge.first, edge.second});

  IsoCut out;
  out.below = Compact(ext.points, below);
  out.above = Compact(ext.points, above);

  // Chain the segments into polylines over the curve's own points.
  std::unordered_map<int64_t, std::vector<size_t>> at;
  for (size_t i = 0; i < segments.size(); ++i)
    for (int64_t v : segments[i])
      at[v].push_back(i);
  std::vector<bool> used(segments.size(), false);
  std::unordered_map<int64_t, int64_t> curve_index;
  auto curve_point = [&](int64_t v) {
    auto [it, fresh] = curve_index.emplace(v, int64_t(out.curve_points.points.size()));
    if (fresh)
      out.curve_points.points.push_back(ext.points.points[size_t(v)]);
    return it->second;
  };
  auto walk = [&](int64_t start) {
    std::vector<int64_t> line{curve_point(start)};
    int64_t v = start;
    for (;;) {
      size_t next = SIZE_MAX;
      for (size_t i : at[v])
        if (!used[i]) {
          next = i;
          break;
        }
      if (next == SIZE_MAX)
        break;
      used[next] = true;
      const int64_t w = segments[next][0] == v ? segments[next][1] : segments[next][0];
      out.length += (ext.points.points[size_t(w)] - ext.points.points[size_t(v)]).norm();
      line.push_back(curve_point(w));
      v = w;
    }
    if (line.size() >= 2)
      out.polylines.push_back(std::move(line));
  };
  // Open chains start at an end (a point of one segment); what is left are closed loops.
  std::vector<int64_t> ends;
  for (const auto& [v, list] : at)
    if (list.size() == 1)
      ends.push_back(v);
  std::sort(ends.begin(), ends.end());
  for (int64_t v : ends)
    walk(v);
  for (size_t i = 0; i < segments.size(); ++i)
    if (!used[i])
      walk(segments[i][0]);
  // The curve's arrays, in the order its points were met.
  std::vector<int64_t> source(out.curve_points.points.size());
  for (const auto& [v, k] : curve_index)
    source[size_t(k)] = v;
  for (const PieceArray& a : ext.points.arrays) {
    PieceArray b{a.name, a.components, {}};
    for (int64_t v : source)
      for (int j = 0; j < a.components; ++j)
        b.values.push_back(a.values[size_t(v * a.components + j)]);
    out.curve_points.arrays.push_back(std::move(b));
  }
  return out;
}

}  // namespace clearflow::splitting
