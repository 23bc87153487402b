"""``--uncertainty`` on ``simulate``, ``start``, ``sweep`` and ``limit --criterion start``
(issue 21): tiny sample counts of a two-factor declaration, in this process (--workers 0).

What is checked is the command line's part: the printed/JSON/summary quantiles are those of
the per-sample table it writes (NumPy's percentiles of bands.csv, an independent
computation), the same seed gives identical bands, a resumed study reuses every run, colder
is never faster, and bad combinations exit 2 with one message. The library's statistics are
tested in tests/studies/montecarlo/.
"""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from tests.cli.helpers import assert_one_error, run, run_json

TWO_FACTORS = """
description = "test: two sourced factors"
[parameters."engine.compression_ratio"]
distribution = "uniform"
low = 17.3
high = 18.0
source = "[S] Volvo D5 gen 1 / gen 2 (as the shipped file)"
[scales.battery_resistance]
paths = ["battery.r_internal_ref"]
low = 0.85
high = 1.22
source = "[D] as the shipped file"
"""
FAST = ["--workers", "0", "--no-progress"]


@pytest.fixture
def unc(tmp_path):
    path = tmp_path / "unc.toml"
    path.write_text(TWO_FACTORS)
    return str(path)


def _band(doc, metric, t=None):
    rows = [q for q in doc["bands"]["quantiles"] if q["metric"] == metric]
    return rows[0] if t is None else next(q for q in rows if q["temperature_C"] == t)


def test_simulate_bands_json_out_and_resume(capsys, tmp_path, unc):
    out = tmp_path / "b"
    argv = ["simulate", "--uncertainty", unc, "--samples", "3", "--seed", "7", "--duration",
            "0.3", "--temperature", "-10", *FAST, "--out", str(out)]  # fmt: skip
    doc = run_json(capsys, *argv)
    assert doc["command"] == "simulate" and doc["bands"]["seed"] == 7
    table = pd.read_csv(out / "bands.csv")
    assert len(table) == 3 and set(table["temperature_C"]) == {-10.0}
    for metric in ("mean_crank_speed_rpm", "mean_current_A", "min_battery_voltage_V"):
        q = _band(doc, metric)
        ref = np.percentile(table[metric], [10, 50, 90])  # NumPy's default, as documented
        assert [q["p10"], q["p50"], q["p90"]] == pytest.approx(ref, rel=1e-9)
        assert q["n"] == 3
    assert json.loads((out / "summary.json").read_text())["bands"] == doc["bands"]
    lines = (out / "results.jsonl").read_text().splitlines()
    assert len(lines) == 3
    # resumed with the same seed: every run reused, the same bands
    again = run_json(capsys, *argv, "--resume")
    assert again["bands"] == doc["bands"]
    assert (out / "results.jsonl").read_text().splitlines() == lines


def test_same_seed_same_bands_and_the_text_output(capsys, unc):
    argv = ["simulate", "--uncertainty", unc, "--samples", "3", "--seed", "11", "--duration",
            "0.3", *FAST]  # fmt: skip
    a, b = run_json(capsys, *argv), run_json(capsys, *argv)
    assert a == b
    code, out, err = run(capsys, *argv)
    assert code == 0, err
    assert "P10" in out and "P50" in out and "P90" in out
    q = _band(a, "mean_crank_speed_rpm")
    assert f"{q['p50']:.4g}" in out


def test_a_drawn_seed_is_printed_and_recorded(capsys, unc):
    code, out, err = run(capsys, "simulate", "--uncertainty", unc, "--samples", "2",
                         "--duration", "0.2", *FAST, "--json")  # fmt: skip
    assert code == 0, err
    seed = json.loads(out)["bands"]["seed"]
    assert f"seed {seed} (continue an interrupted study with --seed {seed} --resume)" in err


def test_simulate_drivers_tornado(capsys, unc):
    doc = run_json(capsys, "simulate", "--uncertainty", unc, "--samples", "2", "--seed", "1",
                   "--duration", "0.3", "--drivers", "--sobol", "0", *FAST)  # fmt: skip
    d = doc["drivers"]
    assert d["sobol"] is None and set(d["top"]) == set(d["top"][:2])
    bars = {b["parameter"]: b for b in d["tornado"]["bars"]}
    assert set(bars) == {"engine.compression_ratio", "scales.battery_resistance"}
    # a higher battery resistance cranks slower (the 95th percentile of the scale)
    r = bars["scales.battery_resistance"]
    assert r["value_high"] > r["value_low"] and r["metric_high"] < r["metric_low"]


def test_sweep_bands_colder_is_never_faster(capsys, tmp_path, unc):
    out = tmp_path / "sw"
    doc = run_json(capsys, "sweep", "--uncertainty", unc, "--samples", "3", "--seed", "2",
                   "--temperatures", "-20,20", "--duration", "0.3", *FAST, "--out", str(out),
                   "--plot")  # fmt: skip
    cold = _band(doc, "mean_crank_speed_rpm", -20.0)
    warm = _band(doc, "mean_crank_speed_rpm", 20.0)
    assert cold["p90"] < warm["p10"]
    assert (out / "bands.png").read_bytes()[:4] == b"\x89PNG"


def test_start_bands_started_fraction(capsys, unc):
    doc = run_json(capsys, "start", "--uncertainty", unc, "--samples", "2", "--seed", "3",
                   "--temperature", "20", *FAST)  # fmt: skip
    (started,) = doc["bands"]["started"]
    assert started["temperature_C"] == 20.0 and started["n"] == 2
    assert started["started"] == 2  # +20 C is well above the set's limit (+9.1 C)
    tti = _band(doc, "time_to_idle_s")
    assert 0.0 < tti["p10"] <= tti["p50"] <= tti["p90"] < 2.0


def test_limit_band(capsys, tmp_path, unc):
    out = tmp_path / "lb"
    doc = run_json(capsys, "limit", "--criterion", "start", "--uncertainty", unc, "--samples",
                   "2", "--seed", "4", "--t-low", "6", "--t-high", "14", *FAST, "--out",
                   str(out))  # fmt: skip
    band = doc["band"]
    assert band["samples"] == 2 and band["range_C"] == [6.0, 14.0]
    table = pd.read_csv(out / "limit_band.csv")
    assert len(table) == 2 and set(table["status"]) <= {"found", "always", "never"}
    found = table[table["status"] == "found"]
    assert ((found["limit_C"] > 6.0) & (found["limit_C"] <= 14.0)).all()
    assert json.loads((out / "summary.json").read_text())["band"] == band
    code, text, err = run(capsys, "limit", "--criterion", "start", "--uncertainty", unc,
                          "--samples", "2", "--seed", "4", "--t-low", "6", "--t-high", "14",
                          *FAST)  # fmt: skip
    assert code == 0, err
    assert "Start-limit band" in text and "P10" in text and "P90" in text


@pytest.mark.parametrize(
    "argv, expected",
    [
        (["simulate", "--samples", "3"], ["--samples belongs to the bands", "--uncertainty"]),
        (["simulate", "--seed", "1", "--drivers"], ["--seed, --drivers belong to the bands"]),
        (["start", "--workers", "2"], ["--workers belongs to the bands"]),
        (["simulate", "--uncertainty", "missing.toml"], ["--uncertainty missing.toml: no such"]),
        (
            ["simulate", "--params", "r78m45-bench", "--uncertainty", "default"],
            ["no default uncertainty file for 'r78m45-bench'", "ned-r78m45"],
        ),
        (
            ["limit", "--uncertainty", "default"],
            ["--uncertainty belongs to --criterion start"],
        ),
        (["limit", "--plot"], ["--plot belongs to --uncertainty"]),
        (
            ["sweep", "--uncertainty", "default", "--vary", "engine.bore=0.08,0.082"],
            ["--vary and --uncertainty exclude each other"],
        ),
        (
            ["simulate", "--uncertainty", "default", "--resume", "--out", "x"],
            ["--resume needs the --seed of the interrupted study"],
        ),
        (["simulate", "--uncertainty", "default", "--resume"], ["--resume needs --out DIR"]),
        (["simulate", "--uncertainty", "default", "--samples", "0"], ["must be >= 1: '0'"]),
    ],
)
def test_bad_band_options(capsys, tmp_path, monkeypatch, argv, expected):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(capsys, *argv)
    assert_one_error(code, out, err, expected)
    assert not (tmp_path / "x").exists()
