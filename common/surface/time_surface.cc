#include "common/surface/time_surface.h"

#include <cmath>
#include <functional>

#include "absl/strings/str_cat.h"
#include "common/surface/mesh_quality.h"

namespace clearflow::surface {

absl::Status FamilyRefinement::Validate() const {
  if (!(max_edge_length >= 0.0) || !std::isfinite(max_edge_length))
    return absl::InvalidArgumentError(absl::StrCat(
        "refinement.max_edge_length must be finite and >= 0, got ", max_edge_length));
  if (max_rounds < 0 || max_rounds > 20)
    return absl::InvalidArgumentError(
        absl::StrCat("refinement.max_rounds must be in [0, 20], got ", max_rounds));
  if (max_seeds < 4 || max_seeds > kMaxSeedSamples)
    return absl::InvalidArgumentError(absl::StrCat("refinement.max_seeds must be in [4, ",
                                                   kMaxSeedSamples, "], got ", max_seeds));
  return absl::OkStatus();
}

namespace {

using integrate::FamilySnapshot;

// The seed grid: parameters along p (fastest) and q; seed (i, j) is index i + p.size() * j.
struct SeedGrid {
  std::vector<double> p, q;
  size_t Size() const { return p.size() * q.size(); }
};

// Midpoints inserted into `v` where split[i] (between v[i] and v[i + 1]).
std::vector<double> Split(const std::vector<double>& v, const std::vector<uint8_t>& split) {
  std::vector<double> out;
  for (size_t i = 0; i < v.size(); ++i) {
    out.push_back(v[i]);
    if (i + 1 < v.size() && split[i]) out.push_back(0.5 * (v[i] + v[i + 1]));
  }
  return out;
}

// Advects the family of the seed grid (seed positions from `at`), refining it as
// FamilyRefinement says. Refinement rounds poll `control` for cancellation but do not
// report progress (the first advection's progress already reached 1).
absl::StatusOr<std::vector<FamilySnapshot>> AdvectRefined(
    const integrate::VelocitySource& source, const std::function<Vec3(double, double)>& at,
    const integrate::FamilyParams& fp, const FamilyRefinement& r, SeedGrid* grid,
    const OperationControl* control) {
  auto seeds_of = [&](const std::vector<std::pair<double, double>>& pq) {
    std::vector<Vec3> s;
    s.reserve(pq.size());
    for (const auto& [pp, qq] : pq) s.push_back(at(pp, qq));
    return s;
  };
  std::vector<std::pair<double, double>> all;
  for (double qq : grid->q)
    for (double pp : grid->p) all.emplace_back(pp, qq);
  absl::StatusOr<std::vector<FamilySnapshot>> fam =
      integrate::AdvectFamily(source, seeds_of(all), fp, control);
  if (!fam.ok() || !(r.max_edge_length > 0.0)) return fam;
  const OperationControl quiet([control] { return IsCancelled(control); }, nullptr);
  const double max2 = r.max_edge_length * r.max_edge_length;
  for (int round = 0; round < r.max_rounds; ++round) {
    const size_t np = grid->p.size(), nq = grid->q.size(), n = np * nq;
    std::vector<uint8_t> split_p(np, 0), split_q(nq, 0);
    bool any = false;
    for (const FamilySnapshot& s : *fam)
      for (int64_t k = 0; k < s.rows; ++k)
        for (size_t j = 0; j < nq; ++j)
          for (size_t i = 0; i < np; ++i) {
            const size_t a = size_t(k) * n + i + np * j;
            if (!s.alive[a]) continue;
            if (i + 1 < np && !split_p[i] && s.alive[a + 1] &&
                (s.positions[a + 1] - s.positions[a]).squaredNorm() > max2 &&
                grid->p[i + 1] - grid->p[i] > 1e-9)
              split_p[i] = any = true;
            if (j + 1 < nq && !split_q[j] && s.alive[a + np] &&
                (s.positions[a + np] - s.positions[a]).squaredNorm() > max2 &&
                grid->q[j + 1] - grid->q[j] > 1e-9)
              split_q[j] = any = true;
          }
    if (!any) break;
    SeedGrid next{Split(grid->p, split_p), Split(grid->q, split_q)};
    if (int64_t(next.Size()) > r.max_seeds) break;
    // Old particles keep their paths; the new grid lines' particles are advected now.
    std::vector<int64_t> old_index(next.Size(), -1);
    std::vector<std::pair<double, double>> fresh;
    std::vector<size_t> fresh_at;
    for (size_t j = 0, oj = 0; j < next.q.size(); ++j) {
      const bool old_row = oj < nq && grid->q[oj] == next.q[j];
      for (size_t i = 0, oi = 0; i < next.p.size(); ++i) {
        const bool old_col = oi < np && grid->p[oi] == next.p[i];
        const size_t id = i + next.p.size() * j;
        if (old_row && old_col) {
          old_index[id] = int64_t(oi + np * oj);
        } else {
          fresh.emplace_back(next.p[i], next.q[j]);
          fresh_at.push_back(id);
        }
        if (old_col) ++oi;
      }
      if (old_row) ++oj;
    }
    absl::StatusOr<std::vector<FamilySnapshot>> add =
        integrate::AdvectFamily(source, seeds_of(fresh), fp, &quiet);
    if (!add.ok()) return add.status();
    const size_t nn = next.Size(), nf = fresh.size();
    for (size_t m = 0; m < fam->size(); ++m) {
      FamilySnapshot& s = (*fam)[m];
      const FamilySnapshot& f = (*add)[m];
      FamilySnapshot merged;
      merged.time = s.time;
      merged.rows = s.rows;
      const size_t total = size_t(s.rows) * nn;
      merged.positions.resize(total);
      merged.velocities.resize(total);
      merged.alive.resize(total);
      merged.termination.resize(total);
      for (int64_t k = 0; k < s.rows; ++k) {
        for (size_t id = 0; id < nn; ++id) {
          if (old_index[id] < 0) continue;
          const size_t dst = size_t(k) * nn + id, src = size_t(k) * n + size_t(old_index[id]);
          merged.positions[dst] = s.positions[src];
          merged.velocities[dst] = s.velocities[src];
          merged.alive[dst] = s.alive[src];
          merged.termination[dst] = s.termination[src];
        }
        for (size_t x = 0; x < nf; ++x) {
          const size_t dst = size_t(k) * nn + fresh_at[x], src = size_t(k) * nf + x;
          merged.positions[dst] = f.positions[src];
          merged.velocities[dst] = f.velocities[src];
          merged.alive[dst] = f.alive[src];
          merged.termination[dst] = f.termination[src];
        }
      }
      s = std::move(merged);
    }
    *grid = std::move(next);
  }
  return fam;
}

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
  if (absl::Status s = params.refinement.Validate(); !s.ok()) return s;
  SeedGrid grid;
  for (int i = 0; i < patch.res_p; ++i) grid.p.push_back(double(i) / (patch.res_p - 1));
  for (int j = 0; j < patch.res_q; ++j) grid.q.push_back(double(j) / (patch.res_q - 1));
  integrate::FamilyParams fp;
  fp.integrator = params.integrator;
  fp.release_times = {params.seed_time};
  fp.output_times = params.output_times;
  fp.num_threads = params.num_threads;
  absl::StatusOr<std::vector<integrate::FamilySnapshot>> fam = AdvectRefined(
      source, [&patch](double p, double q) { return patch.At(p, q); }, fp, params.refinement,
      &grid, control);
  if (!fam.ok()) return fam.status();
  mesh::DataArray p_arr{"p", 1, {}}, q_arr{"q", 1, {}};
  for (double q : grid.q)
    for (double p : grid.p) {
      p_arr.values.push_back(float(p));
      q_arr.values.push_back(float(q));
    }
  std::vector<mesh::PolyData> out;
  for (const integrate::FamilySnapshot& s : *fam) {
    if (IsCancelled(control)) return CancelledDuring("time surfaces");
    mesh::PolyData pd = GridMesh(s, int64_t(grid.p.size()), int64_t(grid.q.size()));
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
  if (absl::Status s = params.refinement.Validate(); !s.ok()) return s;
  const int samples = curve.Samples();
  SeedGrid grid;
  for (int i = 0; i < samples; ++i) grid.p.push_back(double(i) / (samples - 1));
  grid.q = {0.0};
  integrate::FamilyParams fp;
  fp.integrator = params.integrator;
  fp.release_times = params.release_times;
  fp.output_times = params.output_times;
  fp.num_threads = params.num_threads;
  absl::StatusOr<std::vector<integrate::FamilySnapshot>> fam = AdvectRefined(
      source, [&curve](double q, double) { return curve.At(q); }, fp, params.refinement, &grid,
      control);
  if (!fam.ok()) return fam.status();
  const int64_t ns = int64_t(grid.p.size());
  std::vector<mesh::PolyData> out;
  for (const integrate::FamilySnapshot& s : *fam) {
    if (IsCancelled(control)) return CancelledDuring("streak surfaces");
    mesh::PolyData pd = GridMesh(s, ns, s.rows);
    mesh::DataArray q{"q", 1, {}}, r{"release_time", 1, {}};
    for (int64_t k = 0; k < s.rows; ++k)
      for (int64_t i = 0; i < ns; ++i) {
        q.values.push_back(float(grid.p[size_t(i)]));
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
