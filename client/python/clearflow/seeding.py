"""Expressive seeding of several stream surfaces around a point of interest (SeedSurfaces;
thesis Paper E), and the Edmunds et al. 2011 / 2012 baselines on the same inputs.

    with cf.session() as s:
        ours = s.seed_surfaces("box/box.vtk", (0.35, 0.5, 0.3), count=3, width=0.3, length=2)
        base = s.seed_surfaces("box/box.vtk", (0.35, 0.5, 0.3), count=3, width=0.3, length=2,
                               method="edmunds2011")
        for r in (ours, base):
            print(r.method, r.figures["depth_complexity_mean"], r.figures["redundancy"])
        s.render([RenderItem(x.object) for x in ours.surfaces]).save("view.png")

Results mirror `clearflow --json seed-surfaces` (to_dict() gives its keys).
"""
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence

from clearflow import params
from clearflow.errors import invalid_argument
from clearflow.v1 import clearflow_service_pb2 as pb

_METHODS = {"similarity": pb.SEEDING_METHOD_SIMILARITY, "edmunds2011": pb.SEEDING_METHOD_EDMUNDS2011,
            "edmunds2012": pb.SEEDING_METHOD_EDMUNDS2012}
_STAGES = ("streamlines", "hausdorff", "mds", "tensor", "curves", "surfaces", "figures")
_FIGURES = ("depth_complexity_mean", "visible_area_fraction", "occluded_fraction", "self_intersections",
            "mutual_intersections", "redundancy", "redundancy_relative", "views")


@dataclass
class SeededSurface:
    object: str               # the stream surface
    seed_curve: str           # "{object}/seed_curve"
    triangles: int
    vertices: int
    area: float
    seed_curve_length: float
    vtp: bytes = b""
    seed_curve_vtp: bytes = b""

    def to_dict(self):
        return {"object": self.object, "seed_curve": self.seed_curve, "triangles": self.triangles,
                "vertices": self.vertices, "area": self.area, "seed_curve_length": self.seed_curve_length}


@dataclass
class SeedingResult:
    method: str
    surfaces: List[SeededSurface] = field(default_factory=list)
    plane: str = ""            # the seeding plane (lambda_min, lambda_max, e_min, e_max, u_dot_n)
    plane_arrows: str = ""     # its minimum eigenvectors as short lines
    plane_side: float = 0.0
    normal: Sequence[float] = (0.0, 0.0, 1.0)
    streamlines: int = 0
    grid: int = 0
    dimensions: int = 0
    stages: Dict[str, float] = field(default_factory=dict)     # seconds per stage
    figures: Optional[Dict[str, float]] = None                 # None when skipped
    seconds: float = 0.0
    plane_vtp: bytes = b""

    def to_dict(self):
        return {"method": self.method, "surfaces": [s.to_dict() for s in self.surfaces],
                "plane": self.plane, "plane_side": self.plane_side, "normal": list(self.normal),
                "streamlines": self.streamlines, "grid": self.grid, "dimensions": self.dimensions,
                "stages": self.stages, "figures": self.figures, "seconds": self.seconds}


def seeding_request(session, dataset, point, count=3, width=0.1, length=1.0, method="similarity", grid=0,
                    time_step=0, dimensions=0, matrix_points=0, plane_scale=0.0, streamline_step=0.0,
                    tensor_step=0.0, surface_step=0.0, views=0, figures=True, keep_geometry=False):
    if method not in _METHODS:
        raise invalid_argument(f"method must be one of {sorted(_METHODS)}, got {method!r}")
    return pb.SeedSurfacesRequest(
        dataset=dataset, time_step=int(time_step), point=params.vec3(point, "point"), count=int(count),
        width=float(width), length=float(length), method=_METHODS[method],
        session=params.session_name(session), grid=int(grid), plane_scale=float(plane_scale),
        streamline_step=float(streamline_step), matrix_points=int(matrix_points),
        dimensions=int(dimensions), tensor_step=float(tensor_step), surface_step=float(surface_step),
        skip_figures=not figures, figure_views=int(views), omit_geometry=not keep_geometry)


def seeding_result(r) -> SeedingResult:
    return SeedingResult(
        r.method,
        [SeededSurface(s.object, s.seed_curve, s.triangles, s.vertices, s.area, s.seed_curve_length, s.vtp,
                       s.seed_curve_vtp) for s in r.surfaces],
        r.plane, r.plane_arrows, r.plane_side, (r.normal.x, r.normal.y, r.normal.z), r.streamlines, r.grid,
        r.dimensions, {k: getattr(r.stages, k) for k in _STAGES},
        {k: getattr(r.figures, k) for k in _FIGURES} if r.HasField("figures") else None,
        r.compute_seconds, r.plane_vtp)
