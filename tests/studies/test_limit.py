"""The starting-limit temperature: root finding on the model, always/never, the curve file."""

from __future__ import annotations

import json
from types import SimpleNamespace

import pytest

from cranksim.cli.main import build_parser
from cranksim.errors import CranksimError, ParameterError
from cranksim.params.loader import load_params
from cranksim.solve.simulate import simulate
from cranksim.studies.limit import LimitResult, limit_temperature, load_min_speed_curve
from cranksim.units import ZERO_CELSIUS_K


@pytest.fixture(scope="module")
def base():
    return load_params("ned-r78m45")


def synthetic(params, temperature_K, duration=None):
    """A model whose mean speed rises linearly with temperature: 200 + 3 T [rpm]."""
    t = temperature_K - ZERO_CELSIUS_K
    return SimpleNamespace(
        summary={"mean_crank_speed_rpm": 200.0 + 3.0 * t, "mean_drag_torque_Nm": 50.0 - 0.3 * t}
    )


def test_synthetic_limit_is_the_root(base):
    r = limit_temperature(base, 230.0, simulate_fn=synthetic)
    assert r.status == "found"
    assert abs(r.temperature_C - 10.0) < 0.05
    assert r.margin_at_20C_rpm == pytest.approx(30.0)
    assert r.required_power_kW == pytest.approx(47.0 * 230.0 * 0.10471975512 / 1e3, rel=1e-3)
    assert r.evaluations < 20


def test_limit_on_the_model(base):
    r = limit_temperature(base, 250.0, duration=2.0)
    assert r.status == "found" and -30 < r.temperature_C < 90
    speed = simulate(base, r.temperature_C + ZERO_CELSIUS_K, duration=2.0).summary[
        "mean_crank_speed_rpm"
    ]
    assert abs(speed - 250.0) < 1.0
    assert r.required_power_kW > 0 and str(round(r.temperature_C, 2)) in r.message


def test_always_and_never(base):
    always = limit_temperature(base, 1.0, duration=1.0)
    assert always.status == "always" and always.temperature_C is None
    assert "whole range" in always.message
    never = limit_temperature(base, 10000.0, duration=1.0)
    assert never.status == "never" and never.temperature_C is None
    assert "never reaches" in never.message and never.margin_at_20C_rpm < 0


def test_temperature_dependent_curve(base, tmp_path):
    f = tmp_path / "min_speed.csv"
    f.write_text("# from the engine maker\ntemperature_C,min_speed_rpm\n-30,260\n20,200\n")
    curve = load_min_speed_curve(f)
    assert curve(-5.0) == pytest.approx(230.0) and curve(60.0) == 200.0
    r = limit_temperature(base, curve, simulate_fn=synthetic)
    # 200 + 3 T = 260 - 1.2 (T + 30)  ->  T = 24 / 4.2
    assert abs(r.temperature_C - 24 / 4.2) < 0.05


def test_bad_limit_arguments(base):
    with pytest.raises(ParameterError, match="low end"):
        limit_temperature(base, 100.0, 20, -10, simulate_fn=synthetic)
    with pytest.raises(ParameterError, match="validity range"):
        limit_temperature(base, 100.0, -50, 20, simulate_fn=synthetic)
    with pytest.raises(ParameterError, match="must be > 0"):
        limit_temperature(base, -5.0, simulate_fn=synthetic)


def test_cli_limit(tmp_path, capsys):
    parser = build_parser()
    args = parser.parse_args(
        ["limit", "--min-speed", "10000", "--duration", "1", "--json", "--out", str(tmp_path)]
    )
    assert args.func(args) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["status"] == "never" and doc["temperature_C"] is None
    assert json.loads((tmp_path / "limit.json").read_text()) == doc
    args = parser.parse_args(["limit", "--min-speed-curve", str(tmp_path / "missing.csv")])
    with pytest.raises(CranksimError, match="missing.csv: no such file"):
        args.func(args)


# ---- one search, one result type for the three criteria (issue 18 item 4) ------------------
def synthetic_gas(params, temperature_K, duration=None):
    """Ignition integral rising linearly with temperature: I = 0.5 + 0.05 T (I = 1 at 10 C)."""
    t = temperature_K - ZERO_CELSIUS_K
    return SimpleNamespace(
        summary={
            "ignition_integral": 0.5 + 0.05 * t,
            "compression_tdc_temperature_K": 700.0 + 2.0 * t,
            "peak_compression_pressure_Pa": 30e5,
            "mean_crank_speed_rpm": 250.0,
        }
    )


def synthetic_start(params, temperature_K):
    """Starts at and above +7.3 C, else fails for a stated reason."""
    t = temperature_K - ZERO_CELSIUS_K
    ok = t >= 7.3
    return SimpleNamespace(
        summary={"temperature_C": t, "started": ok, "reason": "" if ok else "too cold to fire"}
    )


def test_every_criterion_returns_the_one_result_type(base):
    speed = limit_temperature(base, 230.0, simulate_fn=synthetic)
    ignition = limit_temperature(base, criterion="ignition", t_high_C=40, simulate_fn=synthetic_gas)
    start = limit_temperature(base, criterion="start", t_high_C=40, simulate_fn=synthetic_start)
    for r, t_true, tol in ((speed, 10.0, 0.05), (ignition, 10.0, 0.1), (start, 7.3, 0.25)):
        assert type(r) is LimitResult and r.status == "found"
        assert abs(r.temperature_C - t_true) <= tol
        lo, hi = r.bracket_C  # evaluated points on both sides of the limit
        assert lo <= r.temperature_C <= hi and lo < t_true <= hi + 1e-9
        assert r.evaluations == len(r.points) and r.reason
        doc = r.to_json()
        assert doc["criterion"] == r.criterion and doc["bracket_C"] == [lo, hi]
    assert start.bracket_C[1] - start.bracket_C[0] <= 0.25  # the start's bracket is its xtol
    assert "too cold to fire" in start.reason and "below the minimum" in speed.reason
    assert "ignition integral" in ignition.reason
    # each criterion's own fields, and not the others'
    assert speed.to_json()["required_power_kW"] > 0 and "aid" not in speed.to_json()
    assert ignition.to_json()["correlation"] == base.params.models.ignition_delay
    assert start.to_json()["aid"] == base.params.start.aid and "min_speed" not in start.to_json()


def test_the_old_entry_points_are_thin(base, monkeypatch):
    from cranksim.studies import limit as limit_module
    from cranksim.studies.ignition import ignition_limit
    from cranksim.studies.start_limit import start_limit

    calls = []

    def spy(*args, **kwargs):
        calls.append(kwargs["criterion"])
        return "result"

    monkeypatch.setattr("cranksim.studies.ignition.limit_temperature", spy)
    monkeypatch.setattr("cranksim.studies.start_limit.limit_temperature", spy)
    assert ignition_limit(base) == start_limit(base) == "result"
    assert calls == ["ignition", "start"]
    assert limit_module.LimitResult is LimitResult


def test_criterion_arguments_are_checked(base):
    with pytest.raises(ParameterError, match="choose speed, ignition or start"):
        limit_temperature(base, criterion="torque")
    with pytest.raises(ParameterError, match="belongs to the speed criterion"):
        limit_temperature(base, 150.0, criterion="start")
    with pytest.raises(ParameterError, match="belongs to the start criterion"):
        limit_temperature(base, aid="glow_plugs", simulate_fn=synthetic)
    poly = load_params("ned-r78m45", ["models.cylinder_gas=polytrope"])
    with pytest.raises(ParameterError, match="first_law"):
        limit_temperature(poly, criterion="ignition", simulate_fn=synthetic_gas)


def test_always_and_never_of_the_start_criterion(base):
    always = limit_temperature(base, t_low_C=10.0, criterion="start", simulate_fn=synthetic_start)
    assert always.status == "always" and always.bracket_C is None and always.reason == ""
    never = limit_temperature(
        base, t_low_C=-30.0, t_high_C=0.0, criterion="start", simulate_fn=synthetic_start
    )
    assert never.status == "never" and "too cold to fire" in never.reason
    assert never.evaluations == 1  # the warm end fails: nothing colder is tried


def test_cli_sweep_with_a_non_utf8_curve_exits_2_without_traceback(tmp_path, capsys):
    from cranksim.cli.main import main

    f = tmp_path / "kurve.csv"
    f.write_bytes(b"temperature_C,min_speed_rpm\n-30,200\n0,150 # K\xe4lte\n")
    code = main(["sweep", "--temperature", "20", "--min-speed-curve", str(f), "--workers", "0"])
    err = capsys.readouterr().err
    assert code == 2 and "Traceback" not in err
    assert err.startswith("cranksim: error: ") and "kurve.csv: not UTF-8 text" in err
