"""Occlusion figures of session objects (ComputeVisibility): coverage, depth complexity, visible
area and who hides whom, measured with one ray per pixel on the server.

    with cf.session() as s:
        surface = s.stream_surface("builtin/abc", (1, 2, 3.14), (5, 2, 3.14), 6)
        figures = s.visibility([surface], views=26)
        print(figures.mean.items[0].visible_area_fraction, figures.mean.depth_complexity_mean)

The result mirrors `clearflow --json visibility` (VisibilityResult.to_dict() gives its keys).
"""
from dataclasses import asdict, dataclass, field
from typing import Dict, List, Optional

from clearflow import params
from clearflow import render as render_args
from clearflow.errors import invalid_argument
from clearflow.v1 import visibility_pb2 as vis_pb

_CURVES = {"tubes": vis_pb.VISIBILITY_CURVES_TUBES, "skip": vis_pb.VISIBILITY_CURVES_SKIP}
MAX_VIEWS = 1024


@dataclass
class ItemVisibility:
    """One item's figures in a view.

    visible_area_fraction: its surface area seen first by some camera ray over its whole area
        (an estimate, ~0.5% low on curved surfaces; common/visibility/view_figures.h).
    occluded_fraction: of the pixels whose ray crosses it, those where another item is in front.
    occluded_by: the same per other item, by object name.
    """
    object: str
    visible_area_fraction: float
    occluded_fraction: float
    occluded_by: Dict[str, float] = field(default_factory=dict)
    area: float = 0.0             # world units^2 (tubes' sides included)
    covered_pixels: float = 0.0   # pixels whose ray crosses the item


@dataclass
class ViewVisibility:
    """The figures of one view (or their mean: azimuth and elevation are then None)."""
    azimuth: Optional[float]
    elevation: Optional[float]
    coverage: float                 # fraction of pixels whose ray crosses any surface
    depth_complexity_mean: float    # surface crossings per covered pixel
    depth_complexity_max: float
    depth_complexity_histogram: List[float] = field(default_factory=list)  # [k]: pixel fraction
    items: List[ItemVisibility] = field(default_factory=list)


@dataclass
class VisibilityResult:
    views: List[ViewVisibility]
    mean: ViewVisibility
    seconds: float                  # on the server: scene build + rays
    build_seconds: float = 0.0
    trace_seconds: float = 0.0
    rays: int = 0
    triangles: int = 0
    tube_width: float = 0.0         # the curves' tube diameter (0 when skipped)
    width: int = 0
    height: int = 0
    depth_complexity_png: bytes = b""

    @property
    def rays_per_second(self) -> float:
        return self.rays / self.trace_seconds if self.trace_seconds > 0 else 0.0

    def to_dict(self) -> dict:
        """The keys of `clearflow --json visibility`: views, mean, seconds (and the rest)."""
        out = asdict(self)
        out.pop("depth_complexity_png")
        out["rays_per_second"] = self.rays_per_second
        return out


def request(session, items, views=None, camera=None, width: int = 1024, height: int = 768,
            curves: str = "tubes", line_width: float = 0.0,
            depth_complexity_image: bool = False) -> vis_pb.ComputeVisibilityRequest:
    if isinstance(items, (str, dict)) or not hasattr(items, "__iter__"):
        items = [items]  # one item: a name, a result, an ObjectInfo, a RenderItem
    names = [item["object"] if isinstance(item, dict) else params.object_name(item)
             for item in items]
    if not names:
        raise invalid_argument("items must name at least one object")
    message = vis_pb.ComputeVisibilityRequest(
        session=params.session_name(session), items=names, width=width, height=height,
        curves=params.choice(_CURVES, curves, "curves"), line_width=line_width,
        depth_complexity_image=depth_complexity_image)
    c = render_args.camera_proto(camera)
    message.camera.azimuth_deg = c.azimuth_deg
    message.camera.elevation_deg = c.elevation_deg
    message.camera.zoom = c.zoom
    message.camera.orthographic = c.orthographic
    if c.HasField("pivot"):
        message.camera.pivot.extend([c.pivot.x, c.pivot.y, c.pivot.z])
    if views is not None:
        if isinstance(views, bool) or not isinstance(views, int):
            raise invalid_argument(f"views must be an integer in [1, {MAX_VIEWS}], got {views!r}")
        message.views = views  # the server checks the range and names the field
    return message


def _figures(f, is_mean: bool) -> ViewVisibility:
    names = [i.object for i in f.items]
    items = [ItemVisibility(
        object=i.object, visible_area_fraction=i.visible_area_fraction,
        occluded_fraction=i.occluded_fraction,
        occluded_by={names[j]: v for j, v in enumerate(i.occluded_by) if j != k},
        area=i.area, covered_pixels=i.covered_pixels) for k, i in enumerate(f.items)]
    return ViewVisibility(
        azimuth=None if is_mean else f.azimuth_deg, elevation=None if is_mean else f.elevation_deg,
        coverage=f.coverage, depth_complexity_mean=f.depth_complexity_mean,
        depth_complexity_max=f.depth_complexity_max,
        depth_complexity_histogram=list(f.depth_complexity_histogram), items=items)


def result(r) -> VisibilityResult:
    return VisibilityResult(
        views=[_figures(v, False) for v in r.views], mean=_figures(r.mean, True),
        seconds=r.seconds, build_seconds=r.build_seconds, trace_seconds=r.trace_seconds,
        rays=r.rays, triangles=r.triangles, tube_width=r.tube_width, width=r.width,
        height=r.height,
        depth_complexity_png=r.depth_complexity_png)
