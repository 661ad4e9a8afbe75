#!/usr/bin/python3
"""VTK's side of bench/run_visibility_vs_vtk.sh: the same depth complexity (surface crossings per
pixel ray) with vtkModifiedBSPTree.IntersectWithLine on the same mesh and the same rays.

  visibility_vtk.py MESH.raw RAYS.bin [--seconds S] [--json OUT]

MESH.raw is bench/run_render_vs_vtk.sh's raw mesh; RAYS.bin holds what visibility_bench
--dump-rays wrote: per ray origin, direction, t_near, t_far (8 float32) and our crossing count
(int32). A per-pixel query from Python costs tens of microseconds, so the 786k rays of a
1024x768 view are subsampled (every S-th pixel, S from the dump) and the time is extrapolated
to the whole image; --seconds stops early (the remaining rays are not counted). Crossings of one
segment closer than 1e-5 of the mesh diagonal are merged, as ours are (a ray through a shared
edge meets both triangles).
"""
import argparse
import json
import time

import numpy as np
import vtk
from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray


def load_mesh(path):
    with open(path, "rb") as f:
        nv, nt = np.fromfile(f, "<i4", 2)
        xyz = np.fromfile(f, "<f4", 3 * nv).reshape(-1, 3)
        np.fromfile(f, "<f4", 3 * nv)  # normals: unused
        tris = np.fromfile(f, "<i4", 3 * nt).reshape(-1, 3)
    points = vtk.vtkPoints()
    points.SetData(numpy_to_vtk(xyz, deep=True))
    cells = vtk.vtkCellArray()
    offsets = np.arange(0, 3 * nt + 1, 3, dtype=np.int64)
    cells.SetData(numpy_to_vtkIdTypeArray(offsets, deep=True),
                  numpy_to_vtkIdTypeArray(tris.astype(np.int64).ravel(), deep=True))
    mesh = vtk.vtkPolyData()
    mesh.SetPoints(points)
    mesh.SetPolys(cells)
    return mesh, float(np.linalg.norm(xyz.max(0) - xyz.min(0)))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mesh")
    ap.add_argument("rays")
    ap.add_argument("--seconds", type=float, default=120)
    ap.add_argument("--pixels", type=int, default=1024 * 768, help="pixels of the full view")
    ap.add_argument("--json")
    a = ap.parse_args()

    mesh, diagonal = load_mesh(a.mesh)
    raw = np.fromfile(a.rays, dtype=np.dtype([("ray", "<f4", 8), ("count", "<i4")]))
    points, cells = vtk.vtkPoints(), vtk.vtkIdList()
    t0 = time.perf_counter()
    tree = vtk.vtkModifiedBSPTree()
    tree.SetDataSet(mesh)
    tree.BuildLocator()
    # VTK 9.1 builds the tree on the first query: one call outside the box to time it.
    far = diagonal * 1e3
    tree.IntersectWithLine((far, far, far), (far + 1, far, far), 1e-9, points, cells)
    build = time.perf_counter() - t0

    merge = 1e-5 * diagonal
    counts, agree, n = [], 0, 0
    t0 = time.perf_counter()
    for record in raw:
        o, d, t_near, t_far = record["ray"][:3], record["ray"][3:6], record["ray"][6], record["ray"][7]
        p0 = (o + t_near * d).astype(float)
        p1 = (o + t_far * d).astype(float)
        points.Reset()  # a query that meets nothing leaves the lists as they were
        cells.Reset()
        tree.IntersectWithLine(p0, p1, 1e-9, points, cells)
        ts = sorted(float(np.dot(np.array(points.GetPoint(k)) - p0, d)) for k in range(points.GetNumberOfPoints()))
        kept = []
        for t in ts:  # merge the crossings of shared edges / vertices, as ours do
            if not kept or t - kept[-1] > merge:
                kept.append(t)
        counts.append(len(kept))
        agree += int(len(kept) == record["count"])
        n += 1
        if time.perf_counter() - t0 > a.seconds:
            break
    trace = time.perf_counter() - t0
    per_ray = trace / n
    # The Python side of the loop (call, reading the points back, merging) on a one-triangle
    # mesh that no ray meets: subtracted to estimate what the locator itself costs per ray.
    tiny = vtk.vtkPolyData()
    tiny_points = vtk.vtkPoints()
    for p in ((1e6, 1e6, 1e6), (1e6 + 1, 1e6, 1e6), (1e6, 1e6 + 1, 1e6)):
        tiny_points.InsertNextPoint(p)
    tiny.SetPoints(tiny_points)
    tri = vtk.vtkCellArray()
    tri.InsertNextCell(3, (0, 1, 2))
    tiny.SetPolys(tri)
    empty = vtk.vtkModifiedBSPTree()
    empty.SetDataSet(tiny)
    empty.BuildLocator()
    empty.IntersectWithLine((far, far, far), (far + 1, far, far), 1e-9, points, cells)
    t1 = time.perf_counter()
    for record in raw[:n]:
        o, d, t_near, t_far = record["ray"][:3], record["ray"][3:6], record["ray"][6], record["ray"][7]
        p0 = (o + t_near * d).astype(float)
        p1 = (o + t_far * d).astype(float)
        points.Reset()
        cells.Reset()
        empty.IntersectWithLine(p0, p1, 1e-9, points, cells)
        ts = sorted(float(np.dot(np.array(points.GetPoint(k)) - p0, d)) for k in range(points.GetNumberOfPoints()))
    overhead = (time.perf_counter() - t1) / n
    locator = max(per_ray - overhead, 1e-12)
    ours = raw["count"][:n]
    theirs = np.array(counts)
    covered = ours > 0
    result = {
        "rays": n, "rays_in_dump": len(raw), "build_seconds": build, "seconds_per_ray": per_ray,
        "rays_per_second": 1 / per_ray, "extrapolated_view_seconds": per_ray * a.pixels,
        "python_overhead_per_ray": overhead, "locator_seconds_per_ray": locator,
        "locator_view_seconds": locator * a.pixels,
        "agreement": agree / n,
        "depth_complexity_mean_vtk": float(theirs[theirs > 0].mean()) if (theirs > 0).any() else 0,
        "depth_complexity_mean_ours": float(ours[covered].mean()) if covered.any() else 0,
        "depth_complexity_max_vtk": int(theirs.max()), "depth_complexity_max_ours": int(ours.max()),
    }
    print(f"VTK vtkModifiedBSPTree: build {build:.3f} s; {n} of {len(raw)} rays in {trace:.2f} s = "
          f"{1e6 * per_ray:.1f} us/ray ({1 / per_ray / 1e3:.1f} k rays/s, one thread, Python loop); "
          f"a {a.pixels}-pixel view extrapolated: {per_ray * a.pixels:.1f} s")
    print(f"  of which the Python loop (same calls on a one-triangle mesh): {1e6 * overhead:.1f} us/ray; "
          f"the locator alone: {1e6 * locator:.1f} us/ray, {locator * a.pixels:.1f} s per view")
    print(f"depth complexity on these rays: VTK mean {result['depth_complexity_mean_vtk']:.3f} max "
          f"{result['depth_complexity_max_vtk']}, ours mean {result['depth_complexity_mean_ours']:.3f} max "
          f"{result['depth_complexity_max_ours']}; same count on {100 * agree / n:.2f}% of the rays")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(result, f, indent=2)


if __name__ == "__main__":
    main()
