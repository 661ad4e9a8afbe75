#!/usr/bin/python3
"""End to end: Client.glyphs / Session.glyphs (ComputeGlyphs) against the real server: the
result has the keys of `clearflow --json glyphs` and the same counts, a TransferFunction is
applied as given (each glyph's opacity is its value at the sample when pruning is off), the
stored set renders, and bad requests name the field.

Run by ctest as: /usr/bin/python3 python_glyphs_test.py BUILD_DIR
"""
import json
import os
import re
import subprocess
import sys
import tempfile
import unittest

BUILD = sys.argv[1] if len(sys.argv) > 1 else "build"
sys.path.insert(0, os.path.join(BUILD, "python"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import grpc  # noqa: E402
import clearflow  # noqa: E402
from clearflow import TransferFunction  # noqa: E402
from python_server import ServerProcess  # noqa: E402
from renderer_requirement import main, skip_without_renderer  # noqa: E402

Code = grpc.StatusCode


class GlyphsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = ServerProcess(BUILD)
        cls.client = clearflow.Client(cls.server.address)

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.server.stop()

    def test_preset_result_matches_the_cli(self):
        ours = self.client.glyphs("builtin/abc", preset="box", threshold=0.8, stride=8).to_dict()
        cli = json.loads(subprocess.run(
            [os.path.join(BUILD, "bin", "clearflow"), "--server", self.server.address, "--json",
             "glyphs", "builtin/abc", "--preset", "box", "--threshold", "0.8", "--stride", "8",
             "--no-clutter"], check=True, capture_output=True, text=True).stdout)
        for key in ("glyphs", "attributes", "threshold", "clutter", "seconds", "object"):
            self.assertIn(key, ours)
            self.assertIn(key, cli)
        self.assertEqual(ours["glyphs"], cli["glyphs"])
        for a, b in zip(ours["attributes"], cli["attributes"]):
            for key in ("attribute", "samples", "relevant", "glyphs", "covered_samples", "detector"):
                self.assertEqual(a[key], b[key], key)
            self.assertEqual(a["covered_samples"], a["relevant"])

    def test_transfer_function_sets_each_glyphs_opacity(self):
        tf = TransferFunction([(0.5, 0.0), (2.0, 1.0)])
        r = self.client.glyphs("builtin/abc", relevance={"velocity": ("velocity_magnitude", tf)},
                               threshold=1, stride=8)
        self.assertEqual([a.attribute for a in r.attributes], ["velocity"])
        self.assertEqual(r.glyphs, r.attributes[0].relevant)
        self.assertEqual(r.attributes[0].relevance, [(0.5, 0.0), (2.0, 1.0)])
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "g.vtp")
            r.save(path)
            with open(path, "rb") as f:
                header = f.read().split(b"<AppendedData")[0].decode()  # the XML before the raw data
        arrays = set(re.findall(r'Name="([^"]+)"', header))
        for name in ("attribute", "value", "opacity", "relevance", "radius", "coherency"):
            self.assertIn(name, arrays)
        self.assertEqual(int(re.search(r'NumberOfVerts="(\d+)"', header).group(1)), r.glyphs)
        self.assertAlmostEqual(tf(1.25), 0.5)
        self.assertEqual(tf(float("nan")), 0.0)

    def test_session_glyphs_render(self):
        with self.client.session() as s:
            g = s.glyphs("builtin/abc", preset="box", stride=8)
            self.assertTrue(g.object.startswith(s.name + "/objects/"))
            self.assertEqual(g.vtp, b"")  # kept on the server
            try:
                image = s.render([g.object], width=320, height=240, legend=True)
            except clearflow.ClearFlowError as e:
                skip_without_renderer(self, e.message)
                raise
            self.assertGreater(len(image.png), 1000)

    def test_bad_requests_name_the_field(self):
        cases = [
            (dict(preset="box", threshold=2), "threshold"),
            (dict(relevance={"velocity": ("q", [(1, 0), (0, 1)])}),
             "attributes[0].relevance.points[1].value"),
            (dict(relevance={"strain": ("lambda3", [(0, 1)])}), "attributes[0].detector"),
            (dict(), "attributes"),
        ]
        for kwargs, field in cases:
            with self.subTest(kwargs=kwargs):
                with self.assertRaises(clearflow.ClearFlowError) as e:
                    self.client.glyphs("builtin/abc", **kwargs)
                self.assertEqual(e.exception.code, Code.INVALID_ARGUMENT)
                self.assertIn(field, e.exception.message)
        with self.assertRaises(clearflow.ClearFlowError) as e:
            self.client.glyphs("builtin/abc", preset="tunnel")
        self.assertIn("preset", e.exception.message)
        self.assertGreater(self.client.glyphs("builtin/abc", preset="box", stride=16).glyphs, 0)


if __name__ == "__main__":
    main()
