#!/usr/bin/env bash
# ClearFlow renderer vs the VTK 9.1 anchors (anchors/vtk/RESULTS.md rows 4a-4c), same machine, back
# to back, on the SAME geometry: the anchor's 100k random glyph points and its 1.02 M-triangle ABC
# isosurface are exported to raw files and drawn by clearflow_render_bench.
#   BUILD=build FRAMES=20 REPEATS=2 bench/run_render_vs_vtk.sh
# REPEATS alternates ours and VTK's runs (ours, VTK, ours, VTK, ...) and prints the same-repeat
# ratios at the end; CASES picks our cases (default "glyphs mesh oit png"; "msaa" adds 4x MSAA).
# On a shared machine, run it in one raised-priority autogroup so both sides get the same share:
#   setsid bash -c 'echo -15 > /proc/self/autogroup; exec bench/run_render_vs_vtk.sh'
# Needs python3-vtk9 (and xvfb-run for the VTK side: with INSTALL_XVFB=1 it is apt-installed).
# Without them, ours runs on its own scenes and the recorded VTK figures are printed.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${BUILD:-$ROOT/build}"
BENCH="$BUILD/bin/clearflow_render_bench"
FRAMES="${FRAMES:-20}"
REPEATS="${REPEATS:-2}"
CASES="${CASES:-glyphs mesh oit png}"
ANCHOR="$ROOT/../shared/anchors/vtk"
WORK="${VTKBENCH_DIR:-/tmp/vtkbench}"
OUT="${OUT:-/tmp/clearflow_render_vs_vtk}"
mkdir -p "$WORK" "$OUT"
export VTKBENCH_DIR="$WORK"
export MESA_SHADER_CACHE_DISABLE=true  # cold shader compilation in every process, as the anchors

[[ -x "$BENCH" ]] || { echo "build clearflow_render_bench first ($BENCH)"; exit 1; }
if ! command -v xvfb-run >/dev/null && [[ "${INSTALL_XVFB:-0}" == 1 ]]; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends xvfb xauth >/dev/null
fi

args=()
if /usr/bin/python3 -c 'import vtk' 2>/dev/null; then
  # Export the anchor's geometry (bench_render.py's own functions; the isosurface is cached in $WORK).
  (cd "$ANCHOR" && /usr/bin/python3 - "$OUT" <<'PY'
import sys, numpy as np
sys.argv = sys.argv[:1] + sys.argv[1:]
out = sys.argv[1]
import bench_render as br
from vtkmodules.util.numpy_support import vtk_to_numpy
pd = br.glyph_points()
p = vtk_to_numpy(pd.GetPoints().GetData()).astype('<f4')
u = vtk_to_numpy(pd.GetPointData().GetArray('velocity')).astype('<f4')
with open(f'{out}/points.raw', 'wb') as f:
    np.array([len(p)], '<i4').tofile(f); p.tofile(f); u.tofile(f)
mesh, _ = br.iso_mesh()
x = vtk_to_numpy(mesh.GetPoints().GetData()).astype('<f4')
n = vtk_to_numpy(mesh.GetPointData().GetNormals()).astype('<f4')
polys = vtk_to_numpy(mesh.GetPolys().GetConnectivityArray()).astype('<i4').reshape(-1, 3)
with open(f'{out}/mesh.raw', 'wb') as f:
    np.array([len(x), len(polys)], '<i4').tofile(f); x.tofile(f); n.tofile(f); polys.tofile(f)
print(f'exported {len(p)} glyph points, {len(x)} vertices / {len(polys)} triangles')
PY
  )
  args=(--points-raw "$OUT/points.raw" --mesh-raw "$OUT/mesh.raw")
fi

have_vtk=0
if command -v xvfb-run >/dev/null && /usr/bin/python3 -c 'import vtk' 2>/dev/null; then have_vtk=1; fi
rm -f "$OUT"/ours_*.txt "$OUT"/vtk_*_r*.json
for r in $(seq "$REPEATS"); do
  echo "== ClearFlow renderer, repeat $r ($(date -u +%FT%TZ), load: $(cut -d' ' -f1-3 /proc/loadavg))"
  for c in $CASES; do
    "$BENCH" --frames "$FRAMES" --case "$c" --png-dir "$OUT" "${args[@]}" | grep -v '^renderer:' | tee -a "$OUT/ours_r$r.txt"
  done
  [[ $r == 1 ]] && "$BENCH" --frames 1 --case glyphs "${args[@]}" | grep '^renderer:'
  for i in 1 2; do "$BENCH" --case ttff "${args[@]}" | tee -a "$OUT/ours_r$r.txt"; done
  if [[ $have_vtk == 1 ]]; then
    echo "== VTK 9.1, repeat $r ($(date -u +%FT%TZ), load: $(cut -d' ' -f1-3 /proc/loadavg))"
    for scene in glyph_mapper mesh mesh_peel; do
      xvfb-run -a -s "-screen 0 1280x1024x24" /usr/bin/python3 "$ANCHOR/bench_render.py" --scene "$scene" \
        --frames "$FRAMES" --json "$OUT/vtk_${scene}_r$r.json" --png "$OUT/vtk_$scene.png" >/dev/null
      /usr/bin/python3 -c "import json,sys; r=json.load(open(sys.argv[1])); \
print(f\"{r['scene']:13s} TTFF {r['ttff_s']:.3f} s  fps {r.get('fps_render', 0):.2f}  \" \
      f\"(with read-back {r.get('fps_readback', 0):.2f})\")" "$OUT/vtk_${scene}_r$r.json"
    done
  fi
done
echo "== end ($(date -u +%FT%TZ), load: $(cut -d' ' -f1-3 /proc/loadavg))"

if [[ $have_vtk == 1 ]]; then
  # Same-repeat ratios: our fps (with RGBA read-back) over VTK's fps with read-back.
  /usr/bin/python3 - "$OUT" "$REPEATS" <<'PY'
import json, re, sys
out, repeats = sys.argv[1], int(sys.argv[2])
pairs = {'4a 100k arrow glyphs': 'glyph_mapper', '4b 1M-tri mesh opaque': 'mesh', '4c 1M-tri mesh opacity 0.5': 'mesh_peel'}
targets = {'glyph_mapper': 4, 'mesh': 2, 'mesh_peel': 4}
print('== ratios (ours / VTK, both with RGBA read-back), per repeat')
for r in range(1, repeats + 1):
    text = open(f'{out}/ours_r{r}.txt').read()
    for label, scene in pairs.items():
        m = re.search(re.escape(label) + r'.*?-> +([0-9.]+) fps.*?CPU ([0-9.]+) s/frame', text)
        v = json.load(open(f'{out}/vtk_{scene}_r{r}.json'))
        if m:
            ours, vtk = float(m.group(1)), v.get('fps_readback', 0)
            print(f'repeat {r} {scene:13s} ours {ours:6.2f} fps (CPU {float(m.group(2)):.3f} s/frame)  '
                  f'VTK {vtk:5.2f} fps  ratio {ours / vtk if vtk else 0:5.2f}x  (target {targets[scene]}x)')
PY
else
  echo "== VTK 9.1: not run here (no xvfb-run or python3-vtk9); recorded anchors (RESULTS.md):"
  echo "4a 100k glyphs 1.21 fps, TTFF 1.58 s | 4b 1M-tri mesh 4.62 fps | 4c depth peeling 0.98 fps"
fi
echo "images: $OUT"
