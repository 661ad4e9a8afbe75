#!/usr/bin/python3
"""End to end: the CLI's live view page in a real headless Chromium (Debian's chromium, driven
over the DevTools protocol on a pipe), against the real server rendering with llvmpipe.

With the camera still, the first frame is displayed within 2 s of opening the page (the stream
sends each frame whole, followed by the headers of the next part, which is when a browser shows
it); a mouse drag on the image turns the camera and the displayed image changes. Fails, does not
skip, when chromium is missing (deploy/setup.sh --test-packages installs it).

Run by ctest as: /usr/bin/python3 live_view_browser_test.py BUILD_DIR [--screenshot FILE.png]
"""
import base64
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest
import urllib.request

BUILD = sys.argv[1] if len(sys.argv) > 1 else "build"
SCREENSHOT = sys.argv[sys.argv.index("--screenshot") + 1] if "--screenshot" in sys.argv else ""
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from chromium_cdp import Chromium  # noqa: E402
from python_server import ServerProcess  # noqa: E402

CLI = os.path.join(BUILD, "bin", "clearflow")
WIDTH, HEIGHT = 320, 240

# The displayed frame as the page holds it: drawn to a canvas at its natural size, its pixels
# hashed (FNV-1a) and their distinct colours counted (a real render has many; a blank one, one).
PIXELS = """(() => {
  const img = document.getElementById('view');
  if (!img || !img.complete || img.naturalWidth === 0) return null;
  const c = document.createElement('canvas');
  c.width = img.naturalWidth; c.height = img.naturalHeight;
  const g = c.getContext('2d');
  g.drawImage(img, 0, 0);
  const d = g.getImageData(0, 0, c.width, c.height).data;
  let h = 2166136261 >>> 0;
  const colours = new Set();
  for (let i = 0; i < d.length; i += 4) {
    const rgb = (d[i] << 16) | (d[i + 1] << 8) | d[i + 2];
    colours.add(rgb);
    h = Math.imul(h ^ rgb, 16777619) >>> 0;
  }
  return {width: c.width, height: c.height, hash: h, colours: colours.size};
})()"""


def run_cli(*args):
    out = subprocess.run([CLI, *args], check=True, capture_output=True, text=True, timeout=120)
    return json.loads(out.stdout)


class LiveViewInChromiumTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = ServerProcess(BUILD)
        cls.tmp = tempfile.TemporaryDirectory(prefix="clearflow-browser-")

    @classmethod
    def tearDownClass(cls):
        cls.server.stop()
        cls.tmp.cleanup()

    def start_live_view(self, steps=None):
        """clearflow interactive --live-view 127.0.0.1:0 --control on a stream surface of
        builtin/abc (or on the live objects of a steps file); the page's URL once the first frame
        can be fetched."""
        address = self.server.address
        session = run_cli("--server", address, "--json", "session-create")["name"]
        if steps is None:
            surface = run_cli("--server", address, "--json", "stream-surface", "builtin/abc", "--seed-line",
                              "1,1,1:4,4,1", "--seed-points", "24", "--length", "3", "--step", "0.05",
                              "--session", session)
            self.assertGreater(surface["triangles"], 100)
            scene = ["--item", surface["object"] + ":speed"]
        else:
            path = os.path.join(self.tmp.name, "steps.txt")
            with open(path, "w") as f:
                f.write(steps)
            scene = ["--steps", path]
        self.summary = os.path.join(self.tmp.name, "summary.json")
        with open(self.summary, "w") as out:
            self.cli = subprocess.Popen(
                [CLI, "--server", address, "--json", "interactive", "--session", session, *scene,
                 "--width", str(WIDTH), "--height", str(HEIGHT), "--live-view", "127.0.0.1:0", "--control"],
                stdout=out, stderr=subprocess.PIPE, text=True)
        self.addCleanup(self.stop_cli)
        # The URL is the first line on stderr; the rest is collected so that the CLI never blocks.
        line = self.cli.stderr.readline()
        self.stderr_lines = []
        self.drain = threading.Thread(target=lambda: self.stderr_lines.extend(self.cli.stderr), daemon=True)
        self.drain.start()
        found = re.search(r"live view: (http://\S+)", line)
        self.assertTrue(found, f"no live view URL on stderr: {line!r}")
        url = found.group(1)
        deadline = time.monotonic() + 60
        while True:  # the camera is still from here on: one frame, no more until a move
            try:
                with urllib.request.urlopen(url + "frame.png", timeout=5) as r:
                    if r.status == 200 and r.read(8) == b"\x89PNG\r\n\x1a\n":
                        return url
            except OSError:
                pass
            self.assertLess(time.monotonic(), deadline, "the CLI published no frame in 60 s")
            time.sleep(0.1)

    def stop_cli(self):
        if self.cli.poll() is None:
            self.cli.send_signal(signal.SIGINT)
            try:
                self.cli.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self.cli.kill()
                self.cli.wait()
        self.drain.join(timeout=10)
        if not self.drain.is_alive():
            self.cli.stderr.close()

    def wait_for(self, browser, predicate, seconds):
        """The first PIXELS value that satisfies predicate within `seconds`, else None."""
        deadline = time.monotonic() + seconds
        while True:
            pixels = browser.evaluate(PIXELS)
            if pixels and predicate(pixels):
                return pixels
            if time.monotonic() > deadline:
                return None
            time.sleep(0.05)

    def test_first_frame_shows_at_once_and_a_drag_turns_the_view(self):
        url = self.start_live_view()
        browser = Chromium(width=WIDTH + 160, height=HEIGHT + 160)
        try:
            browser.call("Page.enable")
            opened = time.monotonic()
            browser.call("Page.navigate", url=url)
            first = self.wait_for(browser, lambda p: True, 2.0)
            self.assertIsNotNone(first, "the first frame was not displayed within 2 s of opening the page "
                                        f"(image state: {browser.evaluate(self.IMAGE_STATE)})")
            shown_after = time.monotonic() - opened
            self.assertEqual((first["width"], first["height"]), (WIDTH, HEIGHT))
            self.assertGreater(first["colours"], 50, "a real render (shaded surface on a background)")
            if SCREENSHOT:
                shot = browser.call("Page.captureScreenshot", format="png")
                with open(SCREENSHOT, "wb") as f:
                    f.write(base64.b64decode(shot["data"]))
            # The camera stays still: the page keeps showing that frame.
            time.sleep(0.5)
            self.assertEqual(browser.evaluate(PIXELS)["hash"], first["hash"])

            # The page has the CLI's camera before it can turn it.
            deadline = time.monotonic() + 10
            while browser.evaluate("cam") is None:
                self.assertLess(time.monotonic(), deadline, "the page never got the camera from /camera")
                time.sleep(0.05)
            start = browser.evaluate("cam")
            # Drag across the image: pointer events from real mouse input turn the camera.
            box = browser.evaluate("(() => { const r = document.getElementById('view').getBoundingClientRect();"
                                   " return [r.left, r.top, r.width, r.height]; })()")
            x, y = box[0] + box[2] / 2, box[1] + box[3] / 2
            mouse = dict(button="left", clickCount=1)
            browser.call("Input.dispatchMouseEvent", type="mouseMoved", x=x, y=y)
            browser.call("Input.dispatchMouseEvent", type="mousePressed", x=x, y=y, buttons=1, **mouse)
            for step in range(1, 11):
                browser.call("Input.dispatchMouseEvent", type="mouseMoved", x=x + 12 * step, y=y + 2 * step,
                             buttons=1, button="left")
                time.sleep(0.02)
            browser.call("Input.dispatchMouseEvent", type="mouseReleased", x=x + 120, y=y + 20, buttons=0, **mouse)
            turned = self.wait_for(browser, lambda p: p["hash"] != first["hash"], 10.0)
            self.assertIsNotNone(turned, "the displayed image did not change after the drag")
            self.assertEqual((turned["width"], turned["height"]), (WIDTH, HEIGHT))
            camera = browser.evaluate("cam")
            # 120 px right and 20 down at 0.3 degrees per pixel.
            self.assertAlmostEqual(camera["azimuth"], start["azimuth"] - 0.3 * 120, delta=1e-6)
            self.assertAlmostEqual(camera["elevation"], start["elevation"] + 0.3 * 20, delta=1e-6)
            print(f"first frame displayed {shown_after:.3f} s after opening the page; "
                  f"{first['colours']} colours; the drag changed the image")
        finally:
            browser.close()
        self.stop_cli()
        self.assertEqual(self.cli.returncode, 0)
        with open(self.summary) as f:
            summary = json.load(f)
        self.assertGreaterEqual(summary["requests"], 2, "the drag's moves became requests")

    # An image pixel of the drawn geometry: the first one (row by row from the centre outwards)
    # whose colour differs from the top-left corner's (the background).
    GEOMETRY_PIXEL = """(() => {
      const img = document.getElementById('view');
      const c = document.createElement('canvas');
      c.width = img.naturalWidth; c.height = img.naturalHeight;
      const g = c.getContext('2d'); g.drawImage(img, 0, 0);
      const d = g.getImageData(0, 0, c.width, c.height).data;
      const at = (x, y) => { const i = 4 * (y * c.width + x); return (d[i] << 16) | (d[i + 1] << 8) | d[i + 2]; };
      const bg = at(0, 0);
      for (let r = 0; r < Math.max(c.width, c.height) / 2; r += 2)
        for (let a = 0; a < 32; ++a) {
          const x = Math.round(c.width / 2 + r * Math.cos(a * Math.PI / 16));
          const y = Math.round(c.height / 2 + r * Math.sin(a * Math.PI / 16));
          if (x >= 0 && y >= 0 && x < c.width && y < c.height && Math.abs(at(x, y) - bg) > 0x030303) return [x, y];
        }
      return null; })()"""

    def test_a_click_on_the_geometry_moves_the_live_seeding_point(self):
        url = self.start_live_view(
            "kind=seed-surfaces dataset=builtin/converging_diverging point=-0.6,0.3,0 count=2 width=0.3 "
            "length=1.6 color-by=surface\n")
        browser = Chromium(width=WIDTH + 160, height=HEIGHT + 160)
        try:
            browser.call("Page.enable")
            browser.call("Page.navigate", url=url)
            first = self.wait_for(browser, lambda p: True, 10.0)
            self.assertIsNotNone(first, "no frame displayed")
            deadline = time.monotonic() + 10
            while browser.evaluate("cam") is None:
                self.assertLess(time.monotonic(), deadline, "the page never got the camera from /camera")
                time.sleep(0.05)
            pixel = browser.evaluate(self.GEOMETRY_PIXEL)
            self.assertIsNotNone(pixel, "the seeded surfaces are drawn")
            box = browser.evaluate("(() => { const r = document.getElementById('view').getBoundingClientRect();"
                                   " return [r.left, r.top, r.width, r.height]; })()")
            x = box[0] + (pixel[0] + 0.5) * box[2] / WIDTH
            y = box[1] + (pixel[1] + 0.5) * box[3] / HEIGHT
            mouse = dict(button="left", clickCount=1)
            browser.call("Input.dispatchMouseEvent", type="mouseMoved", x=x, y=y)
            browser.call("Input.dispatchMouseEvent", type="mousePressed", x=x, y=y, buttons=1, **mouse)
            browser.call("Input.dispatchMouseEvent", type="mouseReleased", x=x, y=y, buttons=0, **mouse)
            moved = self.wait_for(browser, lambda p: p["hash"] != first["hash"], 30.0)
            self.assertIsNotNone(moved, "the view did not change after the click")
            picked = [l for l in self.stderr_lines if "point of interest" in l]
            self.assertTrue(picked, f"the click picked no point: {self.stderr_lines}")
        finally:
            browser.close()
        self.stop_cli()
        self.assertEqual(self.cli.returncode, 0)
        with open(self.summary) as f:
            summary = json.load(f)
        recomputed = [f for f in summary["per_frame"] if f["recomputed"]]
        self.assertGreaterEqual(len(recomputed), 2, "the first seeding and the one at the clicked point")

    IMAGE_STATE = ("(() => { const i = document.getElementById('view');"
                   " return i ? {complete: i.complete, naturalWidth: i.naturalWidth} : 'no image'; })()")


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
