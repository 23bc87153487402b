"""The figures of a whole start (:mod:`cranksim.plotting.start`): the panels, the ignition
integral on one logarithmic scale in every run with its meaning written in, the solenoid's
currents on their own axis, the start aid's current and the ECU's supply levels."""

from __future__ import annotations

import pytest

from cranksim.plotting.start import plot_start, start_figure_object
from cranksim.solve.start import simulate_start

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def runs():
    return {
        "warm": simulate_start("ned-r78m45", 293.15),
        "plugs": simulate_start("ned-r78m45", 253.15, aid="glow_plugs"),
    }


@pytest.mark.parametrize("name", ["warm", "plugs"])
def test_the_panels(runs, name):
    fig = start_figure_object(runs[name])
    main = [ax for ax in fig.axes if ax.get_label() != "twin"][:6]
    labels = [ax.get_ylabel() for ax in fig.axes]
    assert "speed [rpm]" in labels and "motor current [A]" in labels
    assert "solenoid current [A]" in labels  # its own axis beside the motor's
    assert any(lb.startswith("start aid") for lb in labels)
    ignition = next(ax for ax in fig.axes if ax.get_ylabel() == "ignition integral [-]")
    assert ignition.get_yscale() == "log"  # one scale, whatever the run
    assert ignition.get_ylim()[0] == pytest.approx(1e-3)
    assert any("last injected cycle" in t.get_text() for t in ignition.texts)
    voltage = next(ax for ax in fig.axes if ax.get_ylabel() == "voltage [V]")
    legend = [t.get_text() for t in voltage.get_legend().get_texts()]
    assert "ECU reset" in legend and "injectors' minimum" in legend
    assert len(main) == 6


def test_the_glow_plugs_current_and_tip(runs):
    fig = start_figure_object(runs["plugs"])
    labels = [ax.get_ylabel() for ax in fig.axes]
    assert "plug tip [C]" in labels
    aid = next(ax for ax in fig.axes if ax.get_ylabel().startswith("start aid"))
    assert max(line.get_ydata().max() for line in aid.get_lines()) > 30.0  # tens of amperes


def test_plot_start_writes_both_figures(runs, tmp_path):
    written = plot_start(runs["warm"], tmp_path)
    assert [p.name for p in written] == ["start.png", "engagement.png"]
    assert all(p.read_bytes()[:8] == PNG for p in written)
