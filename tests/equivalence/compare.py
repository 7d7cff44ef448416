#!/usr/bin/env python3
"""Compare two runs of tests/equivalence/run.sh output by value, for changes that are meant to
move numbers within their tolerances (a faster solver, a different root bracket):

    python3 tests/equivalence/compare.py OLD_DIR NEW_DIR

- design-rows.csv (the database): every value within 1e-9 relative, nulls and statuses equal;
- batch CSVs: the same ids, statuses and solution counts; exact answers still within 0.01 m of
  their targets with D within 1e-6 relative; nearest answers within 0.01 m of their old
  distance (prints the distribution);
- the ascent: H_max and L_max within 1e-6 relative.
Exits 1 on any violation. OLD_DIR is, e.g., a copy of target/equivalence from the commit before.
"""
import csv, json, math, statistics, sys
from pathlib import Path

old, new = Path(sys.argv[1]), Path(sys.argv[2])
failures = []


def rel(a, b):
    return abs(a - b) / max(abs(a), abs(b), 1e-300)


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(l for l in f if not l.startswith("#")))


def database():
    a, b = rows(old / "design-rows.csv"), rows(new / "design-rows.csv")
    if len(a) != len(b):
        failures.append(f"database: {len(a)} rows before, {len(b)} now")
        return
    worst = {}
    for k, (x, y) in enumerate(zip(a, b)):
        for c in x:
            if c == "status":
                if x[c] != y[c]:
                    failures.append(f"database row {k}: status {x[c]} vs {y[c]}")
                continue
            if (x[c] == "") != (y[c] == ""):
                failures.append(f"database row {k} {c}: null in one run only")
                continue
            if x[c] == "":
                continue
            p, q = float(x[c]), float(y[c])
            d = rel(p, q) if max(abs(p), abs(q)) > 1e-6 else abs(p - q)
            if d > worst.get(c, (0, 0))[0]:
                worst[c] = (d, k)
    for c, (d, k) in sorted(worst.items()):
        print(f"database {c:18s} max rel. difference {d:.2e} (row {k})")
        if d > 1e-9:
            failures.append(f"database {c}: {d:.2e} > 1e-9 at row {k}")


def batch(name):
    a, b = rows(old / name), rows(new / name)
    if len(a) != len(b):
        failures.append(f"{name}: {len(a)} rows before, {len(b)} now")
        return
    moved = []
    for k, (x, y) in enumerate(zip(a, b)):
        if (x["id"], x["status"], x["n_solutions"]) != (y["id"], y["status"], y["n_solutions"]):
            failures.append(f"{name} row {k}: {x['status']}/{x['n_solutions']} vs {y['status']}/{y['n_solutions']}")
            continue
        if y["status"] == "exact":
            if float(y["distance_m"]) > 0.01:
                failures.append(f"{name} row {k}: exact answer {y['distance_m']} m away")
            if rel(float(x["diameter_m"]), float(y["diameter_m"])) > 1e-6:
                failures.append(f"{name} row {k}: exact D {x['diameter_m']} vs {y['diameter_m']}")
        elif y["status"] == "nearest":
            d = float(y["distance_m"]) - float(x["distance_m"])
            moved.append(d)
            if abs(d) > 0.01:
                failures.append(f"{name} row {k}: nearest distance moved by {d:.4f} m")
    if moved:
        moved.sort()
        print(f"{name}: {len(a)} rows, statuses equal; nearest distance now − before: median "
              f"{statistics.median(moved):.1e} m, 99 % ≤ {moved[int(0.99 * (len(moved) - 1))]:.1e} m, "
              f"range [{moved[0]:.1e}, {moved[-1]:.1e}] m")


def ascent():
    a = json.loads((old / "ascent.json").read_text())["summary"]
    b = json.loads((new / "ascent.json").read_text())["summary"]
    for c in ("max_altitude_m", "max_length_m", "drift_at_max_length_m"):
        d = rel(a[c], b[c])
        print(f"ascent {c}: {a[c]} before, {b[c]} now ({d:.1e})")
        if d > 1e-6:
            failures.append(f"ascent {c}: {d:.1e} > 1e-6")
    print(f"ascent: {a['marches']} marches before, {b['marches']} now")


database()
for name in ("paper.csv", "example.csv", "targets-10k-results.csv"):
    batch(name)
ascent()
for f in failures[:40]:
    print("FAIL", f)
sys.exit(1 if failures else 0)
