"""``cranksim sweep`` (the start columns moved from tests/test_cli_start.py, every check
kept)."""

from __future__ import annotations

import pandas as pd

from cranksim.params.loader import load_params
from cranksim.studies.runner import START_COLUMNS, make_case, run_cases
from tests.cli.helpers import assert_one_error, run, run_json

PNG = b"\x89PNG\r\n\x1a\n"


def test_sweep_start_adds_the_start_columns(capsys, tmp_path):
    out = tmp_path / "sweep"
    doc = run_json(
        capsys, "sweep", "--temperatures", "0,20", "--start", "--workers", "0", "--duration",
        "1", "--no-progress", "--out", str(out), "--plot",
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
        capsys, "sweep", "--temperatures", "0,20", "--start", "--workers", "0", "--duration",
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
    assert_one_error(code, out, err, ["r78m45-bench", "a start needs", "first_law"])
