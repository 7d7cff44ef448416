"""Shared fixtures: the CLI binary the Python answers are compared with, and small databases
built once per session (a coarse grid, so that the suite runs in seconds)."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest

import aerostat

ROOT = Path(__file__).resolve().parents[2]

# A coarse grid of the default diameters: 74 diameters × 41 lengths, built in about a second.
SMALL_GRID = dict(d_max_m=10.0, d_step_m=0.1, length_samples=41)
SMALL_GRID_FLAGS = ["--d-max-m", "10", "--d-step-m", "0.1", "--length-samples", "41"]


def _binary() -> Path:
    given = os.environ.get("AEROSTAT_BIN")
    if given:
        return Path(given)
    path = ROOT / "target" / "release" / "aerostat"
    # the binary of this checkout (cargo rebuilds it only if the sources changed)
    subprocess.run(["cargo", "build", "--release", "--quiet", "--bin", "aerostat"], cwd=ROOT, check=True)
    return path


@pytest.fixture(scope="session")
def cli():
    """Run the CLI: cli(args…) → (exit code, stdout, stderr)."""
    binary = _binary()

    def run(*args: str, cwd: Path | None = None) -> tuple[int, str, str]:
        p = subprocess.run([str(binary), *args], capture_output=True, text=True, cwd=cwd)
        return p.returncode, p.stdout, p.stderr

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    """The CLI's --json document of a command that succeeds."""

    def run(*args: str) -> object:
        code, out, err = cli(*args, "--json")
        assert code in (0, 1), err
        return json.loads(out)

    return run


@pytest.fixture(scope="session")
def small_db(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("db") / "small.parquet"
    summary = aerostat.build(path, **SMALL_GRID)
    assert summary["rows"] == 74 * 41 and summary["failed"] == 0
    return path


@pytest.fixture(scope="session")
def wind_db(tmp_path_factory) -> Path:
    """A wind-axis database over 2–4 m/s (3 speeds), D 3–10 m every 0.25 m, 21 lengths."""
    path = tmp_path_factory.mktemp("wind") / "wind.parquet"
    aerostat.build(path, d_min_m=3.0, d_max_m=10.0, d_step_m=0.25, length_samples=21, wind_m_per_s=(2, 4), wind_samples=3)
    return path
