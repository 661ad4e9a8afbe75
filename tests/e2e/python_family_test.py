#!/usr/bin/python3
"""End to end: the Python client's time-dependent structures (path lines, families) and
interactive parameter changes (Live objects) against the real server.

Run by ctest as: /usr/bin/python3 python_family_test.py BUILD_DIR
"""
import os
import sys
import tempfile
import unittest

BUILD = sys.argv[1] if len(sys.argv) > 1 else "build"
sys.path.insert(0, os.path.join(BUILD, "python"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import grpc  # noqa: E402
import clearflow  # noqa: E402
from clearflow import Live, RenderItem, TimeRange, View  # noqa: E402
from python_server import ServerProcess  # noqa: E402
from renderer_requirement import main, skip_without_renderer  # noqa: E402

GYRE = "builtin/double_gyre"
Code = grpc.StatusCode


class FamilyTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = ServerProcess(BUILD)
        cls.client = clearflow.Client(cls.server.address)
        cls.tmp = tempfile.TemporaryDirectory(prefix="clearflow-py-family-")

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.server.stop()
        cls.tmp.cleanup()

    def test_pathlines_on_steady_data_equal_streamlines(self):
        seeds = [(0.1, 0.2, 0.3), (-0.5, 0.5, 0.0)]
        s = self.client.streamlines("builtin/saddle", seeds, step=0.05, max_steps=200)
        p = self.client.pathlines("builtin/saddle", seeds, step=0.05, max_steps=200)
        self.assertEqual((p.num_curves, p.num_points), (s.num_curves, s.num_points))
        self.assertEqual(p.terminations, s.terminations)

    def test_time_surfaces_correspond_and_save_a_series(self):
        fam = self.client.time_surfaces(GYRE, origin=(0.2, 0.2, 0.01), edge_p=(0.6, 0, 0),
                                        edge_q=(0, 0.5, 0), res=(6, 4),
                                        output_times=TimeRange(0, 6, 4), step=0.02)
        self.assertEqual(fam.times, [0.0, 2.0, 4.0, 6.0])
        self.assertEqual({m.num_points for m in fam.members}, {24})
        self.assertTrue(all(m.alive + m.ended == 24 for m in fam.members))
        pvd = fam.save(os.path.join(self.tmp.name, "ts"))
        with open(pvd) as f:
            text = f.read()
        for k in range(4):
            self.assertIn(f'file="ts_{k}.vtp"', text)
            self.assertTrue(os.path.getsize(os.path.join(self.tmp.name, f"ts_{k}.vtp")) > 0)

    def test_streaklines_timelines_streak_surface_in_a_session(self):
        with self.client.session() as s:
            sl = s.streaklines(GYRE, [(0.5, 0.5, 0.01)], TimeRange(0, 2, 5), [1, 2], step=0.02)
            self.assertEqual([m.alive + m.ended for m in sl.members], [3, 5])
            tl = s.timelines(GYRE, (0.1, 0.5, 0.01), (1.9, 0.5, 0.01), [0, 3], seed_points=30,
                             step=0.02)
            self.assertEqual(tl.members[0].num_points, 30)
            ss = s.streak_surface(GYRE, (0.4, 0.3, 0.01), (0.4, 0.7, 0.01), TimeRange(0, 2, 3),
                                  [2], seed_points=8, step=0.02)
            self.assertEqual(ss.members[0].num_points, 24)
            names = {o.name for o in s.objects()}
            for m in sl.members + tl.members + ss.members:
                self.assertIn(m.object, names)

    def test_seed_surfaces_around_a_point(self):
        """Session.seed_surfaces: the CLI's keys, surfaces and curves as session objects, every
        method, a curved seed curve for stream_surface, and errors that name the field."""
        with self.client.session() as s:
            r = s.seed_surfaces("builtin/converging_diverging", (-0.6, 0.3, 0.0), count=2, width=0.3,
                                length=1.6, views=6)
            self.assertEqual(set(r.to_dict()), {"method", "surfaces", "plane", "plane_side", "normal",
                                                "streamlines", "grid", "dimensions", "stages", "figures",
                                                "seconds"})
            self.assertEqual(r.method, "similarity")
            self.assertEqual(len(r.surfaces), 2)
            names = {o.name for o in s.objects()}
            for surface in r.surfaces:
                self.assertGreater(surface.triangles, 0)
                self.assertIn(surface.object, names)
                self.assertIn(surface.seed_curve, names)
            self.assertIn(r.plane, names)
            self.assertGreaterEqual(r.figures["visible_area_fraction"], 0)
            self.assertGreater(r.stages["hausdorff"], 0)
            for method in ("edmunds2011", "edmunds2012"):
                b = s.seed_surfaces("builtin/converging_diverging", (-0.6, 0.3, 0.0), count=2, width=0.3,
                                    length=1.6, method=method, figures=False)
                self.assertEqual(b.method, method)
                self.assertIsNone(b.figures)
            curve = [(-0.6, 0.2, 0.0), (-0.6, 0.15, 0.15), (-0.6, 0.0, 0.2)]
            surface = s.stream_surface("builtin/converging_diverging", seed_curve=curve, length=1.0)
            self.assertGreater(surface.num_triangles, 100)
            with self.assertRaises(clearflow.ClearFlowError) as e:
                s.seed_surfaces("builtin/converging_diverging", (-0.6, 0.3, 0.0), count=0, width=0.3)
            self.assertEqual(e.exception.fields, ["count"])
            with self.assertRaises(clearflow.ClearFlowError) as e:
                s.seed_surfaces("builtin/converging_diverging", (5, 0, 0), width=0.3)
            self.assertEqual(e.exception.fields, ["point"])

    def test_split_a_stream_surface(self):
        """Session.split: the tree of a rolled stream surface, walked from the root; pieces
        that tile their parents, session objects for every node, the CLI's keys."""
        with self.client.session() as s:
            surface = s.stream_surface("builtin/abc", (1, 2, 3.14159), (5, 2, 3.14159), length=12)
            tree = s.split(surface.object, levels=2, views=8)
            self.assertEqual(set(tree.to_dict()), {"nodes", "leaves", "exploded", "exploded_all", "pivot",
                                                   "seconds", "stage_seconds", "visibility"})
            self.assertIsNone(tree.root.parent)
            self.assertGreaterEqual(len(tree.nodes), 3)
            walked = list(tree.walk())
            self.assertEqual(sorted(n.id for n in walked), [n.id for n in tree.nodes])
            for node in walked:
                kids = tree.children(node)
                if node.cut is None:
                    self.assertEqual(kids, [])
                    self.assertIn(node.id, tree.leaves)
                    continue
                self.assertIn(node.cut.kind, ("streamline", "timeline"))
                self.assertAlmostEqual(sum(k.area for k in kids) / node.area, 1.0, places=9)
                self.assertEqual([tree.parent(k).id for k in kids], [node.id, node.id])
            names = {o.name for o in s.objects()}
            for node in tree.nodes:
                self.assertIn(node.object, names)
            # Every leaf moved apart, then every cut (one per inner node) drawn on both sides.
            inner = [n for n in tree.nodes if n.cut is not None]
            self.assertEqual(len(tree.exploded), len(tree.leaves) + len(inner))
            self.assertGreater(tree.visibility["after"]["visible_area_fraction"], 0)
            with self.assertRaises(clearflow.ClearFlowError) as e:
                s.split(surface.object, levels=17)
            self.assertEqual(e.exception.fields, ["levels"])
            with self.assertRaises(clearflow.ClearFlowError) as e:
                s.split(surface.object, cuts="diagonals")
            self.assertEqual(e.exception.code, Code.INVALID_ARGUMENT)

    def test_reform_a_family_of_time_surfaces(self):
        """Session.reform / reform_family: time surfaces with a sampled attribute and a family
        name; every member laid flat (a vertical strip is developable: nearly isometric),
        stacked and summarized; the JSON-shaped results of the CLI."""
        with self.client.session() as s:
            fam = s.time_surfaces(GYRE, (0.3, 0.2, 0.002), (1.2, 0.5, 0), (0, 0, 0.016),
                                  TimeRange(0, 3, 4), res=(30, 5), step=0.05,
                                  attributes=["vorticity"])
            self.assertTrue(fam.family.startswith(s.name + "/families/"))
            objects = {o.name: o for o in s.objects()}
            for m in fam.members:
                self.assertEqual(objects[m.object].family, fam.family)
                self.assertIn("vorticity", objects[m.object].point_arrays)
            flat = s.reform(fam.members[-1].object, tensor_lines=10)
            self.assertEqual(flat.object, fam.members[-1].object + "/reformed")
            self.assertLess(flat.area_symmetric["mean"], 1.02)
            self.assertEqual(flat.flips, 0)
            self.assertEqual(set(flat.to_dict()), {"object", "iterations", "converged", "seconds",
                                                   "energy", "area_ratio", "area_symmetric",
                                                   "conformal", "flips", "tensor_lines"})
            r = s.reform_family(fam.family, statistic="vorticity_magnitude", reference=1,
                                spacing=0.3)
            self.assertEqual([m.source for m in r.members], [m.object for m in fam.members])
            self.assertEqual(r.members[0].alignment_rms, 0.0)
            for k, m in enumerate(r.members):
                self.assertAlmostEqual(m.height, 0.3 * k, places=9)
            self.assertEqual(r.statistics, fam.members[1].object + "/statistics")
            self.assertEqual(set(r.to_dict()), {"members", "stack", "statistics", "seconds"})
            with self.assertRaises(clearflow.ClearFlowError) as e:
                s.reform_family([fam.members[0].object, fam.members[1].object],
                                statistic="vorticity_magnitude", reference=5)
            self.assertEqual(e.exception.fields, ["reference"])
            # The stack drawn with a per-vertex opacity transfer function: fully transparent
            # everywhere gives the background alone, opaque does not.
            def stack_png(opacity):
                item = RenderItem(r.stack, color_by="vorticity_magnitude",
                                  opacity_by="vorticity_magnitude",
                                  opacity_points=[(0.0, opacity), (10.0, opacity)])
                try:
                    return s.render([item], width=96, height=64).png
                except clearflow.ClearFlowError as error:
                    if error.code == Code.UNAVAILABLE:
                        skip_without_renderer(self, error.message)
                    raise
            empty = s.render([RenderItem(r.stack, opacity_by="vorticity_magnitude",
                                         opacity_points=[(0.0, 0.0)])], width=96, height=64)
            self.assertEqual(stack_png(0.0), empty.png)
            self.assertNotEqual(stack_png(1.0), empty.png)
            with self.assertRaises(clearflow.ClearFlowError) as e:
                s.render([RenderItem(r.stack, opacity_by="vorticity_magnitude",
                                     opacity_points=[(1.0, 0.5), (0.0, 1.0)])])
            self.assertEqual(e.exception.fields, ["items[0].opacity_points[2]"])

    def test_bad_times_name_the_field(self):
        with self.assertRaises(clearflow.ClearFlowError) as e:
            self.client.timelines(GYRE, (0.1, 0.5, 0.01), (1.9, 0.5, 0.01), [2, 1])
        self.assertEqual(e.exception.code, Code.INVALID_ARGUMENT)
        self.assertIn("output_times must increase", e.exception.message)
        self.assertEqual(e.exception.fields, ["output_times[1]"])
        with self.assertRaises(clearflow.ClearFlowError) as e:
            self.client.pathlines(GYRE, [(0.5, 0.5, 0.01)], seed_time=42)
        self.assertEqual(e.exception.fields, ["seed_time"])
        self.assertIn("[0, 10]", e.exception.field_violations[0].description)

    def test_live_parameter_change_recomputes(self):
        with self.client.session() as s:
            rake = Live("rake", "streamlines", "builtin/abc", rake=((1, 1, 1), (4, 4, 4), 6),
                        step=0.05, max_steps=200)
            views = [View(live=[rake], items=[RenderItem("live/rake", color_by="speed")],
                          width=160, height=120),
                     View(camera={"azimuth": 80}),
                     View(camera={"azimuth": 80},
                          live=[rake.replace(rake=((2, 1, 1), (4, 5, 3), 12))])]
            try:
                list(s.interact(views[:1]))  # a stream of one request: can the server draw?
            except clearflow.ClearFlowError as error:
                if error.code == Code.UNAVAILABLE:
                    skip_without_renderer(self, error.message)
                raise
            # Requests may be coalesced (latest wins); the changes they carried are not lost.
            frames = list(s.interact(views))
            answered = {f.request_id: f for f in frames}
            self.assertEqual(max(answered), 3)
            self.assertIn("rake", frames[0].recomputed)
            self.assertGreater(frames[0].compute_seconds, 0)
            self.assertIn("rake", frames[-1].recomputed)
            self.assertGreater(frames[-1].compute_seconds, 0)


if __name__ == "__main__":
    main()
