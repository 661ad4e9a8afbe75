"""A server-side session: computed objects kept for fetching and rendering.

    with cf.session() as s:                      # CreateSession ... DeleteSession
        lines = s.streamlines("builtin/abc", seeds, step=0.05)
        s.render([RenderItem(lines.object, color_by="speed")]).save("abc.png")
"""
from typing import List, Optional

from clearflow import names, params, reform, results, seeding, split, visibility
from clearflow.results import ObjectInfo, SessionInfo
from clearflow.v1 import clearflow_service_pb2 as pb


def _object_info(o: pb.ObjectInfo) -> ObjectInfo:
    return ObjectInfo(o.name, names.object_kind(o.kind), o.dataset, o.points, o.lines,
                      o.triangles, list(o.point_arrays), o.bytes, o.family)


class Session:
    """One session on the server, named "sessions/{id}".

    Created by Client.session(); as a context manager it deletes itself on exit (its objects
    go with it). Other sessions never see its objects. The server drops it after ttl_seconds
    without use; calls then raise ClearFlowError with NOT_FOUND.
    """

    def __init__(self, client, name: str, ttl_seconds: int):
        self._client = client
        self.name = name
        self.ttl_seconds = ttl_seconds
        self._deleted = False

    def __repr__(self):
        return f"Session({self.name!r})"

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, traceback):
        try:
            self.close()
        except Exception:
            if exc_type is None:  # never hide the error that ended the block
                raise

    def close(self):
        """Deletes the session (DeleteSession) unless already gone; safe to call twice."""
        if not self._deleted:
            self._deleted = True
            self._client._delete_session(self.name)

    def info(self) -> SessionInfo:
        """GetSession: object count and held bytes; refreshes the idle timer."""
        s = self._client._call("GetSession", pb.GetSessionRequest(name=self.name))
        return SessionInfo(s.name, s.ttl_seconds, s.objects, s.bytes)

    def objects(self) -> List[ObjectInfo]:
        """ListObjects: this session's objects, oldest first (every page)."""
        objects = self._client._pages("ListObjects", pb.ListObjectsRequest(session=self.name),
                                      "objects")
        return [_object_info(o) for o in objects]

    def fetch(self, name: str, path: Optional[str] = None) -> bytes:
        """GetObjectGeometry: the object's .vtp bytes (also written to path when given)."""
        data = self._client._download("GetObjectGeometry",
                                      pb.GetObjectGeometryRequest(name=self._object(name)))
        if path:
            results.write(path, data)
        return data

    def delete(self, name: str) -> None:
        """DeleteObject: removes one object of this session."""
        self._client._call("DeleteObject", pb.DeleteObjectRequest(name=self._object(name)))

    def streamlines(self, dataset: str, seeds, **kwargs):
        """Client.streamlines with session=self; the result's .object names the stored curves."""
        return self._client.streamlines(dataset, seeds, session=self, **kwargs)

    def stream_surface(self, dataset: str, seed_start=None, seed_end=None, length: float = 0.0, **kwargs):
        """Client.stream_surface with session=self."""
        return self._client.stream_surface(dataset, seed_start, seed_end, length, session=self,
                                           **kwargs)

    def render(self, items, **kwargs):
        """Client.render with this session (same keyword arguments)."""
        return self._client.render(self, items, **kwargs)

    def visibility(self, items, views: Optional[int] = None, camera=None, width: int = 1024,
                   height: int = 768, curves: str = "tubes", line_width: float = 0.0,
                   depth_complexity_image: bool = False) -> "visibility.VisibilityResult":
        """ComputeVisibility: occlusion figures of objects of this session.

        items: object names, results of streamlines()/stream_surface(), ObjectInfos or
            RenderItems (only the object counts).
        views: N cameras spread evenly over the sphere around the scene (1..1024); None = the
            one camera.
        camera: Camera or dict as for render (azimuth 30, elevation 25 when None); with views,
            its zoom, projection and pivot still apply.
        curves: "tubes" (as render draws them) or "skip".
        depth_complexity_image: also return the first view's per-pixel layer count as a PNG
            (result.depth_complexity_png).

        Returns a VisibilityResult (views, mean, seconds; to_dict() has the keys of
        `clearflow --json visibility`). INVALID_ARGUMENT names the field: items that are
        points only, non-finite vertices, views outside [1, 1024], the image size.
        """
        r = self._client._call("ComputeVisibility", visibility.request(
            self, items, views=views, camera=camera, width=width, height=height, curves=curves,
            line_width=line_width, depth_complexity_image=depth_complexity_image))
        return visibility.result(r)

    def glyphs(self, dataset: str, **kwargs):
        """ComputeGlyphs into this session (object kind "glyphs", drawn by render()); the
        arguments of Client.glyphs. The geometry stays on the server unless
        omit_geometry=False is passed."""
        kwargs.setdefault("omit_geometry", True)
        return self._client.glyphs(dataset, session=self, **kwargs)

    def reform(self, obj, iterations: int = 0, tolerance: float = 0.0, tensor_lines: int = 0,
               keep_geometry: bool = False) -> "reform.ReformResult":
        """ReformSurface: lays a surface of this session flat (ARAP from a conformal start,
        at most `iterations` (0 = 50) local/global steps, stopping below the relative energy
        change `tolerance` (0 = 1e-6)); stored as "{object}/reformed" with the metric tensor
        (metric_area, metric_eigenvalues, metric_e0, metric_e1), <vector>_reformed and
        tangential_ratio; tensor_lines > 0 also traces that many tensor lines of the metric.
        Returns a ReformResult (the keys of `clearflow --json reform`). INVALID_ARGUMENT
        names the field for a disconnected, closed or non-manifold surface."""
        return reform.reform_result(self._client._call("ReformSurface", reform.reform_request(
            obj, iterations, tolerance, tensor_lines, keep_geometry)))

    def split(self, obj, levels: Optional[int] = None, cuts: str = "both", pivot=None,
              min_complexity: Optional[float] = None, explode: Optional[float] = None,
              candidates: int = 0, views: int = 0, visibility: bool = True,
              keep_geometry: bool = False) -> "split.SplitTree":
        """SplitSurface: cuts a surface of this session (with q and time arrays: a stream or
        path surface, or a piece of an earlier split) along the streamline (cuts="streamlines")
        or time line ("timelines", "both") of highest mean occlusion complexity times area
        ratio, recursively to `levels` (None = 3, 0 = the root alone). The complexity of a point
        is the crossings of the surface between it and `pivot` (None = the box centre), each
        weighted by |cos|. A piece stops below `min_complexity` (None = 0) or when no cut
        scores above 0. The exploded view moves the leaves apart (`explode` None = 1: the
        two sides of each cut just clear of each other). Every node's piece, cut curve and
        exploded copy become session objects ("{object}/split/node_{id}", ...). Returns a
        SplitTree (the keys of `clearflow --json split`; walk(), children(), parent())."""
        return split.split_result(self._client._call("SplitSurface", split.split_request(
            obj, levels, cuts, pivot, min_complexity, explode, candidates, views, visibility,
            keep_geometry)), visibility)

    def seed_surfaces(self, dataset: str, point, count: int = 3, width: float = 0.1,
                      length: float = 1.0, method: str = "similarity", grid: int = 0,
                      time_step: int = 0, dimensions: int = 0, matrix_points: int = 0,
                      plane_scale: float = 0.0, streamline_step: float = 0.0,
                      tensor_step: float = 0.0, surface_step: float = 0.0, views: int = 0,
                      figures: bool = True, keep_geometry: bool = False) -> "seeding.SeedingResult":
        """SeedSurfaces: `count` stream surfaces of `width` and `length` around `point`
        (thesis Paper E). method "similarity": a seeding plane at the point (normal along the
        velocity), K x K dense streamlines (grid K, 0 = automatic), their exact Hausdorff
        matrix, MDS into `dimensions` (0 = 5), the similarity tensor J^T J on the plane and
        tensor lines as seeding curves; "edmunds2011" / "edmunds2012": the baselines (iso-lines
        of u.n on the plane / curves of the curvature vector field). The surfaces (one
        family), their seeding curves ("{surface}/seed_curve") and the plane become objects
        of this session. Returns a SeedingResult (the keys of `clearflow --json
        seed-surfaces`: surfaces, plane, streamlines, stages, figures, seconds)."""
        return seeding.seeding_result(self._client._call("SeedSurfaces", seeding.seeding_request(
            self, dataset, point, count, width, length, method, grid, time_step, dimensions,
            matrix_points, plane_scale, streamline_step, tensor_step, surface_step, views,
            figures, keep_geometry)))

    def reform_family(self, objects, iterations: int = 0, tolerance: float = 0.0,
                      spacing: Optional[float] = None, spacing_per_time: Optional[float] = None,
                      statistic: str = "", reference: int = 0, glyph_stride: int = 0,
                      keep_geometry: bool = False) -> "reform.ReformFamilyResult":
        """ReformFamily: reforms every member (a list of objects of one family, or the family
        name of a time_surfaces() result), stacks them along +z (spacing apart, or
        spacing_per_time per unit of time; neither: 0.25 of the largest flat extent), each
        rigidly aligned to the previous one (alignment_rms), and with `statistic` (a point
        array, "<vector>_magnitude" for a length) the per-point mean, median, variance and
        quartiles over the members as box plots over member `reference`."""
        return reform.family_result(self._client._call("ReformFamily", reform.family_request(
            objects, iterations, tolerance, spacing, spacing_per_time, statistic, reference,
            glyph_stride, keep_geometry)))

    def import_object(self, vtp, dataset: str = "") -> ObjectInfo:
        """ImportObject: uploads a .vtp (bytes, or a path to read) as an object of kind
        "imported"; dataset is free text recorded with it (e.g. the source file).

        INVALID_ARGUMENT or DATA_LOSS for unreadable bytes, RESOURCE_EXHAUSTED past the
        upload limit (60 MiB) or the session's budget.
        """
        if not isinstance(vtp, (bytes, bytearray)):
            with open(vtp, "rb") as f:
                vtp = f.read()
        o = self._client._call("ImportObject", pb.ImportObjectRequest(
            session=self.name, vtp=bytes(vtp), dataset=dataset))
        return _object_info(o)

    def interact(self, views, items=None):
        """Interact: a generator of Frames answering an iterable of Views.

        views: View objects, dicts with View's keys, or Cameras (camera moves only); the
            iterable may be lazy (a generator fed by a UI), it is consumed as frames arrive.
        items: the scene for the first request, unless that View names its own.
        Stopping the loop early cancels the stream. Errors end it with ClearFlowError
        (the status Render would return for the bad request).
        """
        return self._client._interact(self, views, items)

    # Time-dependent structures (clearflow.families): Client's methods with session=self;
    # every family member is kept as an object (FamilyMember.object).
    def pathlines(self, dataset: str, seeds, **kwargs):
        return self._client.pathlines(dataset, seeds, session=self, **kwargs)

    def path_surface(self, dataset: str, seed_start, seed_end, length: float, **kwargs):
        return self._client.path_surface(dataset, seed_start, seed_end, length, session=self,
                                         **kwargs)

    def streaklines(self, dataset: str, seeds, release_times, output_times, **kwargs):
        return self._client.streaklines(dataset, seeds, release_times, output_times,
                                        session=self, **kwargs)

    def timelines(self, dataset: str, seed_start, seed_end, output_times, **kwargs):
        return self._client.timelines(dataset, seed_start, seed_end, output_times, session=self,
                                      **kwargs)

    def streak_surface(self, dataset: str, seed_start, seed_end, release_times, output_times,
                       **kwargs):
        return self._client.streak_surface(dataset, seed_start, seed_end, release_times,
                                           output_times, session=self, **kwargs)

    def time_surfaces(self, dataset: str, origin, edge_p, edge_q, output_times, **kwargs):
        return self._client.time_surfaces(dataset, origin, edge_p, edge_q, output_times,
                                          session=self, **kwargs)

    @staticmethod
    def _object(name) -> str:
        return params.object_name(name)
