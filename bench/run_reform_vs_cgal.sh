#!/usr/bin/env bash
# Planar reformation (ARAP, Liu et al. 2008) against the CGAL anchor, back to back on this
# machine: builds ../shared/anchors/algos/arap/cgal_param.cpp as RESULTS.md section 1 does
# (Eigen SparseLU, CGAL's default), generates the meshes with the anchor's gen_meshes.py, runs
# CGAL's ARAP as shipped (re-factorises per solve) and prefactored (the fair anchor), then
# ClearFlow's reform_bench with 1 thread and with its automatic thread count, all on the same
# .off files, and prints per mesh the times, the distortion figures and the ratio
# ours / CGAL-prefactored.
#
# Usage: bench/run_reform_vs_cgal.sh [BUILD_DIR]   (default: build; needs target reform_bench)
# Env:   REPEATS (default 3; CGAL as shipped on wavy300 always runs once: ~1 min),
#        MESHES (default "wavy100 scroll scroll_bulge wavy300"),
#        REFORMBENCH_DIR (scratch: meshes, CGAL binary, outputs; default /tmp/reformbench).
# Needs libcgal-dev (installed with apt-get when missing: run as root) and Debian's python3
# with numpy (python3-numpy) for the mesh generator and the scroll's alignment error.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
anchor="$root/../shared/anchors/algos/arap"
repeats="${REPEATS:-3}"
meshes="${MESHES:-wavy100 scroll scroll_bulge wavy300}"
work="${REFORMBENCH_DIR:-/tmp/reformbench}"
py=/usr/bin/python3
bench="$build/bin/reform_bench"
[[ -x "$bench" ]] || { echo "no $bench: build target reform_bench first" >&2; exit 1; }
mkdir -p "$work"
echo "== load before: $(uptime)"

if ! dpkg -s libcgal-dev >/dev/null 2>&1; then
  echo "== installing libcgal-dev"
  apt-get install -y libcgal-dev libmpfr-dev >/dev/null
fi
cgal="$work/cgal_param_sparselu"
if [[ ! -x "$cgal" || "$cgal" -ot "$anchor/cgal_param.cpp" ]]; then
  echo "== building $cgal"
  g++ -std=c++17 -O3 -DNDEBUG -DCGAL_EIGEN3_ENABLED -DCGAL_PARAMETERIZATION_ARAP_VERBOSE \
      $(pkg-config --cflags eigen3) "$anchor/cgal_param.cpp" -o "$cgal" -lgmp -lmpfr
fi

for m in $meshes; do
  [[ -f "$work/$m.off" ]] || "$py" "$anchor/gen_meshes.py" "$work" "$m" >/dev/null
done

echo "== CGAL ARAP (SparseLU), as shipped and prefactored"
for m in $meshes; do
  for method in arap_prefactored arap; do
    r="$repeats"
    [[ "$m" == wavy300 && "$method" == arap ]] && r=1
    "$cgal" "$work/$m.off" --method "$method" --repeat "$r" --out "$work/${m}_${method}_uv.off" \
        > "$work/cgal_${m}_${method}.json"
    echo "   $m $method: $("$py" -c 'import json,sys; print(json.load(open(sys.argv[1]))["median_s"])' \
        "$work/cgal_${m}_${method}.json") s"
  done
done

echo "== ClearFlow reform_bench, 1 thread and automatic threads"
paths=""
for m in $meshes; do paths="$paths $work/$m.off"; done
"$bench" --repeats "$repeats" --threads 1 $paths | tee "$work/ours_1.txt"
"$bench" --repeats "$repeats" $paths | tee "$work/ours_default.txt"

echo "== comparison (load after: $(cut -d' ' -f1-3 /proc/loadavg))"
"$py" - "$work" $meshes <<'PY'
import json, sys
import numpy as np

work, meshes = sys.argv[1], sys.argv[2:]

def ours(path):
    rows = {}
    for line in open(path):
        if line.startswith("RESULT "):
            kv = dict(f.split("=", 1) for f in line.split()[1:])
            rows[kv["mesh"]] = kv
    return rows

def read_uv(path):
    toks = open(path).read().split()
    n = int(toks[1])
    return np.array(toks[4:4 + 3 * n], dtype=float).reshape(n, 3)[:, :2]

def rigid_error(uv, ideal):  # bench_arap.py's align_error without scale, reflections allowed
    a, b = uv - uv.mean(0), ideal - ideal.mean(0)
    u, _, vt = np.linalg.svd(a.T @ b)
    d = np.linalg.norm(a @ (u @ vt) - b, axis=1)
    return np.sqrt((d * d).mean()), d.max()

one, dflt = ours(f"{work}/ours_1.txt"), ours(f"{work}/ours_default.txt")
print("| mesh | CGAL as shipped s | CGAL prefactored s (iters) | ours 1 thr s (iters) | ours auto thr s "
      "| ours/CGAL-pref 1 thr | ours/CGAL-pref auto | area sym. mean/max CGAL vs ours | conformal mean/max "
      "CGAL vs ours | flips CGAL/ours | energy CGAL/ours | scroll vs exact RMS/max CGAL vs ours |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
for m in meshes:
    shipped = json.load(open(f"{work}/cgal_{m}_arap.json"))
    pref = json.load(open(f"{work}/cgal_{m}_arap_prefactored.json"))
    d = pref["distortion"]
    o1, od = one[m], dflt[m]
    ideal = f"{work}/{m}_ideal_uv.txt"
    vs = "-"
    try:
        rms, mx = rigid_error(read_uv(f"{work}/{m}_arap_prefactored_uv.off"), np.loadtxt(ideal))
        vs = f"{rms:.5f}/{mx:.5f} vs {float(o1['ideal_rms']):.5f}/{float(o1['ideal_max']):.5f}"
    except OSError:
        pass
    t1, td, tp = float(o1["total_s"]), float(od["total_s"]), pref["median_s"]
    print(f"| {m} | {shipped['median_s']:.3f} | {tp:.3f} ({pref['iterations_done']}) | {t1:.3f} "
          f"({o1['iterations']}) | {td:.3f} | {t1 / tp:.2f} | {td / tp:.2f} | "
          f"{d['area_symmetric']['mean']:.4f}/{d['area_symmetric']['max']:.4f} vs "
          f"{float(o1['area_sym_mean']):.4f}/{float(o1['area_sym_max']):.4f} | "
          f"{d['conformal']['mean']:.4f}/{d['conformal']['max']:.4f} vs "
          f"{float(o1['conformal_mean']):.4f}/{float(o1['conformal_max']):.4f} | "
          f"{d['flipped']}/{o1['flips']} | {pref['energy_final']:.4g}/{float(o1['energy']):.4g} | {vs} |")
PY
echo "== load after: $(uptime)"
