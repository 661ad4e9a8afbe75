"""When may a Python e2e test skip for want of a renderer? (The twin of tests/renderer_requirement.h.)

Only when the server says it has no renderer (its message starts "this server has no EGL
renderer"), never for any other UNAVAILABLE; and never under CLEARFLOW_REQUIRE_RENDERER=1 (CI),
where the same condition fails the test with the server's EGL error.

main() runs a module's tests and exits 77 when any test was skipped (ctest's SKIP_RETURN_CODE, so
a skip shows as skipped instead of passed), 1 on a failure, 0 when all passed.
"""
import os
import sys
import unittest

NO_RENDERER_MESSAGE = "this server has no EGL renderer"
SKIP_RETURN_CODE = 77


def renderer_required():
    return os.environ.get("CLEARFLOW_REQUIRE_RENDERER") == "1"


def says_no_renderer(message):
    return NO_RENDERER_MESSAGE in (message or "")


def skip_without_renderer(test, message):
    """Skips `test` (or fails it under CLEARFLOW_REQUIRE_RENDERER=1) when `message` says the
    server has no renderer; returns False otherwise, so the caller re-raises the error."""
    if not says_no_renderer(message):
        return False
    if renderer_required():
        test.fail(f"CLEARFLOW_REQUIRE_RENDERER=1 but the server has no renderer: {message}")
    test.skipTest(f"no renderer: {message}")
    return True  # not reached


def main():
    program = unittest.main(argv=[sys.argv[0]], exit=False, verbosity=2)
    result = program.result
    if not result.wasSuccessful():
        sys.exit(1)
    if result.skipped:
        print(f"{len(result.skipped)} test(s) skipped", file=sys.stderr)
        sys.exit(SKIP_RETURN_CODE)
    sys.exit(0)
