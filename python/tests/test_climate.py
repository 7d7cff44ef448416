"""A site's climate from Python: the same documents as the CLI's --json, a data frame as the
long table it holds, the availability design's answer flying in its share of the profiles."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

import aerostat

ROOT = Path(__file__).resolve().parents[2]
IGRA = str(ROOT / "tests/fixtures/climate/igra2-station.txt")
LONG = ROOT / "tests/fixtures/climate/long.csv"
REQ = dict(min_altitude_m=1200.0, max_drift_m=900.0)
FLAGS = ["--min-altitude-m", "1200", "--max-drift-m", "900"]


def test_climate_is_the_cli_document(cli_json):
    r = aerostat.climate(6.0, 1500.0, profiles=IGRA, **REQ)
    cli = cli_json("climate", "--profiles", IGRA, "--d-m", "6", "--l-m", "1500", *FLAGS)
    assert r.to_dict() == cli
    assert r.summary["summary"]["availability"] == cli["summary"]["availability"]
    frame = r.to_pandas()
    assert len(frame) == 26
    assert (frame["status"] == "skipped").sum() == 1


def test_a_data_frame_is_the_long_table_it_holds():
    frame = pd.read_csv(LONG)
    a = aerostat.climate(6.0, 1500.0, profiles=frame, ground_altitude_m=357.0, **REQ)
    b = aerostat.climate(6.0, 1500.0, profiles=str(LONG), ground_altitude_m=357.0, **REQ)
    c = aerostat.climate(6.0, 1500.0, profiles=IGRA, **REQ)
    assert a.rows["altitude_m"].tolist() == b.rows["altitude_m"].tolist()
    # the IGRA file has one row more: the sounding with one usable level, skipped
    solved = lambda r: [h for h, s in zip(r.rows["altitude_m"].tolist(), r.rows["status"].tolist()) if s in ("free", "grounded")]
    assert solved(a) == solved(c)
    # filters by keyword: January only
    jan = aerostat.climate(6.0, 1500.0, profiles=IGRA, months=[1], **REQ)
    assert jan.rows["profile_id"].tolist() == ["ZZM00099999:2019010100", "ZZM00099999:2019010112"]


def test_the_availability_design_flies_in_its_share(cli_json):
    d = aerostat.availability_design(0.8, profiles=IGRA, min_altitude_m=1000.0, max_stress_pa=200e6)
    cli = cli_json("design", "--profiles", IGRA, "--availability", "0.8", "--min-altitude-m", "1000", "--max-stress-pa", "200e6")
    assert d["design"] == cli["design"]
    assert d["availability"] >= 0.8
    # re-evaluated forward: the answer's climate reaches the target
    r = aerostat.climate(d["design"]["diameter_m"], d["design"]["tether_length_m"], profiles=IGRA, min_altitude_m=1000.0, max_stress_pa=200e6)
    assert r.summary["summary"]["availability"] >= 0.8


def test_bad_keywords_name_the_field():
    with pytest.raises(ValueError, match="availability"):
        aerostat.availability_design(1.5, profiles=IGRA)
    with pytest.raises(ValueError, match="months"):
        aerostat.climate(6.0, 1500.0, profiles=IGRA, months="13")
    with pytest.raises(ValueError, match="d_m"):
        aerostat.climate(0.01, 1500.0, profiles=IGRA)


RAW = str(ROOT / "tests/fixtures/igra2/ZZM00099998-data.txt")
STATIONS = str(ROOT / "tests/fixtures/igra2/igra2-station-list.txt")


def test_a_station_list_gives_the_ground_of_every_sounding(cli_json):
    # without it, the soundings whose surface has no height are skipped with how to give it
    bare = aerostat.climate(5.0, 1000.0, profiles=RAW)
    assert bare.rows["status"].tolist() == ["skipped", "free", "free", "skipped"]
    assert "stations" in bare.rows["reason"].tolist()[0]
    listed = aerostat.climate(5.0, 1000.0, profiles=RAW, stations=STATIONS)
    cli = cli_json("climate", "--profiles", RAW, "--stations", STATIONS, "--d-m", "5", "--l-m", "1000")
    assert listed.to_dict() == cli
    assert set(listed.rows["ground_altitude_m"].tolist()) == {200.0}
    # a ground of 0 is a ground given, in the availability design too
    d = aerostat.availability_design(0.5, profiles=RAW, ground_altitude_m=0.0)
    assert d["skipped_profiles"] == []
