"""The figures of repeated attempts and of a duty (cranksim.plotting.attempts)."""

from __future__ import annotations

import pytest

from cranksim.physics.starter_thermal import NODE_NAMES
from cranksim.plotting.attempts import LABELS, attempts_figure, duty_figure, sequence_figure
from cranksim.studies.attempts import attempts
from cranksim.studies.duty import duty

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def result():
    return attempts("ned-r78m45", 248.15, crank=1.0, pause=5.0, count=2, start=False)


def test_the_panels_show_every_node_the_electrolyte_and_the_charge(result):
    fig = sequence_figure(result.history, result.windows, "t", {"limit": 428.15})
    temps, electrolyte, soc = fig.axes
    assert [line.get_label() for line in temps.get_lines()][:6] == [LABELS[n] for n in NODE_NAMES]
    y = temps.get_lines()[0].get_ydata()
    assert y[0] == pytest.approx(-25.0) and max(y) > -20.0  # degC, the winding warmed
    assert soc.get_lines()[0].get_ydata()[0] == pytest.approx(100.0)  # percent
    assert len(temps.patches) == len(result.windows)  # the runs shaded
    assert electrolyte.get_ylabel().startswith("electrolyte")


def test_the_files(result, tmp_path):
    assert attempts_figure(result, tmp_path / "a.png").read_bytes()[:8] == PNG
    d = duty("ned-r78m45", 293.15, 60.0, hours=0.05, start=False)
    assert duty_figure(d, tmp_path / "d.png").read_bytes()[:8] == PNG
