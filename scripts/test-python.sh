#!/usr/bin/env bash
# The sea_toolchain Python package's tests (tests/python/, pytest) against a build: every public function, the
# errors, equality with the tools' files on the same inputs, Device sessions on --port sim and a sea-sim PTY,
# Ctrl-C during a chirp. Debian's /usr/bin/python3 (with python3-numpy and python3-pytest), not a python3 first
# on PATH. About 10 s.
#   scripts/test-python.sh [BUILD_DIR] [PYTEST ARGS...]     (default build/${SEA_PRESET:-ci})
# Exits 0 when the tests pass, or when the build has no Python package (SEA_PYTHON=OFF: says so); 1 otherwise,
# also when pytest collected no test (its exit 5: a broken tree, not a pass).
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build/${SEA_PRESET:-ci}}"
shift || true
python=${SEA_PYTHON_EXECUTABLE:-/usr/bin/python3}
package="$build/apps/python"
if ! compgen -G "$package/sea_toolchain/_core*.so" >/dev/null; then
  if grep -q '^SEA_PYTHON:BOOL=OFF' "$build/CMakeCache.txt" 2>/dev/null; then
    echo "test-python: $build was configured with SEA_PYTHON=OFF: no Python package to test (skipped)"
    exit 0
  fi
  echo "test-python: no sea_toolchain extension in $package (build the target sea_python_core)" >&2
  exit 1
fi
if grep -q '^SEA_SANITIZE:BOOL=ON' "$build/CMakeCache.txt" 2>/dev/null; then
  echo "test-python: $build is sanitized (the interpreter would need libasan preloaded): skipped"
  exit 0
fi
status=0
PYTHONPATH="$(realpath "$package")" SEA_BUILD_DIR="$(realpath "$build")" PYTHONDONTWRITEBYTECODE=1 \
  "$python" -m pytest -q -p no:cacheprovider tests/python "$@" || status=$?
if ((status == 5)); then
  echo "test-python: pytest collected no tests in tests/python" >&2
  exit 1
fi
exit "$status"
