"""Multi-aspect glyphs (ComputeGlyphs, thesis Paper B): velocity arrows, vorticity glyphs and
strain ellipsoids, each shown where its relevance transfer function over a feature detector is
> 0, thinned by coherency-based pruning into spherical regions, one glyph each.

    from clearflow import TransferFunction
    with cf.session() as s:
        g = s.glyphs("builtin/abc", preset="box", threshold=0.9)
        print(g.glyphs, [a.glyphs for a in g.attributes], g.clutter["pruned"])
        s.render([g.object], legend=True).save("glyphs.png")
        own = s.glyphs("builtin/abc", relevance={"vorticity": ("q", TransferFunction([(1, 0), (2, 1)]))})

The result mirrors `clearflow --json glyphs` (GlyphsResult.to_dict() gives its keys).
"""
from dataclasses import asdict, dataclass, field
from typing import Dict, Iterable, List, Optional, Sequence, Tuple

from clearflow import params
from clearflow.errors import invalid_argument
from clearflow.v1 import glyphs_pb2 as gpb

ATTRIBUTES = {"velocity": gpb.GLYPH_ATTRIBUTE_VELOCITY, "vorticity": gpb.GLYPH_ATTRIBUTE_VORTICITY,
              "strain": gpb.GLYPH_ATTRIBUTE_STRAIN}
_ATTRIBUTE_NAMES = {v: k for k, v in ATTRIBUTES.items()}
COHERENCY = {"both": gpb.COHERENCY_MEASURE_BOTH, "magnitude": gpb.COHERENCY_MEASURE_MAGNITUDE,
             "orientation": gpb.COHERENCY_MEASURE_ORIENTATION}
_COHERENCY_NAMES = {v: k for k, v in COHERENCY.items()}
PRESETS = {"box": gpb.GLYPH_PRESET_BOX, "manifold": gpb.GLYPH_PRESET_MANIFOLD}


class TransferFunction:
    """Piecewise-linear opacity over a detector value: control points (value, opacity) with
    strictly increasing values and opacities in [0, 1]; the end opacities hold beyond them.
    The server checks the points and names the bad one (attributes[i].relevance.points[k])."""

    def __init__(self, points: Iterable[Tuple[float, float]]):
        self.points = [(float(v), float(a)) for v, a in points]

    def __call__(self, x: float) -> float:
        """The opacity at x, as the server evaluates it (for plots and checks)."""
        p = self.points
        if x != x:  # NaN: an invalid point is irrelevant
            return 0.0
        if x <= p[0][0]:
            return p[0][1]
        if x >= p[-1][0]:
            return p[-1][1]
        for (v0, a0), (v1, a1) in zip(p, p[1:]):
            if x <= v1:
                return a0 + (x - v0) / (v1 - v0) * (a1 - a0)
        return p[-1][1]

    def _proto(self, message) -> None:
        for v, a in self.points:
            message.points.add(value=v, opacity=a)

    def __repr__(self) -> str:
        return f"TransferFunction({self.points!r})"


@dataclass
class AttributeGlyphs:
    attribute: str          # velocity, vorticity or strain
    samples: int            # sampled valid grid points
    relevant: int           # with relevance > 0
    glyphs: int
    covered_samples: int    # relevant samples some glyph stands for (= relevant)
    detector: str = ""
    relevance: List[Tuple[float, float]] = field(default_factory=list)  # as applied
    coherency: str = "both"
    seconds: float = 0.0


@dataclass
class GlyphsResult:
    glyphs: int
    attributes: List[AttributeGlyphs]
    threshold: float
    stride: int
    seconds: float
    object: Optional[str] = None  # the stored object, when computed in a session
    # {"grid": {...}, "relevance": {...}, "pruned": {...}}: glyphs, coverage,
    # depth_complexity_mean, occluded_fraction of each stage (None unless clutter=True).
    clutter: Optional[Dict[str, Dict[str, float]]] = None
    vtp: bytes = b""

    def to_dict(self) -> dict:
        """The keys of `clearflow --json glyphs` (without `out`)."""
        out = asdict(self)
        out.pop("vtp")
        return out

    def save(self, path: str) -> None:
        """Writes the glyph set as .vtp (empty when computed in a session with omit_geometry)."""
        with open(path, "wb") as f:
            f.write(self.vtp)


def request(dataset: str, session=None, preset: Optional[str] = None, main_flow=None,
            attributes: Sequence[str] = (), relevance: Optional[Dict] = None,
            coherency: str = "both", threshold: Optional[float] = None, stride: int = 0,
            max_radius: int = 0, time_step: int = 0, clutter: bool = False,
            omit_geometry: bool = False) -> gpb.ComputeGlyphsRequest:
    """relevance: {attribute: (detector, TransferFunction or [(value, opacity), ...])}."""
    message = gpb.ComputeGlyphsRequest(
        dataset=dataset, time_step=time_step, session=params.session_name(session) if session else "",
        stride=stride, max_radius=max_radius, clutter=clutter, omit_geometry=omit_geometry,
        coherency=params.choice(COHERENCY, coherency, "coherency"))
    if preset is not None:
        message.preset = params.choice(PRESETS, preset, "preset")
    if main_flow is not None:
        message.main_flow.extend([float(x) for x in main_flow])
    if threshold is not None:
        message.threshold = float(threshold)
    layouts = {}
    if preset is not None and not attributes and relevance:
        attributes = list(ATTRIBUTES)  # all three of the preset; relevance replaces one's function
    for name in attributes:
        layouts.setdefault(name, message.attributes.add(
            attribute=params.choice(ATTRIBUTES, name, "attributes")))
    for name, spec in (relevance or {}).items():
        try:
            detector, tf = spec
        except (TypeError, ValueError):
            raise invalid_argument(
                f"relevance[{name!r}] must be (detector, TransferFunction), got {spec!r}") from None
        if not isinstance(tf, TransferFunction):
            tf = TransferFunction(tf)
        layout = layouts.get(name) or message.attributes.add(
            attribute=params.choice(ATTRIBUTES, name, "relevance"))
        layouts[name] = layout
        layout.detector = detector
        tf._proto(layout.relevance)
    return message


def result(r) -> GlyphsResult:
    clutter = None
    if r.HasField("clutter"):
        clutter = {stage: {"glyphs": getattr(r.clutter, stage).glyphs,
                           "coverage": getattr(r.clutter, stage).coverage,
                           "depth_complexity_mean": getattr(r.clutter, stage).depth_complexity_mean,
                           "occluded_fraction": getattr(r.clutter, stage).occluded_fraction}
                   for stage in ("grid", "relevance", "pruned")}
    return GlyphsResult(
        glyphs=r.glyphs,
        attributes=[AttributeGlyphs(
            attribute=_ATTRIBUTE_NAMES.get(a.attribute, "unspecified"), samples=a.samples,
            relevant=a.relevant, glyphs=a.glyphs, covered_samples=a.covered_samples,
            detector=a.detector, relevance=[(p.value, p.opacity) for p in a.relevance.points],
            coherency=_COHERENCY_NAMES.get(a.coherency, "both"), seconds=a.seconds)
            for a in r.attributes],
        threshold=r.threshold, stride=r.stride, seconds=r.seconds,
        object=r.object or None, clutter=clutter, vtp=r.vtp)
