#!/usr/bin/python3
"""End to end: the Python client package against the real server on an ephemeral port.

Every call's happy path with a property that breaks if the call is wrong, and one asserted
error code per call (bad arguments -> INVALID_ARGUMENT naming the field, unknown names ->
NOT_FOUND). Render-dependent checks skip only when the server says it has no renderer, and
fail instead under CLEARFLOW_REQUIRE_RENDERER=1 (renderer_requirement.py).

Run by ctest as: /usr/bin/python3 python_client_test.py BUILD_DIR [SHARED_DATA_DIR]
"""
import os
import struct
import sys
import tempfile
import threading
import unittest
import zlib

BUILD = sys.argv[1] if len(sys.argv) > 1 else "build"
DATA = sys.argv[2] if len(sys.argv) > 2 else ""
sys.path.insert(0, os.path.join(BUILD, "python"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import grpc  # noqa: E402
import clearflow  # noqa: E402
from clearflow import Camera, RenderItem, View  # noqa: E402
from python_server import ServerProcess  # noqa: E402
from renderer_requirement import main, skip_without_renderer  # noqa: E402

SADDLE = "builtin/saddle"
SEEDS = [(0.1, 0.2, 0.3), (-0.5, 0.5, 0.0), (0.0, -0.3, 0.6)]
OUTSIDE = (50.0, 50.0, 50.0)
Code = grpc.StatusCode


def png_size(data: bytes):
    """(width, height) from the IHDR chunk, after checking the signature and its CRC."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    length, tag = struct.unpack(">I4s", data[8:16])
    assert tag == b"IHDR" and length == 13
    body = data[12:29]
    assert struct.unpack(">I", data[29:33])[0] == zlib.crc32(body), "IHDR CRC"
    return struct.unpack(">II", data[16:24])


class ClientTestBase(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = ServerProcess(BUILD, DATA)
        cls.client = clearflow.Client(cls.server.address)
        cls.tmp = tempfile.TemporaryDirectory(prefix="clearflow-py-")

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.server.stop()
        cls.tmp.cleanup()

    def path(self, name):
        return os.path.join(self.tmp.name, name)

    def assertError(self, code, *fragments, field=None):
        """Context manager: the block raises ClearFlowError with code, message naming all
        fragments, and (when given) a field violation at the path `field`."""
        test = self

        class Check:
            def __enter__(self):
                self.ctx = test.assertRaises(clearflow.ClearFlowError)
                self.ctx.__enter__()
                return self

            def __exit__(self, *exc):
                handled = self.ctx.__exit__(*exc)
                if not handled:  # another exception type: let it propagate
                    return False
                e = self.ctx.exception
                test.assertEqual(e.code, code, e.message)
                for fragment in fragments:
                    test.assertIn(fragment, e.message)
                if field is not None:
                    test.assertIn(field, e.fields, e.field_violations)
                return handled
        return Check()

    def render_or_skip(self, session, items, **kwargs):
        try:
            return session.render(items, **kwargs)
        except clearflow.ClearFlowError as e:
            if e.code == Code.UNAVAILABLE:
                skip_without_renderer(self, e.message)
            raise


class DatasetCallsTest(ClientTestBase):
    def test_datasets_include_builtins(self):
        names = {d.name for d in self.client.datasets()}
        self.assertIn("builtin/abc", names)
        self.assertIn("builtin/burgers", names)

    def test_datasets_follow_the_pages(self):
        from clearflow import client as client_module
        from clearflow.v1 import clearflow_service_pb2 as pb
        everything = self.client.datasets()
        self.assertGreater(len(everything), 5)
        self.assertIn(everything[0].format, ("builtin", "vtk-legacy", "vti", "pvd", "nrrd"))
        saved = client_module._LARGEST_PAGE
        client_module._LARGEST_PAGE = 2  # pages of 2: the same list from several calls
        try:
            self.assertEqual(self.client.datasets(), everything)
        finally:
            client_module._LARGEST_PAGE = saved
        first = self.client._call("ListDatasets", pb.ListDatasetsRequest(page_size=2))
        self.assertEqual(len(first.datasets), 2)
        self.assertTrue(first.next_page_token)
        with self.assertError(Code.INVALID_ARGUMENT, "1000", field="page_size"):
            self.client._call("ListDatasets", pb.ListDatasetsRequest(page_size=5000))
        with self.assertError(Code.INVALID_ARGUMENT, field="page_token"):
            self.client._call("ListDatasets", pb.ListDatasetsRequest(page_token="garbage"))

    def test_describe_builtin_saddle(self):
        d = self.client.describe(SADDLE)
        self.assertEqual(len(d.dims), 3)
        self.assertEqual(d.num_points, d.dims[0] * d.dims[1] * d.dims[2])
        self.assertIn("velocity", [f.name for f in d.fields])
        self.assertIn("lambda2", d.attributes)
        self.assertEqual((d.valid_points, d.nonfinite_points), (d.num_points, 0))  # no NaN
        for axis in range(3):  # bounds span (dims - 1) cells of the spacing
            self.assertAlmostEqual(d.bounds_max[axis] - d.bounds_min[axis],
                                   (d.dims[axis] - 1) * d.spacing[axis], places=6)

    def test_saddle_q_is_constant(self):
        # A linear field has one velocity gradient everywhere, so Q has no spread.
        s = self.client.stats(SADDLE, "q")
        self.assertAlmostEqual(s.min, s.max, places=4)
        self.assertLess(s.stddev, 1e-4)

    def test_unknown_dataset_raises_not_found(self):
        with self.assertError(Code.NOT_FOUND, "no_such_flow"):
            self.client.describe("builtin/no_such_flow")

    def test_unknown_attribute_names_the_field(self):
        with self.assertError(Code.NOT_FOUND, "entropy"):
            self.client.stats(SADDLE, "entropy")

    def test_export_field_vti_holds_requested_attributes(self):
        data = self.client.export_field(SADDLE, attributes=["q"], path=self.path("saddle.vti"))
        self.assertIn(b'<VTKFile type="ImageData"', data[:200])
        self.assertIn(b'Name="q"', data)
        self.assertIn(b'Name="velocity"', data)
        with open(self.path("saddle.vti"), "rb") as f:
            self.assertEqual(f.read(), data)
        only = self.client.export_field(SADDLE, attributes=["q"], omit_source_arrays=True)
        self.assertNotIn(b'Name="velocity"', only)
        self.assertLess(len(only), len(data))

    def test_export_field_errors(self):
        with self.assertError(Code.INVALID_ARGUMENT, "omit_source_arrays"):
            self.client.export_field(SADDLE, omit_source_arrays=True)
        with self.assertError(Code.NOT_FOUND, "attributes[1]", "entropy"):
            self.client.export_field(SADDLE, attributes=["q", "entropy"])
        with self.assertError(Code.NOT_FOUND):
            self.client.export_field("builtin/no_such_flow")

    @unittest.skipUnless(DATA and os.path.exists(os.path.join(DATA, "cylinder", "cylinder.pvd")),
                         "no shared data")
    def test_time_series_step_stats(self):
        d = self.client.describe("cylinder/cylinder.pvd")
        self.assertEqual(len(d.times), 30)
        s = self.client.stats("cylinder/cylinder.pvd", "velocity_magnitude", step=29)
        self.assertAlmostEqual(s.time, 75.0)
        self.assertLessEqual(s.max, 1.4)
        self.assertEqual(s.count, d.valid_points)
        with self.assertError(Code.OUT_OF_RANGE):
            self.client.stats("cylinder/cylinder.pvd", "q", step=30)


class IntegralCallsTest(ClientTestBase):
    def test_streamlines_one_curve_per_seed_with_reasons(self):
        r = self.client.streamlines(SADDLE, SEEDS + [OUTSIDE], step=0.05, max_steps=200,
                                    attributes=["q"])
        self.assertEqual(r.num_curves, 4)
        self.assertEqual(sum(r.terminations.values()), 4)
        self.assertGreaterEqual(r.terminations.get("out_of_domain", 0), 1)
        self.assertEqual(r.object, "")  # no session
        self.assertIn(b"<VTKFile", r.vtp[:200])
        for name in (b"arc_length", b"seed_id", b"speed", b'Name="q"'):
            self.assertIn(name, r.vtp)
        self.assertEqual(os.path.getsize(r.save(self.path("l.vtp"))), len(r.vtp))

    def test_streamlines_step_and_direction_change_the_result(self):
        # Any iterable of triples works as seeds (a generator here).
        forward = self.client.streamlines(SADDLE, (s for s in SEEDS), step=0.05, max_steps=40)
        both = self.client.streamlines(SADDLE, SEEDS, step=0.05, max_steps=40, direction="both")
        self.assertEqual(both.num_curves, forward.num_curves)
        self.assertGreater(both.num_points, forward.num_points)
        capped = self.client.streamlines(SADDLE, SEEDS, step=0.05, max_steps=5)
        self.assertLessEqual(capped.num_points, 3 * (5 + 1))

    def test_streamlines_errors_name_the_field(self):
        with self.assertError(Code.INVALID_ARGUMENT, field="params.step_size"):
            self.client.streamlines(SADDLE, SEEDS, step=-1.0)
        with self.assertError(Code.INVALID_ARGUMENT, "params.integrator", "rk45",
                              field="params.integrator"):
            self.client.streamlines(SADDLE, SEEDS, integrator="euler")
        with self.assertError(Code.INVALID_ARGUMENT, field="seeds[1]"):
            self.client.streamlines(SADDLE, [(0, 0, 0), (1, 2)])
        with self.assertError(Code.INVALID_ARGUMENT, field="seeds"):
            self.client.streamlines(SADDLE, [])
        with self.assertError(Code.INVALID_ARGUMENT, field="seeds[1].y"):
            self.client.streamlines(SADDLE, [(0, 0, 0), (1, float("nan"), 0)])
        with self.assertError(Code.INVALID_ARGUMENT, field="params.max_steps") as error:
            self.client.streamlines(SADDLE, SEEDS, max_steps=2_000_000)
        description = error.ctx.exception.field_violations[0].description
        self.assertIn("1000000", description, "the description names the limit")
        with self.assertError(Code.NOT_FOUND):
            self.client.streamlines("builtin/no_such_flow", SEEDS)

    def test_stream_surface_mesh(self):
        r = self.client.stream_surface(SADDLE, (-0.5, 0.1, 0), (0.5, 0.1, 0), length=1.0,
                                       seed_points=20)
        self.assertGreater(r.num_triangles, 20)
        self.assertGreater(r.num_vertices, 20)
        self.assertGreater(r.area, 0.0)
        self.assertGreater(r.min_angle_degrees, 0.0)
        self.assertGreaterEqual(r.angle_p01_degrees, r.min_angle_degrees)
        self.assertGreaterEqual(r.angle_median_degrees, r.angle_p01_degrees)
        self.assertEqual(r.seed_points_used, 20)
        self.assertIn(b"<VTKFile", r.vtp[:200])
        self.assertIn(b"Polys", r.vtp)
        longer = self.client.stream_surface(SADDLE, (-0.5, 0.1, 0), (0.5, 0.1, 0), length=1.5,
                                            seed_points=20)
        self.assertGreater(longer.area, r.area)  # the front only advances
        # seed_points 0: the 1.0-long line gets the 0.05 front spacing, 1.0 / 0.05 + 1 = 21.
        fitted = self.client.stream_surface(SADDLE, (-0.5, 0.1, 0), (0.5, 0.1, 0), length=1.0)
        self.assertEqual(fitted.seed_points_used, 21)

    def test_stream_surface_errors_name_the_field(self):
        with self.assertError(Code.INVALID_ARGUMENT, "length", field="arc_length"):
            self.client.stream_surface(SADDLE, (-0.5, 0.1, 0), (0.5, 0.1, 0), length=0.0)
        with self.assertError(Code.INVALID_ARGUMENT, field="integration_time"):
            self.client.stream_surface(SADDLE, (-0.5, 0.1, 0), (0.5, 0.1, 0), length=-1.0,
                                       front="time")
        with self.assertError(Code.INVALID_ARGUMENT, field="params.direction"):
            self.client.stream_surface(SADDLE, (-0.5, 0.1, 0), (0.5, 0.1, 0), length=1.0,
                                       direction="both")
        with self.assertError(Code.INVALID_ARGUMENT, "arc_length, time", field="front"):
            self.client.stream_surface(SADDLE, (-0.5, 0.1, 0), (0.5, 0.1, 0), length=1.0,
                                       front="isochrone")


class SessionCallsTest(ClientTestBase):
    def test_objects_listed_fetched_deleted(self):
        with self.client.session() as s:
            self.assertTrue(s.name.startswith("sessions/"))
            self.assertEqual(s.objects(), [])
            lines = s.streamlines(SADDLE, SEEDS, step=0.05, keep_geometry=False)
            self.assertTrue(lines.object.startswith(s.name + "/objects/"), lines.object)
            self.assertEqual(lines.vtp, b"")
            objects = s.objects()
            self.assertEqual([o.name for o in objects], [lines.object])
            self.assertEqual(objects[0].kind, "streamlines")
            self.assertEqual(objects[0].lines, 3)
            self.assertEqual(objects[0].points, lines.num_points)
            self.assertIn("speed", objects[0].point_arrays)
            self.assertEqual(s.info().objects, 1)
            data = s.fetch(lines, path=self.path("fetched.vtp"))
            self.assertIn(b"<VTKFile", data[:200])
            self.assertEqual(os.path.getsize(self.path("fetched.vtp")), len(data))
            # The stored curves are the ones computed: same bytes as without a session.
            direct = self.client.streamlines(SADDLE, SEEDS, step=0.05)
            self.assertEqual(data, direct.vtp)
            s.delete(lines.object)
            self.assertEqual(s.objects(), [])
            from clearflow import client as client_module
            made = [s.streamlines(SADDLE, SEEDS, step=0.05, keep_geometry=False).object
                    for _ in range(3)]
            saved = client_module._LARGEST_PAGE
            client_module._LARGEST_PAGE = 2  # two pages, oldest first
            try:
                self.assertEqual([o.name for o in s.objects()], made)
            finally:
                client_module._LARGEST_PAGE = saved
            for name in made:
                s.delete(name)
            with self.assertError(Code.NOT_FOUND, "not found"):
                s.fetch(lines.object)
            with self.assertError(Code.NOT_FOUND):
                s.delete(lines.object)
        with self.assertError(Code.NOT_FOUND, s.name):
            s.objects()
        s.close()  # already deleted: no error

    def test_bad_session_arguments(self):
        with self.assertError(Code.INVALID_ARGUMENT, field="ttl_seconds"):
            self.client.session(ttl_seconds=10 ** 9)
        with self.assertError(Code.NOT_FOUND):
            self.client.streamlines(SADDLE, SEEDS, session="sessions/0123456789abcdef")
        with self.assertError(Code.INVALID_ARGUMENT, "sessions/{session}/objects/{object}",
                              field="name"):
            with self.client.session() as s:
                s.fetch("not-an-object-name")

    def test_two_concurrent_sessions_do_not_see_each_other(self):
        sessions, names, errors = {}, {}, []

        def work(key, count):
            try:
                s = self.client.session()
                sessions[key] = s
                names[key] = [s.streamlines(SADDLE, SEEDS, step=0.05).object
                              for _ in range(count)]
            except Exception as e:  # reported on the main thread
                errors.append(e)
        threads = [threading.Thread(target=work, args=("a", 2)),
                   threading.Thread(target=work, args=("b", 3))]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        self.assertEqual(errors, [])
        a, b = sessions["a"], sessions["b"]
        try:
            self.assertNotEqual(a.name, b.name)
            self.assertEqual(sorted(o.name for o in a.objects()), sorted(names["a"]))
            self.assertEqual(sorted(o.name for o in b.objects()), sorted(names["b"]))
            self.render_or_skip(a, [names["a"][0]], width=16, height=16)  # renderer present?
            # a's object drawn in b is refused without rendering anything.
            with self.assertError(Code.INVALID_ARGUMENT, "not in session",
                                  field="items[0].object"):
                b.render([names["a"][0]], width=32, height=32)
            b.close()
            self.assertEqual(len(a.objects()), 2)  # deleting b leaves a alone
        finally:
            a.close()
            b.close()

    def test_import_object_round_trip(self):
        with self.client.session() as a, self.client.session() as b:
            lines = a.streamlines(SADDLE, SEEDS, step=0.05)
            info = b.import_object(lines.vtp, dataset="from a")
            self.assertEqual(info.kind, "imported")
            self.assertEqual(info.dataset, "from a")
            self.assertEqual(info.lines, 3)
            self.assertEqual(info.points, lines.num_points)
            self.assertEqual([o.name for o in b.objects()], [info.name])
            with self.assertRaises(clearflow.ClearFlowError) as ctx:
                b.import_object(b"<VTKFile type='PolyData'> truncated")
            self.assertIn(ctx.exception.code, (Code.INVALID_ARGUMENT, Code.DATA_LOSS))


class RenderCallsTest(ClientTestBase):
    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.session = cls.client.session()
        cls.lines = cls.session.streamlines(SADDLE, SEEDS, step=0.05)
        cls.surface = cls.session.stream_surface(SADDLE, (-0.5, 0.1, 0), (0.5, 0.1, 0),
                                                 length=1.0, seed_points=20)

    @classmethod
    def tearDownClass(cls):
        cls.session.close()
        super().tearDownClass()

    def test_render_png_and_picks(self):
        items = [RenderItem(self.lines.object, color_by="speed", color_map="YlOrRd"),
                 {"object": self.surface.object, "color_by": "time", "color_map": "Blues",
                  "opacity": 0.6}]
        r = self.render_or_skip(self.session, items, camera=Camera(azimuth=30, elevation=60),
                                width=320, height=240, legend=True, silhouettes=True,
                                pick=[(160, 120), (0, 0)])
        self.assertEqual(png_size(r.png), (320, 240))
        self.assertEqual((r.width, r.height), (320, 240))
        self.assertTrue(r.gl_renderer)
        self.assertEqual([p.pixel for p in r.picks], [(160, 120), (0, 0)])
        self.assertFalse(r.picks[1].hit)  # the corner is background
        if r.picks[0].hit:  # the scene is fitted, so a hit lies near the objects
            d = self.client.describe(SADDLE)
            for axis in range(3):
                self.assertGreater(r.picks[0].point[axis], d.bounds_min[axis] - 0.5)
                self.assertLess(r.picks[0].point[axis], d.bounds_max[axis] + 0.5)
        self.assertEqual(os.path.getsize(r.save(self.path("scene.png"))), len(r.png))

    def test_views_differ_by_azimuth(self):
        a = self.render_or_skip(self.session, self.surface, camera={"azimuth": 0},
                                width=96, height=64)
        b = self.render_or_skip(self.session, self.surface, camera={"azimuth": 120},
                                width=96, height=64)
        self.assertEqual(png_size(a.png), (96, 64))
        self.assertNotEqual(a.png, b.png)

    def test_ribbons_and_line_styles(self):
        tube = self.render_or_skip(self.session, RenderItem(self.lines.object, "speed"), width=96, height=64)
        ribbon = self.session.render(RenderItem(self.lines.object, "speed", line_style="ribbon"), width=96, height=64)
        self.assertEqual(png_size(ribbon.png), (96, 64))
        self.assertNotEqual(ribbon.png, tube.png)
        with self.assertError(Code.INVALID_ARGUMENT, "line_style", "ribbon"):
            self.session.render(RenderItem(self.lines.object, line_style="zigzag"))
        # An enum value the server does not know (an older or newer client) names the field too.
        from clearflow.v1 import clearflow_service_pb2 as pb
        request = pb.RenderRequest(session=self.session.name, width=16, height=16,
                                   items=[pb.RenderItem(object=self.lines.object, line_style=7)])
        with self.assertError(Code.INVALID_ARGUMENT, "RIBBON", field="items[0].line_style"):
            self.client._call("Render", request)

    def test_render_errors_name_the_field(self):
        self.render_or_skip(self.session, self.lines, width=16, height=16)  # renderer present?
        with self.assertError(Code.INVALID_ARGUMENT, "YlGnBu", field="items[0].color_map"):
            self.session.render([RenderItem(self.lines.object, "speed", "Rainbow")])
        with self.assertError(Code.INVALID_ARGUMENT, field="items[1].color_by"):
            self.session.render([self.lines, RenderItem(self.surface.object, color_by="nope")])
        with self.assertError(Code.INVALID_ARGUMENT, "8192", field="width"):
            self.session.render(self.lines, width=100000)
        with self.assertError(Code.INVALID_ARGUMENT, "items[0].opacity"):
            self.session.render(RenderItem(self.lines.object, opacity=0.0))
        with self.assertError(Code.INVALID_ARGUMENT, "items[0]", "colour"):
            self.session.render({"object": self.lines.object, "colour": "red"})
        with self.assertError(Code.NOT_FOUND, "items[0].object"):
            self.session.render(self.session.name + "/objects/999")
        with self.assertError(Code.INVALID_ARGUMENT, field="items[1].line_width"):
            self.session.render([self.lines, RenderItem(self.lines.object, line_width=-2.0)])

    def test_interact_frames_answer_requests(self):
        sizes = [(64, 48), (0, 0), (0, 0), (80, 60)]  # 0 = unchanged

        def views():
            for i, (w, h) in enumerate(sizes):
                yield View(camera=Camera(azimuth=90 * i), width=w, height=h)
        item = RenderItem(self.surface.object, color_by="time")
        try:
            frames = list(self.session.interact(views(), items=[item]))
        except clearflow.ClearFlowError as e:
            if e.code == Code.UNAVAILABLE:
                skip_without_renderer(self, e.message)
            raise
        self.assertGreaterEqual(len(frames), 1)
        self.assertEqual(len(frames) + sum(f.dropped for f in frames), len(sizes))
        self.assertEqual(frames[-1].request_id, len(sizes))  # the newest request is answered
        ids = [f.request_id for f in frames]
        self.assertEqual(ids, sorted(set(ids)))
        self.assertEqual(png_size(frames[-1].png), (80, 60))
        for f in frames:
            self.assertEqual(png_size(f.png), (f.width, f.height))

    def test_interact_errors(self):
        self.render_or_skip(self.session, self.lines, width=16, height=16)  # renderer present?
        with self.assertError(Code.INVALID_ARGUMENT, "interact request 2"):
            list(self.session.interact([View(items=[self.lines]), 42]))


if __name__ == "__main__":
    main()
