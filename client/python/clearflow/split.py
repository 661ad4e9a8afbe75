"""Hierarchical splitting (SplitSurface; thesis Paper C): a self-occluded surface cut along its
own streamlines (iso-q) and time lines (iso-time) where it is most occluded, recursively, and
its pieces shown apart.

    with cf.session() as s:
        surface = s.stream_surface("builtin/tornado", (0.35, 0.5, 0.1), (0.65, 0.5, 0.1), length=3)
        tree = s.split(surface.object, levels=3)
        for node in tree.walk():                       # depth first from the root
            print("  " * node.depth, node.id, node.area, node.mean_complexity,
                  node.cut.kind if node.cut else node.stop)
        print(tree.visibility["before"]["visible_area_fraction"],
              tree.visibility["after"]["visible_area_fraction"])
        s.render([RenderItem(o) for o in tree.exploded]).save("exploded.png")

Results mirror `clearflow --json split` (to_dict() gives its keys).
"""
import math
from dataclasses import dataclass, field
from typing import Dict, Iterator, List, Optional, Sequence

from clearflow import params
from clearflow.errors import invalid_argument
from clearflow.v1 import clearflow_service_pb2 as pb

_CUTS = {"both": pb.SPLIT_CUTS_BOTH, "streamlines": pb.SPLIT_CUTS_STREAMLINES,
         "timelines": pb.SPLIT_CUTS_TIMELINES}


@dataclass
class SplitCut:
    kind: str                 # "streamline" or "timeline"
    value: float              # the q or time value cut along
    score: float              # mean complexity along the cut x area ratio (smaller / larger)
    mean_complexity: float
    area_ratio: float
    length: float
    object: str               # "{object}/split/cut_{id}": the curve as polylines
    vtp: bytes = b""

    def to_dict(self):
        return {"kind": self.kind, "value": self.value, "score": self.score, "object": self.object,
                "mean_complexity": self.mean_complexity, "area_ratio": self.area_ratio,
                "length": self.length}


@dataclass
class SplitNode:
    id: int
    parent: Optional[int]     # None for the root
    depth: int
    area: float
    mean_complexity: float    # in the surface it was cut from (the root: its own)
    own_complexity: float     # of the piece alone
    object: str               # "{object}/split/node_{id}"
    cut: Optional[SplitCut]
    children: List[int]
    stop: str                 # "split", "levels", "min_complexity", "no_positive_score"
    triangles: int
    exploded: Optional[str]   # leaves: the piece moved apart
    vtp: bytes = b""

    def to_dict(self):
        return {"id": self.id, "parent": self.parent, "depth": self.depth, "area": self.area,
                "mean_complexity": self.mean_complexity, "own_complexity": self.own_complexity,
                "object": self.object, "cut": self.cut.to_dict() if self.cut else None,
                "children": self.children, "stop": self.stop, "triangles": self.triangles,
                "exploded": self.exploded}


def _visibility(v) -> Dict[str, float]:
    return {"visible_area_fraction": v.visible_area_fraction,
            "depth_complexity_mean": v.depth_complexity_mean,
            "depth_complexity_max": v.depth_complexity_max, "coverage": v.coverage,
            "views": v.views, "width": v.width, "height": v.height}


@dataclass
class SplitTree:
    nodes: List[SplitNode] = field(default_factory=list)
    leaves: List[int] = field(default_factory=list)
    exploded: List[str] = field(default_factory=list)   # moved leaves, then the cuts drawn on both sides
    pivot: Sequence[float] = (0.0, 0.0, 0.0)
    seconds: float = 0.0
    stage_seconds: Dict[str, float] = field(default_factory=dict)
    visibility: Optional[Dict[str, Dict[str, float]]] = None   # {"before": ..., "after": ...}
    array_ranges: Dict[str, Sequence[float]] = field(default_factory=dict)
    exploded_all: str = ""    # the exploded leaves in one surface (point array "node")

    @property
    def root(self) -> SplitNode:
        return self.nodes[0]

    def children(self, node) -> List[SplitNode]:
        """The two pieces a node was cut into ([] for a leaf)."""
        node = self.nodes[node] if isinstance(node, int) else node
        return [self.nodes[c] for c in node.children]

    def parent(self, node) -> Optional[SplitNode]:
        node = self.nodes[node] if isinstance(node, int) else node
        return None if node.parent is None else self.nodes[node.parent]

    def walk(self, start=0) -> Iterator[SplitNode]:
        """The subtree of `start` (a node or its id), depth first, below-side child first."""
        stack = [self.nodes[start] if isinstance(start, int) else start]
        while stack:
            node = stack.pop()
            yield node
            stack.extend(reversed(self.children(node)))

    def to_dict(self):
        return {"nodes": [n.to_dict() for n in self.nodes], "leaves": self.leaves,
                "exploded": self.exploded, "exploded_all": self.exploded_all, "pivot": list(self.pivot), "seconds": self.seconds,
                "stage_seconds": self.stage_seconds, "visibility": self.visibility}


def split_request(obj, levels=None, cuts="both", pivot=None, min_complexity=None, explode=None,
                  candidates=0, views=0, visibility=True, keep_geometry=False):
    if cuts not in _CUTS:
        raise invalid_argument(f"cuts must be one of {sorted(_CUTS)}, got {cuts!r}")
    request = pb.SplitSurfaceRequest(object=params.object_name(obj), cuts=_CUTS[cuts],
                                     candidates=int(candidates), visibility_views=int(views),
                                     skip_visibility=not visibility,
                                     omit_geometry=not keep_geometry)
    if levels is not None:
        if levels < 0:
            raise invalid_argument(f"levels must be in [0, 16], got {levels}")
        request.levels = int(levels)
    if pivot is not None:
        x, y, z = (float(v) for v in pivot)
        if not all(math.isfinite(v) for v in (x, y, z)):
            raise invalid_argument(f"pivot must be finite, got {tuple(pivot)}")
        request.pivot.CopyFrom(pb.Vec3(x=x, y=y, z=z))
    if min_complexity is not None:
        request.min_complexity = float(min_complexity)
    if explode is not None:
        request.explode = float(explode)
    return request


def split_result(r, with_visibility: bool) -> SplitTree:
    nodes = []
    for n in r.nodes:
        cut = None
        if n.HasField("cut"):
            c = n.cut
            cut = SplitCut(c.kind, c.value, c.score, c.mean_complexity, c.area_ratio, c.length,
                           c.object, c.vtp)
        nodes.append(SplitNode(n.id, None if n.parent < 0 else n.parent, n.depth, n.area,
                               n.mean_complexity, n.own_complexity, n.object, cut,
                               list(n.children), n.stop, n.triangles, n.exploded or None, n.vtp))
    return SplitTree(nodes, list(r.leaves), list(r.exploded), (r.pivot.x, r.pivot.y, r.pivot.z),
                     r.compute_seconds,
                     {"complexity": r.complexity_seconds, "search": r.search_seconds,
                      "cut": r.cut_seconds, "explode": r.explode_seconds,
                      "visibility": r.visibility_seconds},
                     {"before": _visibility(r.before), "after": _visibility(r.after)}
                     if with_visibility else None,
                     {a.name: (a.min, a.max) for a in r.array_ranges}, r.exploded_all)
