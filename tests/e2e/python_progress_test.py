#!/usr/bin/python3
"""End to end: progress callbacks, watch() and cancel() of the Python client.

Run by ctest as: /usr/bin/python3 python_progress_test.py BUILD_DIR
"""
import os
import sys
import threading
import time
import unittest

BUILD = sys.argv[1] if len(sys.argv) > 1 else "build"
sys.path.insert(0, os.path.join(BUILD, "python"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import grpc  # noqa: E402
import clearflow  # noqa: E402
from python_server import ServerProcess  # noqa: E402
from renderer_requirement import main  # noqa: E402

Code = grpc.StatusCode


def collector():
    """A progress callback that appends every update to a list, with the lock guarding it."""
    updates = []
    lock = threading.Lock()

    def on_progress(p):
        with lock:
            updates.append(p)

    return updates, lock, on_progress


def seeds(n):
    """n seeds spread over the ABC box (deterministic)."""
    return [(0.5 + 5.0 * ((i * 37) % 1000) / 1000.0, 0.5 + 5.0 * ((i * 91) % 997) / 997.0,
             0.5 + 5.0 * ((i * 53) % 991) / 991.0) for i in range(n)]


class ProgressTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = ServerProcess(BUILD)

    @classmethod
    def tearDownClass(cls):
        cls.server.stop()

    def test_progress_callback_sees_ordered_updates_and_a_final_done(self):
        updates, lock, on_progress = collector()
        with clearflow.Client(self.server.address, on_progress=on_progress) as cf:
            with cf.session() as s:
                lines = s.streamlines("builtin/abc", seeds(20000), step=0.01, max_steps=300,
                                      direction="forward", keep_geometry=False)
                self.assertEqual(lines.num_curves, 20000)
        with lock:
            mine = [u for u in updates if u.method == "ComputeStreamlines"]
        self.assertGreaterEqual(len(mine), 2, "updates while tracing, then the final one")
        fractions = [u.fraction for u in mine]
        self.assertEqual(fractions, sorted(fractions), "fraction never decreases")
        self.assertTrue(mine[-1].done)
        self.assertEqual(mine[-1].code, Code.OK)
        self.assertEqual(mine[-1].fraction, 1.0)
        self.assertTrue(all(not u.done for u in mine[:-1]))
        self.assertEqual(len({u.request_id for u in mine}), 1)

    def test_quick_requests_still_report_their_end(self):
        # Cached stats are over within milliseconds: the follower may be told NOT_FOUND before the
        # request is registered and must watch once more after it returned.
        updates, lock, on_progress = collector()
        with clearflow.Client(self.server.address, on_progress=on_progress) as cf:
            cf.stats("builtin/saddle", "q")
            for i in range(30):
                with lock:
                    updates.clear()
                cf.stats("builtin/saddle", "q")
                with lock:
                    self.assertTrue(updates, f"call {i}: no update at all")
                    self.assertTrue(updates[-1].done, f"call {i}")
                    self.assertEqual(updates[-1].code, Code.OK)

    def test_cancel_from_a_second_client_stops_the_request(self):
        with clearflow.Client(self.server.address) as cf, \
                clearflow.Client(self.server.address) as other, cf.session() as s:
            outcome = {}

            def run():
                try:
                    s.streamlines("builtin/abc", seeds(100000), step=0.01, max_steps=300,
                                  direction="forward", keep_geometry=False)
                    outcome["error"] = None
                except clearflow.ClearFlowError as error:
                    outcome["error"] = error

            worker = threading.Thread(target=run)
            worker.start()
            # Find the request: the latest id this client made, once the server has it.
            deadline = time.monotonic() + 30
            request_id, running = None, False
            while time.monotonic() < deadline and not running:
                request_id = cf.last_request_id
                try:
                    for p in other.watch(request_id):
                        if p.stage != "queued" and p.fraction > 0.1 and not p.done:
                            running = True
                            break
                except clearflow.ClearFlowError as error:
                    self.assertEqual(error.code, Code.NOT_FOUND)
                time.sleep(0.02)
            self.assertTrue(running, "the request did not start")
            answer = other.cancel(request_id)
            self.assertEqual(answer.method, "ComputeStreamlines")
            worker.join(30)
            self.assertFalse(worker.is_alive(), "the request did not stop")
            self.assertIsNotNone(outcome.get("error"))
            self.assertEqual(outcome["error"].code, Code.CANCELLED)
            final = list(other.watch(request_id))[-1]
            self.assertTrue(final.done)
            self.assertEqual(final.code, Code.CANCELLED)
            self.assertLess(final.fraction, 0.85)
            # The server goes on serving.
            self.assertGreater(cf.stats("builtin/saddle", "q").count, 0)

    def test_unknown_ids_are_not_found(self):
        with clearflow.Client(self.server.address) as cf:
            with self.assertRaises(clearflow.ClearFlowError) as raised:
                list(cf.watch("never-seen"))
            self.assertEqual(raised.exception.code, Code.NOT_FOUND)
            with self.assertRaises(clearflow.ClearFlowError) as raised:
                cf.cancel("never-seen")
            self.assertEqual(raised.exception.code, Code.NOT_FOUND)


if __name__ == "__main__":
    main()
