"""The command line, run in-process through ``main([...])`` (plus one real subprocess)."""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import pytest

from cranksim.cli import main as cli
from cranksim.params.loader import load_params, to_toml

main = cli.main

REFERENCE = Path(__file__).parent / "reference" / "starter_characteristic.csv"
TRACE_HEADER = (
    "time_s,crank_angle_deg,crank_speed_rpm,motor_speed_rpm,current_A,battery_voltage_V,"
    "starter_voltage_V"
)


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def run_json(capsys, *argv: str) -> dict:
    code, out, err = run(capsys, *argv, "--json")
    assert code == 0, err
    return json.loads(out)  # the whole of stdout is one JSON object


# ---------------------------------------------------------------- JSON outputs
def test_characteristic_json_keys(capsys):
    doc = run_json(capsys, "characteristic")
    assert set(doc) == {"temperature_C", "rows"}
    assert doc["temperature_C"] == 20.0
    assert [r["load_torque_Nm"] for r in doc["rows"]] == [0, 5, 10, 15, 20]
    assert set(doc["rows"][0]) == {
        "load_torque_Nm",
        "current_A",
        "input_voltage_V",
        "output_power_kW",
        "output_speed_rpm",
        "efficiency",
    }


def _reference_rows(temperature_c: float) -> dict[float, dict[str, float]]:
    with REFERENCE.open() as fh:
        return {
            float(r["load_torque_Nm"]): {k: float(v) for k, v in r.items() if k != "source"}
            for r in csv.DictReader(fh)
            if r["source"] == "thesis_model" and float(r["temperature_C"]) == temperature_c
        }


@pytest.mark.parametrize("temperature_c", [20.0, -30.0])
def test_characteristic_matches_thesis_model_rows(capsys, temperature_c):
    """Against thesis section 3.8, Table 1 (+20 C) / Table 2 (-30 C), column "Model".

    Source: tests/reference/starter_characteristic.csv (see its README). Tolerances:
    3 % relative for current, output power and output speed, 0.15 V absolute for the
    voltage, at the loaded points 5-20 N m (the thesis prints 3 significant digits).
    """
    ref = _reference_rows(temperature_c)
    doc = run_json(
        capsys,
        "characteristic",
        "--temperature",
        str(temperature_c),
        "--load",
        "5",
        "10",
        "15",
        "20",
    )
    assert doc["temperature_C"] == temperature_c
    for row in doc["rows"]:
        r = ref[row["load_torque_Nm"]]
        for q in ("current_A", "output_power_kW", "output_speed_rpm"):
            assert row[q] == pytest.approx(r[q], rel=0.03), (row["load_torque_Nm"], q)
        assert row["input_voltage_V"] == pytest.approx(r["input_voltage_V"], abs=0.15)


def test_validate_json_all_pass(capsys):
    code, out, err = run(capsys, "validate", "--json")
    doc = json.loads(out)
    assert set(doc) == {"cases"}
    assert len(doc["cases"]) == 8  # 6 against the thesis model, 2 against the Bosch rows
    for case in doc["cases"]:
        assert set(case) == {"name", "max_error", "tolerance", "passed"}
        assert case["passed"] is True, case  # the hold-out too (issue 23: power vs T x n)
    assert code == 0, err  # every case passes: exit 0 (1 exactly when a case fails)


def test_validate_fails_with_exit_1(capsys):
    code, out, err = run(capsys, "validate", "--set", "starter.r_stray_ref=0.01")
    assert code == 1
    assert "FAIL" in out
    assert "Traceback" not in out + err


def test_params_show_json(capsys):
    doc = run_json(capsys, "params", "show", "ned-r78m45")
    assert doc["name"] == "ned-r78m45"
    bore = doc["parameters"]["engine"]["bore"]
    assert bore == {
        "value": 0.081,
        "unit": "m",
        "status": "given",
        "source": bore["source"],
    }
    assert "81 mm" in bore["source"]
    assert doc["parameters"]["battery"]["r_internal_ref"]["unit"] == "Ohm"


def test_params_show_override_marked(capsys):
    doc = run_json(capsys, "params", "show", "--set", "engine.bore=0.082")
    assert doc["parameters"]["engine"]["bore"]["value"] == 0.082
    assert doc["parameters"]["engine"]["bore"]["status"] == "override"


def test_params_list_and_show_table(capsys):
    code, out, _ = run(capsys, "params", "list")
    assert code == 0
    assert "ned-r78m45" in out and "r78m45-bench" in out
    code, out, _ = run(capsys, "params", "show", "r78m45-bench")
    assert code == 0
    assert "battery.u0_ref" in out and "calibrated" in out and "Ohm" in out


def test_params_check_ok(capsys, tmp_path):
    path = tmp_path / "good.toml"
    path.write_text(to_toml(load_params("ned-r78m45")))
    code, out, err = run(capsys, "params", "check", str(path))
    assert code == 0, err
    assert out.strip() == f"{path}: ok"


def test_characteristic_table(capsys):
    code, out, _ = run(capsys, "characteristic", "--temperature", "-30")
    assert code == 0
    assert "load_torque_Nm" in out and "output_speed_rpm" in out and "-30 C" in out


def test_characteristic_plot(capsys, tmp_path):
    png = tmp_path / "char.png"
    code, out, err = run(capsys, "characteristic", "--plot", str(png), "--json")
    assert code == 0, err
    json.loads(out)  # --plot does not add anything to stdout in --json mode
    assert png.read_bytes()[:4] == b"\x89PNG" and png.stat().st_size > 20_000


def test_entry_point_subprocess():
    """``python -m cranksim`` is the real command (the console script calls the same main)."""
    proc = subprocess.run(
        [sys.executable, "-m", "cranksim", "characteristic", "--json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    doc = json.loads(proc.stdout)
    assert doc["temperature_C"] == 20.0 and len(doc["rows"]) == 5


# ---------------------------------------------------------------- simulate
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
        _assert_one_error(out, err, expected)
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
    _assert_one_error(out, err, expected)


def test_characteristic_temperature_out_of_range(capsys):
    code, out, err = run(capsys, "characteristic", "--temperature", "-40")
    assert code == 2
    _assert_one_error(out, err, ["temperature -40 C"])


def test_characteristic_negative_load(capsys):
    code, out, err = run(capsys, "characteristic", "--load", "-5")
    assert code == 2
    _assert_one_error(out, err, ["load torque -5.0"])


def _assert_one_error(out: str, err: str, expected: list[str]) -> None:
    assert out == ""
    assert err.startswith("cranksim: error: ")
    assert err.count("cranksim: error:") == 1
    assert "Traceback" not in err
    for text in expected:
        assert text in err, (text, err)


def test_usage_error_exit_2(capsys):
    code, out, err = run(capsys, "characteristic", "--temperature", "warm")
    assert code == 2
    assert "warm" in err and "Traceback" not in err
    code, _, err = run(capsys, "no-such-command")
    assert code == 2


def test_help_exit_0(capsys):
    code, out, _ = run(capsys, "--help")
    assert code == 0 and "simulate" in out


def test_keyboard_interrupt_exit_130(capsys, monkeypatch):
    def interrupted(args):
        raise KeyboardInterrupt

    monkeypatch.setattr(cli, "cmd_validate", interrupted)
    code, out, err = run(capsys, "validate")
    assert code == 130
    assert err.strip() == "cranksim: interrupted"
    assert "Traceback" not in err


# ---------------------------------------------------------------- friction (issue 19)
FRICTION_QUICK = ("friction", "--temperatures", "90", "--speeds", "1000,2000",
                  "--decay-duration", "0.5")  # fmt: skip


def test_friction_json_is_the_study_data(capsys):
    from cranksim.studies.friction import friction_curves

    doc = run_json(capsys, *FRICTION_QUICK)
    assert set(doc) == {"command", "parameters", "curves", "decay"}
    assert doc["curves"]["friction"] == "components"  # the set's default
    assert doc["curves"]["speeds_rpm"] == pytest.approx([1000.0, 2000.0], rel=1e-12)
    # the library's numbers, in kPa (the CLI only converts)
    ref = friction_curves("ned-r78m45", [363.15], [1000 * 3.141592653589793 / 30])
    assert doc["curves"]["total_kPa"][0][0] == pytest.approx(ref.total[0, 0] / 1e3, rel=1e-12)
    assert doc["decay"]["speed_rpm"] == pytest.approx(1000.0)


def test_friction_table_and_bad_input(capsys, tmp_path):
    code, out, _ = run(capsys, *FRICTION_QUICK)
    assert code == 0 and "PNH" in out and "decay at 1000 rpm" in out
    code, _, err = run(capsys, *FRICTION_QUICK, "--plot")
    assert code == 2 and "--out" in err and "Traceback" not in err
    code, _, err = run(capsys, "friction", "--speeds", "0")
    assert code == 2 and "speeds" in err and "Traceback" not in err
