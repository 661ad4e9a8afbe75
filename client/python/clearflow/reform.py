"""Planar reformation (ReformSurface, ReformFamily, ComputeFamilyStatistics; thesis Paper D):
a surface laid flat with as little distortion as possible (ARAP from a conformal start), the
metric tensor of the flattening, the flow's vectors carried onto the flat surface, a family of
time surfaces stacked (each rigidly aligned to the previous one) and summarized per point.

    with cf.session() as s:
        fam = s.time_surfaces("builtin/double_gyre", (0.1, 0.1, 0), (1.8, 0, 0), (0, 0.8, 0),
                              (0, 6, 5), res=(40, 20), attributes=["vorticity"])
        flat = s.reform(fam.members[-1].object, tensor_lines=40)
        print(flat.iterations, flat.area_symmetric["mean"], flat.flips)
        family = s.reform_family(fam.family, statistic="vorticity_magnitude", reference=0)
        print([m.alignment_rms for m in family.members], family.stack, family.statistics)

Results mirror `clearflow --json reform` and `reform-family` (to_dict() gives their keys).
"""
import math
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence

from clearflow import params
from clearflow.errors import invalid_argument
from clearflow.v1 import clearflow_service_pb2 as pb


def _distortion(d) -> Dict[str, object]:
    return {"area_ratio": {"mean": d.area_ratio_mean, "min": d.area_ratio_min,
                           "max": d.area_ratio_max},
            "area_symmetric": {"mean": d.area_symmetric_mean, "max": d.area_symmetric_max},
            "conformal": {"mean": d.conformal_mean, "max": d.conformal_max},
            "flips": d.flips}


@dataclass
class ReformResult:
    object: str                 # "{source}/reformed"
    iterations: int
    converged: bool
    seconds: float
    energy: float
    area_ratio: Dict[str, float]
    area_symmetric: Dict[str, float]
    conformal: Dict[str, float]
    flips: int
    tensor_lines: Optional[str]
    vtp: bytes = b""
    tensor_lines_vtp: bytes = b""

    def to_dict(self):
        return {"object": self.object, "iterations": self.iterations,
                "converged": self.converged, "seconds": self.seconds, "energy": self.energy,
                "area_ratio": self.area_ratio, "area_symmetric": self.area_symmetric,
                "conformal": self.conformal, "flips": self.flips,
                "tensor_lines": self.tensor_lines}


@dataclass
class ReformedMember:
    source: str
    object: str
    time: Optional[float]
    iterations: int
    area_symmetric_mean: float
    alignment_rms: float
    height: float
    vtp: bytes = b""


@dataclass
class ReformFamilyResult:
    members: List[ReformedMember] = field(default_factory=list)
    stack: str = ""
    statistics: Optional[str] = None
    seconds: float = 0.0
    stack_vtp: bytes = b""
    statistics_vtp: bytes = b""

    def to_dict(self):
        return {"members": [{"source": m.source, "object": m.object,
                             "iterations": m.iterations,
                             "area_symmetric_mean": m.area_symmetric_mean,
                             "alignment_rms": m.alignment_rms} for m in self.members],
                "stack": self.stack, "statistics": self.statistics, "seconds": self.seconds}


def _params(iterations: int, tolerance: float) -> pb.ReformParams:
    if iterations < 0:
        raise invalid_argument(f"iterations must be >= 0, got {iterations}")
    return pb.ReformParams(max_iterations=int(iterations), tolerance=float(tolerance))


def reform_request(obj, iterations=0, tolerance=0.0, tensor_lines=0, keep_geometry=False):
    return pb.ReformSurfaceRequest(object=params.object_name(obj),
                                   params=_params(iterations, tolerance),
                                   tensor_lines=int(tensor_lines),
                                   omit_geometry=not keep_geometry)


def reform_result(r) -> ReformResult:
    d = _distortion(r.distortion)
    return ReformResult(r.object, r.iterations, r.converged, r.compute_seconds, r.energy,
                        d["area_ratio"], d["area_symmetric"], d["conformal"], d["flips"],
                        r.tensor_lines or None, r.vtp, r.tensor_lines_vtp)


def family_request(objects, iterations=0, tolerance=0.0, spacing=None, spacing_per_time=None,
                   statistic="", reference=0, glyph_stride=0, keep_geometry=False):
    if isinstance(objects, str) or not isinstance(objects, Sequence):
        objects = [objects]
    names = [params.object_name(o) for o in objects]
    if spacing is not None and spacing_per_time is not None:
        raise invalid_argument("spacing and spacing_per_time exclude each other")
    spacing_field = {}
    if spacing is not None:
        spacing_field["spacing_distance"] = float(spacing)
    if spacing_per_time is not None:
        spacing_field["spacing_per_time"] = float(spacing_per_time)
    return pb.ReformFamilyRequest(objects=names, params=_params(iterations, tolerance),
                                  statistic=statistic, reference=int(reference),
                                  glyph_stride=int(glyph_stride),
                                  omit_geometry=not keep_geometry, **spacing_field)


def family_result(r) -> ReformFamilyResult:
    return ReformFamilyResult(
        members=[ReformedMember(m.source, m.object, None if math.isnan(m.time) else m.time,
                                m.iterations, m.distortion.area_symmetric_mean,
                                m.alignment_rms, m.height, m.vtp) for m in r.members],
        stack=r.stack, statistics=r.statistics or None, seconds=r.compute_seconds,
        stack_vtp=r.stack_vtp, statistics_vtp=r.statistics_vtp)
