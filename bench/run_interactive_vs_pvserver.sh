#!/usr/bin/env bash
# Interact stream vs the ParaView pvserver anchor (anchors/vtk/RESULTS.md row 5), same machine,
# back to back, on the SAME two scenes: the speed = 2 contour of the 128^3 ABC field (VTK's
# contour filter, as ParaView's Contour runs on pvserver, ~146k triangles) and the anchor's
# 1.02 M-triangle isosurface (bench_render.py's iso_mesh). Both are exported to raw files,
# imported into a session (ImportObject) and turned by 1-degree azimuth steps at 1024x768.
#   BUILD=build CHANGES=200 REPEATS=2 bench/run_interactive_vs_pvserver.sh
# Needs python3-vtk9 for the export; the ParaView side needs anchors/vtk/setup.sh (pvpython
# unpacked under $VTKBENCH_DIR/pvroot, pvserver installed). Without it the recorded anchor
# figures are printed next to ours.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${BUILD:-$ROOT/build}"
BENCH="$BUILD/bin/interactive_latency_bench"
SERVER="$BUILD/bin/clearflow-server"
CHANGES="${CHANGES:-200}"
REPEATS="${REPEATS:-1}"
ANCHOR="$ROOT/../shared/anchors/vtk"
WORK="${VTKBENCH_DIR:-/tmp/vtkbench}"
OUT="${OUT:-/tmp/clearflow_interactive_vs_pvserver}"
mkdir -p "$WORK" "$OUT"
export VTKBENCH_DIR="$WORK"
for b in "$BENCH" "$SERVER"; do [[ -x "$b" ]] || { echo "build $(basename "$b") first ($b)"; exit 1; }; done

[ -f "$WORK/abc128.vtk" ] || /usr/bin/python3 "$ANCHOR/gen_fields.py" --field abc --n 128 --out "$WORK/abc128.vtk"
(cd "$ANCHOR" && /usr/bin/python3 - "$OUT" "$WORK/abc128.vtk" <<'PY'
import sys, numpy as np, vtk
from vtkmodules.util.numpy_support import vtk_to_numpy
out, abc = sys.argv[1], sys.argv[2]
import bench_render as br
def dump(mesh, path):
    x = vtk_to_numpy(mesh.GetPoints().GetData()).astype('<f4')
    n = vtk_to_numpy(mesh.GetPointData().GetNormals()).astype('<f4')
    polys = vtk_to_numpy(mesh.GetPolys().GetConnectivityArray()).astype('<i4').reshape(-1, 3)
    with open(path, 'wb') as f:
        np.array([len(x), len(polys)], '<i4').tofile(f); x.tofile(f); n.tofile(f); polys.tofile(f)
    print(f'{path}: {len(x)} vertices / {len(polys)} triangles')
# iso128: legacy reader -> |velocity| -> contour 2.0 with normals, as the pvserver pipeline.
r = vtk.vtkDataSetReader(); r.SetFileName(abc); r.Update()
calc = vtk.vtkArrayCalculator(); calc.SetInputConnection(r.GetOutputPort())
calc.AddVectorArrayName('velocity'); calc.SetFunction('mag(velocity)'); calc.SetResultArrayName('speed')
calc.Update()
img = calc.GetOutput(); img.GetPointData().SetActiveScalars('speed')
con = vtk.vtkContourFilter(); con.SetInputData(img); con.SetValue(0, 2.0)
con.ComputeNormalsOn(); con.ComputeScalarsOff(); con.Update()
tri = vtk.vtkTriangleFilter(); tri.SetInputConnection(con.GetOutputPort()); tri.Update()
dump(tri.GetOutput(), f'{out}/iso128.raw')
mesh, _ = br.iso_mesh()
dump(mesh, f'{out}/mesh1M.raw')
PY
)

PVPYTHON="$WORK/pvroot/usr/bin/pvpython3.11"
have_pv=0
if [[ -x "$PVPYTHON" ]] && command -v pvserver >/dev/null && command -v xvfb-run >/dev/null; then have_pv=1; fi
rm -f "$OUT"/clearflow_r*.jsonl "$OUT"/pvserver_r*.json
# REPEATS alternates our run and pvserver's (ours, pvserver, ours, ...); ratios are per repeat.
for r in $(seq "$REPEATS"); do
  echo "== ClearFlow Interact, repeat $r ($(date -u +%FT%TZ), load: $(cut -d' ' -f1-3 /proc/loadavg))"
  rm -f "$OUT/port"
  "$SERVER" --listen 127.0.0.1:0 --port-file "$OUT/port" --session-mb 4096 >"$OUT/server.log" 2>&1 &
  SERVER_PID=$!
  trap 'kill $SERVER_PID 2>/dev/null || true' EXIT
  for _ in $(seq 100); do [[ -s "$OUT/port" ]] && break; sleep 0.1; done
  "$BENCH" --server "127.0.0.1:$(cat "$OUT/port")" --changes "$CHANGES" \
    --scene "iso128=$OUT/iso128.raw" --scene "mesh1M=$OUT/mesh1M.raw" | tee "$OUT/clearflow_r$r.jsonl"
  kill $SERVER_PID; wait $SERVER_PID 2>/dev/null || true
  trap - EXIT
  if [[ $have_pv == 1 ]]; then
    echo "== ParaView pvserver anchor, repeat $r ($(date -u +%FT%TZ), load: $(cut -d' ' -f1-3 /proc/loadavg))"
    # The anchor scripts write results/ and images/ next to themselves: run a copy (shared/ is read-only).
    rm -rf "$OUT/anchor" && cp -r "$ANCHOR" "$OUT/anchor"
    N="${PV_N:-$CHANGES}" bash "$OUT/anchor/run_pvserver.sh"
    cp "$OUT/anchor/results/pvserver_pv5.11.json" "$OUT/pvserver_r$r.json"
  fi
done
if [[ $have_pv == 1 ]]; then
  echo "== latency p50 / p99 (ours = parameter change to PNG at the client; pvserver = camera azimuth + Render), per repeat"
  /usr/bin/python3 - "$OUT" "$REPEATS" <<'PY'
import json, sys, statistics
out, repeats = sys.argv[1], int(sys.argv[2])
for r in range(1, repeats + 1):
    ours = {}
    for line in open(f'{out}/clearflow_r{r}.jsonl'):
        line = line.strip()
        if line.startswith('{'):
            j = json.loads(line); ours[j['scene']] = j
    pv = json.load(open(f'{out}/pvserver_r{r}.json'))['scenes']
    for name, s in pv.items():
        lat = sorted(s['camera_render_latency_all_s'])
        p50, p99 = statistics.median(lat), lat[min(len(lat) - 1, max(0, -(-99 * len(lat) // 100) - 1))]
        o = ours[name]
        print(f"repeat {r} {name:7s} ours {o['latency_p50_s']:.3f} / {o['latency_p99_s']:.3f} s"
              f"  pvserver {p50:.3f} / {p99:.3f} s  ratio p50 {o['latency_p50_s'] / p50:.2f}x"
              f"  p99 {o['latency_p99_s'] / p99:.2f}x  (target <= 0.5x)  sustained {o['sustained_fps']:.1f} fps")
PY
else
  echo "== ParaView pvserver: not runnable here (needs anchors/vtk/setup.sh); recorded anchor (RESULTS.md row 5):"
  echo "iso128 146,464 tri: camera azimuth + Render 0.143 s median (+PNG screenshot 0.182 s)"
  echo "mesh1M 1,019,168 tri: camera azimuth + Render 0.321 s median (+PNG screenshot 0.337 s)"
fi
echo "results: $OUT"
