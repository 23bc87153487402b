"""``cranksim attempts`` (issue 22): the table, --json, --out with --plot, --duty, bad input."""

from __future__ import annotations

import json

import pytest

from cranksim.cli.main import main

PNG = b"\x89PNG\r\n\x1a\n"


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_json_of_cranking_attempts(capsys):
    code, out, err = run(
        capsys,
        "attempts",
        "--temperature",
        "-25",
        "--crank",
        "2",
        "--pause",
        "10",
        "--count",
        "2",
        "--no-start",
        "--json",
    )
    assert code == 0, err
    doc = json.loads(out)
    assert doc["temperature_C"] == pytest.approx(-25.0)
    assert [a["number"] for a in doc["attempts"]] == [1, 2]
    w = [a["end_C"]["winding_C"] for a in doc["attempts"]]
    assert w[1] > w[0] > -25.0
    assert doc["whole_start"] is False and doc["stopped"] is None
    assert set(doc["time_constants_s"]) >= {"rest", "cranking", "estimates_from_masses"}


def test_the_table_and_the_folder(capsys, tmp_path):
    out_dir = tmp_path / "att"
    code, out, err = run(
        capsys,
        "attempts",
        "--temperature",
        "-25",
        "--crank",
        "1",
        "--pause",
        "5",
        "--count",
        "2",
        "--no-start",
        "--out",
        str(out_dir),
        "--plot",
    )
    assert code == 0, err
    assert "2 attempts at -25 C" in out and "winding C" in out
    assert (out_dir / "attempts.png").read_bytes()[:8] == PNG
    header = (out_dir / "trace.csv").read_text().splitlines()[0]
    assert header.startswith("time_s,winding_C,core_C,commutator_C")
    summary = json.loads((out_dir / "summary.json").read_text())
    assert len(summary["attempts"]) == 2 and "starter_thermal" in summary["parameters"]


def test_duty(capsys):
    code, out, err = run(
        capsys,
        "attempts",
        "--temperature",
        "20",
        "--duty",
        "60",
        "--hours",
        "0.05",
        "--no-start",
        "--json",
    )
    assert code == 0, err
    doc = json.loads(out)
    assert len(doc["restarts"]) == 3 and doc["engine_temperature_C"] == pytest.approx(90.0)
    assert doc["charge_balance_Ah"] > 0.0 and doc["final_state_of_charge"] == 1.0


@pytest.mark.parametrize(
    "argv, expected",
    [
        (["--count", "0"], "must be >= 1"),
        (["--crank", "0", "--no-start"], "crank"),
        (["--plot"], "--plot needs --out"),
        (["--temperature", "-60"], "temperature"),
        (["--set", "starter_thermal.air_gap=-1"], "starter_thermal.air_gap"),
    ],
)
def test_bad_input_is_one_message_and_exit_2(capsys, argv, expected):
    code, out, err = run(capsys, "attempts", *argv)
    assert code == 2 and expected in err and "Traceback" not in err
