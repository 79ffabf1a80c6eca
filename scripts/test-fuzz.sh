#!/usr/bin/env bash
# Fuzzing stage of CI: builds the libFuzzer targets of tests/fuzz/ (clang, ASan + UBSan, only the layers they
# need, in build/fuzz) and runs each (SEA_JOBS at once, default one per core) from its seeds in
# tests/fuzz/corpus/<target>/. Any crash, sanitizer report or broken property fails the stage; the input that
# did it is kept in build/fuzz/artifacts/.
# The CI campaign has a fixed budget: a set number of inputs per target from a fixed libFuzzer seed, so a faster
# machine does not explore further than the campaigns that passed before the change landed. (libFuzzer is not
# strictly deterministic: two runs with one seed reach slightly different coverage. A finding is reproduced from
# the artifact it keeps.) The count per target is what it does in about 60 s of a CI run, 10^6 where faster.
# New ground is covered by longer campaigns by hand, with another seed or a time budget:
#   scripts/test-fuzz.sh                 every target, the CI campaign
#   scripts/test-fuzz.sh csv_reader      one target (name without _fuzz)
#   SEA_FUZZ_SEED=7 SEA_FUZZ_RUNS=-1 SEA_FUZZ_SECONDS=600 scripts/test-fuzz.sh device_receive   a longer campaign
# Clang >= 16: libstdc++ 12's <expected> does not compile with clang 14/15 (see cmake/SeaTargets.cmake).
set -euo pipefail
cd "$(dirname "$0")/.."
seed=${SEA_FUZZ_SEED:-1}
seconds=${SEA_FUZZ_SECONDS:-0}   # 0: no time limit, the count decides
jobs=${SEA_JOBS:-$(nproc)}
cxx=${SEA_FUZZ_CXX:-clang++-16}
build=build/fuzz
command -v "$cxx" >/dev/null || { echo "test-fuzz: $cxx not found (scripts/deps.sh installs clang-16)" >&2; exit 2; }

# The maximum input length per target: a few frames, one blob plus its drive bytes, a log or config of a few KB.
# Inputs per target in CI: at most 10^6, and about 60 s wall each in a fresh CI run on the 2-core machine (two
# targets at once beside nothing else). The JSON targets were cut to that from a run that took 85-145 s each
# (model_json 700000, controller_json 350000, chirp_config 10^6, sim_config 800000, design_config 600000).
# csv_reader also reads every input back from a file through read_csv (the file-level entry: a write, a stat, an
# open and a second parse per input): 100000 inputs took 8.6 s of CPU (6.2 user + 2.4 sys, 11 600/s), so 700000
# fill the ~60 s, down from 10^6 before that entry. output_file runs up to 24 file operations per input in a
# scratch directory on /dev/shm, each write checked against two snapshots of the directory: 50000 inputs took
# 46 s of CPU (25.6 user + 20.5 sys, about 1 100/s), so 60000 per CI run, far short of 10^6 (a file system
# call costs microseconds where a parse costs nanoseconds); longer campaigns by hand (SEA_FUZZ_SECONDS).
declare -A ci_runs=([frame_reader]=1000000 [device_receive]=100000 [controller_params]=1000000
  [csv_reader]=700000 [model_json]=350000 [controller_json]=150000 [chirp_config]=700000 [sim_config]=500000
  [design_config]=375000 [output_file]=60000)
declare -A max_len=([frame_reader]=512 [device_receive]=512 [controller_params]=1024 [csv_reader]=4096
  [model_json]=2048 [controller_json]=4096 [chirp_config]=1024 [sim_config]=1024 [design_config]=2048
  [output_file]=96)
targets=("$@")
if ((${#targets[@]} == 0)); then
  targets=(frame_reader device_receive controller_params csv_reader model_json controller_json chirp_config
    sim_config design_config output_file)
fi

start=$(date +%s)
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" \
  -DSEA_FUZZ=ON -DSEA_BUILD_TESTS=OFF -DSEA_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build" --target "${targets[@]/%/_fuzz}" -j "$jobs"
built=$(date +%s)
echo "test-fuzz: built ${#targets[@]} fuzzers in $((built - start)) s"

mkdir -p "$build/artifacts"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failed=()
# One target per core at a time (SEA_JOBS). exec/s per CPU second is the speed of the target itself; wall
# seconds depend on what else the machine runs.
run_one() {  # run_one TARGET: writes $work/TARGET.result "executions wall cpu rc"
  local t=$1 rc=0 t0 t1
  mkdir -p "$work/$t"
  t0=$(date +%s.%N)
  TIMEFORMAT=%U
  # New inputs go to the scratch corpus (first directory); the committed seeds are only read.
  { time "$build/tests/fuzz/${t}_fuzz" -runs="${SEA_FUZZ_RUNS:-${ci_runs[$t]}}" -seed="$seed" -max_total_time="$seconds" -max_len="${max_len[$t]}" \
      -print_final_stats=1 -artifact_prefix="$build/artifacts/${t}-" "$work/$t" "tests/fuzz/corpus/$t" \
      > "$work/$t.log" 2>&1 || rc=$?; } 2> "$work/$t.cpu"
  t1=$(date +%s.%N)
  local execs
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/$t.log" | tail -1)
  echo "${execs:-?} \
$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }') $(tail -1 "$work/$t.cpu") $rc" > "$work/$t.result"
}
for t in "${targets[@]}"; do
  [[ -d tests/fuzz/corpus/$t ]] || { echo "test-fuzz: no seeds in tests/fuzz/corpus/$t" >&2; exit 2; }
done
for t in "${targets[@]}"; do
  while (( $(jobs -rp | wc -l) >= jobs )); do wait -n || true; done
  run_one "$t" &
done
wait
printf '%-18s %10s %7s %7s %12s %6s %s\n' target executions wall_s cpu_s exec/cpu_s crash "new inputs"
for t in "${targets[@]}"; do
  read -r execs wall cpu rc < "$work/$t.result"
  rate=$(awk -v n="${execs:-0}" -v s="$cpu" 'BEGIN { printf "%.0f", (s > 0 ? n / s : 0) }')
  printf '%-18s %10s %7s %7s %12s %6s %s\n' "$t" "${execs:-?}" "$wall" "$cpu" "$rate" \
    "$([[ $rc == 0 ]] && echo 0 || echo 1)" "$(find "$work/$t" -type f | wc -l)"
  if [[ $rc != 0 ]]; then
    failed+=("$t")
    grep -E "ERROR|SUMMARY|fuzz property failed|Test unit written" "$work/$t.log" | head -20 >&2 || tail -20 "$work/$t.log" >&2
  fi
done
echo "test-fuzz: ${#targets[@]} targets in $(( $(date +%s) - start )) s (build $((built - start)) s)"
if ((${#failed[@]})); then
  echo "test-fuzz: FAILED: ${failed[*]} (reproduce: $build/tests/fuzz/<target>_fuzz $build/artifacts/<file>)" >&2
  exit 1
fi
