#!/usr/bin/env python3
"""The Rust a newcomer needs, stated truly: the `rust-version` of both packages is the highest
that any crate of their dependency tree declares (default features), the README and
python/README state it, and the README states the higher one the `polars` feature needs.

Our own code is held to that version by clippy's `incompatible_msrv` lint, which `make lint`
runs with -D warnings (it refuses a standard-library API stabilised after `rust-version`).
Run: python3 tests/toolchain/check.py (make msrv)."""
import json
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]


def version(text):
    return tuple(int(p) for p in text.split(".")[:2])


def host():
    """This machine's target triple (`rustc -vV`): the dependency tree is the one built here."""
    out = subprocess.run(["rustc", "-vV"], check=True, capture_output=True, text=True).stdout
    return next(l.split(":", 1)[1].strip() for l in out.splitlines() if l.startswith("host:"))


def floor(package, features, undeclared=None):
    """The highest rust_version declared in `package`'s normal and build dependency closure on
    this platform (a crate only another platform builds is not counted); the crates that declare
    none are added to `undeclared`."""
    meta = json.loads(
        subprocess.run(
            ["cargo", "metadata", "--format-version", "1", "--locked",
             "--filter-platform", host(), *features],
            cwd=ROOT, check=True, capture_output=True, text=True,
        ).stdout
    )
    packages = {p["id"]: p for p in meta["packages"]}
    nodes = {n["id"]: n for n in meta["resolve"]["nodes"]}
    root = next(i for i, p in packages.items() if p["name"] == package and p["source"] is None)
    seen, todo = set(), [root]
    while todo:
        node = todo.pop()
        if node in seen:
            continue
        seen.add(node)
        for dep in nodes[node]["deps"]:
            if any(k["kind"] in (None, "build") for k in dep["dep_kinds"]):
                todo.append(dep["pkg"])
    declared = [
        (version(packages[i]["rust_version"]), packages[i]["name"], packages[i]["version"])
        for i in seen - {root}
        if packages[i]["rust_version"]
    ]
    if undeclared is not None:
        undeclared.update(
            f"{packages[i]['name']} {packages[i]['version']}"
            for i in seen - {root}
            if not packages[i]["rust_version"]
        )
    return max(declared)


def declared(manifest):
    text = (ROOT / manifest).read_text()
    return version(re.search(r'^rust-version = "([0-9.]+)"', text, re.M).group(1))


def main():
    failures = []
    undeclared = set()
    default = floor("aerostat", [], undeclared)
    polars = floor("aerostat", ["--features", "polars"])
    python = floor("aerostat-python", [])
    show = lambda v: ".".join(map(str, v))
    for manifest, need in [("Cargo.toml", default), ("python/Cargo.toml", max(default, python))]:
        have = declared(manifest)
        if have != need[0]:
            failures.append(
                f"{manifest}: rust-version {show(have)}, but {need[1]} {need[2]} declares "
                f"{show(need[0])}: set it to {show(need[0])}"
            )
    readme = (ROOT / "README.md").read_text()
    for phrase in [f"{show(default[0])} or newer", f"{show(polars[0])} or newer", "declare none"]:
        if phrase not in readme:
            failures.append(f"README.md does not say \"{phrase}\"")
    if f"{show(max(default, python)[0])} or newer" not in (ROOT / "python/README.md").read_text():
        failures.append(f"python/README.md does not say \"{show(max(default, python)[0])} or newer\"")
    print(
        f"toolchain: default build needs Rust {show(default[0])} ({default[1]} {default[2]}), "
        f"--features polars {show(polars[0])} ({polars[1]} {polars[2]}), "
        f"the Python package {show(max(default, python)[0])}; "
        f"{len(undeclared)} crates of the default build declare no rust-version (not counted): "
        + ", ".join(sorted(undeclared))
    )
    for f in failures:
        print(f"toolchain: {f}", file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
