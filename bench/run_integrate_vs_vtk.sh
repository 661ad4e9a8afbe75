#!/usr/bin/env bash
# Integral curves and stream surface: ours (bench/integrate_bench) next to the VTK 9.1 anchors
# (../shared/anchors/vtk/bench_streamtracer.py and bench_streamsurface.py, python3-vtk9), in one
# go on the same machine, and the ratios. The ParaView (pv511) half of the anchors is skipped.
#
# Usage: bench/run_integrate_vs_vtk.sh [BUILD_DIR]   (default: build; the binary is
#        BUILD_DIR/bin/integrate_bench, or set INTEGRATE_BENCH=/path/to/integrate_bench)
# Env:   REPEATS (default 5), VTKBENCH_DIR (scratch, default /tmp/vtkbench-integrate),
#        BEFORE_BENCH=/path/to/an/older/integrate_bench: run it too, for a before/after table,
#        VTK_LONG=1: rerun VTK's long lines (bench_streamtracer.py --big: writes a 669 MB field
#        and takes minutes) instead of quoting the anchor's results/streamtracer_big JSON.
# The anchor scripts write results and reference CSVs next to themselves, so they run from a
# copy under $VTKBENCH_DIR; ../shared stays untouched.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-$ROOT/build}"
BENCH="${INTEGRATE_BENCH:-$BUILD/bin/integrate_bench}"
[[ -x "$BENCH" || -n "${INTEGRATE_BENCH:-}" ]] || BENCH="$BUILD/bench/integrate_bench"
REPEATS="${REPEATS:-5}"
ANCHORS="$ROOT/../shared/anchors/vtk"
export VTKBENCH_DIR="${VTKBENCH_DIR:-/tmp/vtkbench-integrate}"
export VTKBENCH_RESULTS="$VTKBENCH_DIR/results"
[[ -x "$BENCH" ]] || { echo "no benchmark binary at $BENCH (build target integrate_bench)" >&2; exit 1; }
dpkg -s python3-vtk9 >/dev/null 2>&1 || { echo "python3-vtk9 is not installed" >&2; exit 1; }
mkdir -p "$VTKBENCH_DIR/anchors/reference" "$VTKBENCH_RESULTS"
cp "$ANCHORS"/*.py "$VTKBENCH_DIR/anchors/"
OURS="$VTKBENCH_DIR/ours.txt"

echo "== load before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "== ours: $BENCH --repeats $REPEATS --long"
"$BENCH" --repeats "$REPEATS" --long | tee "$OURS"
echo "== ours, heap kept between repeats: $BENCH --repeats $REPEATS --keep-heap"
"$BENCH" --repeats "$REPEATS" --keep-heap | grep streamlines_rk4 | tee "$OURS.keep"
: > "$OURS.before"
if [[ -n "${BEFORE_BENCH:-}" ]]; then
  echo "== before: $BEFORE_BENCH --repeats $REPEATS"
  "$BEFORE_BENCH" --repeats "$REPEATS" | grep streamlines_rk4 | tee "$OURS.before"
fi
echo "== VTK 9.1 vtkStreamTracer (Sequential x1 and 2 threads)"
env -u PV_PYTHONPATH /usr/bin/python3 "$VTKBENCH_DIR/anchors/bench_streamtracer.py" \
    --repeats "$REPEATS" --skip-threads
if [[ "${VTK_LONG:-0}" == 1 ]]; then
  echo "== VTK 9.1 vtkStreamTracer, long lines (--big)"
  env -u PV_PYTHONPATH /usr/bin/python3 "$VTKBENCH_DIR/anchors/bench_streamtracer.py" \
      --repeats "$REPEATS" --big
  LONG_JSON_DIR="$VTKBENCH_RESULTS"
else
  LONG_JSON_DIR="$ANCHORS/results"
fi
echo "== VTK 9.1 vtkStreamSurface"
env -u PV_PYTHONPATH /usr/bin/python3 "$VTKBENCH_DIR/anchors/bench_streamsurface.py" \
    --repeats "$REPEATS"
echo "== load after: $(cut -d' ' -f1-3 /proc/loadavg)"

/usr/bin/python3 - "$OURS" "$VTKBENCH_RESULTS" "$LONG_JSON_DIR" <<'PY'
import glob, json, sys
def read(path):
    d = {}
    for line in open(path):
        parts = line.split()
        if len(parts) >= 2:
            try:
                d[parts[0]] = float(parts[1])
            except ValueError:
                pass
    return d
ours = read(sys.argv[1])
keep = read(sys.argv[1] + '.keep')
before = read(sys.argv[1] + '.before')
st = json.load(open(sorted(glob.glob(sys.argv[2] + '/streamtracer_vtk9.1*.json'))[-1]))['runs']
ss = json.load(open(sorted(glob.glob(sys.argv[2] + '/streamsurface_vtk9.1*.json'))[-1]))['runs']
seq = st['RK4_Sequentialx1']
par = next(v for k, v in st.items() if k.startswith('RK4_') and k.endswith('x2'))
vtk_pps = seq['points'] / seq['median_s']
vtk_pps_cpu = seq['points'] / seq['median_cpu_s']
print('\n== streamlines: 10,000 RK4 seeds, ABC 128^3 (points/s; tracing + PolyData output)')
print(f"VTK Sequential x1 : {seq['points']} points, {seq['median_s']:.3f} s wall, "
      f"{seq['median_cpu_s']:.3f} s CPU -> {vtk_pps/1e6:.2f} M points/s wall, {vtk_pps_cpu/1e6:.2f} per CPU-s")
print(f"VTK 2 threads     : {par['median_s']:.3f} s wall -> {par['points']/par['median_s']/1e6:.2f} M points/s")
# (label, figures, key of the timed route): the direct route is what the server runs.
rows = [('direct', ours, 'direct'), ('CurveSet+ToPolyData', ours, 'total'),
        ('direct keep-heap', keep, 'direct')]
if before:
    rows.append(('before (CurveSet)', before, 'total'))
print(f"{'ours':28s} thr  points   wall s   CPU s   M pts/s  x VTK wall  x VTK per CPU-s")
for tag, d, route in rows:
    for n in (1, 2):
        if f'streamlines_rk4_x{n}_{route}_s' not in d:
            continue
        pts, wall = d[f'streamlines_rk4_x{n}_points'], d[f'streamlines_rk4_x{n}_{route}_s']
        cpu = d[f'streamlines_rk4_x{n}_{route}_cpu_s']
        print(f"{tag:28s} x{n}  {int(pts)}  {wall:7.4f}  {cpu:7.4f}  {pts/wall/1e6:7.2f}  "
              f"{pts/wall/vtk_pps:9.1f}  " + (f"{pts/cpu/vtk_pps_cpu:9.1f}" if n == 1 else ''))
big = glob.glob(sys.argv[3] + '/streamtracer_big_vtk9.1*.json')
if big and 'long_rk4_x1_s' in ours:
    b = json.load(open(sorted(big)[-1]))['runs']['RK4_Sequentialx1']
    bpps = b['points'] / b['median_s']
    print(f"\n== long lines: ABC [0,6pi]^3 382^3, seeds shifted by 2pi (VTK from {sorted(big)[-1]})")
    print(f"VTK Sequential x1 : {b['points']} points, {b['median_s']:.3f} s wall, "
          f"{b['median_cpu_s']:.3f} s CPU -> {bpps/1e6:.2f} M points/s")
    for n in (1, 2):
        pts, wall, cpu = (ours[f'long_rk4_x{n}_points'], ours[f'long_rk4_x{n}_s'],
                          ours[f'long_rk4_x{n}_cpu_s'])
        print(f"ours direct x{n}    : {int(pts)} points, {wall:.3f} s wall, {cpu:.3f} s CPU -> "
              f"{pts/wall/1e6:.2f} M points/s = {pts/wall/bpps:.1f}x VTK wall, "
              f"{int(ours[f'long_rk4_x{n}_lines_at_max_length'])} lines at max length")
r45 = st.get('RK45_Sequentialx1')
if r45:
    print(f"RK45 x1: VTK {r45['points']} points {r45['median_s']:.3f} s; ours "
          f"{int(ours['streamlines_rk45_x1_points'])} points {ours['streamlines_rk45_x1_total_s']:.3f} s")
print('\n== stream surface: seed line (1,2,pi)-(5,2,pi), 100 points')
for k in ('ruled_maxsteps2000_Sequentialx1', 'iterative_maxsteps2000_Sequentialx1'):
    v = ss.get(k)
    if v:
        print(f"VTK {k}: {v['median_s']:.4f} s, {v['triangles']} triangles, area {v['surface_area']:.2f}")
for n in (1, 2):
    print(f"ours x{n}: {ours[f'streamsurface_x{n}_s']:.4f} s, {int(ours[f'streamsurface_x{n}_triangles'])} triangles")
it = ss.get('iterative_maxsteps2000_Sequentialx1')
if it:
    print(f"ours x1 / VTK iterative time: {ours['streamsurface_x1_s']/it['median_s']:.2f}")
print(f"ours: area {ours['streamsurface_area']:.2f}, min angle {ours['streamsurface_min_angle_deg']:.3f} deg, "
      f"1st pct {ours['streamsurface_angle_p01_deg']:.3f}, median {ours['streamsurface_angle_median_deg']:.2f}, "
      f"max edge / target {ours['streamsurface_max_edge_over_target']:.2f}")
PY
