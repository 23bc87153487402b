"""The figure of a calibration (measured against fitted, one row per data set) and the
calibration's report folder.

matplotlib is imported lazily (through :mod:`cranksim.plotting.run`) when the figure is drawn.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from cranksim.studies.calibrate import Calibration

__all__ = ["plot_calibration", "write_calibration_report"]


def plot_calibration(calibration: Calibration, path: str | Path) -> Path:
    """Measured against fitted, one row per data set: current and speed against the load
    (characteristic), speed and current against time (trace)."""
    from cranksim.plotting.run import _figure, _save

    sets = calibration.datasets
    fig = _figure(figsize=(10.0, 3.4 * max(1, len(sets))), layout="constrained")
    axes = np.atleast_2d(fig.subplots(max(1, len(sets)), 2, squeeze=False))
    for row, ds in zip(axes, sets, strict=False):
        if ds["kind"] == "characteristic":
            for c, (label, curve) in enumerate(ds["curves"].items()):
                col = f"C{c}"
                t_c = float(label.split()[0])
                pts = [p for p in ds["points"] if abs(p["temperature_C"] - t_c) < 1e-6]
                for ax, q, unit in (
                    (row[0], "current_A", "Current [A]"),
                    (row[1], "output_speed_rpm", "Output speed [rpm]"),
                ):
                    # the no-load point apart: the thesis starter switches Kt under load
                    ax.plot(
                        curve["load_torque_Nm"][1:],
                        curve[q][1:],
                        color=col,
                        lw=1.2,
                        label=f"fitted, {label}",
                    )
                    ax.plot(curve["load_torque_Nm"][:1], curve[q][:1], "x", color=col)
                    mp = [p for p in pts if p["quantity"] == q]
                    ax.plot(
                        [p["load_torque_Nm"] for p in mp],
                        [p["measured"] for p in mp],
                        "o",
                        color=col,
                        mfc="none",
                        label=f"measured, {label}",
                    )
                    ax.set_xlabel("Load torque at the output shaft [N m]")
                    ax.set_ylabel(unit)
        elif ds["kind"] == "compression":
            cyl = [p["cylinder"] for p in ds["points"]]
            x = np.arange(len(cyl))
            row[0].bar(x - 0.2, [p["measured_bar"] for p in ds["points"]], 0.4, color="0.6",
                       label="measured (gauge)" if ds["gauge"] else "measured")  # fmt: skip
            row[0].bar(x + 0.2, [p["model_bar"] for p in ds["points"]], 0.4, color="C3",
                       label="fitted")  # fmt: skip
            row[0].set_xticks(x, [f"cyl. {c}" for c in cyl])
            row[0].set_ylabel("Peak pressure [bar]")
            row[1].plot(cyl, [100 * p["relative_error"] for p in ds["points"]], "o", color="C3",
                        label="fitted")  # fmt: skip
            row[1].axhline(0.0, color="0.5", lw=0.8)
            row[1].set_xlabel("Cylinder")
            row[1].set_ylabel("Relative error [%]")
        else:
            meas, cur = ds["measured"], ds["curves"]
            for ax, q, unit in (
                (row[0], "crank_speed_rpm", "Crank speed [rpm]"),
                (row[1], "current_A", "Current [A]"),
            ):
                ax.plot(meas["time_s"], meas[q], color="0.3", lw=0.6, label="measured")
                ax.plot(cur["time_s"], cur[q], color="C3", lw=1.0, label="fitted")
                ax.set_xlabel("Aligned time [s]")
                ax.set_ylabel(unit)
        row[0].set_title(ds["data"], fontsize=9, loc="left")
        for ax in row:
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    names = ", ".join(f"{p.path.split('.')[-1]} = {p.value:.4g}" for p in calibration.parameters)
    fig.suptitle(
        f"cranksim calibrate: {names}" + ("" if calibration.converged else " (NOT CONVERGED)"),
        fontsize=10,
    )
    return _save(fig, path)


def write_calibration_report(calibration: Calibration, folder: str | Path) -> Path:
    """Write ``calibration.json`` (per-point residuals, parameters, correlation) and
    ``calibration.png`` into ``folder`` (replaced as a whole, atomically, if cranksim wrote
    it). Was ``cranksim.studies.calibrate.write_report``."""
    import json

    from cranksim.io.atomic import write_folder_atomically
    from cranksim.studies.calibrate.output import calibration_document

    def fill(tmp: Path) -> None:
        doc = calibration_document(calibration)
        (tmp / "calibration.json").write_text(json.dumps(doc, indent=2, allow_nan=False))
        plot_calibration(calibration, tmp / "calibration.png")

    return write_folder_atomically(folder, fill)
