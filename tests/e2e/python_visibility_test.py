#!/usr/bin/python3
"""End to end: Session.visibility against the real server, on meshes the test writes (two
concentric spheres: closed forms) and on a stream surface; the result has the keys of
`clearflow --json visibility`; bad requests name the field.

Run by ctest as: /usr/bin/python3 python_visibility_test.py BUILD_DIR
"""
import json
import math
import os
import subprocess
import sys
import unittest

BUILD = sys.argv[1] if len(sys.argv) > 1 else "build"
sys.path.insert(0, os.path.join(BUILD, "python"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import grpc  # noqa: E402
import clearflow  # noqa: E402
from clearflow import Camera  # noqa: E402
from python_server import ServerProcess  # noqa: E402
from renderer_requirement import main  # noqa: E402

Code = grpc.StatusCode


def sphere_vtp(radius: float, stacks: int = 60, slices: int = 120) -> bytes:
    """A UV sphere about the origin as ASCII VTK XML PolyData."""
    points = [(0.0, 0.0, radius)]
    for i in range(1, stacks):
        theta = math.pi * i / stacks
        for j in range(slices):
            phi = 2 * math.pi * j / slices
            points.append((radius * math.sin(theta) * math.cos(phi),
                           radius * math.sin(theta) * math.sin(phi), radius * math.cos(theta)))
    points.append((0.0, 0.0, -radius))
    south = len(points) - 1

    def ring(i, j):
        return 1 + (i - 1) * slices + j % slices

    tris = [(0, ring(1, j), ring(1, j + 1)) for j in range(slices)]
    for i in range(1, stacks - 1):
        for j in range(slices):
            tris += [(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)),
                     (ring(i, j), ring(i + 1, j + 1), ring(i, j + 1))]
    tris += [(south, ring(stacks - 1, j + 1), ring(stacks - 1, j)) for j in range(slices)]
    return polydata(points, tris)


def polydata(points, tris) -> bytes:
    xyz = " ".join(f"{c:.7g}" for p in points for c in p)
    polys = ""
    if tris:
        conn = " ".join(str(i) for t in tris for i in t)
        offsets = " ".join(str(3 * (k + 1)) for k in range(len(tris)))
        polys = (f'<Polys><DataArray type="Int64" Name="connectivity" format="ascii">{conn}'
                 f'</DataArray><DataArray type="Int64" Name="offsets" format="ascii">{offsets}'
                 '</DataArray></Polys>')
    return (f'<?xml version="1.0"?><VTKFile type="PolyData" version="1.0" '
            f'byte_order="LittleEndian" header_type="UInt64"><PolyData>'
            f'<Piece NumberOfPoints="{len(points)}" NumberOfVerts="0" NumberOfLines="0" '
            f'NumberOfStrips="0" NumberOfPolys="{len(tris)}"><Points>'
            f'<DataArray type="Float32" NumberOfComponents="3" format="ascii">{xyz}</DataArray>'
            f'</Points>{polys}</Piece></PolyData></VTKFile>').encode()


class VisibilityTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = ServerProcess(BUILD)
        cls.client = clearflow.Client(cls.server.address)

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.server.stop()

    def test_concentric_spheres_match_the_closed_forms(self):
        with self.client.session() as s:
            outer = s.import_object(sphere_vtp(1.0))
            inner = s.import_object(sphere_vtp(0.5, 30, 60))
            r = s.visibility([outer, inner.name], views=4, width=640, height=480)
            self.assertEqual(len(r.views), 4)
            self.assertEqual([i.object for i in r.mean.items], [outer.name, inner.name])
            # Fitted as render fits: the bounding box's sphere (radius sqrt(3) * 1.1) fills
            # the 30-degree view, so the camera is d = sqrt(3) * 1.1 / sin(15 deg) away and
            # sees the cap (1 - r / d) / 2 of the outer sphere.
            d = math.sqrt(3) * 1.1 / math.sin(math.radians(15))
            expected = 0.5 * (1 - 1 / d)
            for v in r.views:
                self.assertAlmostEqual(v.items[0].visible_area_fraction, expected,
                                       delta=0.02 * expected)
                self.assertEqual(v.items[1].visible_area_fraction, 0.0)
                self.assertEqual(v.items[1].occluded_by[outer.name], 1.0)
                self.assertEqual(v.items[0].occluded_fraction, 0.0)
                self.assertEqual(v.depth_complexity_max, 4.0)
                self.assertTrue(-90 < v.elevation < 90)
            self.assertAlmostEqual(r.mean.items[0].visible_area_fraction,
                                   sum(v.items[0].visible_area_fraction for v in r.views) / 4)
            self.assertIsNone(r.mean.azimuth)
            self.assertGreater(r.rays, 0)
            self.assertGreater(r.seconds, 0)

    def test_one_camera_and_the_cli_give_the_same_figures_and_keys(self):
        with self.client.session() as s:
            surface = s.stream_surface("builtin/abc", (1, 2, 3.14159), (5, 2, 3.14159), 6)
            r = s.visibility(surface, camera=Camera(azimuth=40, elevation=10), width=320,
                             height=240)
            self.assertEqual(len(r.views), 1)
            v = r.views[0]
            self.assertAlmostEqual(v.azimuth, 40, places=4)
            self.assertTrue(0 < v.coverage < 1)
            self.assertGreaterEqual(v.depth_complexity_mean, 1)
            self.assertTrue(0 < v.items[0].visible_area_fraction <= 1.02)
            self.assertAlmostEqual(sum(v.depth_complexity_histogram), 1.0, places=9)
            cli = json.loads(subprocess.run(
                [os.path.join(BUILD, "bin", "clearflow"), "--server", self.server.address,
                 "--json", "visibility", "--session", s.name, "--item", surface.object,
                 "--azimuth", "40", "--elevation", "10", "--width", "320", "--height", "240"],
                check=True, capture_output=True, text=True).stdout)
            ours = r.to_dict()
            self.assertEqual(set(ours["views"][0]), set(cli["views"][0]))
            self.assertEqual(set(ours["mean"]), set(cli["mean"]))
            self.assertEqual(set(ours["views"][0]["items"][0]), set(cli["views"][0]["items"][0]))
            self.assertTrue({"views", "mean", "seconds"} <= set(ours) & set(cli))
            for key in ("coverage", "depth_complexity_mean", "depth_complexity_max"):
                self.assertEqual(ours["views"][0][key], cli["views"][0][key])
            self.assertEqual(ours["views"][0]["items"][0]["visible_area_fraction"],
                             cli["views"][0]["items"][0]["visible_area_fraction"])

    def test_bad_requests_name_the_field(self):
        with self.client.session() as s:
            sphere = s.import_object(sphere_vtp(1.0, 8, 16))
            points = s.import_object(polydata([(0, 0, 0), (1, 1, 1)], []))
            cases = [
                (dict(items=[sphere], views=0), "views must be in [1, 1024], got 0"),
                (dict(items=[sphere], views=1025), "views must be in [1, 1024], got 1025"),
                (dict(items=[sphere], width=9000), "width and height must be in [1, 8192]"),
                (dict(items=[points]), "holds only points"),
                (dict(items=[sphere], curves="sideways"), "curves must be one of"),
            ]
            for kwargs, text in cases:
                with self.subTest(kwargs=kwargs):
                    with self.assertRaises(clearflow.ClearFlowError) as e:
                        s.visibility(**kwargs)
                    self.assertEqual(e.exception.code, Code.INVALID_ARGUMENT)
                    self.assertIn(text, e.exception.message)
            with self.assertRaises(clearflow.ClearFlowError) as e:
                s.visibility([])
            self.assertIn("items", e.exception.message)
            with self.assertRaises(clearflow.ClearFlowError) as e:
                s.visibility([s.name + "/objects/999"])
            self.assertEqual(e.exception.code, Code.NOT_FOUND)
            self.assertIn("items[0]", e.exception.message)
            # The server keeps serving.
            self.assertEqual(len(s.visibility(sphere, width=64, height=48).views), 1)


if __name__ == "__main__":
    main()
