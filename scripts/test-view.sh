#!/usr/bin/env bash
# The web view in a real browser (tests/view/view_browser_test.py, headless Chromium through Selenium): a
# small pipeline on the in-process virtual SEA writes what the report page reads (chirp -> identify ->
# design -> run, each with its plot data), then the live page, the stop button on a PTY run, the refusals
# and the report page are checked. The C++ side (403s, frames, a stalled client) is in ctest
# (tests/apps/live_view_test.cpp).
#   scripts/test-view.sh [BUILD_DIR] [--screenshots DIR]     (default build/ci; about 40 s)
# Needs chromium, chromium-driver and python3-selenium (scripts/deps.sh); /usr/bin/python3 is Debian's, the
# one python3-selenium is installed for (a pyenv python3 first on PATH is not).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/ci}
shift || true
apps=$build/apps
work=$build/test-view
rm -rf "$work" "$build/test-view-runs" && mkdir -p "$work"
quiet() { "$@" >"$work/step.txt" 2>&1 || { cat "$work/step.txt" >&2; echo "test-view: failed: $*" >&2; exit 1; }; }
quiet "$apps/sea-chirp/sea-chirp" --port sim -o "$work/chirp.csv" --quiet
quiet "$apps/sea-identify/sea-identify" "$work/chirp.csv" -o "$work/model.json" --plot-dir "$work/identify"
quiet "$apps/sea-design/sea-design" "$work/model.json" -o "$work/controller.json" --plot-dir "$work/design"
quiet "$apps/sea-run/sea-run" --port sim "$work/controller.json" -o "$work/run.csv" --plot-dir "$work/run" --quiet
/usr/bin/python3 tests/view/view_browser_test.py "$build" "$work" "$@"
