#!/usr/bin/env bash
# Installs sea-toolchain and uses it as a user and another project would, from a finished build (scripts/test.sh
# calls it after the build):
#   1. cmake --install into a temporary prefix; tests/consumer configures against it (find_package), builds and
#      identifies G(s) from data/chirp_paper.csv through sea::identify and sea::io;
#   2. scripts/package.sh makes the .deb files of the same build; they are unpacked into a scratch root
#      (dpkg -x) and checked: file names, Depends, sea-identify --version, man pages with EXIT STATUS, the
#      tools finding the shipped configs from an empty folder, find_package against the unpacked root, and
#      python3-sea-toolchain's sea_toolchain imported from the unpacked /usr/lib/python3/dist-packages;
#   3. bash completion, loaded the way bash-completion loads it (lazily, by command name), completes every
#      flag each tool's --help lists, serial ports and `sim` after --port, and files by extension.
#   scripts/test-install.sh [BUILD_DIR]     (default build/ci)
set -euo pipefail
cd "$(dirname "$0")/.."
src=$PWD
build=$(realpath "${1:-build/ci}")
tools=(sea-sim sea-chirp sea-identify sea-design sea-run sea-view)
tmp=$build/test-install  # inside the build: fixed paths, so ccache can reuse the consumer's compile
rm -rf "$tmp" && mkdir -p "$tmp"
trap 'rm -rf "$tmp"' EXIT
fails=0
pass() { echo "test-install: ok: $*"; }
fail() { echo "test-install: FAIL: $*" >&2; fails=$((fails + 1)); }
check() {  # check <what> <command...>: runs the command, passes or fails
  local what=$1
  shift
  if "$@" >"$tmp/check.out" 2>&1; then pass "$what"; else fail "$what"; sed 's/^/    /' "$tmp/check.out" >&2; fi
}
version=$(sed -n 's/^CMAKE_PROJECT_VERSION:STATIC=//p' "$build/CMakeCache.txt")

# ---- 1. a temporary prefix and a consumer project -------------------------------------------------------------
prefix=$tmp/prefix
cmake --install "$build" --prefix "$prefix" >/dev/null
consumer() {  # consumer <prefix> <build dir> [build]: configures tests/consumer against <prefix>
  cmake -S "$src/tests/consumer" -B "$2" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$1" \
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF >"$2.log" 2>&1 || { cat "$2.log"; return 1; }
  if [[ ${3:-} == build ]]; then cmake --build "$2" >>"$2.log" 2>&1 || { cat "$2.log"; return 1; }; fi
}
check "consumer: find_package(sea_toolchain) in $prefix, build" consumer "$prefix" "$tmp/consumer" build
check "consumer: sea::identify identifies data/chirp_paper.csv as configs/sim.json's plant" \
  "$tmp/consumer/identify_chirp" "$src/data/chirp_paper.csv"
sed 's/^/    /' "$tmp/check.out"

# ---- 2. the Debian packages -----------------------------------------------------------------------------------
SEA_BUILD_DIR=$build SEA_DIST_DIR=$tmp/dist bash scripts/package.sh >"$tmp/package.log" 2>&1 ||
  { cat "$tmp/package.log"; fail "scripts/package.sh"; exit 1; }
arch=$(dpkg --print-architecture)
deb=$tmp/dist/sea-toolchain_${version}_${arch}.deb
dev=$tmp/dist/sea-toolchain-dev_${version}_${arch}.deb
check "package names: $(basename "$deb") and $(basename "$dev")" test -f "$deb" -a -f "$dev"
depends=$(dpkg-deb -f "$deb" Depends)
echo "    Depends: $depends"
check "Depends (dpkg-shlibdeps) names libc6, libstdc++6 and libnlopt0" \
  bash -c '[[ $1 == *"libc6 ("* && $1 == *"libstdc++6 ("* && $1 == *"libnlopt0 ("* ]]' _ "$depends"
root=$tmp/root
dpkg -x "$deb" "$root"
dpkg -x "$dev" "$root"
check "sea-identify --version from the unpacked .deb" \
  bash -c '[[ $("$1"/usr/bin/sea-identify --version) == "sea-identify $2" ]]' _ "$root" "$version"
for t in "${tools[@]}"; do
  page=$root/usr/share/man/man1/$t.1.gz
  check "man page $t.1 (NAME, OPTIONS, EXIT STATUS 0..130, FILES)" bash -c \
    'zcat "$1" | grep -q "^\.SH NAME" && zcat "$1" | grep -q "^\.SH OPTIONS" && zcat "$1" | grep -q "^\.SH \"EXIT STATUS\"" \
     && zcat "$1" | grep -q "^\.B 130" && zcat "$1" | grep -q "^\.SH FILES"' _ "$page"
done
# Every exit code the tools define is in the man pages' EXIT STATUS (apps/common/exit_codes.hpp is the one list).
for code in $(sed -n 's/^inline constexpr int kExit[A-Za-z]* = \([0-9]*\);.*/\1/p' apps/common/exit_codes.hpp); do
  grep -qx "\.B $code" cmake/man/sea-toolchain.h2m || fail "exit code $code of apps/common/exit_codes.hpp is not in cmake/man/sea-toolchain.h2m"
done
check "configs in /usr/share/sea-toolchain/configs" \
  test -f "$root/usr/share/sea-toolchain/configs/sim.json" -a -f "$root/usr/share/sea-toolchain/configs/chirp.json"
mkdir "$tmp/empty"
check "sea-chirp --port sim from an empty folder finds the package's sim.json" bash -c \
  'cd "$1" && "$2"/usr/bin/sea-chirp --port sim --duration-s 2 --quiet -o chirp.csv \
   && grep -qx "# sim_config: $2/usr/share/sea-toolchain/configs/sim.json" chirp.csv' _ "$tmp/empty" "$root"
mkdir -p "$tmp/override/configs" "$tmp/here/configs"
cp configs/sim.json "$tmp/override/configs/"
cp configs/sim.json "$tmp/here/configs/"
check "SEA_TOOLCHAIN_DATA_DIR overrides the package's configs" bash -c \
  'cd "$1" && SEA_TOOLCHAIN_DATA_DIR="$3" "$2"/usr/bin/sea-chirp --port sim --duration-s 2 --quiet -o chirp.csv --force \
   && grep -qx "# sim_config: $3/configs/sim.json" chirp.csv' _ "$tmp/empty" "$root" "$tmp/override"
check "configs/sim.json in the working folder comes first" bash -c \
  'cd "$1" && SEA_TOOLCHAIN_DATA_DIR="$3" "$2"/usr/bin/sea-chirp --port sim --duration-s 2 --quiet -o chirp.csv \
   && grep -qx "# sim_config: configs/sim.json" chirp.csv' _ "$tmp/here" "$root" "$tmp/override"
check "find_package(sea_toolchain) against the unpacked sea-toolchain-dev" consumer "$root/usr" "$tmp/consumer-deb"
# The Python package (when the build has it): python3-sea-toolchain installs it where Debian's Python looks.
if grep -q '^SEA_PYTHON:BOOL=ON' "$build/CMakeCache.txt"; then
  pydeb=$tmp/dist/python3-sea-toolchain_${version}_${arch}.deb
  check "package name: $(basename "$pydeb")" test -f "$pydeb"
  echo "    Depends: $(dpkg-deb -f "$pydeb" Depends 2>/dev/null)"
  dpkg -x "$pydeb" "$root"
  py_use() {  # py_use <site dir> <data dir>: imports sea_toolchain from there only, identifies, chirps on sim
    (cd "$tmp/empty" && PYTHONPATH=$1 SEA_TOOLCHAIN_DATA_DIR=$2 PYTHONNOUSERSITE=1 PYTHONDONTWRITEBYTECODE=1 \
      /usr/bin/python3 -c '
import sys, sea_toolchain as sea
assert sea.__file__.startswith(sys.argv[1]), sea.__file__
model = sea.identify(sys.argv[2])
with sea.Device("sim") as dev:
    log = dev.chirp(duration_s=2, force=True)
assert model.fit_percent > 90 and len(log) == 3000 and log.metadata["sim_config"].startswith(sys.argv[3])
' "$1" "$src/data/chirp_paper.csv" "$2")
  }
  check "import sea_toolchain from the unpacked .deb's /usr/lib/python3/dist-packages: identify, a sim chirp" \
    py_use "$root/usr/lib/python3/dist-packages" "$root/usr/share/sea-toolchain"
  check "import sea_toolchain from the install prefix's lib/python3/dist-packages" \
    py_use "$prefix/lib/python3/dist-packages" "$prefix/share/sea-toolchain"
fi

# ---- 3. bash completion ---------------------------------------------------------------------------------------
for t in "${tools[@]}"; do
  [[ -f $root/usr/share/bash-completion/completions/$t ]] || fail "no completion file for $t in the .deb"
done
mkdir -p "$tmp/files/plots"
touch "$tmp/files/chirp.csv" "$tmp/files/model.json" "$tmp/files/notes.txt"
cat >"$tmp/complete.sh" <<'EOF'
# complete <words...>: what bash-completion offers for the last word, one per line.
source /usr/share/bash-completion/bash_completion
compopt() { :; }  # only valid inside a real completion
complete_words() {
  COMP_WORDS=("$@")
  COMP_CWORD=$((${#COMP_WORDS[@]} - 1))
  COMP_LINE="$*"
  COMP_POINT=${#COMP_LINE}
  COMPREPLY=()
  __load_completion "$1" || { echo "no completion loaded for $1"; return 1; }
  local fn
  fn=$(complete -p "$1" | sed -n 's/.*-F \([^ ]*\) .*/\1/p')
  "$fn" "$1" "${COMP_WORDS[-1]}" "${COMP_WORDS[-2]}"
  printf '%s\n' "${COMPREPLY[@]}"
}
complete_words "$@"
EOF
comp() {  # bash-completion looks in $XDG_DATA_DIRS/bash-completion/completions; the tools are on PATH
  (cd "$tmp/files" && PATH="$root/usr/bin:$PATH" XDG_DATA_DIRS="$root/usr/share" bash "$tmp/complete.sh" "$@") || true
}
has() { grep -qx -- "$1" <<<"$2"; }
for t in "${tools[@]}"; do
  offered=$(comp "$t" -)
  missing=""
  # every flag --help lists: "  -o,--output TEXT  ..." -> -o --output
  for f in $("$root/usr/bin/$t" --help | grep -E '^\s+-' | awk '{print $1}' | tr ',' '\n'); do
    has "$f" "$offered" || missing+=" $f"
  done
  if [[ -z $missing ]]; then pass "completion offers every flag of $t --help"; else fail "completion of $t lacks$missing"; fi
done
out=$(comp sea-chirp --port "")
if has sim "$out" && ! grep -qv -e '^sim$' -e '^/dev/tty\(USB\|ACM\)' -e '^/dev/pts/[0-9]' <<<"$out"; then
  pass "sea-chirp --port <TAB>: sim and serial ports ($(echo $out))"
else fail "sea-chirp --port <TAB> gave: $out"; fi
out=$(comp sea-identify "")
if has chirp.csv "$out" && has plots "$out" && ! has model.json "$out" && ! has notes.txt "$out"; then
  pass "sea-identify <TAB>: .csv logs and folders"
else fail "sea-identify <TAB> gave: $out"; fi
out=$(comp sea-design --config "")
if has model.json "$out" && ! has chirp.csv "$out"; then pass "sea-design --config <TAB>: .json"
else fail "sea-design --config <TAB> gave: $out"; fi
out=$(comp sea-chirp -o "")
if has chirp.csv "$out" && ! has model.json "$out"; then pass "sea-chirp -o <TAB>: .csv"
else fail "sea-chirp -o <TAB> gave: $out"; fi
out=$(comp sea-design --switching s)
if [[ $(echo $out) == "sign saturation" ]]; then pass "sea-design --switching s<TAB>: its choices"
else fail "sea-design --switching s<TAB> gave: $out"; fi

if ((fails)); then
  echo "test-install: $fails check(s) failed" >&2
  exit 1
fi
echo "test-install: all checks passed"
