"""`make bench-serve`: the latency of each `aerostat serve` API call (median and p99 over 200
sequential calls from one client; the server answers one request per connection, so each call
includes its TCP connect on loopback), and in headless Chromium the time from a parameter change
on the page to the redrawn ascent (30 changes).

Usage: python3 benches/serve.py [--binary target/release/aerostat] [--db data/design.parquet]
       [--calls 200] [--changes 30] [--no-browser]
"""

from __future__ import annotations

import argparse
import http.client
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

ENDPOINTS = [
    ("GET", "/api/flags", None),
    ("GET", "/api/ascent", None),
    ("GET", "/api/ascent?diameter_m=8.4164", None),
    ("GET", "/api/profile?length_m=1000", None),
    ("GET", "/api/verify?length_m=1000", None),
    ("GET", "/api/envelope?d_m=8.4164&l_m=6027.86&wind_m_per_s=1:8", None),
    ("GET", "/api/query?x_m=4000&h_m=4000", None),
    ("GET", "/api/query?x_m=2000&h_m=1500", None),
    ("GET", "/api/query?d_m=6&l_m=2000", None),
    ("GET", "/api/map?x_m=4000&h_m=4000", None),
    ("GET", "/api/design?wind_m_per_s=2:4&min_altitude_m=3000&max_drift_m=4500&max_stress_pa=90e6", None),
    ("POST", "/api/batch", b"id,drift_m,altitude_m\na,4000,4000\nb,2000,1500\n"),
    ("GET", "/api/plot/ascent?format=svg", None),
]


def percentile(xs: list[float], p: float) -> float:
    s = sorted(xs)
    return s[min(len(s) - 1, int(round(p / 100 * (len(s) - 1))))]


def api_latency(port: int, calls: int) -> None:
    print(f"API latency, {calls} sequential calls each, one client, a connection per call:")
    print(f"  {'request':<100} {'median ms':>10} {'p99 ms':>9} {'bytes':>9}")
    for method, target, body in ENDPOINTS:
        conn = http.client.HTTPConnection("127.0.0.1", port)
        times, size = [], 0
        for k in range(calls + 3):
            t0 = time.perf_counter()
            conn.request(method, target, body=body)
            r = conn.getresponse()
            data = r.read()
            dt = (time.perf_counter() - t0) * 1e3
            assert r.status == 200, (target, r.status, data[:200])
            if k >= 3:  # the first calls build the default wind database, warm caches
                times.append(dt)
            size = len(data)
        conn.close()
        print(f"  {method + ' ' + target:<100} {statistics.median(times):>10.2f} {percentile(times, 99):>9.2f} {size:>9}")


def page_redraw(url: str, changes: int) -> None:
    sys.path.insert(0, str(ROOT / "tests" / "browser"))
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys
    from selenium.webdriver.support.ui import WebDriverWait

    from conftest import CHROMEDRIVER, chrome_options

    options = chrome_options(webdriver)
    d = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    try:
        d.get(url)
        gen = lambda: d.execute_script("return document.getElementById('ascent-timing').dataset.generation || null")
        WebDriverWait(d, 30).until(lambda _: gen() is not None)
        total, request, server = [], [], []
        box = d.find_element(By.ID, "p-diameter_m")
        for k in range(changes):
            before = gen()
            box.send_keys(Keys.CONTROL, "a")
            box.send_keys(Keys.BACKSPACE)
            box.send_keys(f"{5 + (k % 10) * 0.5:g}")
            WebDriverWait(d, 30, poll_frequency=0.02).until(lambda _: gen() != before)
            ds = d.execute_script("return {...document.getElementById('ascent-timing').dataset}")
            total.append(float(ds["ms"]))
            request.append(float(ds["requestToRedrawMs"]))
            server.append(float(ds["serverMs"]))
    finally:
        d.quit()
    print(f"Page, {changes} diameter changes in headless Chromium (1280×800), ms:")
    print(f"  {'':<46} {'median':>8} {'p99':>8}")
    for name, xs in (("change → ascent redrawn (incl. 200 ms debounce)", total),
                     ("request sent → ascent redrawn", request),
                     ("of which the API call (fetch → JSON)", server)):
        print(f"  {name:<46} {statistics.median(xs):>8.1f} {percentile(xs, 99):>8.1f}")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--binary", default=str(ROOT / "target" / "release" / "aerostat"))
    ap.add_argument("--db", default=str(ROOT / "data" / "design.parquet"))
    ap.add_argument("--calls", type=int, default=200)
    ap.add_argument("--changes", type=int, default=30)
    ap.add_argument("--no-browser", action="store_true")
    a = ap.parse_args()
    work = tempfile.mkdtemp(prefix="aerostat-bench-serve-")  # where `design` builds its database
    p = subprocess.Popen([a.binary, "serve", "--port", "0", "--db", str(Path(a.db).resolve()),
                          "--seed-cache", str(Path(work) / "seeds")],
                         stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, cwd=work)
    try:
        line = p.stdout.readline()
        url = line.split("serve: ", 1)[1].split(" ", 1)[0]
        port = int(url.rstrip("/").rsplit(":", 1)[1])
        api_latency(port, a.calls)
        if not a.no_browser:
            page_redraw(url, a.changes)
    finally:
        p.terminate()
        p.wait()


if __name__ == "__main__":
    main()
