"""Interactive rendering over the bidirectional Interact stream.

    views = (View(camera=Camera(azimuth=a)) for a in range(0, 360, 10))
    for frame in s.interact(views, items=[RenderItem(lines.object, color_by="speed")]):
        frame.save(f"frame{frame.request_id:03d}.png")

The server answers latest-wins: requests that arrive while a frame is being drawn are
coalesced, so a frame may answer several requests (Frame.dropped counts the skipped ones).

Parameter changes: a Live object is a computation the stream keeps up to date; items draw it
as "live/ID". Send it again with a changed recipe (moved seed, seed count, time step ...) and
only it is recomputed (Frame.recomputed names it, compute_seconds includes it):

    rake = Live("rake", "streamlines", "builtin/abc", rake=((1, 1, 1), (5, 5, 5), 20))
    views = [View(live=[rake], items=[RenderItem("live/rake", color_by="speed")])]
    views += [View(live=[rake.replace(rake=((1, 1, z), (5, 5, z), 20))]) for z in (2, 3)]
    views += [View(items=[RenderItem("live/rake", color_by="speed", color_map="RdBu")])]
"""
import dataclasses
from dataclasses import dataclass, field
from typing import List, Optional, Sequence

from clearflow import params
from clearflow import render as render_args
from clearflow.errors import invalid_argument
from clearflow.families import _optional
from clearflow.results import write
from clearflow.v1 import clearflow_service_pb2 as pb


_LIVE_KINDS = ("streamlines", "stream_surface", "pathlines", "path_surface")


@dataclass
class Live:
    """A live object of an interactive stream: a computation under a client-chosen id.

    kind: "streamlines", "stream_surface", "pathlines" or "path_surface".
    rake: (start, end, count): count seeds evenly spaced on a segment (curves); or seeds.
    seed_line: (start, end) of a surface's seeding line; seed_points its resolution.
    length: how far a surface's front advances (front "arc_length" or "time").
    time_step: the field's step index (streamlines, stream surfaces); seed_time: release
        time (path lines, path surfaces; None = the dataset's first time).
    step, max_steps, integrator: as for streamlines().
    """
    id: str
    kind: str
    dataset: str
    rake: Optional[Sequence] = None
    seeds: Optional[Sequence] = None
    seed_line: Optional[Sequence] = None
    seed_points: int = 0
    length: float = 0.0
    front: str = "arc_length"
    time_step: int = 0
    seed_time: Optional[float] = None
    step: float = 0.0
    max_steps: int = 0
    integrator: str = "rk4"

    def replace(self, **changes) -> "Live":
        """A copy with some fields changed (a parameter change to send)."""
        return dataclasses.replace(self, **changes)

    def proto(self) -> pb.LiveObject:
        where = f"live object {self.id!r}"
        if self.kind not in _LIVE_KINDS:
            raise invalid_argument(f"{where}: kind must be one of {', '.join(_LIVE_KINDS)}, "
                                   f"got {self.kind!r}")
        p = params.integration(step=self.step, integrator=self.integrator,
                               max_steps=self.max_steps)
        out = pb.LiveObject(id=self.id)
        if self.kind in ("streamlines", "pathlines"):
            seeds = params.seeds(self.seeds or [], f"{where}: seeds")
            if self.rake is not None:
                try:
                    start, end, count = self.rake
                except (TypeError, ValueError):
                    raise invalid_argument(f"{where}: rake must be (start, end, count), "
                                           f"got {self.rake!r}") from None
                out.rake.CopyFrom(pb.SeedRake(start=params.vec3(start, f"{where}: rake start"),
                                              end=params.vec3(end, f"{where}: rake end"),
                                              count=int(count)))
            if self.kind == "streamlines":
                out.streamlines.CopyFrom(pb.ComputeStreamlinesRequest(
                    dataset=self.dataset, time_step=self.time_step, seeds=seeds, params=p))
            else:
                out.pathlines.CopyFrom(pb.ComputePathlinesRequest(
                    dataset=self.dataset, seeds=seeds, params=p,
                    **_optional(seed_time=self.seed_time)))
            return out
        try:
            start, end = self.seed_line
        except (TypeError, ValueError):
            raise invalid_argument(f"{where}: seed_line must be (start, end), "
                                   f"got {self.seed_line!r}") from None
        common = dict(dataset=self.dataset, seed_start=params.vec3(start, f"{where}: seed_line"),
                      seed_end=params.vec3(end, f"{where}: seed_line"),
                      seed_points=self.seed_points, params=p,
                      **params.front_extent(self.front, self.length))
        if self.kind == "stream_surface":
            out.stream_surface.CopyFrom(pb.ComputeStreamSurfaceRequest(time_step=self.time_step,
                                                                        **common))
        else:
            out.path_surface.CopyFrom(pb.ComputePathSurfaceRequest(
                **common, **_optional(seed_time=self.seed_time)))
        return out


@dataclass
class View:
    """One step of an interactive stream.

    camera: Camera or dict (see Camera); None = the default view.
    items: the new scene (as Client.render's items); None = keep the current scene.
    width, height: pixels; 0 = unchanged (first request: 1024x768).
    request_id: echoed in Frame.request_id; None = numbered 1, 2, 3, ... by the client.
    live: Live objects (or dicts with Live's keys) to create or change; None = unchanged.
    """
    camera: object = None
    items: Optional[Sequence] = None
    width: int = 0
    height: int = 0
    silhouettes: bool = False
    png_level: int = 0
    request_id: Optional[int] = None
    live: Optional[Sequence] = None


@dataclass
class Frame:
    request_id: int               # the newest request this frame answers
    dropped: int                  # requests coalesced away since the previous frame
    png: bytes
    width: int                    # pixels
    height: int
    compute_seconds: float        # scene build + upload (0 when the scene was unchanged)
    render_seconds: float         # draw + read-back on the server
    encode_seconds: float         # PNG encoding
    recomputed: List[str] = field(default_factory=list)  # live objects recomputed for it

    def save(self, path: str) -> str:
        return write(path, self.png)


def _items(items):
    if isinstance(items, (str, dict, render_args.RenderItem)) or hasattr(items, "object"):
        items = [items]
    return [render_args.item_proto(item, i, False) for i, item in enumerate(items)]


def _live(objects, number):
    out = []
    for i, o in enumerate(objects or []):
        if isinstance(o, dict):
            o = params.from_dict(Live, o, f"interact request {number}: live[{i}]")
        if not isinstance(o, Live):
            raise invalid_argument(f"interact request {number}: live[{i}] must be a Live or "
                                   f"dict, got {type(o).__name__}")
        out.append(o.proto())
    return out


def requests(session: str, views, items=None):
    """Turns Views (or dicts with View's keys, or bare Cameras) into InteractRequests.

    items, when given, becomes the scene of the first request that names none.
    """
    first_items = items
    for number, view in enumerate(views, start=1):
        if isinstance(view, dict):
            view = params.from_dict(View, view, f"interact request {number}")
        elif isinstance(view, render_args.Camera):
            view = View(camera=view)
        elif not isinstance(view, View):
            raise invalid_argument(f"interact request {number} must be a View, dict or Camera, "
                                   f"got {type(view).__name__}")
        scene = view.items if view.items is not None else first_items
        first_items = None
        yield pb.InteractRequest(
            request_id=view.request_id if view.request_id is not None else number,
            session=session, items=_items(scene) if scene is not None else [],
            camera=render_args.camera_proto(view.camera), width=view.width,
            height=view.height, silhouettes=view.silhouettes, png_level=view.png_level,
            live=_live(view.live, number))


def frame(f: pb.Frame) -> Frame:
    return Frame(f.request_id, f.dropped, f.png, f.width, f.height, f.compute_seconds,
                 f.render_seconds, f.encode_seconds, list(f.recomputed))


class RequestStream:
    """Wraps the request generator so an argument error raised while gRPC consumes it (on
    its own thread, where it would only cancel the call) reaches the caller instead."""

    def __init__(self, generator):
        self._generator = generator
        self.error = None

    def __iter__(self):
        try:
            yield from self._generator
        except Exception as error:  # re-raised on the caller's thread by Client._interact
            self.error = error
