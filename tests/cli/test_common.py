"""The shared options of the command line, and the rule for an option and a ``--set`` of the
same parameter (issue 23): the option wins, with a warning naming both; the same ``--set``
key twice: the last wins, with a warning. Every conflict of the issue is run end to end and
the value actually used is read back from the run's own summary.json."""

from __future__ import annotations

import argparse
import json

import pytest

from cranksim.cli.common import (
    PER_CASE,
    Option,
    load_from_args,
    option_conflicts,
    temperature_K,
    temperatures_of,
)
from cranksim.errors import CranksimError, ParameterError
from tests.cli.helpers import run


def _args(*sets: str, params: str = "ned-r78m45") -> argparse.Namespace:
    return argparse.Namespace(params=params, set=list(sets))


# ---- the rule, without a simulation -------------------------------------------------------------
def test_an_applied_option_wins_and_replaces_the_set(capsys):
    loaded = load_from_args(
        _args("conditions.temperature=250.0"),
        options={"conditions.temperature": Option("--temperature", 263.15, apply=True)},
    )
    err = capsys.readouterr().err
    assert loaded.params.conditions.temperature == 263.15
    assert err == (
        "cranksim: warning: --temperature and --set conditions.temperature=250.0 both set "
        "conditions.temperature; --temperature wins\n"
    )
    assert "set 2 times" not in err  # the replaced --set is not applied at all


def test_the_same_value_is_no_conflict(capsys):
    loaded = load_from_args(
        _args("conditions.temperature=263.15", "models.battery=stiff", "solenoid.enabled=false"),
        options={
            "conditions.temperature": Option("--temperature", 263.15, apply=True),
            "models.battery": Option("--stiff-source", "stiff", apply=True),
            "solenoid.enabled": Option("--no-solenoid", False, apply=True),
        },
    )
    assert capsys.readouterr().err == ""
    assert loaded.params.models.battery == "stiff" and loaded.params.solenoid.enabled is False


def test_an_option_given_to_the_library_keeps_the_set_and_still_wins_by_the_warning(capsys):
    loaded = load_from_args(
        _args("start.aid=glow_plugs"), options={"start.aid": Option("--aid", "none")}
    )
    assert loaded.params.start.aid == "glow_plugs"  # the library gets aid="none" itself
    assert "--aid and --set start.aid=glow_plugs both set start.aid; --aid wins" in (
        capsys.readouterr().err
    )


def test_a_per_case_option_always_warns(capsys):
    assert (
        option_conflicts(
            ["conditions.temperature=253.15"],
            {"conditions.temperature": Option("--temperatures", PER_CASE)},
        )
        == []
    )
    assert "--temperatures and --set conditions.temperature=253.15" in capsys.readouterr().err


def test_an_option_not_given_is_no_conflict(capsys):
    load_from_args(
        _args("simulation.duration=1.0"),
        options={"simulation.duration": Option("--duration", None, apply=True)},
    )
    assert capsys.readouterr().err == ""


def test_the_same_set_key_twice_takes_the_last(capsys):
    loaded = load_from_args(_args("engine.bore=0.081", "engine.bore=0.082"))
    assert loaded.params.engine.bore == 0.082
    assert "engine.bore is set 2 times (0.081, 0.082); the last, 0.082, wins" in (
        capsys.readouterr().err
    )


def test_a_malformed_set_is_refused_before_the_comparison():
    with pytest.raises(ParameterError, match="expected section.key=value"):
        option_conflicts(["conditions.temperature"], {"conditions.temperature": ("--t", 1.0)})


def test_temperatures_one_or_several():
    ns = argparse.Namespace
    assert temperatures_of(ns(temperature=-5.0, temperatures=None), "-30:90:10") == [-5.0]
    assert temperatures_of(ns(temperature=None, temperatures="0,20"), None) == [0.0, 20.0]
    assert temperatures_of(ns(temperature=None, temperatures=None), "-30:30:30") == [
        -30.0,
        0.0,
        30.0,
    ]
    assert temperatures_of(ns(temperature=None, temperatures=None), None) is None
    with pytest.raises(CranksimError, match="give one of them"):
        temperatures_of(ns(temperature=0.0, temperatures="0,20"), None)


def test_temperature_K_is_checked_and_rounded():
    assert temperature_K(-30.0) == 243.15  # not 243.14999999999998
    assert temperature_K(None) is None
    with pytest.raises(CranksimError, match="-40 C is outside the model's validity range"):
        temperature_K(-40.0)


# ---- every conflict of issue 23, end to end: the warning and the value used -------------------
SIM = ["simulate", "--duration", "0.2"]


@pytest.mark.parametrize(
    "argv, warning, path, used",
    [
        (
            ["--stiff-source", "--set", "models.battery=thevenin_rc"],
            "--stiff-source and --set models.battery=thevenin_rc both set models.battery; "
            "--stiff-source wins",
            ("models", "battery"),
            "stiff",
        ),
        (
            ["--no-solenoid", "--set", "solenoid.enabled=true"],
            "--no-solenoid and --set solenoid.enabled=true both set solenoid.enabled; "
            "--no-solenoid wins",
            ("solenoid", "enabled"),
            False,
        ),
        (
            ["--temperature", "-10", "--set", "conditions.temperature=250.0"],
            "--temperature and --set conditions.temperature=250.0 both set "
            "conditions.temperature; --temperature wins",
            ("conditions", "temperature"),
            263.15,
        ),
        (
            ["--set", "simulation.duration=5.0"],  # SIM gives --duration 0.2
            "--duration and --set simulation.duration=5.0 both set simulation.duration; "
            "--duration wins",
            ("simulation", "duration"),
            0.2,
        ),
        (
            ["--set", "engine.bore=0.081", "--set", "engine.bore=0.082"],
            "engine.bore is set 2 times (0.081, 0.082); the last, 0.082, wins",
            ("engine", "bore"),
            0.082,
        ),
    ],
)
def test_simulate_conflict_is_named_and_the_winner_used(
    capsys, tmp_path, argv, warning, path, used
):
    out = tmp_path / "run"
    code, stdout, err = run(capsys, *SIM, *argv, "--out", str(out), "--json")
    assert code == 0, err
    assert f"cranksim: warning: {warning}" in err
    json.loads(stdout)  # the warning is on stderr: stdout stays one JSON object
    summary = json.loads((out / "summary.json").read_text())
    assert summary["parameters"][path[0]][path[1]] == used


def test_start_conflicts(capsys):
    code, out, err = run(
        capsys,
        "start",
        "--temperature",
        "20",
        "--aid",
        "none",
        "--set",
        "conditions.temperature=250.0",
        "--set",
        "start.aid=glow_plugs",
        "--json",
    )
    assert code == 0, err
    doc = json.loads(out)
    assert doc["temperature_C"] == pytest.approx(20.0) and doc["aid"] == "none"
    assert "--temperature and --set conditions.temperature=250.0" in err
    assert "--aid and --set start.aid=glow_plugs both set start.aid; --aid wins" in err


def test_sweep_axis_wins_over_a_set_temperature(capsys):
    code, out, err = run(
        capsys,
        "sweep",
        "--temperatures",
        "20",
        "--duration",
        "0.2",
        "--workers",
        "0",
        "--no-progress",
        "--set",
        "conditions.temperature=250.0",
        "--set",
        "simulation.duration=3.0",
        "--json",
    )
    assert code == 0, err
    (row,) = json.loads(out)["rows"]
    assert row["temperature_C"] == 20.0
    assert "--temperatures and --set conditions.temperature=250.0 both set" in err
    assert "--duration and --set simulation.duration=3.0 both set simulation.duration" in err
