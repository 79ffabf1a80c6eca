#!/usr/bin/env python3
"""sea.identify against sea-identify's in-process time, on the issue's 60 500-sample log (issue 22: within 10 %).

Runs BUILD/tests/bench/identify_speed (which writes the log, a 60 s chirp 0.1-20 Hz at 1 kHz through the paper
plant with 5 % noise, and prints the median CPU and wall ms of identify() on it), then times sea.identify on the
same file, interleaved with identify_signals() alone timed in C++ in this process (sea-identify's in-process
work: the identify() call and its error mapping), so that the machine's load falls on both alike: the median and
the minimum over repeats of the CPU time (user + system, this process). The Python call does more than identify(): the keywords parsed by sea-identify's CLI11 flags, the
arrays copied into the library's vectors, model.json's document and the report text.

  PYTHONPATH=build/ci/apps/python /usr/bin/python3 tests/bench/python_identify_bench.py [BUILD_DIR] [REPEATS]
"""

import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
build = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build", "ci"))
repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 15
sys.path.insert(0, os.path.join(build, "apps", "python"))
import sea_toolchain as sea  # noqa: E402

bench = os.path.join(build, "tests", "bench", "identify_speed")
out = subprocess.run([bench, str(repeats)], capture_output=True, text=True, check=True).stdout
m = re.search(r"identify\(\) \(all of the above, delay auto\)\s+([\d.]+)\s+([\d.]+)", out)
if not m:
    sys.exit(f"python_identify_bench: no identify() line in the output of {bench}:\n{out}")
cli_cpu_ms, cli_wall_ms = float(m.group(1)), float(m.group(2))
csv = os.path.join(tempfile.gettempdir(), "sea_identify_speed", "chirp_60s.csv")
log = sea.read_log(csv)


def _core_cpu(est):
    return sea._core._identify_cpu_ms(est, [])


def once():
    c0, w0 = time.process_time(), time.perf_counter()
    sea.identify(log)
    return 1e3 * (time.process_time() - c0), 1e3 * (time.perf_counter() - w0)


est = (log.t, log.u, log.y, log.seq if len(log.seq) else None, log.lines, log.path)
sea.identify(log)  # warm (page faults, first-call caches), as the C++ bench's first run is
# Interleaved in one process, so that the machine's load drifts over both alike: identify_signals() alone, timed
# in C++ (sea-identify's in-process work), and the whole sea.identify call.
cpp, py = [], []
for _ in range(repeats):
    cpp.append(_core_cpu(est))
    py.append(once())
print(f"sea.identify vs identify() in-process, {len(log)} samples, {repeats} runs each, interleaved")
print(f"  {'':40s} {'CPU ms median':>14s} {'min':>8s} {'wall ms':>9s}")
print(f"  {'identify() in identify_speed (C++ bench)':40s} {cli_cpu_ms:14.2f} {'':>8s} {cli_wall_ms:9.2f}")
print(f"  {'identify_signals() in this process (C++)':40s} {statistics.median(cpp):14.2f} {min(cpp):8.2f}")
py_cpu = [r[0] for r in py]
print(f"  {'sea.identify(log) (Python)':40s} {statistics.median(py_cpu):14.2f} {min(py_cpu):8.2f} "
      f"{statistics.median(r[1] for r in py):9.2f}")
print(f"  overhead of sea.identify over identify_signals(): median {100 * (statistics.median(py_cpu) / statistics.median(cpp) - 1):+.1f} %, "
      f"min {100 * (min(py_cpu) / min(cpp) - 1):+.1f} % CPU (aim, issue 22: within 10 %)")
