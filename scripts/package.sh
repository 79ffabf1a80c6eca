#!/usr/bin/env bash
# Builds the Debian packages of sea-toolchain into dist/:
#   sea-toolchain_<version>_<arch>.deb      the five tools, configs, firmware image(s), man pages, completion
#   sea-toolchain-dev_<version>_<arch>.deb  headers, static libraries, the CMake package
#   python3-sea-toolchain_<version>_<arch>.deb  the sea_toolchain Python package (when the build has it:
#                                           SEA_PYTHON, on when pybind11 and python3-numpy are installed)
# Install with `sudo apt install ./dist/sea-toolchain_*.deb` (apt resolves the Depends).
#   bash scripts/package.sh                       configures and builds build/package (release, warnings as
#                                                 errors, no tests), then runs cpack -G DEB
#   SEA_BUILD_DIR=build/ci bash scripts/package.sh   packages an existing build instead (built first if stale)
#   SEA_DIST_DIR=DIR                              where the .deb files go (default dist/)
#   SEA_FIRMWARE_IMAGES="a.bin;b.hex"             firmware files to ship in /usr/share/sea-toolchain/firmware/
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
jobs=${SEA_JOBS:-$(nproc)}
dist=$(realpath -m "${SEA_DIST_DIR:-dist}")
build=${SEA_BUILD_DIR:-}
if [[ -z $build ]]; then
  build=build/package
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSEA_WARNINGS_AS_ERRORS=ON \
    -DSEA_BUILD_TESTS=OFF -DSEA_BUILD_BENCHMARKS=OFF -DCMAKE_INSTALL_PREFIX=/usr >/dev/null
fi
if [[ -n ${SEA_FIRMWARE_IMAGES:-} ]]; then
  cmake "$build" -DSEA_FIRMWARE_IMAGES="$SEA_FIRMWARE_IMAGES" >/dev/null
fi
cmake --build "$build" -j "$jobs"
mkdir -p "$dist"
(cd "$build" && cpack -G DEB -B "$dist" >/dev/null)
rm -rf "$dist/_CPack_Packages"
for deb in "$dist"/*.deb; do
  echo "$deb: $(dpkg-deb -f "$deb" Package Version Architecture | tr '\n' ' ')"
done
