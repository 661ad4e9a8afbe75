"""A small pythonic wrapper over the generated clearflow.v1 stubs: one method per RPC.

Units: positions, lengths and steps are in the dataset's world units (the grid's origin and
spacing); "time" is the dataset's integration time; angles are degrees; images are pixels.
"""
from dataclasses import dataclass, field
from typing import Iterable, List, Optional, Sequence

import grpc

from clearflow import glyphs as glyph_args
from clearflow import interact, names, params, progress
from clearflow import render as render_args
from clearflow.errors import ClearFlowError, from_rpc_error, invalid_argument
from clearflow.families import FamilyCalls
from clearflow.results import (Pick, RenderResult, StreamlinesResult, StreamSurfaceResult,
                               write)
from clearflow.session import Session
from clearflow.v1 import clearflow_service_pb2 as pb
from clearflow.v1 import clearflow_service_pb2_grpc as pb_grpc

_MAX_MESSAGE = 256 << 20
_LARGEST_PAGE = 1000  # the most ListDatasets / ListObjects return per call


@dataclass
class DatasetSummary:
    name: str
    format: str
    description: str
    file_bytes: int


@dataclass
class ArrayInfo:
    name: str
    kind: str        # "scalar", "vector" or "tensor"
    components: int
    min: float       # value, magnitude or Frobenius norm range over valid points
    max: float


@dataclass
class Dataset:
    name: str
    format: str
    dims: List[int]
    origin: List[float]
    spacing: List[float]
    times: List[float]
    num_points: int
    valid_points: int
    fields: List[ArrayInfo] = field(default_factory=list)
    attributes: List[str] = field(default_factory=list)  # names stats() accepts
    bounds_min: List[float] = field(default_factory=list)  # world units
    bounds_max: List[float] = field(default_factory=list)
    nonfinite_points: int = 0  # points with NaN/Inf values: invalid, not among valid_points


@dataclass
class Stats:
    dataset: str
    attribute: str
    step: int
    time: float
    count: int
    min: float
    max: float
    mean: float
    stddev: float


class Client(FamilyCalls):
    """Connection to one clearflow-server.

    Every method raises clearflow.ClearFlowError on a server error (and on an argument the
    client can reject before sending); use it as a context manager (or call close()) to
    release the channel. timeout is the per-call deadline in seconds.

    on_progress, when given, is called (from a background thread) with a clearflow.Progress
    for every progress update of every call; the last update of a call has done=True. The
    x-request-id of the latest call is in .last_request_id, for watch() / cancel() elsewhere.
    """

    def __init__(self, address: str = "127.0.0.1:50071", timeout: float = 600.0,
                 on_progress=None):
        self._channel = grpc.insecure_channel(
            address, options=[("grpc.max_receive_message_length", _MAX_MESSAGE),
                              ("grpc.max_send_message_length", _MAX_MESSAGE)])
        self._stub = pb_grpc.ClearFlowServiceStub(self._channel)
        self._timeout = timeout
        self._on_progress = on_progress
        self.address = address
        self.last_request_id = None

    def close(self):
        self._channel.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _start(self):
        """A fresh x-request-id for the next call (and its progress follower, if wanted)."""
        request_id = progress.new_request_id()
        self.last_request_id = request_id
        follower = (progress.Follower(self._stub, request_id, self._on_progress)
                    if self._on_progress else None)
        return ((progress.REQUEST_ID_KEY, request_id),), follower

    def _call(self, method: str, request):
        metadata, follower = self._start()
        try:
            return getattr(self._stub, method)(request, timeout=self._timeout,
                                               metadata=metadata)
        except grpc.RpcError as error:
            raise from_rpc_error(error) from None
        finally:
            if follower:
                follower.finish()

    def _download(self, method: str, request) -> bytes:
        """Joins a stream of FileChunk messages into the whole file, checking its length
        against the total every chunk announces (a cut stream must not pass for a file)."""
        parts, total = [], None
        metadata, follower = self._start()
        try:
            for chunk in getattr(self._stub, method)(request, timeout=self._timeout,
                                                     metadata=metadata):
                parts.append(chunk.data)
                total = chunk.total_bytes
        except grpc.RpcError as error:
            raise from_rpc_error(error) from None
        finally:
            if follower:
                follower.finish()
        data = b"".join(parts)
        if total is not None and total != len(data):
            raise ClearFlowError(grpc.StatusCode.DATA_LOSS,
                                 f"{method}: received {len(data)} bytes, the server announced "
                                 f"{total}")
        return data

    # --- operations -----------------------------------------------------------------------

    def watch(self, request_id: str):
        """WatchOperation: yields clearflow.Progress updates of the request with that
        x-request-id until it is done (the last one has done=True and its final code)."""
        try:
            for update in self._stub.WatchOperation(
                    pb.WatchOperationRequest(request_id=request_id)):
                yield progress.from_proto(update)
        except grpc.RpcError as error:
            raise from_rpc_error(error) from None

    def cancel(self, request_id: str) -> "progress.Progress":
        """CancelOperation: asks the request with that x-request-id to stop; it then fails
        with CANCELLED. Returns its progress when asked."""
        try:
            return progress.from_proto(self._stub.CancelOperation(
                pb.CancelOperationRequest(request_id=request_id), timeout=self._timeout))
        except grpc.RpcError as error:
            raise from_rpc_error(error) from None

    # --- datasets -------------------------------------------------------------------------

    def datasets(self) -> List[DatasetSummary]:
        """ListDatasets: the embedded datasets and the files under the server's data root,
        every page (the server sends at most 1000 a call)."""
        return [DatasetSummary(d.name, names.dataset_format(d.format), d.description,
                               d.file_bytes)
                for d in self._pages("ListDatasets", pb.ListDatasetsRequest(), "datasets")]

    def _pages(self, method: str, request, field: str) -> list:
        """Every entry of a paged List call: asks for the largest pages and follows
        next_page_token until it is empty."""
        request.page_size = _LARGEST_PAGE
        out = []
        while True:
            response = self._call(method, request)
            out.extend(getattr(response, field))
            if not response.next_page_token:
                return out
            request.page_token = response.next_page_token

    def describe(self, name: str) -> Dataset:
        """GetDataset: grid, fields (with value ranges) and time steps of one dataset.

        NOT_FOUND for an unknown name, INVALID_ARGUMENT for one escaping the data root.
        """
        d = self._call("GetDataset", pb.GetDatasetRequest(name=name))
        return Dataset(
            name=d.name, format=names.dataset_format(d.format), dims=list(d.dims),
            origin=list(d.origin),
            spacing=list(d.spacing), times=list(d.times), num_points=d.num_points,
            valid_points=d.valid_points,
            fields=[ArrayInfo(a.name, names.array_kind(a.kind), a.components, a.min, a.max)
                    for a in d.arrays],
            attributes=list(d.attributes),
            bounds_min=list(d.bounds_min), bounds_max=list(d.bounds_max),
            nonfinite_points=d.nonfinite_points)

    def stats(self, dataset: str, attribute: str, step: int = 0) -> Stats:
        """ComputeAttributeStats: statistics over valid points of a derived attribute
        (e.g. "q", "lambda2"; Dataset.attributes lists them) at time-step index `step`.

        NOT_FOUND for an unknown dataset or attribute, OUT_OF_RANGE for a step past the series.
        """
        s = self._call("ComputeAttributeStats",
                       pb.ComputeAttributeStatsRequest(dataset=dataset, attribute=attribute,
                                                       time_step=step))
        return Stats(s.dataset, s.attribute, s.time_step, s.time, s.count, s.min, s.max, s.mean,
                     s.stddev)

    def export_field(self, dataset: str, step: int = 0, attributes: Sequence[str] = (),
                     omit_source_arrays: bool = False, path: Optional[str] = None) -> bytes:
        """ExportField: time-step index `step` as VTK XML ImageData (.vti) bytes, with the
        derived `attributes` added (any of Dataset.attributes, plus vorticity, gradient,
        strain_rate, rotation). omit_source_arrays keeps only those (and the mask). With
        path, the file is also written there.
        """
        data = self._download("ExportField", pb.ExportFieldRequest(
            dataset=dataset, time_step=step, attributes=list(attributes),
            omit_source_arrays=omit_source_arrays))
        if path:
            write(path, data)
        return data

    # --- integral curves and surfaces ---------------------------------------------------

    def streamlines(self, dataset: str, seeds: Iterable, step: float = 0.0,
                    integrator: str = "rk4", max_steps: int = 0, direction: str = "forward",
                    attributes: Sequence[str] = (), session=None, *, time_step: int = 0,
                    step_unit: str = "time", max_length: float = 0.0, max_time: float = 0.0,
                    terminal_speed: float = 0.0, abs_tolerance: float = 0.0,
                    rel_tolerance: float = 0.0, min_step: float = 0.0, max_step: float = 0.0,
                    keep_geometry: bool = True) -> StreamlinesResult:
        """ComputeStreamlines: one streamline per seed, in seed order.

        seeds: iterable of (x, y, z) world positions (tuples, lists, numpy rows).
        step: integration step, in time units (step_unit="time") or world length
            ("length"); for "rk45" the initial step. 0 = server default (0.01).
        integrator: "rk4" or "rk45" (Dormand-Prince with error control; abs_tolerance,
            rel_tolerance, min_step, max_step apply).
        max_steps: at most this many steps per direction (0 = 2000; limit 1,000,000).
        direction: "forward", "backward" or "both".
        attributes: derived attributes sampled at every vertex, e.g. ["q", "lambda2"].
        session: a Session (or its name) to keep the curves in; result.object names them.
        time_step: index of the dataset time step whose field is integrated.
        max_length / max_time: arc length / integration time limits (0 = none).
        terminal_speed: stagnation threshold in length/time units (0 = 1e-12).
        keep_geometry: with a session, False leaves result.vtp empty (fetch or render later).

        INVALID_ARGUMENT for bad parameters (the message names the field, e.g.
        "params.step_size"), RESOURCE_EXHAUSTED past the server's seed or vertex budget.
        """
        request = pb.ComputeStreamlinesRequest(
            dataset=dataset, time_step=time_step, seeds=params.seeds(seeds),
            params=params.integration(step, integrator, max_steps, direction, step_unit,
                                      max_length, max_time, terminal_speed, abs_tolerance,
                                      rel_tolerance, min_step, max_step),
            attributes=list(attributes), session=params.session_name(session),
            omit_geometry=not keep_geometry)
        r = self._call("ComputeStreamlines", request)
        return StreamlinesResult(
            num_curves=r.num_curves, num_points=r.num_points,
            terminations={names.termination(t.reason): t.count for t in r.terminations},
            vtp=r.vtp,
            object=r.object, compute_seconds=r.compute_seconds)

    def stream_surface(self, dataset: str, seed_start, seed_end, length: float,
                       seed_points: int = 0, step: float = 0.0, integrator: str = "rk4",
                       direction: str = "forward", front: str = "arc_length",
                       attributes: Sequence[str] = (), session=None, *, time_step: int = 0,
                       keep_geometry: bool = True, seed_curve=None) -> StreamSurfaceResult:
        """ComputeStreamSurface: the surface swept by a seeding line or curve.

        seed_start, seed_end: (x, y, z) ends of the seeding line (world units); None with
            seed_curve.
        seed_curve: a curved seeding curve instead: its (x, y, z) vertices in order (2 to
            100,000), particles spread over it by arc length.
        length: how far the front advances: arc length (front="arc_length", equal arc
            length fronts after Garth et al. 2004) or integration time (front="time",
            every front a time line). Required, > 0.
        seed_points: particles on the seeding line (the initial front); 0 = as many as
            make their spacing the fronts' spacing (step along arc-length fronts, step x the
            median speed along the line for time fronts), at most 1000; the result's
            seed_points_used says how many.
        step: spacing between fronts, in the front's unit (0 = 0.05).
        direction: "forward" or "backward".
        Other arguments as streamlines().
        """
        if seed_curve is not None:
            if seed_start is not None or seed_end is not None:
                raise invalid_argument("give seed_curve or seed_start / seed_end, not both")
            line = dict(seed_curve=[params.vec3(p, f"seed_curve[{i}]") for i, p in enumerate(seed_curve)])
        else:
            line = dict(seed_start=params.vec3(seed_start, "seed_start"),
                        seed_end=params.vec3(seed_end, "seed_end"))
        request = pb.ComputeStreamSurfaceRequest(
            dataset=dataset, time_step=time_step, **line, seed_points=seed_points,
            **params.front_extent(front, length),
            params=params.integration(step=step, integrator=integrator, direction=direction),
            attributes=list(attributes), session=params.session_name(session),
            omit_geometry=not keep_geometry)
        r = self._call("ComputeStreamSurface", request)
        return StreamSurfaceResult(
            num_vertices=r.num_vertices, num_triangles=r.num_triangles,
            min_angle_degrees=r.min_angle_degrees, max_edge_ratio=r.max_edge_ratio,
            area=r.area, vtp=r.vtp, object=r.object, compute_seconds=r.compute_seconds,
            angle_p01_degrees=r.angle_p01_degrees, angle_median_degrees=r.angle_median_degrees,
            seed_points_used=r.seed_points_used)

    def glyphs(self, dataset: str, preset: Optional[str] = None, threshold: Optional[float] = None,
               attributes: Sequence[str] = (), relevance=None, coherency: str = "both",
               main_flow=None, stride: int = 0, max_radius: int = 0, time_step: int = 0,
               clutter: bool = False, session=None, omit_geometry: bool = False):
        """ComputeGlyphs: multi-aspect glyphs (velocity arrows, vorticity glyphs, strain
        ellipsoids) where a relevance transfer function says, pruned into coherent regions.

        preset: "box" or "manifold" (main_flow: its direction, default +x); attributes: the ones
            shown (default: the preset's three); relevance: {attribute: (detector,
            TransferFunction)} over a detector (q, lambda2, shear, velocity_magnitude, ...,
            a dataset scalar, velocity_along); threshold: tau in [0, 1] (None = 0.9, 1 = the
            regular grid); stride: every N-th grid point (0 = longest axis / 32); clutter: also
            the ray-query clutter figures of the grid, relevance and pruned stages.

        Returns a GlyphsResult (to_dict() has the keys of `clearflow --json glyphs`).
        INVALID_ARGUMENT names the field (threshold, attributes[i].relevance.points[k], ...).
        """
        r = self._call("ComputeGlyphs", glyph_args.request(
            dataset, session=session, preset=preset, main_flow=main_flow, attributes=attributes,
            relevance=relevance, coherency=coherency, threshold=threshold, stride=stride,
            max_radius=max_radius, time_step=time_step, clutter=clutter,
            omit_geometry=omit_geometry))
        return glyph_args.result(r)

    # --- sessions and rendering ---------------------------------------------------------

    def session(self, ttl_seconds: int = 0) -> Session:
        """CreateSession: a new session; `with cf.session() as s:` deletes it on exit.

        ttl_seconds: idle time before the server drops it (0 = server default, 30 min).
        RESOURCE_EXHAUSTED when the server holds too many sessions.
        """
        s = self._call("CreateSession", pb.CreateSessionRequest(ttl_seconds=ttl_seconds))
        return Session(self, s.name, s.ttl_seconds)

    def _delete_session(self, name: str) -> None:
        try:
            self._call("DeleteSession", pb.DeleteSessionRequest(name=name))
        except ClearFlowError as error:
            # Already expired or deleted: the goal (no session) holds.
            if error.code != grpc.StatusCode.NOT_FOUND:
                raise

    def _interact(self, session, views, items):
        stream = interact.RequestStream(
            interact.requests(params.session_name(session), views, items))
        calls = self._stub.Interact(iter(stream), timeout=self._timeout)
        try:
            for f in calls:
                if stream.error:
                    raise stream.error
                yield interact.frame(f)
        except grpc.RpcError as error:
            raise (stream.error or from_rpc_error(error)) from None
        finally:
            calls.cancel()
        if stream.error:
            raise stream.error

    def render(self, session, items: Sequence, camera=None, width: int = 1024,
               height: int = 768, silhouettes: bool = False, legend: bool = False,
               pick: Sequence = (), png_level: int = 0) -> RenderResult:
        """Render: draws objects of a session offscreen and returns a PNG.

        items: RenderItem, dicts with RenderItem's keys, object names, or results of
            streamlines()/stream_surface() (drawn flat).
        camera: Camera or dict (azimuth, elevation in degrees, zoom, orthographic, pivot);
            None = azimuth 30, elevation 25, fitted to the scene.
        width, height: image size in pixels (server limit 8192).
        silhouettes: illustrative contour edges.
        legend: a colour legend for every item coloured by an array.
        pick: (x, y) pixels (from the top left) to turn into 3D points: result.picks.
        png_level: zlib level 1..9 (0 = 1, fast).

        INVALID_ARGUMENT for a bad size, colour map or array (the message names the field,
        e.g. "items[0].color_by"); NOT_FOUND for unknown objects; UNAVAILABLE when the
        server has no working EGL renderer.
        """
        if isinstance(items, (str, dict, render_args.RenderItem)) or hasattr(items, "object"):
            items = [items]
        request = pb.RenderRequest(
            session=params.session_name(session),
            items=[render_args.item_proto(item, i, legend) for i, item in enumerate(items)],
            camera=render_args.camera_proto(camera), width=width, height=height,
            silhouettes=silhouettes, pick=render_args.pixels(pick), png_level=png_level)
        r = self._call("Render", request)
        picks = [Pick((p.pixel.x, p.pixel.y), p.hit,
                      (p.point.x, p.point.y, p.point.z) if p.hit else None) for p in r.picks]
        return RenderResult(png=r.png, width=r.width, height=r.height,
                            gl_renderer=r.gl_renderer, render_seconds=r.render_seconds,
                            encode_seconds=r.encode_seconds, picks=picks)
