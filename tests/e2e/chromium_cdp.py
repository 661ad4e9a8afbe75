"""A headless Chromium driven over the DevTools protocol on a pipe (--remote-debugging-pipe):
the browser reads commands from fd 3 and writes answers and events to fd 4, each message one
JSON object ended by a NUL byte. Standard library only (no WebSocket needed)."""
import fcntl
import json
import os
import select
import shutil
import subprocess
import tempfile
import time

CHROMIUM = "/usr/bin/chromium"


class CdpError(RuntimeError):
    pass


class Chromium:
    """One headless browser with one page; call(method, **params) runs a command on the page."""

    def __init__(self, binary: str = CHROMIUM, width: int = 800, height: int = 600):
        if not os.access(binary, os.X_OK):
            raise CdpError(f"{binary} is missing: install Debian's chromium (deploy/setup.sh --test-packages)")
        self._profile = tempfile.mkdtemp(prefix="clearflow-chromium-")
        to_browser_r, self._to_browser = os.pipe()
        self._from_browser, from_browser_w = os.pipe()

        def child_fds():
            # The protocol's fixed descriptors in the browser process. Moved out of the way first:
            # a pipe may already be fd 3 or 4, and dup2 onto itself would keep close-on-exec.
            r = fcntl.fcntl(to_browser_r, fcntl.F_DUPFD, 10)
            w = fcntl.fcntl(from_browser_w, fcntl.F_DUPFD, 10)
            os.dup2(r, 3)
            os.dup2(w, 4)

        args = [binary, "--headless=new", "--no-sandbox", "--disable-gpu", "--remote-debugging-pipe",
                f"--user-data-dir={self._profile}", f"--window-size={width},{height}", "--no-first-run",
                "--no-default-browser-check", "--disable-extensions", "--disable-background-networking",
                "--disable-sync", "--mute-audio", "about:blank"]
        self._process = subprocess.Popen(args, preexec_fn=child_fds, close_fds=False,
                                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(to_browser_r)
        os.close(from_browser_w)
        self._buffer = b""
        self._next_id = 0
        self.events = []  # (method, params, sessionId) of every event seen
        try:
            self._session = None
            targets = self.call("Target.getTargets", timeout=30, session=False)["targetInfos"]
            page = next(t for t in targets if t["type"] == "page")
            self._session = self.call("Target.attachToTarget", targetId=page["targetId"], flatten=True,
                                      session=False)["sessionId"]
        except Exception:
            self.close()
            raise

    def _send(self, message: dict):
        data = json.dumps(message).encode() + b"\0"
        while data:
            data = data[os.write(self._to_browser, data):]

    def _read_message(self, deadline: float):
        while b"\0" not in self._buffer:
            left = deadline - time.monotonic()
            if left <= 0:
                raise CdpError("no answer from chromium in time")
            ready, _, _ = select.select([self._from_browser], [], [], left)
            if ready:
                chunk = os.read(self._from_browser, 1 << 16)
                if not chunk:
                    raise CdpError(f"chromium closed the pipe (exit status {self._process.poll()})")
                self._buffer += chunk
        message, _, self._buffer = self._buffer.partition(b"\0")
        return json.loads(message)

    def call(self, method: str, timeout: float = 10, session: bool = True, **params):
        """The command's result on the page's session (session=False: on the browser)."""
        self._next_id += 1
        message = {"id": self._next_id, "method": method, "params": params}
        if session and self._session:
            message["sessionId"] = self._session
        self._send(message)
        deadline = time.monotonic() + timeout
        while True:
            answer = self._read_message(deadline)
            if answer.get("id") == self._next_id:
                if "error" in answer:
                    raise CdpError(f"{method}: {answer['error']}")
                return answer.get("result", {})
            if "method" in answer:
                self.events.append((answer["method"], answer.get("params", {}), answer.get("sessionId")))

    def evaluate(self, expression: str, timeout: float = 10):
        """The value of a JavaScript expression in the page (awaited when it is a promise)."""
        result = self.call("Runtime.evaluate", timeout=timeout, expression=expression, returnByValue=True,
                           awaitPromise=True)
        if "exceptionDetails" in result:
            raise CdpError(f"{expression}: {result['exceptionDetails']}")
        return result["result"].get("value")

    def close(self):
        if self._process.poll() is None:
            try:
                self._send({"id": 0, "method": "Browser.close", "params": {}})
                self._process.wait(timeout=10)
            except (OSError, subprocess.TimeoutExpired):
                self._process.kill()
                self._process.wait()
        for fd in (self._to_browser, self._from_browser):
            try:
                os.close(fd)
            except OSError:
                pass
        shutil.rmtree(self._profile, ignore_errors=True)
