"""How objects are drawn: RenderItem and Camera, and their conversion to clearflow.v1."""
from dataclasses import dataclass
from typing import Optional, Sequence, Tuple

from clearflow import params
from clearflow.errors import invalid_argument
from clearflow.v1 import clearflow_service_pb2 as pb

# ColorBrewer maps the server knows (RenderItem.color_map).
COLOR_MAPS = ("Blues", "Greens", "Oranges", "Purples", "Reds", "Greys", "YlGnBu", "YlOrRd",
              "RdBu", "PuOr", "BrBG", "PiYG", "RdYlBu")


@dataclass
class RenderItem:
    """One object in a render.

    object: the object's name (sessions/{id}/objects/{n}).
    color_by: point array to colour by (first component, or magnitude for vectors); "" = flat.
    color_map: a ColorBrewer name (COLOR_MAPS); "" = the server default.
    opacity: in (0, 1]; 1 = opaque.
    line_style: "tube" (shaded tubes, line_width = diameter in world units), "line"
        (illuminated lines, line_width in pixels) or "ribbon" (stream ribbons, line_width =
        band width in world units; twisted by the flow's rotation when the curves were computed
        with attributes=["vorticity"]).
    line_width: 0 = automatic (tubes 1/300 of the scene size, ribbons 1/60, lines 2 px).
    range: (min, max) of the colour map in the array's units; None = the data range.
    legend: draw a colour legend for this item.
    color: flat RGB in [0, 1] when color_by is empty.
    opacity_by / opacity_points: per-vertex opacity of a surface, the piecewise-linear transfer
        function [(value, opacity), ...] (values increasing) of that point array, multiplying
        `opacity` (focus+context over a stack of reformed surfaces, thesis Fig. 4.10).
    """
    object: str
    color_by: str = ""
    color_map: str = ""
    opacity: float = 1.0
    line_style: str = "tube"
    line_width: float = 0.0
    range: Optional[Tuple[float, float]] = None
    legend: bool = False
    color: Optional[Tuple[float, float, float]] = None
    opacity_by: str = ""
    opacity_points: Sequence[Tuple[float, float]] = ()


@dataclass
class Camera:
    """Orbit camera around the scene centre (or pivot); angles in degrees."""
    azimuth: float = 30.0         # about +z, from +x
    elevation: float = 25.0       # above the xy plane
    zoom: float = 1.0             # 1 = fit the scene, 2 = twice as close
    orthographic: bool = False
    pivot: Optional[Tuple[float, float, float]] = None  # world point; None = scene centre


def item_proto(item, index: int, legend: bool) -> pb.RenderItem:
    """RenderItem, dict with RenderItem's keys, an object name or a result -> RenderItem."""
    if not isinstance(item, (RenderItem, dict)):
        item = RenderItem(object=params.object_name(item))
    elif isinstance(item, dict):
        item = params.from_dict(RenderItem, item, f"items[{index}]")
    opacity = float(item.opacity)
    if not 0.0 < opacity <= 1.0:
        raise invalid_argument(f"items[{index}].opacity must be in (0, 1], got {opacity}",
                               f"items[{index}].opacity")
    return pb.RenderItem(
        object=item.object, color_by=item.color_by, color_map=item.color_map,
        # The wire format uses 0 for opaque; the server rejects values outside (0, 1].
        opacity=0.0 if opacity == 1.0 else opacity,
        line_style=params.line_style(item.line_style), line_width=item.line_width,
        range=params.floats(item.range, f"items[{index}].range", 2),
        legend=bool(item.legend or (legend and item.color_by)),
        color=params.floats(item.color, f"items[{index}].color", 3),
        opacity_by=item.opacity_by,
        opacity_points=[float(x) for point in item.opacity_points for x in point])


def camera_proto(camera) -> pb.Camera:
    """Camera, dict with Camera's keys, or None (the default view) -> Camera message."""
    if camera is None:
        camera = Camera()
    elif isinstance(camera, dict):
        camera = params.from_dict(Camera, camera, "camera")
    message = pb.Camera(azimuth_deg=camera.azimuth, elevation_deg=camera.elevation,
                        zoom=camera.zoom, orthographic=camera.orthographic)
    if camera.pivot is not None:
        message.pivot.CopyFrom(params.vec3(camera.pivot, "camera.pivot"))
    return message


def pixels(pick: Sequence) -> list:
    out = []
    for i, p in enumerate(pick or ()):
        try:
            x, y = (int(c) for c in p)
        except (TypeError, ValueError):
            raise invalid_argument(f"pick[{i}] must be an (x, y) pixel, got {p!r}") from None
        if x < 0 or y < 0:
            raise invalid_argument(f"pick[{i}] must be >= 0, got ({x}, {y})")
        out.append(pb.Pixel(x=x, y=y))
    return out
