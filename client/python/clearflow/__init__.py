"""ClearFlow Python client: query, compute and render on a clearflow-server from scripts.

Example::

    import clearflow
    from clearflow import RenderItem, Camera

    with clearflow.Client("127.0.0.1:50071") as cf:
        print([d.name for d in cf.datasets()])
        print(cf.stats("builtin/abc", "q").mean)
        cf.export_field("builtin/abc", attributes=["q"], path="abc.vti")
        with cf.session() as s:
            lines = s.streamlines("builtin/abc", [(1, 1, 1), (2, 2, 2)], step=0.05,
                                  attributes=["q"])
            print(lines.num_curves, lines.terminations)
            image = s.render([RenderItem(lines.object, color_by="q", color_map="RdBu")],
                             camera=Camera(azimuth=120), width=640, height=480, legend=True)
            image.save("abc.png")

Every error is a clearflow.ClearFlowError with .code (grpc.StatusCode) and .message.
"""
from clearflow.errors import ClearFlowError, FieldViolation, QuotaViolation
from clearflow.client import (ArrayInfo, Client, Dataset, DatasetSummary, Stats)
from clearflow.families import FamilyMember, FamilyResult, TimeRange
from clearflow.glyphs import AttributeGlyphs, GlyphsResult, TransferFunction
from clearflow.interact import Frame, Live, View
from clearflow.render import COLOR_MAPS, Camera, RenderItem
from clearflow.results import (ObjectInfo, Pick, RenderResult, SessionInfo, StreamlinesResult,
                               StreamSurfaceResult)
from clearflow.session import Session
from clearflow.progress import Progress
from clearflow.visibility import ItemVisibility, ViewVisibility, VisibilityResult

__all__ = ["ArrayInfo", "COLOR_MAPS", "Camera", "ClearFlowError", "Client", "Dataset",
           "FieldViolation", "QuotaViolation",
           "DatasetSummary", "Frame", "ObjectInfo", "Pick", "RenderItem", "RenderResult", "Session",
           "SessionInfo", "Stats", "StreamSurfaceResult", "StreamlinesResult", "View",
           "FamilyMember", "FamilyResult", "Live", "TimeRange", "Progress", "ItemVisibility",
           "ViewVisibility", "VisibilityResult", "AttributeGlyphs", "GlyphsResult",
           "TransferFunction"]
