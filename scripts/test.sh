#!/usr/bin/env bash
# The test command: installs what is missing, configures and builds with warnings as errors, cross-builds the
# device core for a Cortex-M4F, and runs every CTest suite. Exits non-zero on any failure.
#   scripts/test.sh            all tests (unit + e2e)
#   SEA_PRESET=debug scripts/test.sh   the same under ASan + UBSan
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
preset=${SEA_PRESET:-ci}
jobs=${SEA_JOBS:-$(nproc)}
bash scripts/test-lint.sh "build/$preset" format  # clang-format-16 on every tracked C/C++ file
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j "$jobs"
python3 scripts/check-links.py "build/$preset"  # every target links what it includes, along ARCHITECTURE.md
bash scripts/cross-build-device.sh
ctest --preset "$preset" -j "$jobs" --timeout 300
bash scripts/test-firmware.sh "build/$preset"
bash scripts/test-install.sh "build/$preset"  # install, find_package consumer, .deb, man pages, completion
bash scripts/test-spec-client.sh
bash scripts/test-fuzz.sh
bash scripts/test-sanitize.sh
