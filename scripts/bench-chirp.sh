#!/usr/bin/env bash
# Figures for sea-chirp (issue 3): wall time to log a 60 s, 1 kHz chirp in-process (--port sim) and over a
# PTY from `sea-sim --fast`; samples lost over a PTY in real time at 921600 baud, and at 115200 baud for
# decimate 1..4. Uses the ideal paper plant (non-idealities do not change the link figures).
#
#   scripts/bench-chirp.sh [BUILD_DIR]      (default build/release; the tools must be built)
#
# Real-time runs take their chirp's length in wall time (10 s each here, ~1 min in all). The CPU cost of the
# virtual SEA and of the session alone (no CSV) is tests/bench/chirp_link_bench.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build/release}"
chirp="$build/apps/sea-chirp/sea-chirp"
sim="$build/apps/sea-sim/sea-sim"
for t in "$chirp" "$sim"; do
  [[ -x "$t" ]] || { echo "bench-chirp: $t is not built (cmake --build $build --target sea-chirp sea-sim)" >&2; exit 2; }
done
tmp="$(mktemp -d)"
sims=()
cleanup() { for p in "${sims[@]}"; do kill "$p" 2>/dev/null || true; done; rm -rf "$tmp"; }
trap cleanup EXIT
echo '{"format": "sea-sim", "version": 1}' > "$tmp/ideal.json"

start_sim() {  # start_sim ARGS... ; sets PTY
  "$sim" --config "$tmp/ideal.json" "$@" > "$tmp/sim.out" 2> "$tmp/sim.err" &
  sims+=($!)
  for _ in $(seq 200); do [[ -s "$tmp/sim.out" ]] && break; sleep 0.02; done
  PTY="$(head -n1 "$tmp/sim.out")"
}
stop_sim() { kill "${sims[-1]}" 2>/dev/null || true; wait "${sims[-1]}" 2>/dev/null || true; unset 'sims[-1]'; }

# run_chirp OUT ARGS... ; prints "<wall s> <cpu s of sea-chirp> <logged> <missing>"
run_chirp() {
  local out="$1"; shift
  /usr/bin/time -o "$tmp/time" -f "%e %U %S" \
    "$chirp" --config configs/chirp.json -o "$out" --force "$@" 2> "$tmp/chirp.err" || true
  local wall user sys logged missing
  read -r wall user sys < "$tmp/time"
  logged=$(sed -n 's/.*logged \([0-9]*\) samples.*/\1/p' "$tmp/chirp.err" | head -1)
  missing=$(sed -n 's/.*(\([0-9]*\) missing.*/\1/p' "$tmp/chirp.err" | head -1)
  echo "$wall $(echo "$user + $sys" | bc -l) ${logged:-?} ${missing:-?}"
}

echo "sea-chirp figures ($(nproc) cores, $(date -u +%FT%TZ))"
echo "(machine load now: $(cut -d' ' -f1-3 /proc/loadavg); wall times on a loaded machine are upper bounds)"
read -r w c n m < <(run_chirp "$tmp/a.csv" --port sim --sim-config "$tmp/ideal.json" --duration-s 60 --settle-s 0 --rate-hz 1000)
echo "60 s chirp at 1 kHz, --port sim:          ${w} s wall, ${c} s CPU  ($(echo "60 / $w" | bc -l | xargs printf '%.0f')x real time), $n samples, $m missing"
start_sim --fast
read -r w c n m < <(run_chirp "$tmp/b.csv" --port "$PTY" --duration-s 60 --settle-s 0 --rate-hz 1000)
echo "60 s chirp at 1 kHz, PTY sea-sim --fast:  ${w} s wall, ${c} s CPU in sea-chirp  ($(echo "60 / $w" | bc -l | xargs printf '%.0f')x real time), $n samples, $m missing"
stop_sim
start_sim --baud 921600
read -r w c n m < <(run_chirp "$tmp/c.csv" --port "$PTY" --duration-s 10 --settle-s 0 --rate-hz 1000)
echo "10 s chirp at 1 kHz, PTY real time, 921600 baud: $n samples logged, $m missing"
stop_sim
for d in 1 2 3 4; do
  start_sim --baud 115200
  read -r w c n m < <(run_chirp "$tmp/d$d.csv" --port "$PTY" --duration-s 10 --settle-s 0 --rate-hz 1000 --decimate "$d")
  echo "10 s chirp at 1 kHz, PTY real time, 115200 baud, --decimate $d: $n frames logged ($(( 1000 / d )) Hz), $m samples missing"
  stop_sim
done
