"""``cranksim size`` on a tiny catalogue (issue 21 item 3): two batteries at +20 C, three
samples of a two-factor declaration, in this process.

The reference is physical, not fitted: a 40 A (EN) battery's internal resistance, derived
from its rating (thevenin_from_cca: the EN 50342-1 cold test, 7.5 V at 40 A at -18 C, about
0.1 Ohm), cannot supply the starter's inrush of several hundred amperes, so it starts none
of the samples; the set's own 700 A battery starts all of them at +20 C (well above the set's
start limit). The cheaper battery is then the "next cheaper" one that does not start, and the
700 A one is chosen."""

from __future__ import annotations

import json

import pandas as pd
import pytest

from tests.cli.helpers import assert_one_error, run, run_json

CATALOGUE = """
description = "test: two batteries"
[[battery]]
name = "tiny 20 Ah 40 A"
capacity_Ah = 20
cca_A = 40
price_EUR = 40
mass_kg = 6.0
source = "test: far below any car battery's rating"
[[battery]]
name = "L4 80 Ah 700 A"
capacity_Ah = 80
cca_A = 700
price_EUR = 125
mass_kg = 19.5
source = "thesis 6.2: the set's own battery"
"""
UNCERTAINTY = """
description = "test: two factors"
[parameters."engine.compression_ratio"]
distribution = "uniform"
low = 17.3
high = 18.0
source = "[S] as the shipped file"
[scales.battery_resistance]
paths = ["battery.r_internal_ref", "battery.r1_ref"]
low = 0.82
high = 1.18
source = "[D] as the shipped file"
"""


@pytest.fixture
def files(tmp_path):
    cat, unc = tmp_path / "cat.toml", tmp_path / "unc.toml"
    cat.write_text(CATALOGUE)
    unc.write_text(UNCERTAINTY)
    return str(cat), str(unc)


def _argv(files, *more):
    cat, unc = files
    return ["size", "--start-at", "20", "--candidates", cat, "--uncertainty", unc, "--samples",
            "3", "--seed", "1", "--workers", "0", "--no-progress", *more]  # fmt: skip


def test_size_chooses_the_battery_that_starts(capsys, tmp_path, files):
    out = tmp_path / "sz"
    doc = run_json(capsys, *_argv(files, "--by", "price", "--out", str(out), "--plot"))
    assert doc["by"] == "price_EUR" and doc["confidence"] == 0.9  # --by price: the column
    assert doc["chosen"]["battery"] == "L4 80 Ah 700 A" and doc["chosen"]["started"] == 3
    assert doc["next_cheaper_battery"]["battery"] == "tiny 20 Ah 40 A"
    assert doc["next_cheaper_battery"]["started"] == 0
    assert doc["next_cheaper_battery"]["margin"] == pytest.approx(-0.9)
    table = pd.read_csv(out / "sizing.csv")
    assert list(table["battery"]) == ["tiny 20 Ah 40 A", "L4 80 Ah 700 A"]  # cheapest first
    assert list(table["feasible"]) == [False, True]
    assert json.loads((out / "summary.json").read_text())["chosen"] == doc["chosen"]
    assert (out / "sizing.png").read_bytes()[:4] == b"\x89PNG"
    code, text, err = run(capsys, *_argv(files, "--by", "mass"))
    assert code == 0, err
    assert "chosen: L4 80 Ah 700 A" in text and "mass_kg" in text
    assert "next cheaper battery: tiny 20 Ah 40 A" in text


@pytest.mark.parametrize(
    "more, expected",
    [
        (["--by", "volume"], ["cost column 'volume'", "price_EUR"]),
        (["--confidence", "1.5"], ["confidence 1.5", "between 0 and 1"]),
        (["--start-at", "-45"], ["-45", "validity range"]),
        (["--params", "ned-r78m45"], ['needs models.battery = "thevenin_rc"']),
    ],
)
def test_size_bad_input(capsys, files, more, expected):
    code, out, err = run(capsys, *_argv(files, *more))
    assert_one_error(code, out, err, expected)


def test_size_bad_catalogue(capsys, tmp_path, files):
    bad = tmp_path / "bad.toml"
    bad.write_text('[[battery]]\nname = "x"\ncca_A = -5\nsource = "s"\n')
    _, unc = files
    for cat, expected in ((bad, ["cca_A = -5", "must be a number > 0"]), ("nope.toml", ["nope"])):
        code, out, err = run(capsys, "size", "--start-at", "0", "--candidates", str(cat),
                             "--uncertainty", unc)  # fmt: skip
        assert_one_error(code, out, err, expected)
