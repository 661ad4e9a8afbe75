"""The API's enums as the lowercase strings this package has always returned.

ObjectInfo.kind ("stream_surface"), DatasetSummary.format ("vtk-legacy"), the keys of
StreamlinesResult.terminations ("out_of_domain") and Progress.stage ("trace") stay strings, as
the CLI prints them; the server sends enums (clearflow.v1). A value newer than this package
reads as "unknown".
"""
from clearflow.v1 import clearflow_service_pb2 as pb

_TERMINATIONS = {
    pb.TERMINATION_REASON_OUT_OF_DOMAIN: "out_of_domain",
    pb.TERMINATION_REASON_INVALID_REGION: "invalid_region",
    pb.TERMINATION_REASON_STAGNATION: "stagnation",
    pb.TERMINATION_REASON_MAX_TIME: "max_time",
    pb.TERMINATION_REASON_MAX_LENGTH: "max_length",
    pb.TERMINATION_REASON_MAX_STEPS: "max_steps",
    pb.TERMINATION_REASON_END_OF_DATA: "end_of_data",
}
_KINDS = {
    pb.OBJECT_KIND_STREAMLINES: "streamlines",
    pb.OBJECT_KIND_STREAM_SURFACE: "stream_surface",
    pb.OBJECT_KIND_PATHLINES: "pathlines",
    pb.OBJECT_KIND_PATH_SURFACE: "path_surface",
    pb.OBJECT_KIND_STREAKLINES: "streaklines",
    pb.OBJECT_KIND_TIMELINES: "timelines",
    pb.OBJECT_KIND_STREAK_SURFACE: "streak_surface",
    pb.OBJECT_KIND_TIME_SURFACE: "time_surface",
    pb.OBJECT_KIND_IMPORTED: "imported",
    pb.OBJECT_KIND_GLYPHS: "glyphs",
    pb.OBJECT_KIND_REFORMED_SURFACE: "reformed_surface",
    pb.OBJECT_KIND_TENSOR_LINES: "tensor_lines",
    pb.OBJECT_KIND_STACK: "stack",
    pb.OBJECT_KIND_STATISTICS: "statistics",
    pb.OBJECT_KIND_SPLIT_PIECE: "split_piece",
    pb.OBJECT_KIND_CUT_CURVE: "cut_curve",
    pb.OBJECT_KIND_SEED_CURVE: "seed_curve",
    pb.OBJECT_KIND_SEEDING_PLANE: "seeding_plane",
}
_FORMATS = {
    pb.DATASET_FORMAT_BUILTIN: "builtin",
    pb.DATASET_FORMAT_VTK_LEGACY: "vtk-legacy",
    pb.DATASET_FORMAT_VTI: "vti",
    pb.DATASET_FORMAT_PVD: "pvd",
    pb.DATASET_FORMAT_NRRD: "nrrd",
}
_STAGES = {
    pb.OPERATION_STAGE_QUEUED: "queued",
    pb.OPERATION_STAGE_LOAD: "load",
    pb.OPERATION_STAGE_DESCRIBE: "describe",
    pb.OPERATION_STAGE_DERIVE: "derive",
    pb.OPERATION_STAGE_STATS: "stats",
    pb.OPERATION_STAGE_TRACE: "trace",
    pb.OPERATION_STAGE_ADVANCE_FRONTS: "advance fronts",
    pb.OPERATION_STAGE_SCENE: "scene",
    pb.OPERATION_STAGE_RENDER: "render",
    pb.OPERATION_STAGE_ENCODE: "encode",
    pb.OPERATION_STAGE_STORE: "store",
    pb.OPERATION_STAGE_SEND: "send",
}
_ARRAY_KINDS = {pb.ARRAY_KIND_SCALAR: "scalar", pb.ARRAY_KIND_VECTOR: "vector",
                pb.ARRAY_KIND_TENSOR: "tensor"}


def _name(table: dict, value: int) -> str:
    return "" if value == 0 else table.get(value, "unknown")


def termination(value: int) -> str:
    return _name(_TERMINATIONS, value)


def object_kind(value: int) -> str:
    return _name(_KINDS, value)


def dataset_format(value: int) -> str:
    return _name(_FORMATS, value)


def stage(value: int) -> str:
    """The stage's name; the empty string before the request started one."""
    return _name(_STAGES, value)


def array_kind(value: int) -> str:
    return _name(_ARRAY_KINDS, value)
