"""A batch takes a pandas or polars DataFrame, a dict of columns or a CSV path, answers every row
in input order, keeps the caller's columns named in keep= (refuses any other unknown column, as
the CLI does), and reports a bad row in its place."""

from __future__ import annotations

import numpy as np
import pandas as pd
import polars as pl
import pytest

import aerostat

TARGETS = {
    "site": ["north", "south", "bad", "east"],
    "drift_m": [4000.0, 2000.0, None, 478.0],
    "altitude_m": [4000.0, 1500.0, 900.0, 864.0],
    "priority": [3, 1, 2, 5],
}
KEEP = ["site", "priority"]


def check(result: aerostat.Result, site_column: np.ndarray | list) -> None:
    rows = result.rows
    columns = list(rows)
    # the CLI's columns first, then the caller's, in the caller's order
    assert columns[0] == "id" and columns[-2:] == ["site", "priority"]
    assert list(rows["site"]) == list(site_column)
    assert list(rows["priority"]) == [3, 1, 2, 5]
    assert list(rows["status"]) == ["exact", "nearest", "error", "exact"]
    assert list(rows["target_drift_m"].filled(-1)) == [4000.0, 2000.0, -1, 478.0]
    assert "row 3" in rows["error"][2] and "two" in rows["error"][2]
    assert rows["diameter_m"].mask.tolist() == [False, False, True, False]
    # the exact rows' designs meet their targets on the model (the profile at their D, L)
    for k in (0, 3):
        d, l = rows["diameter_m"][k], rows["tether_length_m"][k]
        forward = aerostat.profile(l, diameter_m=d).summary
        assert abs(forward["drift_m"] - rows["target_drift_m"][k]) < 1e-3, k
        assert abs(forward["altitude_m"] - rows["target_altitude_m"][k]) < 1e-3, k


def test_from_pandas(small_db):
    r = aerostat.open(small_db).batch(pd.DataFrame(TARGETS), keep=KEEP)
    check(r, TARGETS["site"])
    frame = r.to_pandas()
    assert frame["diameter_m"].isna().tolist() == [False, False, True, False]
    assert frame["site"].tolist() == TARGETS["site"]


def test_from_polars(small_db):
    r = aerostat.open(small_db).batch(pl.DataFrame(TARGETS), keep=KEEP)
    check(r, TARGETS["site"])
    frame = r.to_polars()
    assert frame["diameter_m"].null_count() == 1 and frame["diameter_m"].dtype == pl.Float64
    assert frame["refine_iterations"].dtype == pl.Int64


def test_from_a_dict_and_from_a_csv_path(small_db, tmp_path):
    check(aerostat.open(small_db).batch(TARGETS, keep=KEEP), TARGETS["site"])
    path = tmp_path / "targets.csv"
    pd.DataFrame(TARGETS).to_csv(path, index=False)
    r = aerostat.open(small_db).batch(str(path), keep=KEEP)
    check(r, TARGETS["site"])
    assert r.rows["priority"].dtype.kind == "f"  # a CSV column of numbers reads back as numbers


def test_pandas_and_polars_give_the_same_rows(small_db):
    db = aerostat.open(small_db)
    a = db.batch(pd.DataFrame(TARGETS), keep=KEEP).records()
    b = db.batch(pl.DataFrame(TARGETS), keep=KEEP).records()
    assert a == b


def test_a_column_named_like_a_result_is_kept_under_another_name(small_db):
    r = aerostat.open(small_db).batch({"drift_m": [478.0], "altitude_m": [864.0], "status": ["planned"]}, keep=["status"])
    assert r.rows["status"][0] == "exact" and r.rows["input_status"][0] == "planned"


def test_batch_limits_and_row_limits(small_db):
    db = aerostat.open(small_db)
    free = db.batch({"drift_m": [4000.0, 4000.0], "altitude_m": [4000.0, 4000.0], "max_stress_pa": [None, 200e6]}, max_stress_pa=50e6)
    stress = free.rows["stress_max_pa"]
    assert stress[0] <= 50e6 * (1 + 1e-9) and free.rows["status"][0] == "nearest"
    assert free.rows["status"][1] == "exact"
    with pytest.raises(ValueError, match="max_stress_pa"):
        db.batch({"drift_m": [1.0], "altitude_m": [1.0]}, max_stress_pa=-5)


def test_not_a_target_list(small_db):
    with pytest.raises(TypeError, match="not a target list"):
        aerostat.open(small_db).batch([1, 2, 3])
    with pytest.raises(aerostat.AerostatError, match="cannot read"):
        aerostat.open(small_db).batch("/nonexistent/targets.csv")


def test_an_unknown_column_is_refused_as_the_cli_refuses_it(small_db, tmp_path):
    db = aerostat.open(small_db)
    # a typo: every row would have failed for want of a second target
    with pytest.raises(ValueError, match='unknown column "drift"'):
        db.batch({"drift": [4000.0], "altitude_m": [4000.0]})
    with pytest.raises(ValueError, match=r"keep=\['site'\]"):
        db.batch(pd.DataFrame(TARGETS), keep=["priority"])
    path = tmp_path / "t.csv"
    path.write_text("drift,altitude_m\n4000,4000\n")
    with pytest.raises(ValueError, match='unknown column "drift"'):
        db.batch(str(path))
    with pytest.raises(ValueError, match="keep: no column 'nope'"):
        db.batch({"drift_m": [4000.0], "altitude_m": [4000.0]}, keep=["nope"])


def test_columns_of_unequal_length_are_refused_naming_them(small_db):
    db = aerostat.open(small_db)
    with pytest.raises(ValueError, match=r"drift_m: 3, altitude_m: 1"):
        db.batch({"drift_m": [4000, 2000, 1000], "altitude_m": [4000]})
    with pytest.raises(ValueError, match=r"note: 1"):
        db.batch({"drift_m": [4000, 2000], "altitude_m": [4000, 1500], "note": ["a"]}, keep=["note"])
