#!/usr/bin/env python3
"""sea.identify against sea-identify's in-process time, on the issue's 60 500-sample log (issue 22: within 10 %).

Runs BUILD/tests/bench/identify_speed (which writes the log, a 60 s chirp 0.1-20 Hz at 1 kHz through the paper
plant with 5 % noise, and prints the median CPU and wall ms of identify() on it), then times sea.identify on the
same file the same way: the median over repeats of the CPU time (user + system, this process) and the wall time
of one call. The Python call does more than identify(): the keywords parsed by sea-identify's CLI11 flags, the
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


def once():
    c0, w0 = time.process_time(), time.perf_counter()
    sea.identify(log)
    return 1e3 * (time.process_time() - c0), 1e3 * (time.perf_counter() - w0)


once()  # warm (page faults, first-call caches), as the C++ bench's first run is
runs = [once() for _ in range(repeats)]
py_cpu_ms = statistics.median(r[0] for r in runs)
py_wall_ms = statistics.median(r[1] for r in runs)
print(f"sea.identify vs identify() in-process, {len(log)} samples, median of {repeats} runs")
print(f"  {'':34s} {'CPU ms':>9s} {'wall ms':>9s}")
print(f"  {'identify() (C++, identify_speed)':34s} {cli_cpu_ms:9.2f} {cli_wall_ms:9.2f}")
print(f"  {'sea.identify(log) (Python)':34s} {py_cpu_ms:9.2f} {py_wall_ms:9.2f}")
ratio = py_cpu_ms / cli_cpu_ms
print(f"  overhead: {100 * (ratio - 1):+.1f} % CPU, {100 * (py_wall_ms / cli_wall_ms - 1):+.1f} % wall "
      f"(aim, issue 22: within 10 %)")
