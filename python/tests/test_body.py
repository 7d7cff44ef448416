"""A lifting body from Python: `body=` takes the same coefficient table as the CLI's --body,
the sphere written as a table is the sphere, and a kite-balloon's trim is in the results."""

from __future__ import annotations

from pathlib import Path

import aerostat

ROOT = Path(__file__).resolve().parents[2]
SPHERE = str(ROOT / "queries/bodies/sphere.csv")
KITE = str(ROOT / "queries/bodies/kite-balloon-illustrative.csv")


def test_the_sphere_as_a_table_is_the_sphere():
    a = aerostat.ascent()
    b = aerostat.ascent(body=SPHERE)
    for key in ("max_altitude_m", "max_length_m", "drift_at_max_length_m", "max_tension_n"):
        assert abs(a.summary[key] - b.summary[key]) <= 1e-9 * abs(a.summary[key]), key
    assert "body" not in a.summary and b.summary["body"]["rows"] == 2


def test_a_kite_balloon_profile_is_the_cli_document(cli_json):
    r = aerostat.profile(1000.0, body=KITE, wind_speed_m_per_s=8.0)
    cli = cli_json("profile", "--length-m", "1000", "--body", KITE, "--wind-speed-m-per-s", "8")
    assert r.summary == cli["summary"]
    assert r.summary["lift_n"] > 0 and r.summary["trim_alpha_deg"] == r.summary["pitch_deg"]
