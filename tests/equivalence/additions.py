#!/usr/bin/env python3
"""Check that two runs of tests/equivalence/run.sh differ only by added JSON fields:

    python3 tests/equivalence/additions.py OLD_DIR NEW_DIR [FIELD ...]

Every JSON output of NEW_DIR, with the named fields removed wherever they occur (default: the
3-D placement of issue 26, east_m, north_m, bearing_deg), must equal OLD_DIR's exactly; every
other output must have the same checksum. Prints which fields each file gained. Exits 1 on any
other difference.
"""
import hashlib, json, sys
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


bad = 0
for f in sorted(p for p in new.iterdir() if p.name != "sha256"):
    o = old / f.name
    if not o.exists():
        print(f"{f.name}: new output")
        continue
    if f.suffix == ".json":
        seen = set()
        same = json.loads(o.read_text()) == strip(json.loads(f.read_text()), seen)
        what = f"identical once {', '.join(sorted(seen))} are removed" if seen else "identical"
    else:
        same = hashlib.sha256(o.read_bytes()).digest() == hashlib.sha256(f.read_bytes()).digest()
        what = "identical"
    print(f"{f.name}: {what if same else 'DIFFERENT'}")
    bad += not same
sys.exit(1 if bad else 0)
