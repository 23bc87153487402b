"""
A temperature sweep with two batteries
======================================

:func:`cranksim.studies.sweep.sweep` runs the cranking transient at every point of a
full-factorial grid, here six ambient temperatures from -30 C to +20 C times two batteries
(the stock 3 mOhm one and a 5 mOhm one, as in example 02), and returns one table row per
point. With ``plot=True`` it writes the figures of the sweep (thesis section 5.1): the mean
cranking speed with its settled min..max band against the minimum starting speed, the peak
and mean starter current, the lowest battery voltage, and the starter torque available at the
crank at the minimum starting speed against the engine's mean drag torque (thesis Fig 5.1:
where they cross is the starting limit). ``start=True`` would also run the whole start at
every point (``sweep_start.png``). Writes ``sweep.csv``, ``sweep.json`` and the PNGs into
``OUTPUT_FOLDER/sweep``.

Run it yourself: ``python examples/09_temperature_sweep.py [OUTPUT_FOLDER]``; the same sweep
from the command line is ``cranksim sweep --temperatures=-30:20:10
--vary battery.r_internal_ref=0.003,0.005 --min-speed 150 --duration 3 --out OUTPUT_FOLDER/sweep
--plot``.
"""

import sys
import tempfile
from pathlib import Path

from cranksim.params.loader import load_params
from cranksim.plotting.sweep import plot_sweep
from cranksim.studies.sweep import sweep, sweep_figure_data

out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp(prefix="cranksim-"))

# %%
# Twelve runs
# -----------
# ``workers=0`` runs the points in this process (the default starts a local Dask cluster,
# one worker per core). 3 s of simulated time per point: the mean cranking speed over the
# settled window moves by less than 1 rpm from 3 s to 10 s (at -30, -10 and +20 C).

base = load_params("ned-r78m45")
df = sweep(
    base,
    [-30.0, -20.0, -10.0, 0.0, 10.0, 20.0],  # [degC]
    {"battery.r_internal_ref": [0.003, 0.005]},  # [Ohm] at the reference temperature
    out_dir=out / "sweep",
    workers=0,
    duration=3.0,
)
# the figures: the study returns data, plotting draws it (the starter's torque at the
# crank at 150 rpm beside the engine's drag gives the limit where they cross)
plot_sweep(sweep_figure_data(df, base, min_speed_rpm=150.0), out / "sweep")
columns = ["battery.r_internal_ref", "temperature_C", "mean_crank_speed_rpm"]
columns += ["peak_current_A", "min_battery_voltage_V", "mean_drag_torque_Nm"]
print(df[columns].to_string(index=False, float_format="{:.4g}".format))
print(f"written: {', '.join(sorted(p.name for p in (out / 'sweep').iterdir()))}")
