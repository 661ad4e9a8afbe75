#!/usr/bin/env bash
# Visibility figures (common/visibility, Embree) vs VTK's vtkModifiedBSPTree, same machine, back to
# back, on the SAME mesh and the SAME rays: the render benchmark's 1.02 M-triangle ABC isosurface
# (anchors/vtk/bench_render.py iso_mesh, exported to a raw file as bench/run_render_vs_vtk.sh does)
# at 1024x768, camera azimuth 30 / elevation 25 fitted to the mesh.
#   BUILD=build THREADS=2 STRIDE=8 VTK_SECONDS=120 bench/run_visibility_vs_vtk.sh
# Ours: the BVH build, one view (all crossings per pixel + the area sample), 26 views, rays/s.
# VTK: vtkModifiedBSPTree.IntersectWithLine on every STRIDE-th pixel's centre ray (a per-pixel
# query from Python costs tens of microseconds, so 786k rays are subsampled and the time
# extrapolated to the whole view; the Python loop's own cost is measured on a one-triangle mesh and
# reported apart), the crossing counts compared ray by ray with ours.
# Needs python3-vtk9 and python3-numpy (../shared/anchors/vtk/setup.sh); without them only ours runs.
# On a shared machine, figures measured under load are upper bounds: the script prints the load.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${BUILD:-$ROOT/build}"
BENCH="$BUILD/bin/visibility_bench"
THREADS="${THREADS:-2}"
STRIDE="${STRIDE:-8}"
VTK_SECONDS="${VTK_SECONDS:-120}"
ANCHOR="$ROOT/../shared/anchors/vtk"
WORK="${VTKBENCH_DIR:-/tmp/vtkbench}"
OUT="${OUT:-/tmp/clearflow_visibility_vs_vtk}"
mkdir -p "$WORK" "$OUT"
export VTKBENCH_DIR="$WORK"

[[ -x "$BENCH" ]] || { echo "build visibility_bench first ($BENCH)"; exit 1; }
have_vtk=0
/usr/bin/python3 -c 'import vtk, numpy' 2>/dev/null && have_vtk=1

args=()
if [[ $have_vtk == 1 ]]; then
  if [[ ! -s "$OUT/mesh.raw" ]]; then
    (cd "$ANCHOR" && /usr/bin/python3 - "$OUT" <<'PY'
import sys, numpy as np
out = sys.argv[1]
import bench_render as br
from vtkmodules.util.numpy_support import vtk_to_numpy
mesh, _ = br.iso_mesh()
x = vtk_to_numpy(mesh.GetPoints().GetData()).astype('<f4')
n = vtk_to_numpy(mesh.GetPointData().GetNormals()).astype('<f4')
polys = vtk_to_numpy(mesh.GetPolys().GetConnectivityArray()).astype('<i4').reshape(-1, 3)
with open(f'{out}/mesh.raw', 'wb') as f:
    np.array([len(x), len(polys)], '<i4').tofile(f); x.tofile(f); n.tofile(f); polys.tofile(f)
print(f'exported {len(x)} vertices / {len(polys)} triangles')
PY
    )
  fi
  args=(--mesh-raw "$OUT/mesh.raw" --dump-rays "$OUT/rays.bin" --stride "$STRIDE")
fi

echo "== ClearFlow visibility, $THREADS threads ($(date -u +%FT%TZ), load: $(cut -d' ' -f1-3 /proc/loadavg))"
"$BENCH" --threads "$THREADS" "${args[@]}" | tee "$OUT/ours.txt"
echo "== ClearFlow visibility, 1 thread"
"$BENCH" --threads 1 --views 1 --repeats 1 ${args[0]:+--mesh-raw "$OUT/mesh.raw"} | tee "$OUT/ours_1thread.txt"
if [[ $have_vtk == 1 ]]; then
  echo "== VTK 9.1 vtkModifiedBSPTree ($(date -u +%FT%TZ), load: $(cut -d' ' -f1-3 /proc/loadavg))"
  /usr/bin/python3 "$ROOT/bench/visibility_vtk.py" "$OUT/mesh.raw" "$OUT/rays.bin" --seconds "$VTK_SECONDS" \
    --json "$OUT/vtk.json"
  /usr/bin/python3 - "$OUT" <<'PY'
import json, re, sys
out = sys.argv[1]
ours = open(f'{out}/ours.txt').read()
one = float(re.search(r'one view: ([0-9.]+) s', ours).group(1))
per_ray = float(re.search(r'one thread: ([0-9.]+) us/ray', ours).group(1)) * 1e-6
v = json.load(open(f'{out}/vtk.json'))
print('== ratios (VTK / ours)')
print(f"whole 1024x768 view: VTK {v['extrapolated_view_seconds']:.1f} s (Python loop, extrapolated) / ours "
      f"{one:.3f} s (all figures, 2 rays/pixel) = {v['extrapolated_view_seconds'] / one:.0f}x")
print(f"per depth-complexity ray, one thread each: VTK locator alone {1e6 * v['locator_seconds_per_ray']:.1f} us "
      f"(Python loop subtracted) / ours {1e6 * per_ray:.2f} us = {v['locator_seconds_per_ray'] / per_ray:.0f}x")
print(f"same crossing count on {100 * v['agreement']:.2f}% of {v['rays']} rays")
PY
else
  echo "== VTK: not run here (needs python3-vtk9 and python3-numpy: ../shared/anchors/vtk/setup.sh)"
fi
echo "== end ($(date -u +%FT%TZ), load: $(cut -d' ' -f1-3 /proc/loadavg))"
