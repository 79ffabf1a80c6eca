#!/usr/bin/env bash
# Cross-builds src/sea/device/ for a Cortex-M4F (-mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard) with
# Debian's gcc-arm-none-eabi and newlib, and prints the library's code and data size.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! ls src/sea/device/*.cpp >/dev/null 2>&1; then
  echo "cross-build-device: no device sources yet" >&2
  exit 0
fi
out=build/device-cross
cmake -S cmake/device-cross -B "$out" -G Ninja -DCMAKE_BUILD_TYPE=MinSizeRel \
  -DCMAKE_TOOLCHAIN_FILE="$PWD/cmake/arm-none-eabi.cmake" >/dev/null
cmake --build "$out"
echo "cross-build-device: Cortex-M4F build of sea_device OK"
arm-none-eabi-size -t "$out"/libsea_device_mcu.a | tail -n 1
