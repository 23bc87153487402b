"""``cranksim characteristic`` (moved from tests/test_cli.py, every check kept)."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from tests.cli.helpers import assert_one_error, run, run_json

REFERENCE = Path(__file__).parents[1] / "reference" / "starter_characteristic.csv"
PNG = b"\x89PNG"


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


def test_characteristic_table(capsys):
    code, out, _ = run(capsys, "characteristic", "--temperature", "-30")
    assert code == 0
    assert "load_torque_Nm" in out and "output_speed_rpm" in out and "-30 C" in out


def test_characteristic_plot(capsys, tmp_path):
    """The old spelling ``--plot FILE.png`` (deprecated) still writes FILE.png."""
    png = tmp_path / "char.png"
    code, out, err = run(capsys, "characteristic", "--plot", str(png), "--json")
    assert code == 0, err
    assert f"cranksim: warning: --plot {png} is deprecated, use --plot --out DIR" in err
    json.loads(out)  # --plot does not add anything to stdout in --json mode
    assert png.read_bytes()[:4] == PNG and png.stat().st_size > 20_000


def test_characteristic_plot_into_out(capsys, tmp_path):
    """--plot is a flag: the figure goes into --out DIR, beside the table."""
    out = tmp_path / "char"
    code, stdout, err = run(capsys, "characteristic", "--plot", "--out", str(out), "--json")
    assert code == 0, err
    doc = json.loads(stdout)  # --plot adds nothing to stdout in --json mode
    assert json.loads((out / "characteristic.json").read_text()) == doc
    png = out / "characteristic.png"
    assert png.read_bytes()[:4] == PNG and png.stat().st_size > 20_000


def test_characteristic_plot_needs_out(capsys):
    code, out, err = run(capsys, "characteristic", "--plot")
    assert_one_error(code, out, err, ["--plot needs --out DIR"])


def test_characteristic_temperature_out_of_range(capsys):
    code, out, err = run(capsys, "characteristic", "--temperature", "-40")
    assert code == 2
    assert_one_error(code, out, err, ["temperature -40 C"], first=True)


def test_characteristic_negative_load(capsys):
    code, out, err = run(capsys, "characteristic", "--load", "-5")
    assert code == 2
    assert_one_error(code, out, err, ["load torque -5.0"], first=True)
