#!/usr/bin/python3
"""End to end: client/python/examples/batch.py run as a user would, against a real server.

Run by ctest as: /usr/bin/python3 python_batch_test.py BUILD_DIR SOURCE_DIR
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

BUILD = sys.argv[1] if len(sys.argv) > 1 else "build"
SOURCE = sys.argv[2] if len(sys.argv) > 2 else "."
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from python_server import ServerProcess  # noqa: E402
from renderer_requirement import main, skip_without_renderer  # noqa: E402

EXAMPLE = os.path.join(SOURCE, "client", "python", "examples", "batch.py")


class BatchExampleTest(unittest.TestCase):
    def test_batch_writes_every_output(self):
        server = ServerProcess(BUILD)
        try:
            with tempfile.TemporaryDirectory(prefix="clearflow-batch-") as out:
                env = dict(os.environ, PYTHONPATH=os.path.join(BUILD, "python"))
                run = subprocess.run(
                    ["/usr/bin/python3", EXAMPLE, "--server", server.address, "--dataset",
                     "builtin/abc", "--out", out, "--seeds", "4", "--size", "160x120"],
                    env=env, capture_output=True, text=True, timeout=240)
                self.assertEqual(run.returncode, 0, run.stdout + run.stderr)
                with open(os.path.join(out, "summary.json")) as f:
                    summary = json.load(f)
                self.assertIn("builtin/abc", summary["datasets"])
                self.assertIn("q", summary["stats"])
                self.assertEqual(summary["streamlines"]["curves"], 16)  # --seeds 4: 4x4
                # direction "both": each curve ends twice, once per direction.
                self.assertEqual(sum(summary["streamlines"]["terminations"].values()), 2 * 16)
                self.assertGreater(summary["surface"]["triangles"], 0)
                self.assertEqual(sorted(summary["objects"]),
                                 sorted([summary["streamlines"]["object"],
                                         summary["surface"]["object"]]))
                for name in ("streamlines.vtp", "surface.vtp"):
                    with open(os.path.join(out, name), "rb") as f:
                        self.assertIn(b'<VTKFile type="PolyData"', f.read(200))
                with open(os.path.join(out, "field.vti"), "rb") as f:
                    vti = f.read()
                self.assertEqual(len(vti), summary["field_vti_bytes"])
                self.assertIn(b'Name="lambda2"', vti)
                if "render_skipped" in summary:
                    if not skip_without_renderer(self, summary["render_skipped"]):
                        self.fail(f"render failed: {summary['render_skipped']}")
                views = [os.path.join(out, f"view_{a:03d}.png") for a in (0, 120, 240)]
                self.assertEqual([os.path.basename(p) for p in summary["views"]],
                                 [os.path.basename(p) for p in views])
                images = []
                for path in views:
                    with open(path, "rb") as f:
                        images.append(f.read())
                    self.assertEqual(images[-1][:8], b"\x89PNG\r\n\x1a\n")
                self.assertEqual(len(set(images)), 3, "three azimuths give three images")
        finally:
            server.stop()


if __name__ == "__main__":
    main()
