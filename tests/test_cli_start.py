"""The whole start on the command line: ``start``, ``limit --criterion start``,
``sweep --start``, run in-process through ``main([...])`` as in tests/test_cli.py.

A start at +20 C takes about 0.05 s once compiled; a start that fires but does not run up
(+10..+15 C unaided) about 0.1 s; one that never fires cranks 10 s of simulated time (about
0.5 s), so the ranges below avoid the cold.
"""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

from cranksim.cli import main as cli
from cranksim.params.loader import load_params
from cranksim.studies.runner import START_COLUMNS, make_case, run_cases

main = cli.main
PNG = b"\x89PNG\r\n\x1a\n"
SUMMARY_KEYS = {
    "started",
    "reason",
    "time_to_mesh_s",
    "time_to_first_fire_s",
    "time_to_idle_s",
    "key_release_s",
    "fires",
    "misfires",
    "peak_current_A",
    "min_battery_voltage_V",
    "mean_cranking_speed_rpm",
    "energy_audit",
    "engagement_energy_audit",
}


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def run_json(capsys, *argv: str) -> dict:
    code, out, err = run(capsys, *argv, "--json")
    assert code == 0, err
    return json.loads(out)  # the whole of stdout is one JSON object


def _assert_one_error(code: int, out: str, err: str, expected: list[str]) -> None:
    assert code == 2
    assert out == ""
    assert err.count("error:") == 1, err
    assert "Traceback" not in err
    line = next(ln for ln in err.splitlines() if "error:" in ln)
    for text in expected:
        assert text in line, (text, err)


# ---------------------------------------------------------------- cranksim start
def test_start_json_at_plus20(capsys):
    doc = run_json(capsys, "start", "--temperature", "20")
    assert SUMMARY_KEYS <= set(doc), SUMMARY_KEYS - set(doc)
    assert doc["started"] is True and doc["reason"] is None
    assert doc["temperature_C"] == pytest.approx(20.0) and doc["aid"] == "none"
    assert 0.0 < doc["time_to_mesh_s"] < doc["time_to_first_fire_s"] < doc["time_to_idle_s"] < 2.0
    assert doc["fires"] > 0 and doc["peak_current_A"] > 500.0
    assert doc["energy_audit"]["closure_error_fraction"] < 0.01


def test_start_plot_writes_the_figures(capsys, tmp_path):
    out = tmp_path / "run"
    code, stdout, err = run(capsys, "start", "--temperature", "20", "--out", str(out), "--plot")
    assert code == 0, err
    assert "start at +20 C (oil +20 C), aid none: started" in stdout
    assert f"results written to {out}/" in stdout
    for name in ("start.png", "engagement.png"):
        data = (out / name).read_bytes()
        assert data[:8] == PNG and len(data) > 20_000, name
    assert {"trace.csv", "summary.json"} <= {p.name for p in out.iterdir()}
    assert json.loads((out / "summary.json").read_text())["started"] is True


def test_start_trace_as_parquet(capsys, tmp_path):
    from cranksim.io.tables import read_table, read_table_metadata

    out = tmp_path / "run"
    code, _, err = run(capsys, "start", "--temperature", "20", "--out", str(out), "--format",
                       "parquet")  # fmt: skip
    assert code == 0, err
    df = read_table(out / "trace.parquet")
    assert {"heat_release_rate_kW", "plunger_travel_mm", "key"} <= set(df.columns)
    units, meta = read_table_metadata(out / "trace.parquet")
    assert units["heat_release_rate_kW"]["unit"] == "kW"
    assert units["pinion_travel_mm"]["unit"] == "mm"
    assert meta["summary"]["started"] is True


# ---------------------------------------------------------------- limit --criterion start
def test_limit_criterion_start_finds_the_limit(capsys, tmp_path):
    out = tmp_path / "limit"
    code, stdout, err = run(
        capsys, "limit", "--criterion", "start", "--t-low", "8", "--t-high", "10", "--out",
        str(out),
    )  # fmt: skip
    assert code == 0, err
    doc = json.loads((out / "limit.json").read_text())
    assert doc["command"] == "limit" and doc["criterion"] == "start"
    assert doc["status"] == "found" and doc["aid"] == "none"
    assert 8.0 < doc["temperature_C"] <= 10.0  # the default set's limit is +8.25 C
    lines = stdout.splitlines()
    assert lines[0] == doc["message"] and lines[0].startswith("start limit +")
    assert len(lines) == 1 + len(doc["points"])  # the message, one line per evaluated point
    by_t = {p["temperature_C"]: p for p in doc["points"]}
    assert by_t[10.0]["started"] and not by_t[8.0]["started"]
    assert f"{doc['temperature_C']:+7.2f} C  started   idle after" in stdout
    assert f"{8.0:+7.2f} C  no start  {by_t[8.0]['reason']}" in stdout
    # --json: the same document on stdout
    assert run_json(capsys, "limit", "--criterion", "start", "--aid", "none", "--t-low", "8",
                    "--t-high", "10") == doc  # fmt: skip


# ---------------------------------------------------------------- sweep --start
def test_sweep_start_adds_the_start_columns(capsys, tmp_path):
    out = tmp_path / "sweep"
    doc = run_json(
        capsys, "sweep", "--temperature", "0,20", "--start", "--workers", "0", "--duration",
        "1", "--no-progress", "--out", str(out),
    )  # fmt: skip
    cold, warm = doc["rows"]
    assert warm["started"] is True and warm["start_reason"] == ""
    assert 0.0 < warm["time_to_first_fire_s"] < warm["time_to_idle_s"] < 2.0
    assert cold["started"] is False and cold["time_to_idle_s"] is None  # NaN in the table
    assert cold["start_reason"] == "compression temperature too low"
    assert isinstance(cold["misfires"], int)
    table = pd.read_csv(out / "sweep.csv", keep_default_na=False)
    cols = list(table.columns)
    assert cols[-7:] == [*START_COLUMNS, "status", "error"]
    assert (out / "sweep_start.png").read_bytes()[:8] == PNG
    code, text, err = run(
        capsys, "sweep", "--temperature", "0,20", "--start", "--workers", "0", "--duration",
        "1", "--no-progress",
    )  # fmt: skip
    assert code == 0, err
    assert "started  idle [s]  fire [s]  misfires" in text
    assert "no start (compression temperature too low): 0 C" in text


def test_start_cases_on_dask_match_in_process():
    """The start runs inside the runner's task, so a Dask cluster gives the same table."""
    base = load_params("ned-r78m45")
    cases = [make_case(20.0, start=True), make_case(20.0, {"start.aid": "glow_plugs"}, start=True)]
    assert cases[0].key != make_case(20.0).key  # a start case is another case
    serial = run_cases(base, cases, workers=0, duration=0.5)
    dask = run_cases(base, cases, workers=1, duration=0.5)
    pd.testing.assert_frame_equal(serial, dask)
    assert serial["started"].tolist() == [True, True]
    assert list(serial.columns[-7:]) == [*START_COLUMNS, "status", "error"]


def test_sweep_start_needs_a_set_that_can_start(capsys):
    code, out, err = run(capsys, "sweep", "--params", "r78m45-bench", "--temperature", "20",
                         "--start", "--workers", "0")  # fmt: skip
    _assert_one_error(code, out, err, ["r78m45-bench", "a start needs", "first_law"])


# ---------------------------------------------------------------- user errors
@pytest.mark.parametrize(
    "argv, expected",
    [
        (
            ["limit", "--criterion", "speed", "--aid", "glow_plugs"],
            ["--aid belongs to --criterion start"],
        ),
        (["limit", "--aid", "glow_plugs"], ["--aid belongs to --criterion start"]),
        (
            ["limit", "--criterion", "start", "--min-speed", "120"],
            ["--min-speed/--min-speed-curve belong to --criterion speed"],
        ),
        (["limit", "--criterion", "start", "--duration", "3"], ["--duration belongs to"]),
        (["start", "--aid", "nonsense"], ["--aid", "'nonsense'", "glow_plugs"]),
        (["start", "--temperature", "-40"], ["-40 C", "-30 C .. +90 C"]),
        (["start", "--plot"], ["--plot needs --out"]),
    ],
)
def test_errors_are_one_readable_line(capsys, argv, expected):
    code, out, err = run(capsys, *argv)
    _assert_one_error(code, out, err, expected)


def test_report_start_temperatures_are_checked(capsys, tmp_path):
    out = tmp_path / "r.html"
    code, stdout, err = run(capsys, "report", "--start-temperatures", "-45,20", "--out", str(out))
    _assert_one_error(code, stdout, err, ["-45", "validity range"])
    assert not Path(out).exists()
