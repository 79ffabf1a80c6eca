#!/usr/bin/env bash
# Emulated instructions per 1 kHz tick of the firmware's device core on the STM32F405, worst case and mean over
# whole activities driven by the real tools: the bench image (firmware/stm32f405/bench.hpp) under
# `qemu-system-arm -icount shift=0` (one instruction per virtual ns, counted by TIM5), a 20 s chirp with
# sea-chirp, sea-identify and sea-design on its log, then a 6 s ISMC + DOB run with sea-run (d = 200 at 1 s).
# Prints each activity's compute (chirp sample / controller step), encode (telemetry frame) and whole device
# tick against the budget of 20 000 instructions (12 % of a 168 MHz tick), and the double-precision soft-float
# routines (__aeabi_d*) the tick path still calls.
#   scripts/bench-firmware.sh [host build dir with the tools, default build/ci]
# SEA_BENCH_DESIGN=configs/design-recommended.json runs the recommended design (the Kalman ESO and its jump
# detector) instead of the paper's; SEA_BENCH_REFERENCE=chirp:0.5,0.5,5,4 gives the run that --reference (default:
# the controller's scenario); SEA_BENCH_FRICTION=15 adds a Coulomb friction of 15 (u units) to the identified
# model, so the design switches the device's friction feed-forward on and the run measures its path.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/ci}
bin=$build/apps
SEA_HOST_BUILD="$build" bash scripts/firmware-build.sh >/dev/null
cmake --build "$build" --target sea-chirp sea-identify sea-design sea-run >/dev/null
work=$(mktemp -d "${TMPDIR:-/tmp}/sea-fw-bench.XXXXXX")
prio=()
if chrt -f 10 true 2>/dev/null; then prio=(chrt -f 10); fi
if setpriv --pdeathsig TERM true 2>/dev/null; then prio=(setpriv --pdeathsig TERM "${prio[@]}"); fi
qemu_pid=
trap '[[ -z $qemu_pid ]] || { kill "$qemu_pid" 2>/dev/null || true; wait "$qemu_pid" 2>/dev/null || true; }; rm -rf "$work"' EXIT
"${prio[@]}" qemu-system-arm -M netduinoplus2 -nographic -monitor none -serial pty -icount shift=0 \
  -semihosting-config enable=on,target=native -kernel build/firmware/sea-fw-bench.elf \
  >"$work/bench.out" 2>"$work/qemu.err" </dev/null &  # QEMU prints the PTY on stdout, semihosting on stderr here
qemu_pid=$!
pty=
for _ in $(seq 300); do
  pty=$(cat "$work/qemu.err" "$work/bench.out" | grep -o -m1 '/dev/pts/[0-9]*' || true)
  [[ -n $pty ]] && break
  sleep 0.05
done
[[ -n $pty ]] || { echo "bench-firmware: QEMU did not start: $(cat "$work/qemu.err")" >&2; exit 4; }
# A tool that fails says why before the work directory goes.
tool() {
  local out=$1
  shift
  "$@" >"$out" 2>&1 || { local rc=$?; echo "bench-firmware: $(basename "$1") failed (exit $rc):" >&2; cat "$out" >&2; exit "$rc"; }
}
tool "$work/chirp.txt" "$bin"/sea-chirp/sea-chirp --port "$pty" --config configs/chirp.json --duration-s 20 \
  -o "$work/chirp.csv" --force --quiet
tool "$work/identify.txt" "$bin"/sea-identify/sea-identify "$work/chirp.csv" -o "$work/model.json"
if [[ -n ${SEA_BENCH_FRICTION:-} ]]; then
  # The emulated float plant has no friction, so its model has none: give the model a Coulomb level (u units) so
  # that the design switches the device's friction feed-forward on and its path is on the measured tick.
  /usr/bin/python3 - "$work/model.json" "$SEA_BENCH_FRICTION" <<'PY'
import json, sys
path, fc = sys.argv[1], float(sys.argv[2])
m = json.load(open(path))
m["friction"] = {"model": "coulomb", "coulomb_positive": fc, "coulomb_negative": fc, "stiction": 0,
                 "stribeck_velocity": 0, "decision": "bench-firmware: SEA_BENCH_FRICTION"}
json.dump(m, open(path, "w"), indent=2)
PY
fi
tool "$work/design.txt" "$bin"/sea-design/sea-design "$work/model.json" --config "${SEA_BENCH_DESIGN:-configs/design.json}" \
  -o "$work/controller.json"
ref=()
[[ -z ${SEA_BENCH_REFERENCE:-} ]] || ref=(--reference "$SEA_BENCH_REFERENCE")
"$bin"/sea-run/sea-run --port "$pty" "$work/controller.json" "${ref[@]}" -o "$work/run.csv" --force --quiet \
  >"$work/run.txt" 2>&1 || true
sleep 0.2
cat "$work/bench.out" "$work/qemu.err" | grep '^bench:' > "$work/bench.txt" || true
cat "$work/bench.txt"
awk '/^bench: (chirp|run) ticks / {
  for (i = 1; i <= NF; ++i) if ($i == "device") { w = $(i + 2); break }
  printf "bench-firmware: %s: worst device tick %d instructions = %.1f %% of the 20000 budget (%.2f %% of a 168 MHz 1 kHz tick)\n",
    $2, w, 100 * w / 20000, 100 * w / 168000 }' "$work/bench.txt"
# Which functions reachable from the tick call double-precision helpers (static: from the image's disassembly).
arm-none-eabi-objdump -d --no-show-raw-insn -C build/firmware/sea-fw-plant.elf |
  awk '/^[0-9a-f]+ <.*>:$/ { fn = substr($0, index($0, "<") + 1); sub(/>:$/, "", fn) }
       /bl.*<__aeabi_d|bl.*<__aeabi_[lu]*[id]2d|bl.*<__aeabi_d2/ { c = $0; sub(/.*</, "", c); sub(/>.*/, "", c); calls[fn] = calls[fn] " " c }
       END { for (f in calls) {
               if (f ~ /^__aeabi|^(ceil|floor|ldexp|scalbn|llround)$/) continue
               tick = f ~ /chirp_value|ChirpGenerator::value|SweepPhase::(cycles_q64|sine)|to_seconds|tick_running|tick_exciting|reference_value|ReferenceGenerator::value|Device::tick|FloatPlant::(advance|measure|apply)/
               print "bench-firmware: double helpers " (tick ? "ON THE TICK PATH" : "at a command or boot") " in " f ":" calls[f] } }' |
  sort
