"""cranksim friction (issue 19): the motored FMEP study on the command line."""

from __future__ import annotations

import math

import pytest

from tests.cli.helpers import run, run_json

FRICTION_QUICK = ("friction", "--temperatures", "90", "--speeds", "1000,2000",
                  "--decay-duration", "0.5")  # fmt: skip


def test_friction_json_is_the_study_data(capsys):
    from cranksim.studies.friction import friction_curves

    doc = run_json(capsys, *FRICTION_QUICK)
    assert set(doc) == {"command", "parameters", "curves", "decay"}
    assert doc["curves"]["friction"] == "components"  # the set's default
    assert doc["curves"]["speeds_rpm"] == pytest.approx([1000.0, 2000.0], rel=1e-12)
    # the library's numbers, in kPa (the CLI only converts)
    ref = friction_curves("ned-r78m45", [363.15], [1000 * math.pi / 30])
    assert doc["curves"]["total_kPa"][0][0] == pytest.approx(ref.total[0, 0] / 1e3, rel=1e-12)
    assert doc["decay"]["speed_rpm"] == pytest.approx(1000.0)


def test_friction_table_and_bad_input(capsys):
    code, out, _ = run(capsys, *FRICTION_QUICK)
    assert code == 0 and "PNH" in out and "decay at 1000 rpm" in out
    code, _, err = run(capsys, *FRICTION_QUICK, "--plot")
    assert code == 2 and "--out" in err and "Traceback" not in err
    code, _, err = run(capsys, "friction", "--speeds", "0")
    assert code == 2 and "speeds" in err and "Traceback" not in err


def test_friction_plot_writes_the_figures(capsys, tmp_path):
    out = tmp_path / "fr"
    code, _, err = run(capsys, *FRICTION_QUICK, "--plot", "--out", str(out))
    assert code == 0, err
    pngs = sorted(p.name for p in out.glob("*.png"))
    assert len(pngs) == 2, pngs  # the FMEP curves and the decay
    assert all((out / p).stat().st_size > 10_000 for p in pngs)
