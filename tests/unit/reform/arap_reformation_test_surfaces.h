// Test surfaces for the reformation tests, built in code so that their exact flattening (or the
// distortion their curvature forces) is known: grids mapped through a function, polar disks and
// annuli, and the anchors' meshes from ../shared.
#pragma once

#include <cmath>
#include <fstream>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/io/vtp_reader.h"
#include "common/mesh/poly_data.h"

namespace clearflow::reform::testing {

inline constexpr double kPi = std::numbers::pi;

// nu x nv points p(i, j), point index i * nv + j, each quad split along (i, j)-(i+1, j+1) as
// the anchors' gen_meshes.py does: counter-clockwise when i runs along x and j along y.
inline mesh::PolyData Grid(int nu, int nv, const std::function<Eigen::Vector3d(int, int)>& p) {
  mesh::PolyData s;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) s.points.push_back(p(i, j).cast<float>());
  for (int i = 0; i + 1 < nu; ++i)
    for (int j = 0; j + 1 < nv; ++j) {
      const int64_t v00 = i * nv + j, v10 = (i + 1) * nv + j, v01 = v00 + 1, v11 = v10 + 1;
      s.triangles.push_back({v00, v10, v11});
      s.triangles.push_back({v00, v11, v01});
    }
  return s;
}

inline std::vector<Eigen::Vector2d> GridUv(int nu, int nv,
                                           const std::function<Eigen::Vector2d(int, int)>& uv) {
  std::vector<Eigen::Vector2d> out;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) out.push_back(uv(i, j));
  return out;
}

// A cylinder patch of radius r, angle span `angle`, height h: developable, and its triangulation
// is isometric to the grid of cumulative chords (2 r sin(dtheta / 2) apart) times heights.
struct DevelopablePatch {
  mesh::PolyData surface;
  std::vector<Eigen::Vector2d> unrolled;  // the exact flattening of the triangulated patch
};

inline DevelopablePatch CylinderPatch(int nu, int nv, double r, double angle, double h) {
  const double dtheta = angle / (nu - 1), chord = 2 * r * std::sin(dtheta / 2);
  return {
      Grid(nu, nv,
           [&](int i, int j) {
             return Eigen::Vector3d(r * std::cos(i * dtheta), r * std::sin(i * dtheta),
                                    h * j / (nv - 1));
           }),
      GridUv(nu, nv, [&](int i, int j) { return Eigen::Vector2d(i * chord, h * j / (nv - 1)); })};
}

// A cone patch: generators at azimuth phi in [0, span] from the apex, half-angle beta, radii
// (distance from the apex) in [r0, r1]. Each quad between two generators is a planar trapezoid,
// so the triangulation unrolls exactly: generator i at the flat angle i * delta, delta being
// the angle between neighbouring generators.
inline DevelopablePatch ConePatch(int nu, int nv, double beta, double span, double r0, double r1) {
  const double dphi = span / (nu - 1);
  const double delta = 2 * std::asin(std::sin(beta) * std::sin(dphi / 2));
  auto radius = [&](int j) { return r0 + (r1 - r0) * j / (nv - 1); };
  return {Grid(nu, nv,
               [&](int i, int j) -> Eigen::Vector3d {
                 const double phi = i * dphi;
                 return Eigen::Vector3d(std::sin(beta) * std::cos(phi),
                                        std::sin(beta) * std::sin(phi), std::cos(beta)) *
                        radius(j);
               }),
          GridUv(nu, nv, [&](int i, int j) -> Eigen::Vector2d {
            return Eigen::Vector2d(std::cos(i * delta), std::sin(i * delta)) * radius(j);
          })};
}

// A polar disk (first_ring = 0: a centre point) or annulus (first_ring > 0) of `rings` rings at
// radii k * spacing, ring k with 6 k points (spacing ~ the edge length), consecutive rings
// stitched by angle. Points are mapped through `place` from their planar position; the
// triangles are counter-clockwise in the plane.
inline mesh::PolyData PolarMesh(int first_ring, int rings, double spacing,
                                const std::function<Eigen::Vector3d(Eigen::Vector2d)>& place) {
  mesh::PolyData s;
  std::vector<std::vector<int64_t>> ring_points;
  std::vector<std::vector<double>> ring_angles;
  for (int k = first_ring; k <= rings; ++k) {
    const int count = k == 0 ? 1 : 6 * k;
    ring_points.emplace_back();
    ring_angles.emplace_back();
    for (int m = 0; m < count; ++m) {
      const double angle = 2 * kPi * (m + 0.5 * (k % 2)) / count;  // stagger odd rings
      const Eigen::Vector2d planar =
          k * spacing * Eigen::Vector2d(std::cos(angle), std::sin(angle));
      ring_points.back().push_back(s.NumPoints());
      ring_angles.back().push_back(angle);
      s.points.push_back(place(planar).cast<float>());
    }
  }
  for (size_t r = 0; r + 1 < ring_points.size(); ++r) {
    const auto &in = ring_points[r], &out = ring_points[r + 1];
    const auto &ain = ring_angles[r], &aout = ring_angles[r + 1];
    const size_t n_in = in.size(), n_out = out.size();
    if (n_in == 1) {
      for (size_t m = 0; m < n_out; ++m)
        s.triangles.push_back({in[0], out[m], out[(m + 1) % n_out]});
      continue;
    }
    // Walk both loops once, always advancing the one whose next point comes first by angle.
    size_t i = 0, o = 0;
    while (i < n_in || o < n_out) {
      const double next_in = ain[0] + 2 * kPi * double(i + 1) / double(n_in);
      const double next_out = aout[0] + 2 * kPi * double(o + 1) / double(n_out);
      if (o < n_out && (i >= n_in || next_out <= next_in)) {
        s.triangles.push_back({in[i % n_in], out[o % n_out], out[(o + 1) % n_out]});
        ++o;
      } else {
        s.triangles.push_back({in[i % n_in], out[o % n_out], in[(i + 1) % n_in]});
        ++i;
      }
    }
  }
  return s;
}

inline Eigen::Vector3d Flat(Eigen::Vector2d p) { return {p.x(), p.y(), 0.0}; }

// The planar point at distance rho from the origin goes to the unit sphere at geodesic distance
// rho from the north pole (the azimuthal equidistant projection, inverted).
inline Eigen::Vector3d OnUnitSphere(Eigen::Vector2d p) {
  const double rho = p.norm();
  if (rho == 0) return {0, 0, 1};
  const Eigen::Vector2d dir = p / rho;
  return {std::sin(rho) * dir.x(), std::sin(rho) * dir.y(), std::cos(rho)};
}

// A sphere cap of polar angle `cap_angle` (radians) on the unit sphere.
inline mesh::PolyData SphereCap(double cap_angle, int rings) {
  return PolarMesh(0, rings, cap_angle / rings, OnUnitSphere);
}

// A tube: the cylinder band of radius r and height h all the way round (two boundary loops).
inline mesh::PolyData Tube(int around, int along, double r, double h) {
  mesh::PolyData s;
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < along; ++j) {
      const double theta = 2 * kPi * i / around;
      s.points.push_back(Eigen::Vector3f(float(r * std::cos(theta)), float(r * std::sin(theta)),
                                         float(h * j / (along - 1))));
    }
  for (int i = 0; i < around; ++i)
    for (int j = 0; j + 1 < along; ++j) {
      const int64_t v00 = i * along + j, v10 = ((i + 1) % around) * along + j;
      s.triangles.push_back({v00, v10, v10 + 1});
      s.triangles.push_back({v00, v10 + 1, v00 + 1});
    }
  return s;
}

inline std::string SharedMesh(const std::string& name) {
  return std::string(CLEARFLOW_SHARED_DIR) + "/anchors/algos/meshes/" + name;
}

// `u v` per line.
inline std::vector<Eigen::Vector2d> ReadUvText(const std::string& path) {
  std::vector<Eigen::Vector2d> uv;
  std::ifstream in(path);
  double u, v;
  while (in >> u >> v) uv.emplace_back(u, v);
  return uv;
}

}  // namespace clearflow::reform::testing
