#!/usr/bin/python3
"""Figures for the web view (issue 24): does the view cost the control link anything, and is the host tool's
memory bounded whatever the browser does? Three 60 s real-time chirps at 1 kHz (configs/chirp.json) over a
sea-sim PTY, each printing sea-chirp's sample count, the host's link counters and the device's STATS, and the
tool's peak and final resident memory (VmHWM, VmRSS from /proc):

  1. no view;
  2. --view with headless Chromium showing the page for the whole run (at nice 19: on a loaded 2-core machine
     a browser at normal priority starves the real-time virtual SEA itself, view or not);
  3. --view with a WebSocket client that completes the handshake and then never reads (4 kB receive window).

  /usr/bin/python3 tests/view/view_figures.py BUILD_DIR [none|browser|stalled ...]
      (default all three, about 3.5 min; scripts/bench-view.sh runs it; a mode named twice runs twice)
"""

import os
import re
import socket
import subprocess
import sys
import tempfile
import time
import urllib.parse

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))


def proc_kb(pid, key):
    try:
        with open(f"/proc/{pid}/status", encoding="utf-8") as f:
            m = re.search(rf"^{key}:\s+(\d+) kB", f.read(), re.M)
            return int(m.group(1)) if m else 0
    except OSError:
        return 0


def stalled_client(url):
    """Opens the page's WebSocket, completes the handshake, then never reads."""
    u = urllib.parse.urlsplit(url)
    s = socket.socket()
    s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
    s.connect((u.hostname, u.port))
    s.sendall((f"GET /ws?{u.query} HTTP/1.1\r\nHost: {u.netloc}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
               "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n").encode())
    head = s.recv(200)
    assert head.startswith(b"HTTP/1.1 101"), head
    return s


def run_chirp(build, tmp, name, mode):
    apps = os.path.join(build, "apps")
    sim = subprocess.Popen([f"{apps}/sea-sim/sea-sim", "--config", "configs/sim.json"], stdout=subprocess.PIPE,
                           stderr=subprocess.DEVNULL, text=True)
    pty = sim.stdout.readline().strip()
    argv = [f"{apps}/sea-chirp/sea-chirp", "--port", pty, "--config", "configs/chirp.json", "-o",
            f"{tmp}/{name}.csv", "--force"]
    if mode != "none":
        argv.append("--view")
    err_path = f"{tmp}/{name}.txt"
    err = open(err_path, "w+")
    p = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=err)
    keep = []
    driver = None
    if mode != "none":
        url = None
        for _ in range(500):
            err.seek(0)
            m = re.search(r": view: (http://\S+)", err.read())
            if m:
                url = m.group(1)
                break
            time.sleep(0.01)
        if mode == "browser":
            import view_browser_test
            driver = view_browser_test.browser(nice=True)
            driver.get(url)
        else:
            keep.append(stalled_client(url))
    hwm = rss = 0
    rss_at_10s = None
    t0 = time.time()
    while p.poll() is None:
        hwm = max(hwm, proc_kb(p.pid, "VmHWM"))
        rss = proc_kb(p.pid, "VmRSS") or rss
        if rss_at_10s is None and time.time() - t0 > 10:
            rss_at_10s = rss
        time.sleep(0.25)
    page_count = None
    if driver is not None:
        page_count = driver.find_element("id", "sample-count").text
        driver.quit()
    for s in keep:
        s.close()
    sim.terminate()
    sim.wait(5)
    err.seek(0)
    text = err.read()
    with open(f"{tmp}/{name}.csv", encoding="utf-8") as f:
        link = next((line.strip("# \n") for line in f if line.startswith("# link:")), "")
    logged = re.search(r"logged (\d+) samples .*?\((\d+) missing", text)
    print(f"view-figures: {name}: exit {p.returncode}; logged {logged.group(1) if logged else '?'} samples, "
          f"{logged.group(2) if logged else '?'} missing; {link}", flush=True)
    stats_line = next((line for line in text.splitlines() if line.startswith("sea-chirp: device:")), "")
    print(f"view-figures: {name}: STATS {stats_line.replace('sea-chirp: ', '')}", flush=True)
    for line in text.splitlines():
        if "error" in line or "warning" in line:
            print(f"view-figures: {name}: {line}", flush=True)
    extra = f"; the page received {page_count} samples" if page_count is not None else ""
    print(f"view-figures: {name}: memory: peak {hwm / 1024:.1f} MiB, at 10 s {(rss_at_10s or 0) / 1024:.1f} MiB, "
          f"at the end {rss / 1024:.1f} MiB{extra}", flush=True)


def main():
    build = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else "build/ci")
    names = {"none": "no-view", "browser": "view+browser", "stalled": "view+stalled-client"}
    modes = sys.argv[2:] or ["none", "browser", "stalled"]
    with tempfile.TemporaryDirectory() as tmp:
        for i, mode in enumerate(modes):
            run_chirp(build, tmp, f"{names[mode]}#{i + 1}", mode)


if __name__ == "__main__":
    main()
