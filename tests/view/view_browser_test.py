#!/usr/bin/python3
"""The view in a real browser: Debian's headless Chromium driven by Selenium (chromium, chromium-driver,
python3-selenium; run with /usr/bin/python3, whose site-packages hold python3-selenium).

  /usr/bin/python3 tests/view/view_browser_test.py BUILD_DIR WORK_DIR [--screenshots DATA_DIR]

1. sea-run --port sim --view: the page loads without console errors and shows the samples as they arrive
   (#sample-count grows); a request without the token, or with a foreign Host, is refused (403).
2. sea-sim on a PTY (real time, 1 kHz) and sea-run --view: the stop button stops the run: the log ends
   "stopped from the view: STOP acknowledged", sea-run exits 130, and the device logged at most 100 samples
   (100 ms at 1 kHz) after the click.
   A device fault (a y limit on a PTY run) shows the banner with the fault's name; sea-run exits 5.
3. sea-view WORK_DIR: the report page draws the identify, design and run files without console errors.
Prints one line per check and the figures; exits 1 if any check failed.
"""

import http.client
import json
import os
import re
import subprocess
import sys
import time
import urllib.parse

from selenium import webdriver
from selenium.webdriver.chrome.options import Options
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By

FAILS = []


def check(ok, what):
    print(("view-browser: ok: " if ok else "view-browser: FAIL: ") + what, flush=True)
    if not ok:
        FAILS.append(what)


def start_tool(argv, log_path):
    """Starts a tool whose stderr prints 'TOOL: view: URL'; returns (process, url)."""
    err = open(log_path, "w+")
    p = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=err)
    deadline = time.time() + 20
    while time.time() < deadline:
        err.seek(0)
        m = re.search(r": view: (http://\S+)", err.read())
        if m:
            return p, m.group(1)
        if p.poll() is not None:
            break
        time.sleep(0.02)
    err.seek(0)
    raise RuntimeError(f"{argv[0]} printed no view URL: {err.read()}")


def status_of(url, target, host=None):
    u = urllib.parse.urlsplit(url)
    c = http.client.HTTPConnection(u.hostname, u.port, timeout=5)
    c.putrequest("GET", target, skip_host=True)
    c.putheader("Host", host or u.netloc)
    c.endheaders()
    return c.getresponse().status


def browser(nice=False):
    """Headless Chromium; with nice, it runs at the lowest CPU priority (nice 19), so that on a loaded machine
    it takes the CPU the real-time processes (the virtual SEA, the tool) leave, as a desktop's browser would."""
    o = Options()
    o.binary_location = "/usr/bin/chromium"
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1280,1400"):
        o.add_argument(a)
    o.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = "/usr/bin/chromedriver"
    if nice:
        wrapper = os.path.join(os.environ.get("TMPDIR", "/tmp"), f"sea-view-nice-chromedriver-{os.getpid()}")
        with open(wrapper, "w", encoding="utf-8") as f:
            f.write('#!/bin/sh\nexec nice -n 19 /usr/bin/chromedriver "$@"\n')
        os.chmod(wrapper, 0o755)
        driver = wrapper
    return webdriver.Chrome(service=Service(driver), options=o)


def save_small_png(d, path):
    """A screenshot for the README, reduced to a 64-colour palette (the plots have few colours) if PIL is there."""
    d.save_screenshot(path)
    try:
        from PIL import Image
        Image.open(path).convert("RGB").quantize(colors=64).save(path, optimize=True)
    except ImportError:
        pass


def console_errors(d):
    return [e for e in d.get_log("browser") if e["level"] == "SEVERE"]


def count(d):
    return int(d.find_element(By.ID, "sample-count").text or 0)


def wait_for(fn, timeout_s, poll_s=0.02):
    end = time.time() + timeout_s
    while time.time() < end:
        if fn():
            return True
        time.sleep(poll_s)
    return False


def main():
    build, work = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    shots = sys.argv[sys.argv.index("--screenshots") + 1] if "--screenshots" in sys.argv else None
    apps = os.path.join(build, "apps")
    runs = os.path.join(work, "..", "test-view-runs")  # this test's own logs, outside the report's directory
    os.makedirs(runs, exist_ok=True)
    controller = os.path.join(work, "controller.json")
    d = browser()
    procs = []
    try:
        # ---- 1. --port sim: the page, the samples as they arrive, the refusals -----------------------------------
        run, url = start_tool([f"{apps}/sea-run/sea-run", "--port", "sim", controller, "--duration-s", "0",
                               "-o", f"{runs}/sim.csv", "--force", "--quiet", "--view"], f"{runs}/sim.txt")
        procs.append(run)
        u = urllib.parse.urlsplit(url)
        check(status_of(url, "/") == 403, "a request without the token is refused (403)")
        check(status_of(url, "/ws") == 403, "a WebSocket request without the token is refused (403)")
        check(status_of(url, "/?" + u.query, host=f"rebound.example:{u.port}") == 403,
              "a request with the token but a foreign Host header is refused (403)")
        check(status_of(url, "/?" + u.query) == 200, "the URL the tool printed is served (200)")
        d.get(url)
        check(wait_for(lambda: count(d) > 0, 10), "the page shows samples of the --port sim run")
        c1 = count(d)
        time.sleep(1.0)
        c2 = count(d)
        check(c2 > c1, f"#sample-count grows as samples arrive ({c1} -> {c2} in 1 s)")
        errs = console_errors(d)
        check(not errs, "the live page loads without console errors" + (f": {errs}" if errs else ""))
        d.find_element(By.ID, "stop").click()
        rc = run.wait(30)
        check(rc == 130, f"the stop button ends the --port sim run (exit {rc}, 130 expected)")

        # ---- 2. a PTY run in real time: the stop button within 100 ms -----------------------------------------
        sim = subprocess.Popen([f"{apps}/sea-sim/sea-sim", "--config", "configs/sim.json"], stdout=subprocess.PIPE,
                               stderr=subprocess.DEVNULL, text=True)
        procs.append(sim)
        pty = sim.stdout.readline().strip()
        log = f"{runs}/pty.csv"
        run, url = start_tool([f"{apps}/sea-run/sea-run", "--port", pty, controller, "--duration-s", "60",
                               "-o", log, "--force", "--quiet", "--view"], f"{runs}/pty.txt")
        procs.append(run)
        d.get(url)
        check(wait_for(lambda: count(d) > 2000, 20), "the page shows the PTY run's samples")
        time.sleep(1.0)
        if shots:
            save_small_png(d, os.path.join(shots, "view_live.png"))
        t_click = time.time()
        d.find_element(By.ID, "stop").click()
        ended = wait_for(lambda: "# end:" in open(log, encoding="utf-8", errors="replace").read(), 10, 0.002)
        t_end = time.time()
        rc = run.wait(30)
        page_click_s = d.execute_script("return window.seaStopClickMs") / 1000.0
        page_last_t = d.execute_script("return window.seaStopLastT")
        with open(log, encoding="utf-8") as f:
            lines = f.read().splitlines()
        end_line = next((line for line in lines if line.startswith("# end:")), "")
        last_t = max(float(line.split(",")[1]) for line in lines if line[:1].isdigit())
        check(ended and "stopped from the view: STOP acknowledged" in end_line,
              f"the PTY run's log ends with the view's STOP ('{end_line}')")
        check(rc == 130, f"sea-run exits 130 after the view's stop (exit {rc})")
        # The stop in device time: the device's last sample against the device time at the click, which is the
        # newest sample the page had plus how long before the click that frame arrived (a frame's own transport,
        # up to 33 ms, makes this estimate early, so the figure is an upper bound). The wall time from the click
        # to the log's end line adds the STATS read and the summary after STOP's acknowledgement.
        frame_age_ms = d.execute_script("return window.seaStopFrameAgeMs")
        stop_ms = 1000 * (last_t - page_last_t) - frame_age_ms
        check(stop_ms <= 100, f"the stop button stops the device within 100 ms: its last sample {stop_ms:.0f} ms "
              "(device time) after the click")
        print(f"view-browser: figure: click -> the log's end line (STOP acknowledged, STATS read, log closed) "
              f"{1000 * (t_end - page_click_s):.0f} ms wall; WebDriver click -> the page's handler "
              f"{1000 * (page_click_s - t_click):.0f} ms (the browser's input latency on this machine)", flush=True)
        sim.terminate()
        sim.wait(5)

        # ---- 2b. a fault on a PTY run: the banner names it -----------------------------------------------------
        with open("configs/sim.json", encoding="utf-8") as f:
            cfg = json.load(f)
        cfg["device"]["y_max"] = 0.1           # the d = 200 step drives y to about 0.22: a y limit fault
        cfg["disturbance"]["start_s"] = 3.0    # late enough for the page to be open
        with open(f"{runs}/fault-sim.json", "w", encoding="utf-8") as f:
            json.dump(cfg, f)
        sim = subprocess.Popen([f"{apps}/sea-sim/sea-sim", "--config", f"{runs}/fault-sim.json"],
                               stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        procs.append(sim)
        pty = sim.stdout.readline().strip()
        run, url = start_tool([f"{apps}/sea-run/sea-run", "--port", pty, controller, "--duration-s", "10",
                               "-o", f"{runs}/fault.csv", "--force", "--quiet", "--view"], f"{runs}/fault.txt")
        procs.append(run)
        d.get(url)
        banner = d.find_element(By.ID, "fault-banner")
        shown = wait_for(lambda: banner.is_displayed() and "y limit" in banner.text, 15)
        check(shown, f"the page's banner names the device's fault ('{banner.text}')")
        rc = run.wait(30)
        check(rc == 5, f"sea-run exits 5 on the fault (exit {rc})")
        sim.terminate()
        sim.wait(5)

        # ---- 3. sea-view: the report page ---------------------------------------------------------------------
        view, url = start_tool([f"{apps}/sea-view/sea-view", work], f"{runs}/report.txt")
        procs.append(view)
        d.get(url)
        check(wait_for(lambda: d.find_element(By.TAG_NAME, "body").get_attribute("data-done") == "1", 60),
              "the report page draws the pipeline's files")
        shown = int(d.find_element(By.ID, "file-count").text or 0)
        failed = [h.text for h in d.find_elements(By.TAG_NAME, "h2") if h.text.startswith("could not draw")]
        check(shown >= 8 and not failed, f"{shown} files drawn, none failed" + (f": {failed}" if failed else ""))
        errs = console_errors(d)
        check(not errs, "the report page loads without console errors" + (f": {errs}" if errs else ""))
        titles = " ".join(h.text for h in d.find_elements(By.TAG_NAME, "h2"))
        for want in ("sea-identify: fit", "Bode", "sea-design: poles", "sea-run: the run against its prediction"):
            check(want in titles, f"the report shows '{want}'")
        if shots:
            d.set_window_size(1280, 1000)
            save_small_png(d, os.path.join(shots, "view_report.png"))
        view.terminate()
        check(view.wait(10) == 0, "sea-view ends with 0 on SIGTERM")
    finally:
        d.quit()
        for p in procs:
            if p.poll() is None:
                p.kill()
                p.wait()
    print(f"view-browser: {len(FAILS)} failed" if FAILS else "view-browser: all checks passed")
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
