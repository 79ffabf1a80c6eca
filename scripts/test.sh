#!/usr/bin/env bash
# The test command: installs what is missing, checks the formatting, configures and builds with warnings as
# errors, runs clang-tidy on src/ and apps/, cross-builds the device core for a Cortex-M4F, and runs every CTest
# suite, the Python package's tests (tests/python) and the install, fuzz and sanitizer stages. Exits non-zero on
# any failure; prints each stage's wall seconds at the end (also when a stage fails).
#   scripts/test.sh            all tests (unit + e2e)
#   SEA_PRESET=debug scripts/test.sh   the same under ASan + UBSan
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
preset=${SEA_PRESET:-ci}
jobs=${SEA_JOBS:-$(nproc)}

stages=()
report() {
  ((${#stages[@]})) || return 0
  echo "test.sh: stage times (wall s):"
  printf '  %s\n' "${stages[@]}"
}
trap report EXIT
stage() {  # stage NAME COMMAND...: runs it, records its wall time
  local name=$1 t0=$SECONDS
  shift
  "$@"
  stages+=("$(printf '%-14s %5d' "$name" $((SECONDS - t0)))")
}

stage format bash scripts/test-lint.sh "build/$preset" format  # clang-format-16 on every tracked C/C++ file
stage configure cmake --preset "$preset" >/dev/null
stage build cmake --build --preset "$preset" -j "$jobs"
stage links python3 scripts/check-links.py "build/$preset"  # every target links what it includes
stage tidy bash scripts/test-lint.sh "build/$preset" tidy   # clang-tidy-16 with .clang-tidy, src/ and apps/
stage cross-build bash scripts/cross-build-device.sh
stage ctest ctest --preset "$preset" -j "$jobs" --timeout 300
stage python bash scripts/test-python.sh "build/$preset"  # tests/python: the sea_toolchain package (pytest)
stage view bash scripts/test-view.sh "build/$preset"  # the web view in headless Chromium
stage firmware bash scripts/test-firmware.sh "build/$preset"
stage install bash scripts/test-install.sh "build/$preset"  # install, consumer, .deb, man pages, completion
stage spec-client bash scripts/test-spec-client.sh
stage fuzz bash scripts/test-fuzz.sh
stage sanitize bash scripts/test-sanitize.sh
