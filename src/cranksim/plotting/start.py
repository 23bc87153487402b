"""Figures of a whole start (:func:`cranksim.solve.start.simulate_start`), written atomically.

``start.png``: crank speed (with the idle band and the key), currents, the start aid on the
battery, voltages with the ECU's supply levels, heat release and the ignition integral
against the time from key-on. ``engagement.png``: the pull-in phase in milliseconds: plunger
and pinion travel, solenoid and motor currents.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from cranksim.plotting.run import _display, _figure, _save
from cranksim.results.glossary import RPM
from cranksim.results.result import Result
from cranksim.results.summary import cycle_mean_speed


def _mark_events(ax, summary: dict) -> None:
    for key, label, style in (
        ("time_to_mesh_s", "mesh", ":"),
        ("time_to_first_fire_s", "first fire", "--"),
        ("key_release_s", "key released", "-."),
        ("time_to_idle_s", "idle", "-"),
    ):
        t = summary.get(key)
        if t is not None:
            ax.axvline(t, color="0.5", lw=0.8, ls=style, label=label)


def start_figure(result: Result, path: str | Path) -> Path:
    """``start.png``: six panels against the time from key-on [s]: speeds, the motor current
    (the solenoid's on its own axis), the start aid on the battery, the voltages with the
    ECU's supply levels, the heat release and the ignition integral (one logarithmic scale
    in every run)."""
    return _save(start_figure_object(result), path)


def start_figure_object(result: Result):
    """The matplotlib Figure of :func:`start_figure` (its axes in panel order)."""
    s, summary = result.signals, result.summary
    t = s["time"]
    fig = _figure(figsize=(8.5, 13.0), layout="constrained")
    axes = fig.subplots(6, 1, sharex=True)
    _speed_panel(axes[0], result, t)
    verdict = "started" if summary["started"] else f"did not start: {summary['reason']}"
    fig.suptitle(f"start at {summary['temperature_C']:+.0f} C, aid {summary['aid']}: {verdict}")
    ax = axes[1]
    ax.plot(t, s["current"], label="motor current")
    ax.set_ylabel("motor current [A]")
    # the solenoid's currents (tens of A) on their own axis beside the motor's (1000 A)
    _solenoid_axis(ax, t, s["pull_in_current"], s["hold_in_current"], fontsize=7)
    _aid_panel(axes[2], result, t)
    _voltage_panel(axes[3], result, t)
    ax = axes[4]
    zero = np.zeros_like(t)  # a start that never cranked has no gas signals
    ax.plot(t, s.get("heat_release_rate", zero) * 1e-3, color="tab:red")
    ax.set_ylabel("heat release [kW]")
    _ignition_panel(axes[5], s.get("ignition_integral", zero), t)
    axes[5].set_xlabel("time from key-on [s]")
    return fig


def _speed_panel(ax, result: Result, t: np.ndarray) -> None:
    """Crank speed, its mean over the last cycle (the idle criterion), the motor speed over
    the gear ratio, the idle band and the events."""
    s, summary = result.signals, result.summary
    ax.plot(t, _display(result, "crank_speed"), label="crank speed")
    cycle = cycle_mean_speed(t, s["crank_angle"], 0) * RPM
    ax.plot(t, cycle, color="k", lw=1.0, label="mean over the last cycle (the idle criterion)")
    ratio = result.parameters["gear"]["planetary_ratio"] * result.parameters["gear"]["pinion_ratio"]
    ax.plot(t, s["motor_speed"] / ratio * RPM, lw=0.8, label="motor speed / gear ratio")
    idle = summary["idle_speed_rpm"]
    tol = result.parameters["start"]["idle_tolerance"]
    ax.axhspan(idle * (1 - tol), idle * (1 + result.parameters["start"]["governor_band"]),
               color="tab:green", alpha=0.12, label="idle band")  # fmt: skip
    _mark_events(ax, summary)
    ax.set_ylabel("speed [rpm]")
    # above the panel: inside it would cover the speed trace or the idle band
    ax.legend(fontsize=7, ncol=4, loc="lower center", bbox_to_anchor=(0.5, 1.0), frameon=False)


def _aid_panel(ax, result: Result, t: np.ndarray) -> None:
    """The start aid's battery current, and the glow-plug tip temperature on its own axis."""
    s, summary = result.signals, result.summary
    current = s.get("aid_current", np.zeros_like(t))
    ax.plot(t, current, color="tab:orange", label="aid current from the battery")
    ax.set_ylabel("start aid\ncurrent [A]")
    ax.set_ylim(bottom=0.0, top=max(1.0, 1.15 * float(np.max(current)) if len(t) else 1.0))
    plug = s.get("glow_plug_temperature", np.zeros_like(t))
    if np.any(plug > 0.0):
        right = ax.twinx()
        right.plot(t, plug - 273.15, color="tab:brown", lw=0.9, label="plug tip (right)")
        right.set_ylabel("plug tip [C]")
        h1, l1 = ax.get_legend_handles_labels()
        h2, l2 = right.get_legend_handles_labels()
        ax.legend(h1 + h2, l1 + l2, fontsize=7, loc="upper right")
    else:
        note = {"none": "no start aid", "intake_heater": "intake heater"}.get(summary["aid"], "")
        ax.text(0.5, 0.5, note, transform=ax.transAxes, ha="center", va="center", fontsize=8,
                color="0.4")  # fmt: skip
        ax.legend(fontsize=7, loc="upper right")


def _voltage_panel(ax, result: Result, t: np.ndarray) -> None:
    """Battery and starter voltages, the ECU's reset and release levels and the injectors'
    minimum, the ECU's down time shaded."""
    s, summary = result.signals, result.summary
    ax.plot(t, s["battery_voltage"], label="battery voltage (the ECU's supply)")
    ax.plot(t, s["starter_voltage"], lw=0.8, label="starter (motor terminal) voltage")
    ecu = summary.get("ecu", {})
    for key, label, style in (("reset_voltage_V", "ECU reset", ":"),
                              ("injector_min_voltage_V", "injectors' minimum", "--")):  # fmt: skip
        if ecu.get(key) is not None:
            ax.axhline(ecu[key], color="tab:red", lw=0.8, ls=style, label=label)
    running = s.get("ecu_running")
    if running is not None and np.any(running < 0.5):
        ax.fill_between(t, 0, 1, where=running < 0.5, transform=ax.get_xaxis_transform(),
                        color="tab:red", alpha=0.15, label="ECU in reset")  # fmt: skip
    ax.set_ylabel("voltage [V]")
    ax.set_ylim(bottom=0.0)
    ax.legend(fontsize=7, ncol=2, loc="lower right")


def _ignition_panel(ax, integral: np.ndarray, t: np.ndarray) -> None:
    """The ignition integral on one logarithmic scale, its meaning written in the panel."""
    shown = np.where(integral > 0.0, integral, np.nan)  # 0: no injected cycle ended yet
    ax.plot(t, shown, color="tab:purple")
    ax.axhline(1.0, color="0.4", lw=0.8, ls="--")
    ax.set_yscale("log")
    top = float(np.nanmax(shown)) if np.any(np.isfinite(shown)) else 1.0
    ax.set_ylim(1e-3, max(10.0, 2.0 * top))
    ax.set_ylabel("ignition integral [-]")
    ax.text(
        0.01, 0.97,
        "Livengood-Wu integral of each cylinder's last injected cycle, smallest of the "
        "cylinders\n(1: ignition, where it stops; below 1 at the window's end: a misfire)",
        transform=ax.transAxes, ha="left", va="top", fontsize=7, color="0.25",
    )  # fmt: skip


def engagement_figure(result: Result, path: str | Path) -> Path:
    """``engagement.png``: the pull-in and engagement phase, time in milliseconds."""
    s, summary = result.signals, result.summary
    t_end = summary.get("time_to_mesh_s") or float(s["time"][-1])
    keep = s["time"] <= 1.5 * t_end
    t = s["time"][keep] * 1e3
    fig = _figure(figsize=(8.0, 6.5), layout="constrained")
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    ax1.plot(t, s["plunger_travel"][keep] * 1e3, label="plunger travel")
    ax1.plot(t, s["pinion_travel"][keep] * 1e3, label="pinion travel")
    ax1.set_ylabel("travel [mm]")
    ax1.legend(fontsize=8)
    eng = summary.get("engagement", {})
    abut = "tooth on tooth" if eng.get("abutted") else "no abutment"
    ax1.set_title(f"pull-in and engagement ({abut}), mesh at {1e3 * t_end:.1f} ms")
    ax2.plot(t, s["pull_in_current"][keep], color="C1", label="pull-in current")
    ax2.plot(t, s["hold_in_current"][keep], color="C2", label="hold-in current")
    ax2.set_ylabel("solenoid current [A]")
    ax2.set_xlabel("time from key-on [ms]")
    ax2.axvline(1e3 * t_end, color="0.5", lw=0.8, ls=":", label="mesh")
    # the motor current (1000 A once the contacts close) on its own axis
    right = ax2.twinx()
    right.plot(t, s["current"][keep], color="C0", lw=0.8, label="motor current (right)")
    right.set_ylabel("motor current [A]")
    _align_zero(ax2, right)
    h1, l1 = ax2.get_legend_handles_labels()
    h2, l2 = right.get_legend_handles_labels()
    ax2.legend(h1 + h2, l1 + l2, fontsize=8, loc="upper left")
    return _save(fig, path)


def _solenoid_axis(ax, t, pull_in, hold_in, fontsize: float) -> None:
    """The solenoid's pull-in and hold-in currents on a right axis of ``ax``; one legend."""
    right = ax.twinx()
    right.plot(t, pull_in, color="C1", lw=0.8, label="pull-in current (right)")
    right.plot(t, hold_in, color="C2", lw=0.8, label="hold-in current (right)")
    right.set_ylabel("solenoid current [A]")
    _align_zero(ax, right)
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = right.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, fontsize=fontsize, loc="upper right")


def plot_start(result: Result, folder: str | Path) -> list[Path]:
    """Write ``start.png`` and ``engagement.png`` of a start into ``folder``."""
    folder = Path(folder)
    if not np.size(result.signals.get("time", [])):
        return []
    return [
        start_figure(result, folder / "start.png"),
        engagement_figure(result, folder / "engagement.png"),
    ]


def _align_zero(left, right) -> None:
    """Scale ``right``'s y range so that its zero is at the height of ``left``'s."""
    l0, l1 = left.get_ylim()
    r0, r1 = right.get_ylim()
    if not (l1 > 0 and r1 > 0):
        return
    f = max(0.0, -l0) / l1  # how far below zero the left axis reaches, relative to its top
    g = max(0.0, -r0) / r1
    if g > f:  # the right axis reaches further below zero: lower the left one
        left.set_ylim(-g * l1, l1)
        right.set_ylim(-g * r1, r1)
    else:
        right.set_ylim(-f * r1, r1)
