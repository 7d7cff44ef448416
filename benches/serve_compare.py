"""Two `aerostat serve` binaries side by side: each request alternately to one and the other, so
that the machine's drift falls on both alike. Medians of --calls calls after 5 warm-up calls.

Usage: python3 benches/serve_compare.py OLD_BINARY NEW_BINARY [--db data/design.parquet]
       [--calls 120] [--keep-alive-old]
(--keep-alive-old: one kept-alive connection to the old server, as tiny_http served it.)
"""

from __future__ import annotations

import argparse
import http.client
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ENDPOINTS = [
    "/api/flags",
    "/api/profile?length_m=1000",
    "/api/ascent",
    "/api/query?x_m=4000&h_m=4000",
    "/api/map?x_m=4000&h_m=4000",
]


def start(binary: str, db: str) -> tuple[subprocess.Popen, int]:
    work = tempfile.mkdtemp(prefix="aerostat-serve-compare-")
    p = subprocess.Popen([str(Path(binary).resolve()), "serve", "--port", "0", "--db", db], stdout=subprocess.PIPE,
                         stderr=subprocess.DEVNULL, text=True, cwd=work)
    url = p.stdout.readline().split("serve: ", 1)[1].split(" ", 1)[0]
    return p, int(url.rstrip("/").rsplit(":", 1)[1])


def call(port: int, target: str, conn: http.client.HTTPConnection | None) -> float:
    c = conn or http.client.HTTPConnection("127.0.0.1", port)
    t0 = time.perf_counter()
    c.request("GET", target)
    r = c.getresponse()
    r.read()
    assert r.status == 200, (target, r.status)
    return (time.perf_counter() - t0) * 1e3


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--db", default=str(ROOT / "data" / "design.parquet"))
    ap.add_argument("--calls", type=int, default=120)
    ap.add_argument("--keep-alive-old", action="store_true")
    a = ap.parse_args()
    db = str(Path(a.db).resolve())
    (old, po), (new, pn) = start(a.old, db), start(a.new, db)
    try:
        print(f"{'request':<40} {'old ms':>8} {'new ms':>8}")
        for t in ENDPOINTS:
            kept = http.client.HTTPConnection("127.0.0.1", po) if a.keep_alive_old else None
            xs, ys = [], []
            for _ in range(a.calls + 5):
                xs.append(call(po, t, kept))
                ys.append(call(pn, t, None))
            print(f"{t:<40} {statistics.median(xs[5:]):8.2f} {statistics.median(ys[5:]):8.2f}")
    finally:
        old.terminate()
        new.terminate()


if __name__ == "__main__":
    main()
