"""Figures of the motored friction study (:mod:`cranksim.studies.friction`).

:func:`plot_friction_curves` writes ``friction_fmep.png``: one panel per friction group and
one for the total, FMEP against crank speed at each oil temperature, with the
Patton-Nitschke-Heywood and Sandoval-Heywood totals beside the total. :func:`plot_friction_decay`
writes ``friction_decay.png``: the cycle-mean friction against time after a cold soak, with
the film temperatures. matplotlib is imported when a figure is drawn.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

from cranksim.plotting.run import _figure, _save

if TYPE_CHECKING:
    from cranksim.studies.friction import FrictionCurves, FrictionDecay

__all__ = ["plot_friction_curves", "plot_friction_decay"]

RPM = 30.0 / math.pi
ZERO_C = 273.15


def plot_friction_curves(curves: FrictionCurves, folder: str | Path) -> Path:
    """FMEP per group and in total against speed at each oil temperature (kPa, rpm)."""
    groups = list(curves.fmep)
    fig = _figure(figsize=(11.0, 7.5), layout="constrained")
    axes = fig.subplots(2, 4, sharex=True).ravel()
    rpm = curves.speeds * RPM
    colors = [f"C{j}" for j in range(len(curves.oil_temperatures))]
    for ax, name in zip(axes, [*groups, "total"], strict=False):
        values = curves.total if name == "total" else curves.fmep[name]
        for j, t in enumerate(curves.oil_temperatures):
            ax.plot(rpm, values[j] / 1e3, "o-", ms=3, color=colors[j],
                    label=f"{t - ZERO_C:+.0f} C")  # fmt: skip
            if name == "total":
                ax.plot(rpm, curves.sandoval_heywood[j] / 1e3, "--", color=colors[j], lw=1,
                        label="Sandoval-Heywood" if j == 0 else None)  # fmt: skip
                ax.plot(rpm, curves.pnh[j] / 1e3, ":", color=colors[j], lw=1,
                        label="PNH" if j == 0 else None)  # fmt: skip
        ax.set_title(name.replace("_", " "), fontsize=10)
        ax.grid(True, alpha=0.3)
        ax.set_xlabel("crank speed [rpm]")
        ax.set_ylabel("FMEP [kPa]")
    axes[len(groups)].legend(fontsize=7)
    for ax in axes[len(groups) + 1 :]:
        ax.set_visible(False)
    fig.suptitle(f"Motored friction ({curves.friction}), films at the oil temperature",
                 fontsize=11)  # fmt: skip
    return _save(fig, Path(folder) / "friction_fmep.png")


def plot_friction_decay(decay: FrictionDecay, folder: str | Path) -> Path:
    """Cycle-mean friction [N m] against time, and the film temperatures [degC]."""
    fig = _figure(figsize=(7.5, 4.5), layout="constrained")
    ax = fig.add_subplot()
    ax.plot(decay.times, decay.total, "k-", lw=2, label="total")
    for name, values in decay.groups.items():
        ax.plot(decay.times, values, lw=1, label=name.replace("_", " "))
    ax.set_xlabel("time [s]")
    ax.set_ylabel("cycle-mean friction torque [N m]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="upper right")
    if decay.films:
        twin = ax.twinx()
        for name, values in decay.films.items():
            twin.plot(decay.times, values - ZERO_C, "--", lw=1, label=f"{name} film")
        twin.set_ylabel("film temperature [°C]")
        twin.legend(fontsize=7, loc="center right")
    ax.set_title(
        f"Motored at {decay.speed * RPM:.0f} rpm after a {decay.oil_temperature - ZERO_C:+.0f} C "
        f"soak ({decay.friction})",
        fontsize=10,
    )
    return _save(fig, Path(folder) / "friction_decay.png")
