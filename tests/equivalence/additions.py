#!/usr/bin/env python3
"""Check that two runs of tests/equivalence/run.sh differ only by added fields:

    python3 tests/equivalence/additions.py OLD_DIR NEW_DIR [FIELD ...]

Every JSON output of NEW_DIR with the named fields removed wherever they occur, every CSV
output without those columns (`#` comment lines kept) and every Parquet output without them
(pyarrow) must equal OLD_DIR's exactly (default fields: the 3-D placement of issue 26,
east_m, north_m, bearing_deg); every other output must have the same checksum. Prints which
fields each file gained. Exits 1 on any other difference.
"""
import csv, hashlib, io, json, sys
from pathlib import Path

old, new = Path(sys.argv[1]), Path(sys.argv[2])
added_fields = set(sys.argv[3:]) or {"east_m", "north_m", "bearing_deg"}


def strip(v, seen):
    if isinstance(v, dict):
        out = {}
        for k, x in v.items():
            if k in added_fields:
                seen.add(k)
            else:
                out[k] = strip(x, seen)
        return out
    if isinstance(v, list):
        return [strip(x, seen) for x in v]
    return v


def drop_csv(text, seen):
    """`text` without the added columns (comment lines as they are)."""
    lines = text.splitlines(keepends=True)
    comments = [l for l in lines if l.startswith("#")]
    rows = list(csv.reader(l for l in lines if not l.startswith("#")))
    if not rows:
        return text
    keep = [k for k, name in enumerate(rows[0]) if name not in added_fields]
    seen.update(name for name in rows[0] if name in added_fields)
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    for r in rows:
        w.writerow([r[k] for k in keep])
    return "".join(comments) + out.getvalue()


bad = 0
for f in sorted(p for p in new.iterdir() if p.name != "sha256"):
    o = old / f.name
    if not o.exists():
        print(f"{f.name}: new output")
        continue
    seen = set()
    if f.suffix == ".json":
        same = json.loads(o.read_text()) == strip(json.loads(f.read_text()), seen)
    elif f.suffix == ".csv":
        same = o.read_text() == drop_csv(f.read_text(), seen)
    elif f.suffix == ".parquet":
        import pyarrow.parquet as pq
        a, b = pq.read_table(o), pq.read_table(f)
        gained = [c for c in b.column_names if c in added_fields and c not in a.column_names]
        seen.update(gained)
        same = a.equals(b.drop_columns(gained))
    else:
        same = hashlib.sha256(o.read_bytes()).digest() == hashlib.sha256(f.read_bytes()).digest()
    what = f"identical once {', '.join(sorted(seen))} are removed" if seen else "identical"
    print(f"{f.name}: {what if same else 'DIFFERENT'}")
    bad += not same
sys.exit(1 if bad else 0)
