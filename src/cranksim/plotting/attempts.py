"""Figures of repeated attempts and of a stop-start duty (:mod:`cranksim.studies.attempts`).

``attempts.png`` (and ``duty.png``): the starter's node temperatures, the battery's
electrolyte temperature and its state of charge over the whole sequence, runs shaded, the
armature winding's insulation limits drawn, written atomically.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from cranksim.physics.starter_thermal import NODE_NAMES
from cranksim.plotting.run import _figure, _save
from cranksim.units import ZERO_CELSIUS_K

LABELS = {
    "winding": "armature winding",
    "core": "armature core",
    "commutator": "commutator and brushes",
    "field": "field (magnets, pole housing)",
    "housing": "housing",
    "solenoid": "solenoid windings",
}


def sequence_figure(
    history: dict[str, np.ndarray],
    windows: list[tuple[float, float]],
    title: str,
    limits: dict[str, float] | None = None,
) -> Any:
    """Three panels against the time of the sequence: node temperatures [degC] (with the
    ``limits`` [K] by label as dashed lines), electrolyte temperature [degC], state of
    charge [%]; the runs (``windows`` [s]) shaded."""
    t = history["time"]
    minutes = t[-1] > 600.0 if len(t) else False
    x = t / 60.0 if minutes else t
    fig = _figure(figsize=(9.0, 8.0), layout="constrained")
    axes = fig.subplots(3, 1, sharex=True, height_ratios=(3, 1.2, 1.5))
    for ax in axes:
        for a, b in windows:
            scale = 60.0 if minutes else 1.0
            ax.axvspan(a / scale, b / scale, color="tab:orange", alpha=0.15, lw=0)
    ax = axes[0]
    for name in NODE_NAMES:
        ax.plot(x, history[name] - ZERO_CELSIUS_K, label=LABELS[name])
    for label, value in (limits or {}).items():
        ax.axhline(value - ZERO_CELSIUS_K, color="0.4", lw=0.8, ls="--")
        ax.annotate(
            label,
            (0.005, value - ZERO_CELSIUS_K),
            xycoords=("axes fraction", "data"),
            fontsize=7,
            va="bottom",
            color="0.3",
        )
    ax.set_ylabel("starter temperature [C]")
    ax.legend(fontsize=7, ncol=3, loc="lower center", bbox_to_anchor=(0.5, 1.0), frameon=False)
    axes[1].plot(x, history["electrolyte"] - ZERO_CELSIUS_K, color="tab:brown")
    axes[1].set_ylabel("electrolyte [C]")
    axes[2].plot(x, 100.0 * history["state_of_charge"], color="tab:green")
    axes[2].set_ylabel("state of charge [%]")
    axes[2].set_xlabel("time of the sequence [min]" if minutes else "time of the sequence [s]")
    fig.suptitle(title)
    return fig


def _limits(parameters: dict[str, Any]) -> dict[str, float]:
    th = parameters.get("starter_thermal", {})
    out = {}
    if "winding_insulation_limit" in th:
        out["armature winding: warning (class limit)"] = th["winding_insulation_limit"]
    if "winding_insulation_failure" in th:
        out["armature winding: failure"] = th["winding_insulation_failure"]
    return out


def attempts_figure(result: Any, path: str | Path) -> Path:
    """``attempts.png`` of an :class:`~cranksim.studies.attempts.AttemptsResult`."""
    kind = "whole starts" if result.whole_start else "cranking runs"
    title = (
        f"{len(result.attempts)} attempts at {result.temperature_C:+.0f} C: "
        f"{result.crank_s:g} s {kind}, {result.pause_s:g} s pauses"
    )
    if result.stopped:
        title += f" ({result.stopped})"
    fig = sequence_figure(result.history, result.windows, title, _limits(result.parameters))
    return _save(fig, path)


def duty_figure(result: Any, path: str | Path) -> Path:
    """``duty.png`` of a :class:`~cranksim.studies.attempts.DutyResult`."""
    title = (
        f"stop-start duty at {result.temperature_C:+.0f} C: "
        f"{result.restarts_per_hour:g} warm restarts an hour, engine "
        f"{result.engine_temperature_C:.0f} C, {result.recharge_current_A:g} A recharge"
    )
    return _save(sequence_figure(result.history, result.windows, title), path)
