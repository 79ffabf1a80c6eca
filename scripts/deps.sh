#!/usr/bin/env bash
# Installs the Debian packages sea-toolchain needs, if any is missing (as root, or through sudo).
# Sourced by scripts/test.sh and scripts/quickstart.sh; safe to run again.
set -euo pipefail
SEA_PACKAGES=(cmake ninja-build g++ pkg-config libeigen3-dev libceres-dev libnlopt-cxx-dev libnlopt-dev
  libboost-dev libcli11-dev nlohmann-json3-dev libgtest-dev libgmock-dev googletest libbenchmark-dev gnuplot-nox
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm
  help2man dpkg-dev file bash-completion clang-16 libclang-rt-16-dev clang-format-16 clang-tidy-16
  python3-dev pybind11-dev python3-numpy python3-pytest python3-matplotlib
  libjs-chart.js chromium chromium-driver python3-selenium)
missing=()
for p in "${SEA_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "deps: installing ${missing[*]}" >&2
  sudo_cmd=()
  if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
