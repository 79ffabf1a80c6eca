#!/usr/bin/env bash
# The whole pipeline on the virtual SEA, end to end:
#   sea-sim (a virtual actuator on a pseudo-terminal) <- sea-chirp -> out/chirp.csv
#   sea-identify out/chirp.csv -> out/model.json
#   sea-design out/model.json -> out/controller.json
#   sea-run --port <pty> out/controller.json -> out/run.csv
# Installs what is missing, builds the release preset, writes everything to out/ and prints a short report.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
bin=build/release/apps
out=${SEA_OUT:-out}
mkdir -p "$out"
start=$(date +%s.%N)

# The virtual SEA on a PTY, sped up so the whole pipeline fits in well under two minutes.
"$bin"/sea-sim/sea-sim --config configs/sim.json --fast --seed 1 > "$out/sea-sim.stdout" 2> "$out/sea-sim.log" &
sim_pid=$!
trap 'kill "$sim_pid" 2>/dev/null || true; wait "$sim_pid" 2>/dev/null || true' EXIT
for _ in $(seq 100); do
  [[ -s "$out/sea-sim.stdout" ]] && break
  sleep 0.05
done
port=$(head -n 1 "$out/sea-sim.stdout")
[[ -n "$port" ]] || { echo "quickstart: sea-sim did not start (see $out/sea-sim.log)" >&2; exit 4; }
echo "== virtual SEA on $port"

echo "== sea-chirp: excite and log"
"$bin"/sea-chirp/sea-chirp --port "$port" --config configs/chirp.json -o "$out/chirp.csv" --force --quiet \
  --plot "$out/chirp.png"

echo "== sea-identify: fit G(s)"
"$bin"/sea-identify/sea-identify "$out/chirp.csv" -o "$out/model.json" --plot-dir "$out/identify"

if [[ -x "$bin"/sea-design/sea-design ]]; then
  echo "== sea-design: ISMC + DOB"
  "$bin"/sea-design/sea-design "$out/model.json" --config configs/design.json -o "$out/controller.json" \
    --plot-dir "$out/design"
fi

if [[ -x "$bin"/sea-run/sea-run ]]; then
  echo "== sea-run: upload, verify and run the loop with the paper's d = 200 disturbance"
  "$bin"/sea-run/sea-run --port "$port" "$out/controller.json" --duration-s 6 -o "$out/run.csv" \
    --plot-dir "$out/run" --quiet
fi

end=$(date +%s.%N)
awk -v a="$start" -v b="$end" -v o="$out" 'BEGIN { printf "== quickstart done in %.1f s; everything is in %s/\n", b - a, o }'
