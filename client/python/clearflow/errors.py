"""One exception type for every error, carrying the gRPC code, message and field violations.

Server errors arrive with the server's code; arguments the client rejects before sending (an
unknown integrator name, a seed that is not three numbers) raise the same type with
grpc.StatusCode.INVALID_ARGUMENT, so callers handle a single exception. INVALID_ARGUMENT from
the server carries google.rpc.BadRequest field violations (the request field's path, e.g.
"seeds[3].x", and what is wrong with it), RESOURCE_EXHAUSTED a google.rpc.QuotaFailure naming
the limit; both come from the `grpc-status-details-bin` trailer.
"""
from dataclasses import dataclass
from typing import List, Sequence

import grpc

from google.rpc import error_details_pb2, status_pb2

_DETAILS_KEY = "grpc-status-details-bin"


@dataclass(frozen=True)
class FieldViolation:
    field: str        # a path in the request: "params.step_size", "items[0].opacity"
    description: str  # what is wrong with it, with the limit


@dataclass(frozen=True)
class QuotaViolation:
    subject: str      # the limit: a server flag ("--max-queued") or a request field ("seeds")
    description: str


class ClearFlowError(Exception):
    """Raised when the server answers with a non-OK status, or an argument is malformed.

    Attributes:
        code: the grpc.StatusCode (e.g. grpc.StatusCode.NOT_FOUND).
        message: the server's message, which names the offending field and the limit.
        field_violations: list of FieldViolation (field path, description); empty when the
            error names no field.
        quota_violations: list of QuotaViolation (the limit exceeded).
    """

    def __init__(self, code, message, field_violations: Sequence[FieldViolation] = (),
                 quota_violations: Sequence[QuotaViolation] = ()):
        super().__init__(f"{code.name}: {message}")
        self.code = code
        self.message = message
        self.field_violations: List[FieldViolation] = list(field_violations)
        self.quota_violations: List[QuotaViolation] = list(quota_violations)

    @property
    def fields(self) -> List[str]:
        """The field paths of the violations, e.g. ["seeds[3].x"]."""
        return [v.field for v in self.field_violations]


def _details(error: grpc.RpcError):
    """The google.rpc.Status of the error's trailer, or None."""
    trailer = getattr(error, "trailing_metadata", None)
    for key, value in (trailer() or ()) if callable(trailer) else ():
        if key == _DETAILS_KEY:
            status = status_pb2.Status()
            try:
                status.ParseFromString(value)
            except Exception:  # a malformed trailer: the code and message still stand
                return None
            return status
    return None


def from_rpc_error(error: grpc.RpcError) -> ClearFlowError:
    fields, quotas = [], []
    status = _details(error)
    for detail in status.details if status else ():
        bad_request = error_details_pb2.BadRequest()
        quota_failure = error_details_pb2.QuotaFailure()
        if detail.Unpack(bad_request):
            fields += [FieldViolation(v.field, v.description) for v in bad_request.field_violations]
        elif detail.Unpack(quota_failure):
            quotas += [QuotaViolation(v.subject, v.description) for v in quota_failure.violations]
    return ClearFlowError(error.code(), error.details(), fields, quotas)


def invalid_argument(message: str, field: str = "") -> ClearFlowError:
    """A client-side argument error, shaped like the server's (naming `field` when given)."""
    violations = [FieldViolation(field, message)] if field else []
    return ClearFlowError(grpc.StatusCode.INVALID_ARGUMENT, message, violations)
