"""Bad input raises ValueError (or TypeError) with the CLI's message; failures that are not bad
input raise aerostat's own exceptions; a result never holds a NaN."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

import aerostat


def cli_error(cli, *args: str) -> str:
    code, out, err = cli(*args)
    assert code == 2, (out, err)
    assert err.startswith("error: ")
    return err[len("error: ") :].strip()


@pytest.mark.parametrize(
    "call, flags",
    [
        (lambda: aerostat.ascent(diameter_m=-1), ["ascent", "--diameter-m", "-1"]),
        (lambda: aerostat.ascent(diameter_m=math.nan), ["ascent", "--diameter-m", "NaN"]),
        (lambda: aerostat.ascent(diameter_m=1.5), ["ascent", "--diameter-m", "1.5"]),
        (lambda: aerostat.ascent(tether_density_kg_per_m3=9e5, tether_diameter_m=0.05), ["ascent", "--tether-density-kg-per-m3", "900000", "--tether-diameter-m", "0.05"]),
        (lambda: aerostat.ascent(wind_speed_m_per_s=1e9), ["ascent", "--wind-speed-m-per-s", "1e9"]),
        (lambda: aerostat.profile(5000), ["profile", "--length-m", "5000"]),
        (lambda: aerostat.profile(-3), ["profile", "--length-m", "-3"]),
        (lambda: aerostat.verify(1000, elements=0), ["verify", "--length-m", "1000", "--elements", "0"]),
        (lambda: aerostat.envelope(5, 1000, wind_m_per_s=(8, 1)), ["envelope", "--d-m", "5", "--l-m", "1000", "--wind-m-per-s", "8:1"]),
        (lambda: aerostat.ascent(config="/nonexistent/site.toml"), ["ascent", "--config", "/nonexistent/site.toml"]),
    ],
)
def test_bad_input_raises_value_error_with_the_cli_message(cli, call, flags):
    with pytest.raises(ValueError) as e:
        call()
    message = cli_error(cli, *flags)
    # the CLI names its flags where Python names its keywords; the library's words are the same
    assert str(e.value) == message.replace("--wind-m-per-s", "wind_m_per_s")


def test_bad_config_file(cli, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[balloon]\ndiameterm = 5\n")
    with pytest.raises(ValueError) as e:
        aerostat.ascent(config=bad)
    assert str(e.value) == cli_error(cli, "ascent", "--config", str(bad))
    assert "diameterm" in str(e.value)


def test_wrong_types_and_names():
    with pytest.raises(TypeError, match="unknown design keyword \"diamter_m\""):
        aerostat.ascent(diamter_m=5)
    with pytest.raises(TypeError, match="diameter_m = 'five' is invalid: must be a number"):
        aerostat.ascent(diameter_m="five")
    with pytest.raises(ValueError, match="model = \"matlab\" is invalid"):
        aerostat.ascent(model="matlab")
    with pytest.raises(ValueError, match="method = \"euler\" is invalid"):
        aerostat.profile(100, method="euler")
    with pytest.raises(ValueError, match="nearest_step applies to method=\"segments\" only"):
        aerostat.profile(100, nearest_step=True)
    with pytest.raises(ValueError, match="node_spacing_m = 0 is invalid"):
        aerostat.profile(100, node_spacing_m=0)
    with pytest.raises(TypeError, match="needs tether_length_m"):
        aerostat.envelope(5)


def test_switches_only_from_bools_and_counts_only_from_ints(small_db):
    # a string is no switch: "no" ran *with* nearest_step before
    with pytest.raises(ValueError, match="nearest_step = 'no' is invalid: must be True or False"):
        aerostat.profile(1000, method="segments", nearest_step="no")
    with pytest.raises(ValueError, match="vertical_start = 1 is invalid"):
        aerostat.verify(1000, vertical_start=1)
    # a count is an int: 40.7 was truncated, -1 an OverflowError naming nothing
    with pytest.raises(ValueError, match=r"elements = 40\.7 is invalid: must be a whole number"):
        aerostat.verify(1000, elements=40.7)
    with pytest.raises(ValueError, match="elements = -1 is invalid"):
        aerostat.verify(1000, elements=-1)
    with pytest.raises(ValueError, match="samples = True is invalid"):
        aerostat.envelope(5, 1000, samples=True)
    # a bool is no number either
    with pytest.raises(ValueError, match="diameter_m = True is invalid: must be a number, not a bool"):
        aerostat.ascent(diameter_m=True)
    with pytest.raises(ValueError, match="allow_grounded = 'yes' is invalid"):
        aerostat.open(small_db).design(wind_m_per_s=(2, 3), allow_grounded="yes")
    # and the real ones still work
    assert aerostat.verify(1000, elements=np.int64(20), vertical_start=np.bool_(False)).summary["tether_length_m"] == 1000


def test_database_errors(tmp_path, small_db, cli):
    with pytest.raises(aerostat.DatabaseError):
        aerostat.open(tmp_path / "missing.parquet")
    corrupt = tmp_path / "corrupt.parquet"
    corrupt.write_bytes(b"PAR1" + bytes(range(256)) * 8 + b"PAR1")
    with pytest.raises(aerostat.DatabaseError) as e:
        aerostat.open(corrupt)
    assert str(e.value) == cli_error(cli, "query", "--db", str(corrupt), "--x-m", "1000", "--h-m", "1000")
    assert isinstance(e.value, aerostat.AerostatError)
    truncated = tmp_path / "truncated.parquet"
    truncated.write_bytes(small_db.read_bytes()[:5000])
    with pytest.raises(aerostat.DatabaseError):
        aerostat.open(truncated)
    db = aerostat.open(small_db)
    with pytest.raises(ValueError, match="give exactly two"):
        db.query(drift_m=1000)
    with pytest.raises(ValueError, match="no wind axis"):
        db.query(drift_m=1000, altitude_m=800, wind_speed_m_per_s=5)
    with pytest.raises(ValueError, match="has no wind axis"):
        db.design(min_altitude_m=1000)


def test_a_wind_axis_database_needs_its_speed(wind_db):
    db = aerostat.open(wind_db)
    assert db.wind_axis_m_per_s == [2.0, 3.0, 4.0]
    with pytest.raises(ValueError, match=r"has a wind axis \(2, 3, 4 m/s\): choose one with wind_speed_m_per_s"):
        db.query(drift_m=3000, altitude_m=3000)
    with pytest.raises(aerostat.AerostatError):
        db.query(drift_m=3000, altitude_m=3000, wind_speed_m_per_s=3.5)
    with pytest.raises(aerostat.DatabaseError, match="not over the range 2:5"):
        db.design(wind_m_per_s=(2, 5), min_altitude_m=1000)


def test_infeasible_query_raises(small_db, cli):
    db = aerostat.open(small_db)
    with pytest.raises(aerostat.InfeasibleError) as e:
        db.query(drift_m=4000, altitude_m=4000, max_diameter_m=2)
    code, _, err = cli("query", "--db", str(small_db), "--x-m", "4000", "--h-m", "4000", "--max-diameter-m", "2")
    assert code == 1 and str(e.value) in err


def no_nan(result: aerostat.Result) -> None:
    for name, table in result.tables.items():
        for column, values in table.items():
            if values.dtype.kind == "f":
                data = np.ma.compressed(values) if isinstance(values, np.ma.MaskedArray) else values
                assert np.isfinite(data).all(), (name, column)


def test_no_nan_in_any_result(small_db, wind_db):
    db = aerostat.open(small_db)
    for r in (
        aerostat.ascent(),
        aerostat.profile(1500),
        aerostat.envelope(5, 1600, wind_m_per_s=(0.5, 12)),  # grounded at the strong winds
        db.query(drift_m=2000, altitude_m=1500),
        db.batch({"drift_m": [1000, "x", None], "altitude_m": [800, 800, 800]}),
        aerostat.open(wind_db).design(min_altitude_m=2000),
    ):
        no_nan(r)
        frame = r.to_pandas()
        for column in frame.columns:
            series = frame[column]
            if series.dtype.kind != "f":
                continue
            if isinstance(series.dtype, pd.api.extensions.ExtensionDtype):
                # a missing cell is <NA> (masked); a NaN would be a value: only <NA> is filled
                values = series.array.to_numpy(dtype=float, na_value=0.0)
            else:
                values = series.to_numpy(dtype=float)
            assert np.isfinite(values).all(), column
        frame = r.to_polars()
        for column in frame.columns:
            if frame[column].dtype.is_float():
                assert not frame[column].is_nan().any(), column
