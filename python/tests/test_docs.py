"""The Python API explains itself: every parameter of every function is in its docstring, the
design keywords are the CLI's design flags, the module's docstring example runs."""

from __future__ import annotations

import doctest
import inspect
import re
from pathlib import Path

import pytest

import aerostat

try:
    import tomllib
except ModuleNotFoundError:  # Python < 3.11: the test extra installs tomli (never a silent skip)
    import tomli as tomllib

FUNCTIONS = [
    aerostat.ascent,
    aerostat.profile,
    aerostat.verify,
    aerostat.envelope,
    aerostat.build,
    aerostat.parameters,
    aerostat.open,
    aerostat.Database.query,
    aerostat.Database.batch,
    aerostat.Database.design,
]


@pytest.mark.parametrize("fn", FUNCTIONS, ids=lambda f: f.__qualname__)
def test_every_parameter_is_documented(fn):
    doc = inspect.getdoc(fn) or ""
    for name, p in inspect.signature(fn).parameters.items():
        if name == "self":
            continue
        if p.kind is inspect.Parameter.VAR_KEYWORD:
            for keyword in aerostat._native.design_keywords():
                assert keyword in doc, (fn.__qualname__, keyword)
        else:
            assert re.search(rf"\b{name}\b", doc), (fn.__qualname__, name)


def test_the_design_keywords_are_the_cli_design_flags(cli):
    code, out, _ = cli("config", "--help")
    assert code == 0
    flags = {f.replace("-", "_") for f in re.findall(r"--([a-z][a-z0-9-]+)", out)} - {"help", "version"}
    assert flags == set(aerostat._native.design_keywords())


def test_every_design_keyword_is_accepted_and_applied(cli, tmp_path):
    """Each of the design keywords, given alone, sets the parameters the CLI's flag of the same
    name sets (`aerostat config --flag VALUE`, whose TOML is the parameters), and changes them."""
    base = aerostat.parameters()
    assert base["balloon"]["diameter_m"] == 5.0 and base["model"]["profile"] == "hatasim"
    profile = tmp_path / "wind.csv"
    profile.write_text("height_m,speed_m_per_s\n0,2\n500,6\n3000,11\n")
    config = tmp_path / "site.toml"
    config.write_text("[balloon]\npayload_mass_kg = 3.5\n")
    flat = {k: v for section in base.values() for k, v in section.items()}
    checked = 0
    for keyword in aerostat._native.design_keywords():
        extra: dict = {}
        if keyword == "config":
            value = str(config)
        elif keyword == "model":
            value = "paper"
        elif keyword == "wind_profile":
            value = str(profile)
        elif keyword == "wind_format":
            value, extra = "csv", {"wind_profile": str(profile)}
        elif keyword == "body":
            value = str(Path(__file__).resolve().parents[2] / "queries/bodies/sphere.csv")
        else:
            default = {
                "tether_diameter_m": base["tether"]["diameter_m"],
                "tether_density_kg_per_m3": base["tether"]["density_kg_per_m3"],
                "wind_speed_m_per_s": base["wind"]["reference_speed_m_per_s"],
                # left out of the parameters at their defaults (outputs stay as they were)
                "wind_direction_deg": base["wind"].get("direction_deg", 270.0),
                "veer_deg_per_km": base["wind"].get("veer_deg_per_km", 0.0),
            }.get(keyword, flat.get(keyword))
            assert isinstance(default, float), keyword
            value = default * 1.25 if default else 120.0
        py = aerostat.parameters(**{keyword: value}, **extra)
        flags = [f"--{keyword.replace('_', '-')}", str(value)]
        for k, v in extra.items():
            flags += [f"--{k.replace('_', '-')}", str(v)]
        code, out, err = cli("config", *flags)
        assert code == 0, err
        want = tomllib.loads(out)
        # the TOML leaves out what is unset (null in Python)
        assert {s: {k: v for k, v in t.items() if v is not None} for s, t in py.items()} == want, keyword
        assert py != base, f"{keyword} changed nothing"
        checked += 1
    # the files and choices, and one a numeric parameter (src/config/parameters.rs)
    assert checked == len(aerostat._native.design_keywords()) >= 25


def test_the_module_example_runs():
    failures, tried = doctest.testmod(aerostat, verbose=False)
    assert tried >= 2 and failures == 0
