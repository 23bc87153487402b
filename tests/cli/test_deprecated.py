"""The old spellings keep working for one version, with ``cranksim: warning: --x is
deprecated, use --y`` on stderr (issue 18 item 5): the rewriting alone, then each spelling
end to end."""

from __future__ import annotations

import json

import pytest

import cranksim.report.html
from cranksim.cli.deprecated import DEPRECATED, rewrite
from cranksim.io.atomic import file_marker
from tests.cli.helpers import run


@pytest.mark.parametrize(
    "argv, new, extra",
    [
        (["sweep", "--temperature", "-30:90:10"], ["sweep", "--temperatures", "-30:90:10"], {}),
        (["sweep", "--temperature=-30,20"], ["sweep", "--temperatures", "-30,20"], {}),
        (["sweep", "--temperature", "-20"], ["sweep", "--temperature", "-20"], {}),  # one value
        (
            ["report", "--temperature", "-20", "10", "--temperature", "-20", "--out", "r.html"],
            ["report", "--out", "r.html", "--temperatures", "-20,10,-20"],
            {},
        ),
        (["report", "--temperature", "-30:90:60"], ["report", "--temperatures", "-30:90:60"], {}),
        (["report", "--temperature", "-10"], ["report", "--temperature", "-10"], {}),
        (
            ["characteristic", "--plot", "c.png", "--json"],
            ["characteristic", "--plot", "--json"],
            {"plot_file": "c.png"},
        ),
        (["characteristic", "--plot", "--json"], ["characteristic", "--plot", "--json"], {}),
        (["montecarlo", "--no-plots", "--samples", "3"], ["montecarlo", "--samples", "3"], {}),
        (["simulate", "--temperature", "-20"], ["simulate", "--temperature", "-20"], {}),
    ],
)
def test_rewrite(argv, new, extra):
    got, got_extra, notes = rewrite(argv)
    assert got == new and got_extra == extra
    assert len(notes) == (0 if got == argv else 1)
    for note in notes:
        assert " is deprecated, use " in note or "is deprecated, leave it out" in note


def test_every_spelling_is_listed_with_its_replacement():
    assert {(s.command, s.old) for s in DEPRECATED} == {
        ("sweep", "--temperature START:STOP:STEP"),
        ("report", "--temperature T1 T2 ..."),
        ("characteristic", "--plot FILE.png"),
        ("montecarlo", "--no-plots"),
    }


def test_sweep_temperature_range(capsys):
    argv = ["sweep", "--temperature", "0,20", "--duration", "0.2", "--workers", "0"]
    code, out, err = run(capsys, *argv, "--no-progress", "--json")
    assert code == 0, err
    assert [r["temperature_C"] for r in json.loads(out)["rows"]] == [0.0, 20.0]
    assert (
        "cranksim: warning: --temperature 0,20 is deprecated, use --temperatures 0,20 "
        "(--temperature is one temperature in every command)\n"
    ) in err


def test_report_several_temperatures(capsys, monkeypatch, tmp_path):
    seen = {}

    def fake_data(params, temps, **kwargs):
        seen["temps"] = temps

    def fake_build(data):
        page = '<!DOCTYPE html><html><head><meta name="generator" content="{}"></head></html>'
        return cranksim.report.html.Report(html=page.format(file_marker("report")), title="t")

    monkeypatch.setattr(cranksim.report.html, "report_data", fake_data)
    monkeypatch.setattr(cranksim.report.html, "build_report", fake_build)
    out = tmp_path / "r.html"
    code, _, err = run(capsys, "report", "--temperature", "-20", "10", "--out", str(out))
    assert code == 0, err
    assert seen["temps"] == [-20.0, 10.0]
    assert "--temperature -20 10 is deprecated, use --temperatures -20,10" in err
    code, _, err = run(capsys, "report", "--temperatures", "-20,10", "--out", str(out))
    assert code == 0 and "deprecated" not in err and seen["temps"] == [-20.0, 10.0]
    code, _, err = run(capsys, "report", "--temperature", "-10", "--out", str(out))
    assert code == 0 and "deprecated" not in err and seen["temps"] == [-10.0]


def test_montecarlo_no_plots(capsys, tmp_path):
    spread = tmp_path / "s.toml"
    spread.write_text(
        'temperature_C = 20\nmin_speed_rpm = 100\n[spread."battery.r_internal_ref"]\n'
        'distribution = "normal"\nrelative_sd = 0.05\n'
    )
    out = tmp_path / "mc"
    code, stdout, err = run(
        capsys, "montecarlo", "--samples", "2", "--spread", str(spread), "--seed", "1",
        "--sobol", "0", "--workers", "0", "--duration", "0.2", "--no-progress", "--no-plots",
        "--out", str(out), "--json",
    )  # fmt: skip
    assert code == 0, err
    json.loads(stdout)
    assert "cranksim: warning: --no-plots is deprecated, leave it out" in err
    assert not list(out.glob("*.png"))  # no figures without --plot, as --no-plots asked
