"""The mean friction torques the global variants of ``models.friction`` spread (plain Python).

``pnh``, ``sandoval_heywood`` and ``map`` give the engine's motored friction as a mean
effective pressure at a crank speed and oil viscosity (or temperature); the compiled kernel
(:mod:`cranksim.model.friction`) spreads it over the crank angle with the components' shape.
Here: the speed grid of the ratio table and the target mean torque [N m] at each speed,
``T = fmep V_d / (4 pi)`` (:func:`cranksim.physics.friction_pnh.fmep_to_mean_torque`).

* ``pnh`` -- Patton, Nitschke, Heywood, SAE 890836: :func:`~cranksim.physics.friction_pnh.
  pnh_total_fmep` with ``N_x = 1000`` rev/min, ``k = 1``, no camshaft seals, no viscosity
  scaling;
* ``sandoval_heywood`` -- SAE 2003-01-0725: :func:`~cranksim.physics.friction_pnh.
  sandoval_heywood_fmep` at ``mu / mu_ref`` with the bulk viscosity at the oil temperature
  and ``mu_ref`` = :data:`~cranksim.physics.friction_pnh.SH_REFERENCE_VISCOSITY`;
* ``map`` -- a measured motoring FMEP map (:func:`cranksim.io.friction_map.read_friction_map`)
  at the run's oil temperature, linear between the map's temperatures.

Both correlations take the intake at the ambient pressure (``p_i / p_a = 1``: an unthrottled
diesel, motored) and the valve-train constants of ``[engine]`` (Sandoval Table 4.2).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from cranksim.errors import ParameterError
from cranksim.physics.friction_pnh import (
    SH_REFERENCE_VISCOSITY,
    fmep_to_mean_torque,
    pnh_total_fmep,
    sandoval_heywood_fmep,
)
from cranksim.physics.volumes import displacement_volume

#: the ratio table's speeds [rad/s]: 20 to 6000 rev/min, about geometric with the round speeds
#: of motoring data on the grid (below and above, the end ratios hold)
CORRELATION_SPEEDS = np.array([
    20.0, 30.0, 40.0, 50.0, 60.0, 80.0, 100.0, 125.0, 150.0, 175.0, 200.0, 250.0, 300.0,
    350.0, 400.0, 500.0, 600.0, 700.0, 800.0, 1000.0, 1250.0, 1500.0, 2000.0, 2500.0, 3000.0,
    4000.0, 5000.0, 6000.0,
]) * np.pi / 30.0  # fmt: skip


def engine_displacement(e: Any) -> float:
    """Total displacement ``V_d`` of the engine [m^3]."""
    r = 0.5 * e.stroke
    return float(displacement_volume(e.bore, r, e.rod_length, e.pin_offset)) * e.cylinders


def _geometry(e: Any) -> tuple:
    valves = e.valves_per_event * len(e.valve_events) * e.cylinders
    return (
        e.bore, e.stroke, e.cylinders, e.main_bearing_diameter, e.main_bearing_length,
        e.main_bearings, e.big_end_diameter, e.big_end_length, e.cam_bearings, valves,
        e.valve_lift, e.valvetrain_flat_follower_constant,
        e.valvetrain_roller_follower_constant, e.valvetrain_oscillating_hydro_constant,
        e.valvetrain_oscillating_mixed_constant, e.compression_ratio, 1.0,
    )  # fmt: skip


def pnh_fmep(e: Any, speeds: np.ndarray) -> np.ndarray:
    """Patton-Nitschke-Heywood rubbing and auxiliary FMEP [Pa] at ``speeds`` [rad/s]."""
    return np.asarray(pnh_total_fmep(np.asarray(speeds, float), *_geometry(e), 1.0, 1000.0, 1.0,
                                     0.0))  # fmt: skip


def sandoval_heywood(e: Any, speeds: np.ndarray, viscosity: float) -> np.ndarray:
    """Sandoval-Heywood rubbing and auxiliary FMEP [Pa] at ``speeds`` [rad/s] and the bulk
    oil ``viscosity`` [Pa s]."""
    ratio = viscosity / SH_REFERENCE_VISCOSITY
    return np.asarray(sandoval_heywood_fmep(np.asarray(speeds, float), *_geometry(e), ratio))


def map_file(e: Any, loaded: Any) -> Path:
    """The path of ``engine.friction_map_file``: relative to the parameter file that gives it
    (or to the working folder for a built-in set or ``--set``)."""
    name = e.friction_map_file
    if not name:
        raise ParameterError(
            "models.friction = 'map' needs engine.friction_map_file: the CSV of a measured "
            "motoring FMEP map (columns speed_rpm, oil_temperature_C, fmep_kPa)"
        )
    path = Path(name)
    origin = getattr(loaded, "defined_in", {}).get("engine.friction_map_file") if loaded else None
    if not path.is_absolute() and origin and Path(origin).is_file():
        path = Path(origin).parent / path
    return path


def target_mean_torques(variant: str, op: Any) -> tuple[np.ndarray, np.ndarray]:
    """(speeds [rad/s], mean friction torque [N m]) the variant prescribes at the operating
    point's oil temperature."""
    e = op.params.engine
    vd = engine_displacement(e)
    if variant == "pnh":
        speeds = CORRELATION_SPEEDS
        fmep = pnh_fmep(e, speeds)
    elif variant == "sandoval_heywood":
        speeds = CORRELATION_SPEEDS
        fmep = sandoval_heywood(e, speeds, float(op.oil_viscosity))
    elif variant == "map":
        from cranksim.io.friction_map import read_friction_map

        table = read_friction_map(map_file(e, op.loaded))
        speeds = table.speeds
        fmep = table.at_temperature(op.oil_temperature)
    else:  # pragma: no cover - the family checks the names
        raise ValueError(variant)
    return np.asarray(speeds, float), np.asarray(fmep_to_mean_torque(fmep, vd), float)
