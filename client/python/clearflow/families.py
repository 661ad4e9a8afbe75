"""Time-dependent integral structures: path lines, path surfaces and families (streak lines,
time lines, streak surfaces, time surfaces: one mesh per output time).

    with clearflow.Client(address) as cf:
        lines = cf.pathlines("builtin/double_gyre", [(0.5, 0.5, 0.01)], seed_time=0, step=0.01)
        fam = cf.time_surfaces("builtin/double_gyre", origin=(0.1, 0.1, 0.01),
                               edge_p=(0.8, 0, 0), edge_q=(0, 0.8, 0), res=(20, 20),
                               output_times=TimeRange(0, 10, 11))
        fam.save("out/gyre")  # out/gyre_0.vtp ... out/gyre_10.vtp + out/gyre.pvd

Times are absolute dataset times (Dataset.times). Release and output times are a sequence
of increasing times or a (start, end, count) triple of evenly spaced ones. A steady dataset
is a frozen field: path lines on it equal streamlines.
"""
import os
from dataclasses import dataclass, field
from typing import List, Optional, Sequence

from clearflow import names, params
from clearflow.errors import invalid_argument
from clearflow.results import StreamlinesResult, StreamSurfaceResult, write
from clearflow.v1 import clearflow_service_pb2 as pb


@dataclass
class FamilyMember:
    """The structure at one output time."""
    time: float
    vtp: bytes                  # empty when only kept in a session (keep_geometry=False)
    num_points: int
    num_lines: int
    num_triangles: int
    alive: int                  # particles released by this time and still integrating
    ended: int                  # released particles that ended before this time
    object: str                 # with a session: this member's object name

    def save(self, path: str) -> str:
        return write(path, self.vtp)


@dataclass
class FamilyResult:
    """One member per output time, in time order."""
    members: List[FamilyMember] = field(default_factory=list)
    compute_seconds: float = 0.0
    family: str = ""            # with a session: "sessions/{id}/families/{n}" (reform_family)

    @property
    def times(self) -> List[float]:
        return [m.time for m in self.members]

    def save(self, base: str) -> str:
        """Writes base_0.vtp, base_1.vtp, ... and base.pvd (a ParaView time series listing
        them with their times); returns the .pvd path."""
        for suffix in (".vtp", ".pvd"):
            if base.endswith(suffix):
                base = base[:-len(suffix)]
        rows = []
        for k, m in enumerate(self.members):
            path = write(f"{base}_{k}.vtp", m.vtp)
            rows.append(f'    <DataSet timestep="{m.time!r}" part="0" '
                        f'file="{os.path.basename(path)}"/>\n')
        pvd = ('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1" '
               'byte_order="LittleEndian">\n  <Collection>\n' + "".join(rows) +
               "  </Collection>\n</VTKFile>\n")
        return write(base + ".pvd", pvd.encode())


@dataclass
class TimeRange:
    """count evenly spaced times from start to end, both included (count 1: start)."""
    start: float
    end: float
    count: int


def time_list(value, name: str) -> pb.TimeList:
    """A TimeRange (or a dict with its keys) or a sequence of increasing times."""
    if value is None:
        raise invalid_argument(f"{name} is required")
    if isinstance(value, dict):
        value = params.from_dict(TimeRange, value, name)
    if isinstance(value, TimeRange):
        if int(value.count) < 1:
            raise invalid_argument(f"{name}.count must be >= 1, got {value.count}")
        return pb.TimeList(start=float(value.start), end=float(value.end),
                           count=int(value.count))
    try:
        return pb.TimeList(times=[float(t) for t in value])
    except (TypeError, ValueError):
        raise invalid_argument(f"{name} must be a sequence of times or a TimeRange, "
                               f"got {value!r}") from None


def _optional(**fields):
    """Keyword arguments without the None ones (unset optional fields)."""
    return {k: v for k, v in fields.items() if v is not None}


def _family(r) -> FamilyResult:
    return FamilyResult(
        members=[FamilyMember(m.time, m.vtp, m.num_points, m.num_lines, m.num_triangles,
                              m.alive, m.ended, m.object) for m in r.members],
        compute_seconds=r.compute_seconds, family=r.family)


def _params(step, integrator, max_steps, max_time=0.0, direction="forward"):
    return params.integration(step=step, integrator=integrator, max_steps=max_steps,
                              max_time=max_time, direction=direction)


class FamilyCalls:
    """The Client methods for time-dependent structures (mixed into Client)."""

    def pathlines(self, dataset: str, seeds, seed_time: Optional[float] = None,
                  step: float = 0.0, integrator: str = "rk4", max_steps: int = 0,
                  direction: str = "forward", session=None, *, max_time: float = 0.0,
                  keep_geometry: bool = True) -> StreamlinesResult:
        """ComputePathlines: one path line per seed released at seed_time (None = the
        dataset's first time), followed through the time-dependent field; curves end with
        "end_of_data" where the series ends. Result as streamlines()."""
        r = self._call("ComputePathlines", pb.ComputePathlinesRequest(
            dataset=dataset, seeds=params.seeds(seeds), **_optional(seed_time=seed_time),
            params=_params(step, integrator, max_steps, max_time, direction),
            session=params.session_name(session), omit_geometry=not keep_geometry))
        return StreamlinesResult(
            num_curves=r.num_curves, num_points=r.num_points,
            terminations={names.termination(t.reason): t.count for t in r.terminations},
            vtp=r.vtp,
            object=r.object, compute_seconds=r.compute_seconds)

    def path_surface(self, dataset: str, seed_start, seed_end, length: float,
                     seed_time: Optional[float] = None, seed_points: int = 0, step: float = 0.0,
                     integrator: str = "rk4", direction: str = "forward",
                     front: str = "arc_length", session=None, *,
                     keep_geometry: bool = True) -> StreamSurfaceResult:
        """ComputePathSurface: the seeding line's front advected through the time-dependent
        field from seed_time on; arguments and result as stream_surface()."""
        r = self._call("ComputePathSurface", pb.ComputePathSurfaceRequest(
            dataset=dataset, seed_start=params.vec3(seed_start, "seed_start"),
            seed_end=params.vec3(seed_end, "seed_end"), seed_points=seed_points,
            **_optional(seed_time=seed_time), **params.front_extent(front, length),
            params=_params(step, integrator, 0, direction=direction),
            session=params.session_name(session),
            omit_geometry=not keep_geometry))
        return StreamSurfaceResult(
            num_vertices=r.num_vertices, num_triangles=r.num_triangles,
            min_angle_degrees=r.min_angle_degrees, max_edge_ratio=r.max_edge_ratio,
            area=r.area, vtp=r.vtp, object=r.object, compute_seconds=r.compute_seconds,
            angle_p01_degrees=r.angle_p01_degrees, angle_median_degrees=r.angle_median_degrees,
            seed_points_used=r.seed_points_used)

    def streaklines(self, dataset: str, seeds, release_times, output_times, step: float = 0.0,
                    integrator: str = "rk4", max_steps: int = 0, session=None, *,
                    keep_geometry: bool = True) -> FamilyResult:
        """ComputeStreaklines: every seed releases a particle at each release time; one
        member per output time with one polyline per seed (newest particle first), point
        arrays release_time, time, seed_id."""
        return _family(self._call("ComputeStreaklines", pb.ComputeStreaklinesRequest(
            dataset=dataset, seeds=params.seeds(seeds),
            release_times=time_list(release_times, "release_times"),
            output_times=time_list(output_times, "output_times"),
            params=_params(step, integrator, max_steps), session=params.session_name(session),
            omit_geometry=not keep_geometry)))

    def timelines(self, dataset: str, seed_start, seed_end, output_times,
                  seed_time: Optional[float] = None, seed_points: int = 0, step: float = 0.0,
                  integrator: str = "rk4", max_steps: int = 0, session=None, *,
                  keep_geometry: bool = True) -> FamilyResult:
        """ComputeTimelines: the seeding line's particles released at seed_time; one member
        per output time (split where particles ended), point arrays q and time."""
        return _family(self._call("ComputeTimelines", pb.ComputeTimelinesRequest(
            dataset=dataset, seed_start=params.vec3(seed_start, "seed_start"),
            seed_end=params.vec3(seed_end, "seed_end"), seed_points=seed_points,
            **_optional(seed_time=seed_time),
            output_times=time_list(output_times, "output_times"),
            params=_params(step, integrator, max_steps), session=params.session_name(session),
            omit_geometry=not keep_geometry)))

    def streak_surface(self, dataset: str, seed_start, seed_end, release_times, output_times,
                       seed_points: int = 0, step: float = 0.0, integrator: str = "rk4",
                       max_steps: int = 0, session=None, *, max_edge_length: float = 0.0,
                       attributes: Sequence[str] = (), keep_geometry: bool = True) -> FamilyResult:
        """ComputeStreakSurfaces: the seeding line releases a row of particles at each
        release time; one triangle mesh per output time, point arrays q, release_time, time,
        alive, velocity, normals (and the derived `attributes`, e.g. "vorticity", each vertex
        read at the member's time). max_edge_length > 0 inserts seeds along the line (at the
        seed time, in every member) where neighbours end farther apart."""
        return _family(self._call("ComputeStreakSurfaces", pb.ComputeStreakSurfacesRequest(
            dataset=dataset, seed_start=params.vec3(seed_start, "seed_start"),
            seed_end=params.vec3(seed_end, "seed_end"), seed_points=seed_points,
            release_times=time_list(release_times, "release_times"),
            output_times=time_list(output_times, "output_times"),
            params=_params(step, integrator, max_steps), session=params.session_name(session),
            omit_geometry=not keep_geometry, max_edge_length=max_edge_length,
            attributes=list(attributes))))

    def time_surfaces(self, dataset: str, origin, edge_p, edge_q, output_times,
                      res: Sequence[int] = (0, 0), seed_time: Optional[float] = None,
                      step: float = 0.0, integrator: str = "rk4", max_steps: int = 0,
                      session=None, *, max_edge_length: float = 0.0,
                      attributes: Sequence[str] = (), keep_geometry: bool = True) -> FamilyResult:
        """ComputeTimeSurfaces: the patch origin + p edge_p + q edge_q (res = points per
        edge, 0 = 20) released at seed_time; one mesh per output time, every member with the
        same vertices in the same order; point arrays p, q, time, alive, velocity, normals and
        the derived `attributes` ("vorticity", "q", "strain_rate", ...) read at the member's
        time, blended between the two dataset steps around it. max_edge_length > 0 refines by
        whole grid lines inserted at the seed time. With a session the result's `family` names
        the members as one thing (Session.reform_family accepts it)."""
        res_p, res_q = (int(v) for v in res)
        return _family(self._call("ComputeTimeSurfaces", pb.ComputeTimeSurfacesRequest(
            dataset=dataset, origin=params.vec3(origin, "origin"),
            edge_p=params.vec3(edge_p, "edge_p"), edge_q=params.vec3(edge_q, "edge_q"),
            res_p=res_p, res_q=res_q, **_optional(seed_time=seed_time),
            output_times=time_list(output_times, "output_times"),
            params=_params(step, integrator, max_steps), session=params.session_name(session),
            omit_geometry=not keep_geometry, max_edge_length=max_edge_length,
            attributes=list(attributes))))
