"""Result objects of the computing and rendering calls; each can save() its payload."""
import os
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Tuple


def _write(path: str, data: bytes) -> str:
    directory = os.path.dirname(path)
    if directory:
        os.makedirs(directory, exist_ok=True)
    with open(path, "wb") as f:
        f.write(data)
    return path


@dataclass
class StreamlinesResult:
    """ComputeStreamlines: one polyline per seed, in seed order.

    vtp holds VTK XML PolyData bytes with point arrays time (integration time, dataset time
    units), arc_length (world length units), seed_id, speed, velocity and the requested
    attributes; it is empty when the curves were only stored in a session (keep_geometry=False).
    """
    num_curves: int
    num_points: int
    terminations: Dict[str, int]  # reason -> curves, e.g. {"out_of_domain": 3}
    vtp: bytes
    object: str                   # "sessions/{id}/objects/{n}", or "" without a session
    compute_seconds: float        # wall time on the server

    def save(self, path: str) -> str:
        """Writes the .vtp to path (directories created); returns path."""
        return _write(path, self.vtp)


@dataclass
class StreamSurfaceResult:
    """ComputeStreamSurface: a triangle mesh with point arrays q (seed parameter in [0, 1])
    and time (integration time), plus mesh-quality figures."""
    num_vertices: int
    num_triangles: int
    min_angle_degrees: float      # smallest interior angle over all triangles
    max_edge_ratio: float         # longest edge / target edge length
    area: float                   # world length units squared
    vtp: bytes
    object: str
    compute_seconds: float
    angle_p01_degrees: float = 0.0     # 1st percentile of each triangle's smallest angle
    angle_median_degrees: float = 0.0  # median of each triangle's smallest angle
    seed_points_used: int = 0          # particles on the seeding line (given or fitted)

    def save(self, path: str) -> str:
        return _write(path, self.vtp)


@dataclass
class Pick:
    """One requested pixel turned into the 3D point under it (world coordinates)."""
    pixel: Tuple[int, int]        # (x from the left, y from the top)
    hit: bool                     # False over the background
    point: Optional[Tuple[float, float, float]]


@dataclass
class RenderResult:
    png: bytes
    width: int                    # pixels
    height: int
    gl_renderer: str              # e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
    render_seconds: float         # scene build + draw + read-back on the server
    encode_seconds: float         # PNG encoding on the server
    picks: List[Pick] = field(default_factory=list)

    def save(self, path: str) -> str:
        """Writes the PNG to path; returns path."""
        return _write(path, self.png)


@dataclass
class ObjectInfo:
    """An object held by a session."""
    name: str                     # sessions/{id}/objects/{n}
    kind: str                     # "streamlines" or "stream_surface"
    dataset: str
    points: int
    lines: int
    triangles: int
    point_arrays: List[str]
    bytes: int                    # server memory the object holds
    family: str = ""              # sessions/{id}/families/{n} for a member of a family


@dataclass
class SessionInfo:
    name: str
    ttl_seconds: int              # idle time before the server drops the session
    objects: int
    bytes: int


def write(path: str, data: bytes) -> str:
    return _write(path, data)
