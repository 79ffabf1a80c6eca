#!/usr/bin/env bash
# Figures for the web view (issue 24): link statistics and host memory of three 60 s real-time chirps at
# 1 kHz over a sea-sim PTY: no view, the view with headless Chromium attached, the view with a WebSocket
# client that never reads (tests/view/view_figures.py). About 3.5 min.
#   scripts/bench-view.sh [BUILD_DIR [none|browser|stalled ...]]   (default build/ci, all three once)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/ci}
shift || true
exec /usr/bin/python3 tests/view/view_figures.py "$build" "$@"
