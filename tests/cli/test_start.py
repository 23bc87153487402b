"""``cranksim start``: a whole start from key-on, run in-process through ``main([...])``
(moved from tests/test_cli_start.py, every check kept).

A start at +20 C takes about 0.05 s once compiled; a start that fires but does not run up
(+10..+15 C unaided) about 0.1 s; one that never fires cranks 10 s of simulated time (about
0.5 s), so the ranges below avoid the cold.
"""

from __future__ import annotations

import json

import pytest

from tests.cli.helpers import assert_one_error, run, run_json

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


@pytest.mark.parametrize(
    "argv, expected",
    [
        (["start", "--aid", "nonsense"], ["--aid", "'nonsense'", "glow_plugs"]),
        (["start", "--temperature", "-40"], ["-40 C", "-30 C .. +90 C"]),
        (["start", "--plot"], ["--plot needs --out"]),
    ],
)
def test_errors_are_one_readable_line(capsys, argv, expected):
    code, out, err = run(capsys, *argv)
    assert_one_error(code, out, err, expected)
