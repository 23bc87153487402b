"""``cranksim simulate``, run in-process through ``main([...])`` (moved from
tests/test_cli.py, every check kept)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from cranksim.params.loader import load_params, to_toml
from tests.cli.helpers import assert_one_error, run, run_json

TRACE_HEADER = (
    "time_s,crank_angle_deg,crank_speed_rpm,motor_speed_rpm,current_A,battery_voltage_V,"
    "starter_voltage_V"
)


def test_simulate_json(capsys):
    doc = run_json(capsys, "simulate", "--duration", "1")
    for key in ("mean_crank_speed_rpm", "peak_current_A", "energy_audit", "temperature_C"):
        assert key in doc
    assert doc["duration_s"] == 1.0
    assert doc["energy_audit"]["closure_error_fraction"] < 0.01


def test_simulate_summary_table(capsys):
    code, out, err = run(capsys, "simulate", "--duration", "1", "--stiff-source", "--no-solenoid")
    assert code == 0, err
    assert "mean_crank_speed_rpm" in out
    assert "closure error" in out
    assert "solenoid_J" in out


def test_simulate_out_writes_folder(capsys, tmp_path):
    out_dir = tmp_path / "run"
    code, out, err = run(capsys, "simulate", "--duration", "1", "--out", str(out_dir), "--plot")
    assert code == 0, err
    header = (out_dir / "trace.csv").read_text().splitlines()[0]
    assert header.startswith(TRACE_HEADER)
    summary = json.loads((out_dir / "summary.json").read_text())
    assert summary["duration_s"] == 1.0
    assert summary["parameters"]["simulation"]["duration"] == 1.0  # the exact values used
    for name in ("speed.png", "current.png", "voltage.png", "loss_torques.png"):
        assert (out_dir / name).stat().st_size > 20_000
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]  # no temporaries


def test_simulate_out_unwritable(capsys, tmp_path):
    blocker = tmp_path / "file.txt"
    blocker.write_text("a regular file")
    code, out, err = run(capsys, "simulate", "--duration", "1", "--out", str(blocker / "run"))
    assert code == 2
    assert err.startswith("cranksim: error: cannot write to")
    assert "Traceback" not in out + err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file.txt"]  # nothing left behind
    assert blocker.read_text() == "a regular file"


# ---------------------------------------------------------------- user errors
def _toml(tmp_path: Path, edit) -> str:
    text = to_toml(load_params("ned-r78m45"))
    path = tmp_path / "set.toml"
    path.write_text(edit(text))
    return str(path)


def _drop_line(prefix: str):
    return lambda t: "\n".join(ln for ln in t.splitlines() if not ln.startswith(prefix))


FILE_ERRORS = {
    "unknown key": (
        lambda t: t.replace("\nbore = ", "\nboer = "),
        ["engine.boer", "did you mean 'engine.bore'"],
    ),
    "wrong type": (
        lambda t: t.replace("cylinders = { value = 5,", 'cylinders = { value = "five",'),
        ["engine.cylinders", "'five'"],
    ),
    "missing value": (_drop_line("bore = "), ["missing required value 'engine.bore'"]),
    "malformed toml": (lambda t: t.replace("[engine]", "[engine"), ["malformed TOML"]),
}


@pytest.mark.parametrize("case", list(FILE_ERRORS))
def test_bad_parameter_file(capsys, tmp_path, case):
    edit, expected = FILE_ERRORS[case]
    path = _toml(tmp_path, edit)
    for argv in (["params", "check", path], ["simulate", "--params", path, "--duration", "1"]):
        code, out, err = run(capsys, *argv)
        assert code == 2, (case, argv)
        assert_one_error(code, out, err, expected, first=True)
        assert path in err


SET_ERRORS = {
    "unknown set name": (["--params", "ned-r87m45"], ["ned-r87m45", "did you mean 'ned-r78m45'"]),
    "set without =": (["--set", "engine.bore"], ["'engine.bore'", "section.key=value"]),
    "set unknown path": (["--set", "engine.bores=0.08"], ["engine.bores", "'engine.bore'"]),
    "wrong type via set": (["--set", "engine.bore=wide"], ["engine.bore = 'wide'"]),
    "out of bounds": (["--set", "engine.bore=0.5"], ["engine.bore = 0.5", "0.3"]),
    "rod shorter than crank radius": (["--set", "engine.stroke=0.3"], ["rod_length = 0.147"]),
    "ivc after evo": (["--set", "engine.ivc=9.0"], ["ivc = 9.0", "evo"]),
    "compression ratio 1": (["--set", "engine.compression_ratio=1.0"], ["compression_ratio"]),
    "compression ratio below 1": (
        ["--set", "engine.compression_ratio=0.5"],
        ["engine.compression_ratio = 0.5"],
    ),
    "negative resistance": (["--set", "cable.r_nom=-0.001"], ["cable.r_nom = -0.001"]),
    "temperature out of range": (["--temperature", "-40"], ["-40 C", "-30 C .. +90 C"]),
    "duration out of range": (["--duration", "1000"], ["simulation.duration = 1000.0", "120"]),
    "duration zero": (["--duration", "0"], ["simulation.duration = 0.0"]),
    "plot without out": (["--plot"], ["--plot needs --out"]),
}


@pytest.mark.parametrize("case", list(SET_ERRORS))
def test_bad_simulate_input(capsys, case):
    argv, expected = SET_ERRORS[case]
    extra = [] if "--duration" in argv else ["--duration", "1"]
    code, out, err = run(capsys, "simulate", *argv, *extra)
    assert code == 2, case
    assert_one_error(code, out, err, expected, first=True)
