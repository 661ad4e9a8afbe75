#!/usr/bin/env bash
# Installs what is needed, builds, and runs every test with ctest (unit, golden, e2e).
# Usage: bash deploy/test.sh [extra ctest arguments, e.g. -L unit]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$here/deploy/setup.sh" --test-packages
cd "$here"
ctest --test-dir build --output-on-failure -j 2 --timeout 300 "$@"
