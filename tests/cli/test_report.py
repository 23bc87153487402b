"""``cranksim report`` on the command line (moved from tests/test_cli_start.py)."""

from __future__ import annotations

from pathlib import Path

from tests.cli.helpers import assert_one_error, run


def test_report_start_temperatures_are_checked(capsys, tmp_path):
    out = tmp_path / "r.html"
    code, stdout, err = run(capsys, "report", "--start-temperatures", "-45,20", "--out", str(out))
    assert_one_error(code, stdout, err, ["-45", "validity range"])
    assert not Path(out).exists()
