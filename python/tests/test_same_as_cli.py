"""Every function's numbers equal the CLI's --json for the same inputs, to the last digit: the
whole document (plain fields and every table row) compared with ==, floats included."""

from __future__ import annotations

import json
import random

import numpy as np
import pandas as pd
import pytest

import aerostat

from conftest import SMALL_GRID_FLAGS


def assert_same(py: dict, cli: dict) -> None:
    assert py.keys() == cli.keys()
    for key in cli:
        assert py[key] == cli[key], key


def test_ascent_table1(cli_json):
    r = aerostat.ascent()
    assert_same(r.to_dict(), cli_json("ascent"))
    # against the authors' published run (HATASIM, segments: H_max 1052.18 m, printed to the
    # centimetre); the continuous method within the segments' O(K) error of it (tests/physics.rs)
    published = aerostat.ascent(method="segments").summary["max_altitude_m"]
    assert published == pytest.approx(1052.18, abs=0.005)
    assert r.summary["max_altitude_m"] == pytest.approx(1052.18, abs=0.05)
    assert len(r.path["altitude_m"]) == 131


@pytest.mark.parametrize(
    "kw, flags",
    [
        (dict(diameter_m=6.5, wind_speed_m_per_s=4.25), ["--diameter-m", "6.5", "--wind-speed-m-per-s", "4.25"]),
        (dict(model="paper", shear_exponent=0.14, payload_mass_kg=2), ["--model", "paper", "--shear-exponent", "0.14", "--payload-mass-kg", "2"]),
        (dict(method="segments", diameter_m=3.5), ["--method", "segments", "--diameter-m", "3.5"]),
    ],
)
def test_ascent_other_designs(cli_json, kw, flags):
    assert_same(aerostat.ascent(**kw).to_dict(), cli_json("ascent", *flags))


def test_ascent_config_file_and_wind_profile(cli_json, tmp_path):
    config = tmp_path / "site.toml"
    config.write_text("[balloon]\ndiameter_m = 7.0\n[tether]\ndensity_kg_per_m3 = 1100.0\n")
    wind = tmp_path / "wind.csv"
    wind.write_text("height_m,speed_m_per_s\n0,1.5\n500,4\n2000,6.5\n")
    r = aerostat.ascent(config=config, wind_profile=str(wind))
    assert_same(r.to_dict(), cli_json("ascent", "--config", str(config), "--wind-profile", str(wind)))
    assert r.summary["diameter_m"] == 7.0


def test_profile(cli_json):
    r = aerostat.profile(1000)
    assert_same(r.to_dict(), cli_json("profile", "--length-m", "1000"))
    assert r.summary["altitude_m"] == pytest.approx(863.5, abs=0.1)
    nodes = r.nodes
    assert nodes["arc_length_m"][0] == 0 and len(nodes["arc_length_m"]) == 1001
    r = aerostat.profile(700.5, method="segments", nearest_step=True, diameter_m=4.5)
    flags = ["--length-m", "700.5", "--method", "segments", "--nearest-step", "--diameter-m", "4.5"]
    assert_same(r.to_dict(), cli_json("profile", *flags))


def test_verify(cli_json):
    r = aerostat.verify(1000, elements=20)
    assert_same(r.to_dict(), cli_json("verify", "--length-m", "1000", "--elements", "20"))
    # the gap is the finite elements' discretisation error: second order in the element
    # length (0.14 m at 20 elements, a quarter of it at 40; a bound kept to catch changes)
    gap = r.summary["max_shape_gap_m"]
    assert gap < 0.2
    assert aerostat.verify(1000, elements=40).summary["max_shape_gap_m"] < gap / 3


def test_envelope(cli_json):
    r = aerostat.envelope(8.4164, 6027.86, wind_m_per_s=(1, 8))
    doc = cli_json("envelope", "--d-m", "8.4164", "--l-m", "6027.86", "--wind-m-per-s", "1:8")
    assert_same(r.to_dict(), doc)
    assert len(r.rows["wind_speed_m_per_s"]) == 21
    listed = aerostat.envelope(5, 1200, wind_m_per_s=[1, 2.5, 6])
    assert_same(listed.to_dict(), cli_json("envelope", "--d-m", "5", "--l-m", "1200", "--wind-m-per-s", "1,2.5,6"))


def test_build_writes_the_cli_database(cli, small_db, tmp_path):
    import pyarrow.parquet as pq

    other = tmp_path / "cli.parquet"
    code, _, err = cli("build", *SMALL_GRID_FLAGS, "--out", str(other))
    assert code == 0, err
    # every cell equal; the footer differs in its build time only
    assert pq.read_table(small_db).equals(pq.read_table(other))
    meta = aerostat.open(small_db).metadata
    assert meta["grid"]["d_step_m"] == 0.1 and meta["wind_axis_m_per_s"] is None


@pytest.mark.parametrize(
    "kw, flags",
    [
        (dict(drift_m=4000, altitude_m=4000), ["--x-m", "4000", "--h-m", "4000"]),
        (dict(drift_m=2000, altitude_m=1500), ["--x-m", "2000", "--h-m", "1500"]),
        (dict(diameter_m=6, tether_length_m=2000), ["--d-m", "6", "--l-m", "2000"]),
        (dict(drift_m=3000, altitude_m=3000, max_stress_pa=60e6, metric="relative"), ["--x-m", "3000", "--h-m", "3000", "--max-stress-pa", "60000000", "--metric", "relative"]),
    ],
)
def test_query(cli_json, small_db, kw, flags):
    r = aerostat.open(small_db).query(**kw)
    assert_same(r.to_dict(), cli_json("query", "--db", str(small_db), *flags))
    if "drift_m" in kw and kw["drift_m"] == 4000:
        assert r.summary["status"] == "exact"
        # an exact inverse answer: the model at its (D, L) meets the targets
        d, l = r.solutions["diameter_m"][0], r.solutions["tether_length_m"][0]
        forward = aerostat.profile(l, diameter_m=d).summary
        assert abs(forward["drift_m"] - 4000) < 1e-3 and abs(forward["altitude_m"] - 4000) < 1e-3


def random_targets(n: int, seed: int) -> pd.DataFrame:
    rng = random.Random(seed)
    rows = []
    for k in range(n):
        kind = k % 3
        if kind == 0:
            rows.append(dict(id=f"r{k}", drift_m=rng.uniform(200, 6000), altitude_m=rng.uniform(200, 6000)))
        elif kind == 1:
            rows.append(dict(id=f"r{k}", diameter_m=rng.uniform(3, 10), tether_length_m=rng.uniform(100, 6000)))
        else:
            rows.append(dict(id=f"r{k}", altitude_m=rng.uniform(300, 5000), diameter_m=rng.uniform(3, 10), max_stress_pa=rng.choice([np.nan, 80e6])))
    return pd.DataFrame(rows)


def test_batch_of_50(cli, small_db, tmp_path):
    targets = random_targets(50, seed=7)
    path = tmp_path / "targets.csv"
    targets.to_csv(path, index=False, float_format="%.17g")
    r = aerostat.open(small_db).batch(targets)
    # exit 2: some rows are errors (a length beyond reach), reported in their rows
    code, out, err = cli("batch", str(path), "--db", str(small_db), "--json")
    assert code == 2, err
    assert r.records() == json.loads(out)
    statuses = list(r.rows["status"])
    assert "exact" in statuses and "error" in statuses and len(statuses) == 50


def test_design(cli_json, wind_db):
    db = aerostat.open(wind_db)
    r = db.design(min_altitude_m=2500, max_drift_m=5000, max_stress_pa=90e6)
    flags = ["--wind-m-per-s", "2:4", "--min-altitude-m", "2500", "--max-drift-m", "5000", "--max-stress-pa", "90000000"]
    assert_same(r.to_dict(), cli_json("design", "--db", str(wind_db), *flags))
    assert r.summary["status"] == "feasible"
    assert min(r.envelope["altitude_m"]) >= 2500 - 1e-6


def test_query_in_a_wind_axis_database(cli_json, wind_db):
    r = aerostat.open(wind_db).query(drift_m=3000, altitude_m=3000, wind_speed_m_per_s=3)
    assert_same(r.to_dict(), cli_json("query", "--db", str(wind_db), "--x-m", "3000", "--h-m", "3000", "--wind-speed-m-per-s", "3"))


def test_a_wind_profile_data_frame_is_the_same_as_its_file(tmp_path):
    import pandas as pd
    import polars as pl

    rows = {"height_m": [0.0, 150.0, 800.0, 3000.0], "speed_m_per_s": [2.0, 5.5, 7.0, 11.0]}
    path = tmp_path / "w.csv"
    pd.DataFrame(rows).to_csv(path, index=False)
    by_file = aerostat.ascent(wind_profile=path)
    for frame in (pd.DataFrame(rows), pl.DataFrame(rows)):
        by_frame = aerostat.ascent(wind_profile=frame)
        assert by_frame.summary["max_altitude_m"] == by_file.summary["max_altitude_m"]
        assert by_frame.summary["wind_profile"]["speeds_m_per_s"] == rows["speed_m_per_s"]
    with pytest.raises(ValueError, match="no column height_m"):
        aerostat.ascent(wind_profile=pd.DataFrame({"h": [0.0, 1.0], "speed_m_per_s": [1.0, 2.0]}))


def test_a_turning_wind_in_three_dimensions(cli_json, tmp_path):
    """A data frame with directions that swing round: the tether in 3-D, the same as the CLI's
    for the same levels, and the balloon placed east and north of the anchor."""
    frame = pd.DataFrame(
        {
            "height_m": [0.0, 200.0, 570.0, 870.0, 1200.0, 2400.0],
            "speed_m_per_s": [1.0, 6.0, 4.6, 4.6, 4.6, 6.0],
            "direction_deg": [55.0, 137.0, 230.0, 350.0, 80.0, 240.0],
        }
    )
    wind = tmp_path / "turning.csv"
    frame.to_csv(wind, index=False)
    r = aerostat.profile(1000, wind_profile=frame)
    cli = cli_json("profile", "--length-m", "1000", "--wind-profile", str(wind))
    for key in ("altitude_m", "drift_m", "east_m", "north_m", "bearing_deg", "tension_top_n"):
        assert r.summary[key] == cli["summary"][key], key
    s = r.summary
    assert s["drift_m"] == pytest.approx(np.hypot(s["east_m"], s["north_m"]), rel=1e-12)
    assert r.nodes["east_m"][-1] == pytest.approx(0.0, abs=1e-9)
    veer = aerostat.ascent(veer_deg_per_km=60.0)
    assert veer.path["north_m"][-1] < -10.0  # veering from the west: south of east
