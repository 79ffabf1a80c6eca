#!/usr/bin/env bash
# Lint: (1) every tracked C/C++ file is formatted as .clang-format says (clang-format-16 --dry-run -Werror);
# (2) clang-tidy-16 with the repository's .clang-tidy over the src/ and apps/ translation units of a configured
# build's compile_commands.json (headers under src/ and apps/ included), in parallel; any warning fails, with
# a count per check and per directory. Exits non-zero on any finding.
#   scripts/test-lint.sh [BUILD_DIR] [format|tidy|all]     defaults: build/ci, all
# The tidy part needs a configured build (cmake --preset ci; CMAKE_EXPORT_COMPILE_COMMANDS is on); .clang-tidy
# says which checks it leaves out to fit the CI budget (README: the CI stage times).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/ci}
what=${2:-all}
jobs=${SEA_JOBS:-$(nproc)}
root=$PWD

lint_format() {
  local files
  mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h' '*.c')
  if [[ ${#files[@]} -eq 0 ]]; then
    echo "lint: git ls-files found no C/C++ files (run it in a git checkout of sea-toolchain)" >&2
    return 2
  fi
  if ! clang-format-16 --dry-run -Werror "${files[@]}"; then
    echo "lint: the files above are not formatted as .clang-format says; fix with: clang-format-16 -i FILE" >&2
    return 1
  fi
  echo "lint: clang-format-16: ${#files[@]} files formatted"
}

lint_tidy() {
  if [[ ! -f $build/compile_commands.json ]]; then
    echo "lint: $build/compile_commands.json not found: configure first (cmake --preset ci)" >&2
    return 2
  fi
  local log=$build/clang-tidy.log findings=$build/clang-tidy.findings
  # The build is GCC's: clang 16 spells C++23 -std=c++2b and does not know some of GCC's warning flags, and
  # libstdc++ 12 offers <expected> only to a compiler reporting __cpp_concepts >= 202002L, which clang 16
  # implements but does not report (see cmake/SeaTargets.cmake, SEA_FUZZ). -Wno-double-promotion: clang's
  # flags every float widened to double, also a lossless initialisation in host code (the tools print and sum
  # float telemetry in double); the build's GCC -Wdouble-promotion, for the host and the MCU, keeps guarding
  # float arithmetic that is promoted.
  # Each translation unit gets at most SEA_TIDY_TIMEOUT_S seconds (default 300; the slowest takes about 15 s):
  # clang-tidy once hung on one file under heavy load and could not be made to again; a hang must not hold the
  # CI. A unit that times out is named as not checked (a warning, not a finding).
  local bounded=$build/clang-tidy-bounded
  cat >"$bounded" <<'WRAPPER'
#!/usr/bin/env bash
timeout "${SEA_TIDY_TIMEOUT_S:-300}" clang-tidy-16 "$@"
rc=$?
if ((rc == 124)); then echo "lint: clang-tidy-16 timed out, not checked: ${*: -1}"; fi
exit "$rc"
WRAPPER
  chmod +x "$bounded"
  local start=$SECONDS
  run-clang-tidy-16 -clang-tidy-binary "$bounded" -p "$build" -j "$jobs" -quiet -header-filter="^$root/(src|apps)/" \
    -extra-arg=-std=c++2b -extra-arg=-Wno-unknown-warning-option -extra-arg=-Wno-macro-redefined \
    -extra-arg=-D__cpp_concepts=202002L -extra-arg=-Wno-double-promotion "^$root/(src|apps)/" >"$log" 2>&1 || true
  local secs=$((SECONDS - start))
  # One line per distinct finding (a header's finding is reported by every file that includes it).
  grep -E "^$root/[^ ]+:[0-9]+:[0-9]+: (warning|error): .* \[[^]]+\]$" "$log" | sort -u >"$findings" || true
  local n
  n=$(wc -l <"$findings")
  echo "lint: clang-tidy-16: $n findings in ${secs} s ($jobs jobs); full output in $log"
  grep -h '^lint: clang-tidy-16 timed out' "$log" | sort -u >&2 || true
  if ((n > 0)); then
    echo "  per check:"
    sed -E 's/.*\[([^]]+)\]$/\1/' "$findings" | sort | uniq -c | sort -rn
    echo "  per directory:"
    sed -E "s|^$root/||; s|/[^/]+:[0-9]+:[0-9]+:.*||" "$findings" | sort | uniq -c | sort -rn
    return 1
  fi
}

case $what in
  format) lint_format ;;
  tidy) lint_tidy ;;
  all)
    rc=0
    lint_format || rc=1
    lint_tidy || rc=1
    exit $rc
    ;;
  *)
    echo "usage: scripts/test-lint.sh [BUILD_DIR] [format|tidy|all]" >&2
    exit 2
    ;;
esac
