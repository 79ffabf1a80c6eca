#!/usr/bin/env bash
# The firmware stage of scripts/test.sh: cross-builds the STM32F405 images (scripts/firmware-build.sh) and runs
# the end-to-end tests against the plant-in-the-loop image on an emulated board (tests/firmware/, QEMU
# netduinoplus2 through scripts/sea-qemu.sh): boot and INFO, a chirp with sea-chirp, an upload with readback,
# the watchdog stop (exact, and with sea-run killed), a y-limit fault, a chirp too slow for the IWDG refused, a
# chirp reference (followed sample by sample, and refused above Nyquist),
# QEMU stopped with a killed sea-qemu.sh. One test at a time: QEMU takes ~40 % of a
# core at 1 kHz, and the emulated device runs in real time, so tests in parallel would only compete for CPU.
#   scripts/test-firmware.sh [build dir of the host build, default build/ci]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/${SEA_PRESET:-ci}}
start=$(date +%s.%N)
SEA_HOST_BUILD="$build" bash scripts/firmware-build.sh
cmake --build "$build" --target sea_firmware_e2e_tests sea-chirp sea-run >/dev/null
# The tests in a process group of their own (job control on just for the start): whatever they started, the boards
# (sea-qemu.sh, QEMU) and the tools, goes with them when they fail, crash or this script is interrupted, and a
# test run that leaves anything behind fails.
set -m
SEA_FW_ELF="$PWD/build/firmware/sea-fw-plant.elf" "$build"/tests/firmware/sea_firmware_e2e_tests &
tests=$!
set +m
stop_group() {
  kill -TERM -- -"$tests" 2>/dev/null || return 0
  for _ in $(seq 50); do
    pgrep -g "$tests" >/dev/null || return 0
    sleep 0.1
  done
  kill -KILL -- -"$tests" 2>/dev/null || true
}
trap stop_group EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
status=0
wait "$tests" || status=$?
if left=$(pgrep -a -g "$tests"); then
  echo "test-firmware: the tests left processes running (stopped now):" >&2
  echo "$left" >&2
  ((status != 0)) || status=1
fi
((status == 0)) || exit "$status"
awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "test-firmware: %.1f s\n", b - a }'
