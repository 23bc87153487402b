"""Sweeps: range and --vary parsing, the full-factorial table, its files, the CLI."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from cranksim.cli.main import build_parser
from cranksim.errors import CranksimError, ParameterError
from cranksim.params.loader import load_params
from cranksim.plotting.sweep import plot_sweep
from cranksim.studies.sweep import parse_range, parse_vary, sweep, sweep_figure_data


@pytest.fixture(scope="module")
def base():
    return load_params("ned-r78m45")


def cli(argv: list[str]) -> int:
    args = build_parser().parse_args(argv)
    return args.func(args)


def test_parse_range():
    assert parse_range("-30:90:10") == [float(t) for t in range(-30, 91, 10)]
    assert parse_range("0:1:0.1")[-1] == 1.0 and len(parse_range("0:1:0.1")) == 11
    assert parse_range("0:25:10") == [0.0, 10.0, 20.0]  # end off the grid: not included
    assert parse_range("90:-30:-60") == [90.0, 30.0, -30.0]
    assert parse_range("20") == [20.0]
    assert parse_range("-30, 0,20") == [-30.0, 0.0, 20.0]


@pytest.mark.parametrize(
    "text, match",
    [
        ("-30:90:0", "step is 0"),
        ("90:-30:10", "reversed"),
        ("-30:90:-10", "reversed"),
        ("a:b:c", "'a' is not a number"),
        ("-30:90", "START:STOP:STEP"),
        ("0:1e6:1", "more than 10000"),
        ("nan:1:1", "finite"),
        ("", "empty"),
    ],
)
def test_parse_range_rejects(text, match):
    with pytest.raises(ParameterError, match=match):
        parse_range(text)


def test_parse_vary():
    assert parse_vary("battery.r_internal_ref=0.003,0.005") == (
        "battery.r_internal_ref",
        [0.003, 0.005],
    )
    assert parse_vary("engine.ring_tensions=[70, 60, 200],[80,65,210]")[1] == [
        [70, 60, 200],
        [80, 65, 210],
    ]
    with pytest.raises(ParameterError, match="did you mean 'battery.r_internal_ref'"):
        parse_vary("battery.r_internl_ref=0.003")
    with pytest.raises(ParameterError, match="expected section.key=v1,v2"):
        parse_vary("battery.r_internal_ref")
    with pytest.raises(ParameterError, match="empty value"):
        parse_vary("battery.r_internal_ref=0.003,,0.004")


def test_bad_values_and_temperatures_fail_before_anything_runs(base, tmp_path):
    out = tmp_path / "s"
    with pytest.raises(ParameterError, match=r"battery.r_internal_ref = 5"):
        sweep(base, [20.0], {"battery.r_internal_ref": [0.003, 5]}, out_dir=out, workers=0)
    with pytest.raises(ParameterError, match="validity range"):
        sweep(base, [-40.0, 20.0], out_dir=out, workers=0)
    with pytest.raises(ParameterError, match="use --temperature"):
        sweep(base, [20.0], {"conditions.temperature": [250.0]}, out_dir=out, workers=0)
    assert not out.exists()


def test_full_factorial_sweep_writes_table_and_figures(base, tmp_path):
    vary = {"battery.r_internal_ref": [0.003, 0.006]}
    df = sweep(base, [-30.0, 20.0], vary, out_dir=tmp_path, workers=0, duration=1.0)
    plot_sweep(sweep_figure_data(df, base), tmp_path)  # the figures: drawn in plotting
    assert list(zip(df["battery.r_internal_ref"], df["temperature_C"], strict=True)) == [
        (0.003, -30.0),
        (0.003, 20.0),
        (0.006, -30.0),
        (0.006, 20.0),
    ]
    assert (df["status"] == "ok").all()
    speed = df.set_index(["battery.r_internal_ref", "temperature_C"])["mean_crank_speed_rpm"]
    assert speed[(0.003, -30.0)] < speed[(0.003, 20.0)]  # colder cranks slower
    assert speed[(0.006, -30.0)] < speed[(0.003, -30.0)]  # a weaker battery too
    for name in (
        "results.jsonl",
        "sweep.csv",
        "sweep.json",
        "sweep_speed.png",
        "sweep_current.png",
        "sweep_voltage.png",
        "starter_vs_drag.png",
    ):
        assert (tmp_path / name).stat().st_size > 0, name
    csv = pd.read_csv(tmp_path / "sweep.csv", keep_default_na=False)
    assert list(csv.columns) == list(df.columns)
    assert csv["mean_crank_speed_rpm"].tolist() == df["mean_crank_speed_rpm"].tolist()
    doc = json.loads((tmp_path / "sweep.json").read_text())
    assert doc["points"] == 4 and doc["failed"] == 0
    assert doc["axes"] == {"temperature_C": [-30.0, 20.0], **vary}


def test_cli_sweep_json_resume_and_bad_input(tmp_path, capsys):
    out = tmp_path / "run"
    argv = [
        "sweep",
        "--temperatures",
        "-30:90:60",
        "--workers",
        "0",
        "--duration",
        "1",
        "--out",
        str(out),
        "--json",
        "--no-progress",
    ]
    assert cli(argv) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["points"] == 3 and doc["failed"] == 0
    assert [r["temperature_C"] for r in doc["rows"]] == [-30.0, 30.0, 90.0]
    with pytest.raises(CranksimError, match="use --resume"):
        cli(argv)
    assert cli([*argv, "--resume"]) == 0
    assert json.loads(capsys.readouterr().out)["rows"] == doc["rows"]

    for bad, match in (
        (["--temperatures", "-30:90:0"], "step is 0"),
        (["--temperatures", "90:-30:10"], "reversed"),
        (["--temperatures", "a:b:c"], "not a number"),
        (["--vary", "battery.r_internl_ref=1"], "did you mean"),
        (["--scheduler", "tcp://127.0.0.1:1"], "tcp://127.0.0.1:1"),
    ):
        fresh = tmp_path / f"bad{len(list(tmp_path.iterdir()))}"
        with pytest.raises(CranksimError, match=match):
            cli(["sweep", "--duration", "1", "--out", str(fresh), "--no-progress", *bad])
        assert not fresh.exists()
    assert capsys.readouterr().out == ""


def test_cli_sweep_human_output(capsys):
    assert (
        cli(["sweep", "--temperature", "20", "--workers", "0", "--duration", "1", "--no-progress"])
        == 0
    )
    text = capsys.readouterr().out
    assert "speed [rpm]" in text and "1 points, 0 failed" in text


def test_figure_data_is_computed_in_the_study(base):
    vary = {"battery.r_internal_ref": [0.003, 0.006]}
    df = sweep(base, [-30.0, 0.0, 30.0], vary, workers=0, duration=1.0)
    data = sweep_figure_data(df, base, min_speed_rpm=150.0)
    assert [g.label for g in data.groups] == ["r_internal_ref=0.003", "r_internal_ref=0.006"]
    assert data.dense_C[0] == -30.0 and data.dense_C[-1] == 30.0 and len(data.dense_C) == 41
    assert np.all(data.min_speed_rpm == 150.0) and data.min_speed_text == "150 rpm"
    strong, weak = data.starter_torque_Nm
    # the starter's torque at the crank at 150 rpm: a weaker battery gives less, everywhere
    assert np.all(strong > 0) and np.all(weak < strong)
    for g, starter, cross in zip(
        data.groups, data.starter_torque_Nm, data.crossings_C, strict=True
    ):
        surplus = (
            np.interp(g.rows["temperature_C"], data.dense_C, starter)
            - g.rows["mean_drag_torque_Nm"].to_numpy()
        )
        if cross is None:
            assert np.all(surplus >= 0) or np.all(surplus < 0)
        else:
            assert -30.0 <= cross <= 30.0
