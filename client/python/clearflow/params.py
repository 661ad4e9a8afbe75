"""Conversions from pythonic arguments (strings, tuples) to clearflow.v1 messages."""
import dataclasses
import math
from typing import Iterable, Optional, Sequence, Tuple

from clearflow.errors import invalid_argument
from clearflow.v1 import clearflow_service_pb2 as pb

_INTEGRATORS = {"rk4": pb.INTEGRATOR_RK4, "rk45": pb.INTEGRATOR_RK45}
_STEP_UNITS = {"time": pb.STEP_UNIT_TIME, "length": pb.STEP_UNIT_LENGTH}
_DIRECTIONS = {"forward": pb.DIRECTION_FORWARD, "backward": pb.DIRECTION_BACKWARD,
               "both": pb.DIRECTION_BOTH}
# front= of the surface calls -> the member of the request's front_extent oneof it sets.
_FRONTS = {"arc_length": "arc_length", "time": "integration_time"}
_LINE_STYLES = {"tube": pb.LINE_STYLE_TUBE, "line": pb.LINE_STYLE_LINE, "ribbon": pb.LINE_STYLE_RIBBON}

Point = Tuple[float, float, float]


def choice(table, value: str, field: str) -> int:
    """The enum value for `value` (case-insensitive) or a ClearFlowError naming `field`."""
    key = str(value).lower()
    if key not in table:
        raise invalid_argument(f"{field} must be one of {', '.join(sorted(table))}, got '{value}'",
                               field)
    return table[key]


def vec3(point, field: str) -> pb.Vec3:
    """(x, y, z) -> Vec3; any sequence of three numbers (tuple, list, numpy row) works."""
    try:
        x, y, z = (float(c) for c in point)
    except (TypeError, ValueError):
        raise invalid_argument(f"{field} must be three numbers (x, y, z), got {point!r}",
                               field) from None
    return pb.Vec3(x=x, y=y, z=z)


def seeds(points: Iterable, field: str = "seeds"):
    return [vec3(p, f"{field}[{i}]") for i, p in enumerate(points)]


def integration(step: float = 0.0, integrator: str = "rk4", max_steps: int = 0,
                direction: str = "forward", step_unit: str = "time", max_length: float = 0.0,
                max_time: float = 0.0, terminal_speed: float = 0.0, abs_tolerance: float = 0.0,
                rel_tolerance: float = 0.0, min_step: float = 0.0,
                max_step: float = 0.0) -> pb.IntegrationParams:
    """IntegrationParams; 0 keeps the server default. The server validates the numbers."""
    if max_steps < 0:
        raise invalid_argument(f"params.max_steps must be >= 0, got {max_steps}",
                               "params.max_steps")
    return pb.IntegrationParams(
        integrator=choice(_INTEGRATORS, integrator, "params.integrator"),
        step_unit=choice(_STEP_UNITS, step_unit, "params.step_unit"),
        step_size=step, max_steps=max_steps, max_length=max_length, max_time=max_time,
        terminal_speed=terminal_speed, abs_tolerance=abs_tolerance,
        rel_tolerance=rel_tolerance, min_step_size=min_step, max_step_size=max_step,
        direction=choice(_DIRECTIONS, direction, "params.direction"))


def front_extent(front: str, length: float) -> dict:
    """The front_extent oneof of a surface request as keyword arguments: front "arc_length"
    sets arc_length=length, "time" sets integration_time=length."""
    return {choice(_FRONTS, front, "front"): length}


def line_style(value: str) -> int:
    return choice(_LINE_STYLES, value, "line_style")


def session_name(session) -> str:
    """A Session object, a "sessions/{id}" string, or None -> the name ("" for none)."""
    if session is None:
        return ""
    return session if isinstance(session, str) else session.name


def floats(values: Optional[Sequence[float]], field: str, count: int):
    if values is None:
        return []
    out = [float(v) for v in values]
    if len(out) != count or not all(math.isfinite(v) for v in out):
        raise invalid_argument(f"{field} must be {count} finite numbers, got {values!r}", field)
    return out


def object_name(value) -> str:
    """An object name, or anything carrying one (StreamlinesResult.object, ObjectInfo.name)."""
    if isinstance(value, str):
        return value
    for attribute in ("object", "name"):
        name = getattr(value, attribute, None)
        if isinstance(name, str):
            return name
    raise invalid_argument(f"expected an object name, got {type(value).__name__}")


def from_dict(cls, values: dict, field: str):
    """cls(**values) with unknown or missing keys reported as INVALID_ARGUMENT naming field."""
    known = [f.name for f in dataclasses.fields(cls)]
    unknown = sorted(set(values) - set(known))
    if unknown:
        raise invalid_argument(f"{field} has unknown keys {unknown}; known: {known}")
    try:
        return cls(**values)
    except TypeError as error:
        raise invalid_argument(f"{field}: {error}") from None
