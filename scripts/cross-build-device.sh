#!/usr/bin/env bash
# Cross-builds src/sea/device/ for a Cortex-M4F (-mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard) with
# Debian's gcc-arm-none-eabi and newlib, checks that the library references no heap, exception or RTTI
# symbol, links a minimal firmware image with it and prints the code and data sizes.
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
lib="$out"/libsea_device_mcu.a

# Symbols the library needs from outside itself must not include the heap (operator new/delete, malloc),
# exceptions (__cxa_*, unwinding) or RTTI (typeinfo).
forbidden='^(_Znw|_Zna|_Zdl|_Zda|malloc$|calloc$|realloc$|free$|__cxa_|_Unwind_|__gxx_personality|_ZTI|_ZTS)'
undefined=$(arm-none-eabi-nm -u "$lib" | awk 'NF == 2 { print $2 }' | sort -u)
defined=$(arm-none-eabi-nm --defined-only "$lib" | awk 'NF == 3 { print $3 }' | sort -u)
external=$(comm -23 <(echo "$undefined") <(echo "$defined"))
if bad=$(echo "$external" | grep -E "$forbidden"); then
  echo "cross-build-device: the device core references forbidden symbols:" >&2
  echo "$bad" >&2
  exit 1
fi
echo "cross-build-device: Cortex-M4F build of sea_device OK (no heap, exception or RTTI symbols)"
echo "cross-build-device: external symbols: $(echo "$external" | tr '\n' ' ')"
echo "cross-build-device: library (all objects, before dead-code removal):"
arm-none-eabi-size -t "$lib" | tail -n 1
echo "cross-build-device: minimal firmware image (one static Device, newlib-nano, --gc-sections):"
arm-none-eabi-size "$out"/sea_device_firmware
