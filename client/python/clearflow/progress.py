"""Progress and cancellation of long requests (WatchOperation / CancelOperation).

Every request carries an x-request-id. With Client(on_progress=callback), each call gets a
fresh id and a background thread follows it, calling callback(Progress) with every update
(the last one has done=True). Client.watch(request_id) iterates over the updates of any
request; Client.cancel(request_id) asks it to stop (it then fails with CANCELLED).
"""
import secrets
import threading
from dataclasses import dataclass
from typing import Callable, Optional

import grpc

from clearflow import names
from clearflow.v1 import clearflow_service_pb2 as pb

REQUEST_ID_KEY = "x-request-id"

_CODES = {code.value[0]: code for code in grpc.StatusCode}


@dataclass
class Progress:
    request_id: str
    method: str           # the RPC, e.g. "ComputeStreamSurface"
    fraction: float       # of the whole request, 0..1, never decreasing
    stage: str            # "queued", "load", "trace", "encode", ...
    done: bool
    code: Optional[grpc.StatusCode] = None  # once done: grpc.StatusCode.OK, CANCELLED, ...
    message: str = ""


def new_request_id() -> str:
    return "py-" + secrets.token_hex(8)


def from_proto(p: pb.OperationProgress) -> Progress:
    return Progress(p.request_id, p.method, p.fraction, names.stage(p.stage), p.done,
                    _CODES.get(p.code) if p.done else None, p.message)


class Follower:
    """Follows one request from a second stream while it runs. The watch may reach the server
    before the request itself (NOT_FOUND): it retries until the request is over, and once more
    after that."""

    def __init__(self, stub, request_id: str, callback: Callable[[Progress], None]):
        self._stub = stub
        self._request_id = request_id
        self._callback = callback
        self._request_done = threading.Event()
        self._call = None
        self._lock = threading.Lock()
        self._thread = threading.Thread(target=self._follow, daemon=True)
        self._thread.start()

    def _follow(self):
        request = pb.WatchOperationRequest(request_id=self._request_id)
        last_try = False
        while True:
            with self._lock:
                self._call = self._stub.WatchOperation(request)
            try:
                for update in self._call:
                    self._callback(from_proto(update))
                    if update.done:
                        return
                return
            except grpc.RpcError as error:
                if error.code() != grpc.StatusCode.NOT_FOUND or last_try:
                    return
            # Not registered yet. Once the request has returned, one more watch: a quick request
            # may have started and finished between two tries, and the server keeps it findable
            # for a while after it finished, so that watch still delivers its final update.
            last_try = self._request_done.wait(0.02)

    def finish(self, grace: float = 2.0):
        """The request returned: give its final update a moment, then stop watching."""
        self._request_done.set()
        self._thread.join(grace)
        if self._thread.is_alive():
            with self._lock:
                if self._call:
                    self._call.cancel()
            self._thread.join()
