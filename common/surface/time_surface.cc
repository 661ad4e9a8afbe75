#include "common/surface/time_surface.h"

#include "common/surface/mesh_quality.h"

namespace clearflow::surface {
namespace {

// A structured grid of n_i x n_j particles (i fastest) as a triangle mesh, two triangles per
// cell, split along the shorter diagonal; cells with a dead corner are left out.
mesh::PolyData GridMesh(const integrate::FamilySnapshot& s, int64_t n_i, int64_t n_j) {
  mesh::PolyData pd;
  const size_t n = size_t(n_i * n_j);
  pd.points.resize(n);
  for (size_t v = 0; v < n; ++v) pd.points[v] = s.positions[v].cast<float>();
  for (int64_t j = 0; j + 1 < n_j; ++j)
    for (int64_t i = 0; i + 1 < n_i; ++i) {
      const int64_t a = i + n_i * j, b = a + 1, c = a + n_i, d = c + 1;
      if (!(s.alive[size_t(a)] && s.alive[size_t(b)] && s.alive[size_t(c)] && s.alive[size_t(d)]))
        continue;
      const double ad = (s.positions[size_t(a)] - s.positions[size_t(d)]).squaredNorm();
      const double bc = (s.positions[size_t(b)] - s.positions[size_t(c)]).squaredNorm();
      if (ad <= bc) {
        pd.triangles.push_back({a, b, d});
        pd.triangles.push_back({a, d, c});
      } else {
        pd.triangles.push_back({a, b, c});
        pd.triangles.push_back({b, d, c});
      }
    }
  mesh::DataArray alive{"alive", 1, {}}, time{"time", 1, {}}, vel{"velocity", 3, {}};
  for (size_t v = 0; v < n; ++v) {
    alive.values.push_back(float(s.alive[v]));
    time.values.push_back(float(s.time));
    for (int c = 0; c < 3; ++c) vel.values.push_back(float(s.velocities[v][c]));
  }
  pd.point_data = {std::move(alive), std::move(time), std::move(vel)};
  return pd;
}

}  // namespace

absl::StatusOr<std::vector<mesh::PolyData>> TimeSurfaces(const integrate::VelocitySource& source,
                                                         const SeedingPatch& patch,
                                                         const TimeSurfaceParams& params,
                                                         const OperationControl* control) {
  if (absl::Status s = patch.Validate(); !s.ok()) return s;
  std::vector<Vec3> seeds;
  mesh::DataArray p_arr{"p", 1, {}}, q_arr{"q", 1, {}};
  for (int j = 0; j < patch.res_q; ++j)
    for (int i = 0; i < patch.res_p; ++i) {
      const double p = double(i) / (patch.res_p - 1), q = double(j) / (patch.res_q - 1);
      seeds.push_back(patch.At(p, q));
      p_arr.values.push_back(float(p));
      q_arr.values.push_back(float(q));
    }
  integrate::FamilyParams fp;
  fp.integrator = params.integrator;
  fp.release_times = {params.seed_time};
  fp.output_times = params.output_times;
  fp.num_threads = params.num_threads;
  absl::StatusOr<std::vector<integrate::FamilySnapshot>> fam =
      integrate::AdvectFamily(source, seeds, fp, control);
  if (!fam.ok()) return fam.status();
  std::vector<mesh::PolyData> out;
  for (const integrate::FamilySnapshot& s : *fam) {
    if (IsCancelled(control)) return CancelledDuring("time surfaces");
    mesh::PolyData pd = GridMesh(s, patch.res_p, patch.res_q);
    pd.point_data.push_back(p_arr);
    pd.point_data.push_back(q_arr);
    ComputeNormals(&pd);
    out.push_back(std::move(pd));
  }
  return out;
}

absl::StatusOr<std::vector<mesh::PolyData>> StreakSurfaces(
    const integrate::VelocitySource& source, const SeedingCurve& curve,
    const StreakSurfaceParams& params, const OperationControl* control) {
  const int ns = curve.Samples();
  std::vector<Vec3> seeds;
  for (int i = 0; i < ns; ++i) seeds.push_back(curve.At(double(i) / (ns - 1)));
  integrate::FamilyParams fp;
  fp.integrator = params.integrator;
  fp.release_times = params.release_times;
  fp.output_times = params.output_times;
  fp.num_threads = params.num_threads;
  absl::StatusOr<std::vector<integrate::FamilySnapshot>> fam =
      integrate::AdvectFamily(source, seeds, fp, control);
  if (!fam.ok()) return fam.status();
  std::vector<mesh::PolyData> out;
  for (const integrate::FamilySnapshot& s : *fam) {
    if (IsCancelled(control)) return CancelledDuring("streak surfaces");
    mesh::PolyData pd = GridMesh(s, ns, s.rows);
    mesh::DataArray q{"q", 1, {}}, r{"release_time", 1, {}};
    for (int64_t k = 0; k < s.rows; ++k)
      for (int i = 0; i < ns; ++i) {
        q.values.push_back(float(double(i) / (ns - 1)));
        r.values.push_back(float(params.release_times[size_t(k)]));
      }
    pd.point_data.push_back(std::move(q));
    pd.point_data.push_back(std::move(r));
    ComputeNormals(&pd);
    out.push_back(std::move(pd));
  }
  return out;
}

}  // namespace clearflow::surface
