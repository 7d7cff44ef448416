"""The Python API explains itself: every parameter of every function is in its docstring, the
design keywords are the CLI's design flags, the module's docstring example runs."""

from __future__ import annotations

import doctest
import inspect
import re

import pytest

import aerostat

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


def test_every_design_keyword_is_accepted_and_applied():
    base = aerostat.parameters()
    assert base["balloon"]["diameter_m"] == 5.0 and base["model"]["profile"] == "hatasim"
    changed = aerostat.parameters(diameter_m=6.5, shear_exponent=0.15, model="paper", ground_altitude_m=120)
    assert changed["balloon"]["diameter_m"] == 6.5
    assert changed["wind"]["shear_exponent"] == 0.15
    assert changed["model"]["profile"] == "paper"
    assert changed["site"]["ground_altitude_m"] == 120


def test_the_module_example_runs():
    failures, tried = doctest.testmod(aerostat, verbose=False)
    assert tried >= 2 and failures == 0
