"""``cranksim limit`` (the start criterion moved from tests/test_cli_start.py, every check
kept)."""

from __future__ import annotations

import json

import pytest

from tests.cli.helpers import assert_one_error, run, run_json


def test_limit_criterion_start_finds_the_limit(capsys, tmp_path):
    out = tmp_path / "limit"
    code, stdout, err = run(
        capsys, "limit", "--criterion", "start", "--t-low", "0", "--t-high", "10", "--out",
        str(out),
    )  # fmt: skip
    assert code == 0, err
    doc = json.loads((out / "limit.json").read_text())
    assert doc["command"] == "limit" and doc["criterion"] == "start"
    assert doc["status"] == "found" and doc["aid"] == "none"
    # +8.5 C with the default set (docs/start_acceptance.md); near it the outcome is not
    # monotonic in the temperature (fires, and the run-up succeeds or not), so the bracket
    # starts well below it: at 0 C the engine fires but does not run up
    assert 0.0 < doc["temperature_C"] <= 10.0
    lines = stdout.splitlines()
    assert lines[0] == doc["message"] and lines[0].startswith("start limit +")
    assert len(lines) == 1 + len(doc["points"])  # the message, one line per evaluated point
    by_t = {p["temperature_C"]: p for p in doc["points"]}
    assert by_t[10.0]["started"] and not by_t[0.0]["started"]
    assert f"{doc['temperature_C']:+7.2f} C  started   idle after" in stdout
    assert f"{0.0:+7.2f} C  no start  {by_t[0.0]['reason']}" in stdout
    # --json: the same document on stdout
    assert run_json(capsys, "limit", "--criterion", "start", "--aid", "none", "--t-low", "0",
                    "--t-high", "10") == doc  # fmt: skip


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
    ],
)
def test_errors_are_one_readable_line(capsys, argv, expected):
    code, out, err = run(capsys, *argv)
    assert_one_error(code, out, err, expected)
