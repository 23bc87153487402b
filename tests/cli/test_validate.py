"""``cranksim validate`` (moved from tests/test_cli.py, every check kept)."""

from __future__ import annotations

import json

from tests.cli.helpers import run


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
