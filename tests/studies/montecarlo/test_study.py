"""Monte Carlo and Sobol' studies (issue sections 3 and 6).

The index computation is checked on functions with known Sobol' indices (Ishigami, a linear
model) through a fake evaluator; the simulator runs only in short (1 s) in-process studies
through the real runner.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import scipy.stats

from cranksim.cli.main import build_parser
from cranksim.errors import CranksimError, ParameterError
from cranksim.params.loader import load_params
from cranksim.solve.simulate import simulate
from cranksim.studies.montecarlo import (
    Marginal,
    load_spread,
    monte_carlo,
    run_study,
    sample_design,
    sobol_indices,
    sobol_sensitivity,
    tornado_indices,
)

BASE = load_params("ned-r78m45")
EXAMPLE = Path(__file__).parents[3] / "examples" / "spread_ned.toml"
FAST = {"workers": 0, "duration": 1.0}


def spread_file(tmp_path: Path, body: str, head: str = "temperature_C = -20\n") -> Path:
    path = tmp_path / "spread.toml"
    path.write_text(head + body)
    return path


def one(path: str, spec: str) -> str:
    return f'[spread."{path}"]\n{spec}\n'


# ---- sampling -------------------------------------------------------------------------------


def test_same_seed_same_table_other_seed_differs():
    a = monte_carlo(BASE, EXAMPLE, 5, seed=7, **FAST)
    b = monte_carlo(BASE, EXAMPLE, 5, seed=7, **FAST)
    c = monte_carlo(BASE, EXAMPLE, 5, seed=8, **FAST)
    pd.testing.assert_frame_equal(a.table, b.table)
    pd.testing.assert_frame_equal(a.percentiles, b.percentiles)
    assert a.failed == 0 and list(a.table["status"]) == ["ok"] * 5
    assert not np.allclose(a.table[a.parameters], c.table[c.parameters])
    assert not np.allclose(a.table["mean_crank_speed_rpm"], c.table["mean_crank_speed_rpm"])


def test_truncation_and_schema_bounds_respected(tmp_path):
    body = (
        one(
            "battery.r_internal_ref",
            'distribution = "normal"\nrelative_sd = 0.5\nlower = 0.002\nupper = 0.0035',
        )
        + one("cable.r_nom", 'distribution = "normal"\nrelative_sd = 2.0')  # schema >= 0
        + one("oil.vogel_a", 'distribution = "normal"\nrelative_sd = 3.0')
    )  # schema > 0
    margs = load_spread(spread_file(tmp_path, body)).marginals(BASE)
    x = sample_design(margs, 4000, seed=1)
    assert x[:, 0].min() >= 0.002 and x[:, 0].max() <= 0.0035
    assert x[:, 1].min() >= 0.0 and x[:, 1].max() <= 0.1
    assert x[:, 2].min() > 0.0
    # the inverse CDF on the truncated interval is the truncated normal
    sd = 0.5 * 0.003
    ref = scipy.stats.truncnorm((0.002 - 0.003) / sd, (0.0035 - 0.003) / sd, 0.003, sd)
    assert scipy.stats.kstest(x[:, 0], ref.cdf).pvalue > 1e-3
    assert abs(x[:, 0].mean() - ref.mean()) < 4 * ref.std() / math.sqrt(len(x))


def test_lognormal_relative_sd_is_the_coefficient_of_variation(tmp_path):
    body = one("oil.vogel_a", 'distribution = "lognormal"\nrelative_sd = 0.2')
    (m,) = load_spread(spread_file(tmp_path, body)).marginals(BASE)
    x = sample_design([m], 20000, seed=2)[:, 0]
    assert np.median(x) == pytest.approx(BASE.params.oil.vogel_a, rel=0.01)
    assert x.std() / x.mean() == pytest.approx(0.2, rel=0.05)


# ---- bad spread files: one clear message each -----------------------------------------------


@pytest.mark.parametrize(
    ("body", "expected"),
    [
        (
            one("battery.r_internal_rf", 'distribution = "normal"\nrelative_sd = 0.1'),
            r"unknown parameter path 'battery.r_internal_rf'; did you mean "
            r"'battery.r_internal_ref'\?",
        ),
        (
            one("cable.r_nom", 'distribution = "normal"\nsd = -0.0001'),
            r'spread."cable.r_nom": sd = -0.0001 \[Ohm\]: a standard deviation must be > 0',
        ),
        (
            one("cable.r_nom", 'distribution = "uniform"\nlow = 0.002\nhigh = 0.001'),
            r'spread."cable.r_nom": low = 0.002 >= high = 0.001',
        ),
        (
            one("engine.pin_offset", 'distribution = "lognormal"\nrelative_sd = 0.1'),
            r'spread."engine.pin_offset": a lognormal needs a positive centre, but the base '
            r"value of engine.pin_offset is 0 m",
        ),
        (
            one("cable.r_nom", 'distribution = "normal"\nrelative_sdd = 0.1'),
            r"unknown key 'relative_sdd' for a normal distribution; did you mean 'relative_sd'\?",
        ),
        (
            one("cable.r_nom", 'distribution = "normal"\nrelative_sd = "ten"'),
            r"relative_sd = 'ten': must be a finite number",
        ),
        (
            one("cable.r_nom", 'distribution = "normal"\nrelative_sd = 0.1\nlower = 0.002'),
            r"exclude the centre, the base value 0.001 Ohm",
        ),
        (
            one(
                "cable.r_nom",
                'distribution = "normal"\nrelative_sd = 0.1\n'
                "lower = 0.00099999\nupper = 0.00100001",
            ),
            r"keeps only 0.008 % of the normal distribution",
        ),
        (
            one("cable.r_nom", 'distribution = "gauss"\nrelative_sd = 0.1'),
            r"distribution = 'gauss'; allowed: normal, uniform, lognormal",
        ),
        (
            "temprature_C = 3\n" + one("cable.r_nom", 'distribution = "normal"\nsd = 1e-4'),
            r"unknown key 'temprature_C'; did you mean 'temperature_C'\?",
        ),
    ],
    ids=[
        "unknown-path",
        "negative-sd",
        "low>=high",
        "lognormal-zero-centre",
        "unknown-key",
        "non-numeric",
        "bounds-exclude-centre",
        "no-mass",
        "unknown-distribution",
        "unknown-top-key",
    ],
)
def test_spread_file_errors(tmp_path, body, expected):
    path = spread_file(tmp_path, body)
    with pytest.raises(ParameterError, match=expected) as info:
        load_spread(path)
    assert str(path) in str(info.value)
    assert len(info.value.problems) == 1  # one clear message


def test_all_problems_reported_together(tmp_path):
    body = one("cable.r_nom", 'distribution = "normal"\nsd = -1e-4') + one(
        "starter.kt_lod_ref", 'distribution = "uniform"\nrelative_halfwidth = 0.05'
    )
    with pytest.raises(ParameterError, match="2 problems") as info:
        load_spread(spread_file(tmp_path, body))
    assert len(info.value.problems) == 2


def test_cli_bad_input_raises_and_writes_nothing(tmp_path):
    parser = build_parser()
    bad = spread_file(tmp_path, one("cable.r_nm", 'distribution = "normal"\nsd = 1e-4'))
    out = tmp_path / "out"
    args = parser.parse_args(
        ["montecarlo", "--samples", "4", "--spread", str(bad), "--out", str(out), "--workers", "0"]
    )
    with pytest.raises(CranksimError, match="did you mean 'cable.r_nom'"):
        args.func(args)
    args = parser.parse_args(
        [
            "montecarlo",
            "--samples",
            "4",
            "--spread",
            str(EXAMPLE),
            "--sobol",
            "6",
            "--out",
            str(out),
        ]
    )
    with pytest.raises(CranksimError, match="power of two"):
        args.func(args)
    assert not out.exists()


# ---- Sobol' and tornado on functions with known answers --------------------------------------


def _uniform(name: str, lo: float, hi: float) -> Marginal:
    return Marginal(
        name, "uniform", 0.5 * (lo + hi), lo, hi, "uniform", {"loc": lo, "scale": hi - lo}
    )


def test_sobol_ishigami_known_indices():
    margs = [_uniform(f"x{i}", -math.pi, math.pi) for i in (1, 2, 3)]

    def ishigami(x):
        return np.sin(x[:, 0]) + 7 * np.sin(x[:, 1]) ** 2 + 0.1 * x[:, 2] ** 4 * np.sin(x[:, 0])

    res = sobol_indices(margs, ishigami, n_base=2048, seed=3)
    ind = res.indices.set_index("parameter")
    s1 = {"x1": 0.3139, "x2": 0.4424, "x3": 0.0}
    st = {"x1": 0.5576, "x2": 0.4424, "x3": 0.2437}
    for name in s1:
        assert ind.loc[name, "S1"] == pytest.approx(s1[name], abs=0.04)
        assert ind.loc[name, "ST"] == pytest.approx(st[name], abs=0.04)
    assert list(res.indices["parameter"]) == ["x1", "x2", "x3"]  # ranked by ST
    assert res.evaluations == 2048 * 5


def test_sobol_linear_through_truncated_normal_mapping():
    # y = 3 a + b with a, b normal (sd 1, 2): S1 = ST = 9/13, 4/13 (truncation far out)
    margs = [
        Marginal("a", "normal", 0.0, -50.0, 50.0, "norm", {"loc": 0.0, "scale": 1.0}),
        Marginal("b", "normal", 1.0, -50.0, 50.0, "norm", {"loc": 1.0, "scale": 2.0}),
    ]
    res = sobol_indices(margs, lambda x: 3 * x[:, 0] + x[:, 1], n_base=1024, seed=5)
    ind = res.indices.set_index("parameter")
    assert ind.loc["a", "S1"] == pytest.approx(9 / 13, abs=0.03)
    assert ind.loc["b", "ST"] == pytest.approx(4 / 13, abs=0.03)
    tor = tornado_indices(margs, lambda x: 3 * x[:, 0] + x[:, 1], "y")
    assert list(tor.table["parameter"]) == ["a", "b"]
    z = scipy.stats.norm.ppf(0.95)
    assert tor.table["swing"].tolist() == pytest.approx([3 * 2 * z, 2 * 2 * z], rel=1e-6)
    assert tor.center_value == pytest.approx(1.0)


# ---- the real simulator, tiny ---------------------------------------------------------------


def test_tiny_real_sobol_run():
    res = sobol_sensitivity(BASE, EXAMPLE, n_base=2, seed=0, **FAST)
    assert res.indices.shape == (4, 6)
    assert res.evaluations == 2 * (4 + 2)
    assert np.isfinite(res.indices[["S1", "ST"]].to_numpy()).all()
    assert sorted(res.indices["parameter"]) == sorted(load_spread(EXAMPLE).paths)


def test_probability_below_min_speed_is_the_empirical_fraction(tmp_path):
    center = simulate(BASE, 253.15, duration=1.0).summary["mean_crank_speed_rpm"]
    body = one("battery.r_internal_ref", 'distribution = "normal"\nrelative_sd = 0.3')
    spread = spread_file(tmp_path, body, f"temperature_C = -20\nmin_speed_rpm = {center}\n")
    mc = monte_carlo(BASE, spread, 12, seed=11, **FAST)
    speed = mc.table["mean_crank_speed_rpm"].to_numpy()
    assert 0.0 <= mc.probability_below_min_speed <= 1.0
    assert mc.probability_below_min_speed == pytest.approx(np.mean(speed < center))
    assert 0.0 < mc.probability_below_min_speed < 1.0
    lo, hi = mc.probability_ci95
    assert lo <= mc.probability_below_min_speed <= hi
    pct = mc.percentiles.loc["mean_crank_speed_rpm"]
    assert pct["p5"] <= pct["p25"] <= pct["p50"] <= pct["p75"] <= pct["p95"]
    assert pct["p50"] == pytest.approx(np.median(speed))


def test_study_outputs_cli_json_and_resume(tmp_path, capsys):
    parser = build_parser()
    out = tmp_path / "mc"
    argv = [
        "montecarlo",
        "--samples",
        "6",
        "--spread",
        str(EXAMPLE),
        "--seed",
        "2",
        "--sobol",
        "2",
        "--workers",
        "0",
        "--duration",
        "1",
        "--out",
        str(out),
        "--json",
        "--plot",
        "--no-progress",
    ]
    args = parser.parse_args(argv)
    assert args.func(args) == 0
    doc = json.loads(capsys.readouterr().out)  # one JSON object, nothing else
    assert doc["seed"] == 2 and doc["samples"] == 6 and doc["failed"] == 0
    assert set(doc["sobol"]["ranking"]) == set(load_spread(EXAMPLE).paths)
    names = {p.name for p in out.iterdir()}
    assert {
        "results.jsonl",
        "samples.csv",
        "summary.json",
        "mc_histograms.png",
        "tornado.png",
        "sobol.png",
    } <= names
    summary = json.loads((out / "summary.json").read_text())
    assert summary["percentiles"]["mean_crank_speed_rpm"]["n"] == 6
    assert "parameters" in summary and summary["spread"]["min_speed_rpm"] == 100
    first = pd.read_csv(out / "samples.csv")
    # resume: same seed, same cases, nothing recomputed, same table
    again = run_study(BASE, EXAMPLE, 6, seed=2, sobol_n_base=2, out_dir=out, resume=True, **FAST)
    pd.testing.assert_frame_equal(pd.read_csv(out / "samples.csv"), first)
    assert len(again.montecarlo.table) == 6
    n_lines = len((out / "results.jsonl").read_text().splitlines())
    assert n_lines == 6 + 9 + 12
