#!/usr/bin/env bash
# The main job: installs, builds, starts clearflow-server on loopback with the embedded
# datasets, runs the client against the default one (builtin/abc unless CLEARFLOW_DATASET is
# set), writes the results into out/ and stops the server.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$here/deploy/setup.sh"
cd "$here"
out="$here/out"
mkdir -p "$out"
dataset="${CLEARFLOW_DATASET:-builtin/abc}"
bin="$here/build/bin"

port_file="$(mktemp -u /tmp/clearflow-port.XXXXXX)"
"$bin/clearflow-server" --listen 127.0.0.1:0 --port-file "$port_file" 2>"$out/server.log" &
server_pid=$!
trap 'kill "$server_pid" 2>/dev/null || true; wait "$server_pid" 2>/dev/null || true; rm -f "$port_file"' EXIT
for _ in $(seq 1 100); do [ -s "$port_file" ] && break; sleep 0.1; done
[ -s "$port_file" ] || { echo "quickstart: server did not start, see $out/server.log" >&2; exit 1; }
addr="127.0.0.1:$(cat "$port_file")"
cf() { "$bin/clearflow" --server "$addr" "$@"; }

cf --json datasets >"$out/datasets.json"
cf --json describe "$dataset" >"$out/describe.json"
summary="$out/summary.txt"
{
  echo "ClearFlow quick start, $(date -u +%Y-%m-%dT%H:%M:%SZ), dataset $dataset"
  echo
  cf describe "$dataset"
  echo
  echo "Derived attributes (over valid points):"
} >"$summary"
for attribute in velocity_magnitude vorticity_magnitude strain_norm q lambda2 shear helicity \
                 normalized_helicity; do
  cf --json stats "$dataset" --attribute "$attribute" >"$out/stats_$attribute.json"
  cf stats "$dataset" --attribute "$attribute" | sed 's/^/  /' >>"$summary"
done

# Geometry for ParaView: 400 streamlines from a grid of seeds, a stream surface, and the field
# with derived attributes.
/usr/bin/python3 - "$out/seeds.csv" <<'PY'
import math, sys
with open(sys.argv[1], "w") as f:
    f.write("x,y,z\n")
    for i in range(20):
        for j in range(20):
            f.write(f"{0.2 + i * 5.9 / 19:.6f},{0.2 + j * 5.9 / 19:.6f},{math.pi:.6f}\n")
PY
{
  echo
  echo "Integral structures:"
  cf streamlines "$dataset" --seeds "$out/seeds.csv" --integrator rk4 --step 0.05 \
     --max-steps 2000 --attribute q --out "$out/streamlines.vtp" | sed 's/^/  /'
  cf stream-surface "$dataset" --seed-line 1,2,3.14159:5,2,3.14159 --length 4 \
     --out "$out/stream_surface.vtp" | sed 's/^/  /'
  cf export-field "$dataset" --attribute q --attribute lambda2 --attribute vorticity \
     --out "$out/field.vti" | sed 's/^/  /'
} >>"$summary"

# Pictures: the same structures kept in a session on the server and rendered offscreen.
session="$(cf session-create)"
lines_obj="$(cf --json streamlines "$dataset" --seeds "$out/seeds.csv" --step 0.05 \
             --max-steps 2000 --attribute q --session "$session" | sed -n 's/.*"object": "\(.*\)".*/\1/p')"
surface_obj="$(cf --json stream-surface "$dataset" --seed-line 1,2,3.14159:5,2,3.14159 --length 4 \
               --session "$session" | sed -n 's/.*"object": "\(.*\)".*/\1/p')"
# Stream ribbons: 12 streamlines sampled with their vorticity, so the bands spin with the flow.
printf 'x,y,z\n' >"$out/ribbon_seeds.csv"
for i in 0 1 2 3 4 5 6 7 8 9 10 11; do echo "$((1 + i % 4)).5,$((2 + i / 4)).0,3.14159" >>"$out/ribbon_seeds.csv"; done
ribbons_obj="$(cf --json streamlines "$dataset" --seeds "$out/ribbon_seeds.csv" --step 0.05 \
               --max-steps 300 --attribute vorticity --session "$session" | sed -n 's/.*"object": "\(.*\)".*/\1/p')"
{
  echo
  echo "Images:"
  cf render --session "$session" --item "$lines_obj:speed:YlOrRd" --lines --legend \
     --out "$out/streamlines.png" | sed 's/^/  /'
  cf render --session "$session" --item "$surface_obj:speed:YlGnBu" --legend --silhouettes \
     --azimuth 60 --elevation 30 --out "$out/stream_surface.png" | sed 's/^/  /'
  cf render --session "$session" --item "$lines_obj:q:RdBu:0.35" --item "$surface_obj:time:Purples" \
     --legend --out "$out/surface_and_lines.png" | sed 's/^/  /'
  cf render --session "$session" --item "$ribbons_obj:speed:YlOrRd" --ribbons --legend \
     --out "$out/stream_ribbons.png" | sed 's/^/  /'
} >>"$summary" || echo "  (rendering unavailable: see $out/server.log)" >>"$summary"
# Visibility as figures (issue 13): how much of the streamlines and the stream surface a viewer
# sees from 26 directions around the scene, how many layers a pixel crosses, who hides whom; and
# where the layers pile up, as a picture.
cf --json visibility --session "$session" --item "$lines_obj" --item "$surface_obj" --views 26 \
   >"$out/visibility.json"
{
  echo
  echo "Visibility over 26 views (visibility.json):"
  /usr/bin/python3 - "$out/visibility.json" <<'PY'
import json, sys
mean = json.load(open(sys.argv[1]))["mean"]
print(f"  coverage {mean['coverage']:.3f}, depth complexity mean {mean['depth_complexity_mean']:.2f}"
      f" max {mean['depth_complexity_max']:.1f}")
for item in mean["items"]:
    print(f"  {item['object']}: visible area {item['visible_area_fraction']:.3f},"
          f" occluded {item['occluded_fraction']:.3f}")
PY
  cf render --session "$session" --item "$lines_obj" --item "$surface_obj" --depth-complexity \
     --out "$out/depth_complexity.png" | sed 's/^/  /'
} >>"$summary" || echo "  (depth-complexity image unavailable: see $out/server.log)" >>"$summary"

# Multi-aspect glyphs (Paper B, the thesis' Fig. 4.4): velocity arrows, vorticity glyphs and
# strain ellipsoids as a regular grid of every sample, where the box preset's relevance says,
# and with coherency-based pruning too; glyphs.json has the counts and the clutter of the stages.
cf --json glyphs "$dataset" --preset box --threshold 0.9 >"$out/glyphs.json"
everywhere=(--relevance velocity:velocity_magnitude:0=1 --relevance vorticity:velocity_magnitude:0=1
            --relevance strain:velocity_magnitude:0=1)
grid_obj="$(cf --json glyphs "$dataset" "${everywhere[@]}" --threshold 1 --no-clutter --session "$session" |
            /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["object"])')"
relevant_obj="$(cf --json glyphs "$dataset" --preset box --threshold 1 --no-clutter --session "$session" |
                /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["object"])')"
pruned_obj="$(cf --json glyphs "$dataset" --preset box --threshold 0.9 --no-clutter --session "$session" |
              /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["object"])')"
{
  echo
  echo "Multi-aspect glyphs, preset box, tau 0.9 (glyphs.json):"
  /usr/bin/python3 - "$out/glyphs.json" <<'PY'
import json, sys
g = json.load(open(sys.argv[1]))
for a in g["attributes"]:
    print(f"  {a['attribute']:9s} {a['relevant']:6d} relevant of {a['samples']} samples -> {a['glyphs']} glyphs")
for stage in ("grid", "relevance", "pruned"):
    c = g["clutter"][stage]
    print(f"  clutter {stage:9s} {c['glyphs']:6d} glyphs: coverage {c['coverage']:.3f},"
          f" depth complexity {c['depth_complexity_mean']:.2f}, occluded {c['occluded_fraction']:.3f}")
PY
  cf render --session "$session" --item "$grid_obj" --out "$out/glyphs_grid.png" | sed 's/^/  /'
  cf render --session "$session" --item "$relevant_obj" --out "$out/glyphs_relevance.png" | sed 's/^/  /'
  cf render --session "$session" --item "$pruned_obj" --legend --out "$out/glyphs_pruned.png" | sed 's/^/  /'
} >>"$summary" || echo "  (glyph pictures unavailable: see $out/server.log)" >>"$summary"

# Planar reformation (Paper D, the thesis' Figs. 4.8-4.10). A family of 9 time surfaces of the
# embedded double gyre (a vertical strip whose time line folds in the gyres: developable, so the
# reformation must be isometric) reformed, stacked with a vorticity transfer function for
# opacity, and the vorticity's per-point statistics as box plots over the first member
# (reform_family.json, reform_family/); and a rolled-up time surface of the tornado, which no
# flat layout keeps undistorted, with its metric (area change) and tensor lines (reform.json).
family_json="$(cf --json time-surfaces builtin/double_gyre --origin 0.1,0.1,0.002 --edge-p 1.8,0.8,0 \
               --edge-q 0,0,0.016 --res-p 120 --res-q 8 --output-times 0:8:9 --attribute vorticity \
               --step 0.05 --session "$session")"
family="$(echo "$family_json" | /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["family"])')"
cf --json reform-family "$family" --session "$session" --spacing-per-time 0.05 \
   --statistic vorticity_magnitude --reference 0 --opacity-by vorticity_magnitude:0=0.05,1.5=0.9 \
   --out-dir "$out/reform_family" >"$out/reform_family.json"
tornado="$(cf --json time-surfaces builtin/tornado --origin 0.2,0.5,0.2 --edge-p 0.6,0,0 --edge-q 0,0,0.6 \
           --res-p 50 --res-q 50 --output-times 1.5 --attribute vorticity --step 0.02 --session "$session" |
           /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["members"][0]["object"])')"
cf --json reform "$tornado" --session "$session" --tensor-lines 80 --out "$out/reformed_tornado.vtp" \
   >"$out/reform.json"
{
  echo
  echo "Planar reformation (reform.json, reform_family.json, reform_family/):"
  /usr/bin/python3 - "$out/reform.json" "$out/reform_family.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
print(f"  tornado time surface t=1.5 (2,500 points): {r['iterations']} ARAP iterations in"
      f" {r['seconds']:.3f} s, area sym. mean {r['area_symmetric']['mean']:.3f}, conformal mean"
      f" {r['conformal']['mean']:.3f}, flips {r['flips']}")
f = json.load(open(sys.argv[2]))
print(f"  double-gyre family of {len(f['members'])} reformed, stacked and summarized in {f['seconds']:.3f} s")
for m in f["members"]:
    print(f"    {m['source']}: {m['iterations']:3d} iterations, area sym. mean"
          f" {m['area_symmetric_mean']:.4f}, alignment RMS {m['alignment_rms']:.4f}")
PY
  cf render --session "$session" --item "$tornado:vorticity_magnitude:Purples" --legend \
     --azimuth 35 --elevation 30 --out "$out/reform_tornado_3d.png" | sed 's/^/  /'
  cf render --session "$session" --item "$tornado/reformed:metric_area:RdBu::0,2" \
     --item "$tornado/tensor_lines:sqrt_eigenvalue:YlOrRd::0,3" --legend --azimuth -90 --elevation 89.9 \
     --ortho --out "$out/reform_tornado_metric.png" | sed 's/^/  /'
  cf render --session "$session" --item "$tornado/reformed:velocity_tangential_ratio:Greens" --legend \
     --azimuth -90 --elevation 89.9 --ortho --out "$out/reform_tornado_tangential_ratio.png" | sed 's/^/  /'
} >>"$summary" || echo "  (reformation pictures unavailable: see $out/server.log)" >>"$summary"
# Hierarchical splitting (Paper C, the thesis' Figs. 4.5-4.7 and 5.5): a stream surface of the
# embedded tornado that winds round the funnel and hides its own inner turns, cut three levels
# deep along its own streamlines and time lines where it occludes itself most. Pictures of each
# stage (split/stage_K.png: the cuts as tubes in their own colours, green, cyan, purple, ...,
# the pieces moved apart, coloured by time), every piece and cut as .vtp, the tree
# (split/tree.json = split.json) and the visibility before/after over 26 views.
roll="$(cf --json stream-surface builtin/tornado --seed-line 0.35,0.5,0.1:0.65,0.5,0.1 --length 3 \
        --step 0.01 --seed-points 31 --session "$session" |
        /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["object"])')"
cf --json split "$roll" --session "$session" --levels 3 --explode 1 --out-dir "$out/split" >"$out/split.json"
{
  echo
  echo "Hierarchical splitting (split.json, split/):"
  /usr/bin/python3 - "$out/split.json" <<'PY'
import json, sys
t = json.load(open(sys.argv[1]))
nodes = t["nodes"]
print(f"  tornado stream surface ({nodes[0]['triangles']:,} triangles): {len(nodes)} nodes,"
      f" {len(t['leaves'])} leaves in {t['seconds']:.2f} s (complexity"
      f" {t['stage_seconds']['complexity']:.2f} s, cut search {t['stage_seconds']['search']:.2f} s)")
for n in nodes:
    what = (f"cut along the {n['cut']['kind']} {n['cut']['value']:.4g} ({n['cut']['color']},"
            f" score {n['cut']['score']:.3f})" if n["cut"] else f"leaf ({n['stop']})")
    print(f"  {'  ' * n['depth']}node {n['id']}: area {n['area']:.3f}, complexity"
          f" {n['mean_complexity']:.3f}, {what}")
b, a = t["visibility"]["before"], t["visibility"]["after"]
print(f"  visible area {b['visible_area_fraction']:.3f} -> {a['visible_area_fraction']:.3f}, depth"
      f" complexity {b['depth_complexity_mean']:.2f} -> {a['depth_complexity_mean']:.2f} (26 views)")
PY
} >>"$summary"
# Expressive seeding (Paper E, the thesis' Figs. 4.11-4.12 and 5.10): three stream surfaces around
# one point of the ABC flow, seeded by tensor lines of the streamline-similarity tensor on a plane
# at the point (similarity) and by the two Edmunds et al. baselines on the same inputs. Per method:
# seeding_METHOD/view.png (the surfaces), plane.png (the plane coloured by the similarity
# tensor's minimum eigenvalue, its eigenvector lines, the method's seeding curves), every surface,
# seeding curve and the plane as .vtp, and the figures table in the summary.
for method in similarity edmunds2011 edmunds2012; do
  cf --json seed-surfaces builtin/abc --point 3.4,1.6,3.0 --count 3 --width 1.2 --length 6 \
     --method "$method" --out-dir "$out/seeding_$method" >"$out/seeding_$method.json"
done
{
  echo
  echo "Expressive seeding around (3.4, 1.6, 3.0) of builtin/abc, 3 surfaces (seeding_*.json, seeding_*/):"
  /usr/bin/python3 - "$out" <<'PY'
import json, sys
print(f"  {'method':<12} {'depth cx':>8} {'visible':>8} {'occluded':>8} {'self-x':>7} {'mutual-x':>8}"
      f" {'redundancy':>10} {'seconds':>8}")
for m in ("similarity", "edmunds2011", "edmunds2012"):
    r = json.load(open(f"{sys.argv[1]}/seeding_{m}.json"))
    f = r["figures"]
    print(f"  {m:<12} {f['depth_complexity_mean']:8.3f} {f['visible_area_fraction']:8.3f}"
          f" {f['occluded_fraction']:8.3f} {f['self_intersections']:7d} {f['mutual_intersections']:8d}"
          f" {f['redundancy']:10.4f} {r['seconds']:8.2f}")
print("  (redundancy: mean Hausdorff distance between the surfaces' streamlines; larger = less redundant)")
PY
} >>"$summary"
cf session-delete "$session"

kill -TERM "$server_pid"; wait "$server_pid" 2>/dev/null || true
trap - EXIT; rm -f "$port_file"
echo "quickstart: results in $out:"; ls -1 "$out" | sed 's/^/  /'
cat "$summary"
