"""Every packed structure of the compiled model, generated from one field table each.

A :class:`Field` names a quantity, its SI unit and what it is. From a table of fields this
module makes what the compiled code reads *by name*:

* :func:`named_tuple` -- an immutable ``typing.NamedTuple`` of floats (numba compiles and
  caches them; ``params.kt_load`` in compiled code is a register load, not ``sp[6]``);
* :func:`record_dtype` -- a NumPy structured dtype for mutable per-run records (the resumable
  state, per-cylinder outputs), which compiled code reads and writes as ``state[0].current``.

The same tables feed the Result glossary (trace columns), the energy-audit rows and the
per-cylinder outputs, so a name, its unit and its description are written once. Adding a
column is adding a row here and computing it at its use site.
"""

from __future__ import annotations

import typing
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Field:
    """One named quantity of a packed structure: its name, SI unit and description."""

    name: str
    unit: str
    description: str


def named_tuple(
    name: str,
    fields: Sequence[Field],
    module: str,
    arrays: Sequence[Field] = (),
    parts: Sequence[Field] = (),
) -> type:
    """An immutable ``NamedTuple`` class with one float attribute per field (then one
    float-array attribute per entry of ``arrays``, then one attribute per entry of ``parts``
    holding a submodel's own tuple).

    ``module`` must be the module that binds the class under ``name`` (numba's on-disk cache
    refers to the class by module and name).
    """
    cls = typing.NamedTuple(
        name,
        [(f.name, float) for f in fields]
        + [(f.name, np.ndarray) for f in arrays]
        + [(f.name, typing.Any) for f in parts],
    )
    cls.__module__ = module
    cls.FIELDS = tuple(fields) + tuple(arrays) + tuple(parts)
    cls.__doc__ = f"{name}: " + "; ".join(
        f"{f.name} [{f.unit}] {f.description}" for f in cls.FIELDS
    )
    return cls


def record_dtype(fields: Sequence[Field]) -> np.dtype:
    """A structured dtype of float64 fields, in table order."""
    return np.dtype([(f.name, np.float64) for f in fields])


def field_names(fields: Sequence[Field]) -> tuple[str, ...]:
    """The names of ``fields`` in table order."""
    return tuple(f.name for f in fields)


# ---- the engine's torque groups (reciprocating inertia is handled by the dynamics) -------
GROUP_FIELDS = (
    Field("compression", "N m", "gas torque of the closed cylinders"),
    Field("rings", "N m", "piston-ring friction"),
    Field("skirt", "N m", "piston-skirt friction"),
    Field("bearings", "N m", "main, big-end and cam bearings"),
    Field("valvetrain", "N m", "valve train (cam/follower)"),
    Field("oil_pump", "N m", "oil pump"),
    Field("constant", "N m", "constant drag (tests, studies)"),
    Field(
        "timing_drive",
        "N m",
        "accessories on the timing drive: fuel and vacuum pumps, water pump, belt, seals",
    ),
)
GROUP_NAMES = field_names(GROUP_FIELDS)

# ---- per-cylinder outputs ---------------------------------------------------------------
PER_CYLINDER_FIELDS = (
    Field("compression", "N m", "gas torque"),
    Field("rings", "N m", "piston-ring friction"),
    Field("skirt", "N m", "piston-skirt friction"),
    Field("big_end", "N m", "big-end bearing friction"),
    Field("rec_j", "kg m^2", "reciprocating inertia M (r G)^2"),
    Field("rec_v", "N m", "reciprocating velocity torque M r G G1 w^2"),
    Field("pressure", "Pa", "cylinder pressure"),
    Field("volume", "m^3", "cylinder volume"),
    Field("gas_temperature", "K", "bulk gas temperature (first-law gas; 0 for the polytrope)"),
)
PER_CYLINDER_DTYPE = record_dtype(PER_CYLINDER_FIELDS)

# ---- the resumable state of a run -------------------------------------------------------
STATE_FIELDS = (
    Field("current", "A", "armature current"),
    Field("motor_speed", "rad/s", "starter armature speed"),
    Field("crank_angle", "rad", "crank angle of cylinder 1 from its gas-exchange TDC"),
    Field("crank_speed", "rad/s", "crankshaft speed"),
    Field("engaged", "-", "1 while the overrunning clutch is locked"),
    Field("time", "s", "simulated time"),
    Field("polarisation_voltage", "V", "voltage of the battery's RC branch"),
    Field("state_of_charge", "-", "battery state of charge"),
)
STATE_DTYPE = record_dtype(STATE_FIELDS)

# ---- what a run reports besides its state -----------------------------------------------
INFO_FIELDS = (
    Field("status", "-", "0 ok, 1 diverged"),
    Field("separations", "-", "clutch separations (overrun starts)"),
    Field("engagements", "-", "clutch re-engagements"),
    Field("clutch_engagement_J", "J", "energy lost in the clutch engagement impacts"),
)
INFO_DTYPE = record_dtype(INFO_FIELDS)

# ---- trace columns: names are the Result glossary's signal names -------------------------
TRACE_FIELDS = (
    Field("time", "s", "time since the main contacts closed"),
    Field("crank_angle", "rad", "crank angle of cylinder 1 (cumulative)"),
    Field("crank_speed", "rad/s", "crankshaft speed"),
    Field("motor_speed", "rad/s", "starter armature speed"),
    Field("current", "A", "starter (armature) current"),
    Field("battery_voltage", "V", "battery terminal voltage"),
    Field("starter_voltage", "V", "starter terminal voltage"),
    Field("clutch_engaged", "-", "1 while the clutch transmits torque"),
    Field("torque_starter", "N m", "starter torque at the crank"),
    Field("torque_reciprocating", "N m", "reciprocating inertia torque"),
    *(Field(f"torque_{g.name}", g.unit, g.description) for g in GROUP_FIELDS),
    Field("load_torque", "N m", "external load torque at the crank"),
    Field("peak_cylinder_pressure", "Pa", "highest cylinder pressure of all cylinders"),
    Field(
        "compression_tdc_temperature",
        "K",
        "gas temperature at compression TDC, mean of the cylinders' last TDCs",
    ),
    Field(
        "blowby_fraction",
        "-",
        "mass lost per cycle over trapped mass, mean of the cylinders' last cycles",
    ),
    Field(
        "ignition_integral",
        "-",
        "Livengood-Wu integral of the gas from injection, smallest of the cylinders' last "
        "cycles (a start: of the injected cycles, frozen at ignition)",
    ),
    Field("heat_release_rate", "W", "combustion heat release rate of all cylinders (a start)"),
    Field("film_temperature_max", "K", "hottest film temperature of the friction's film nodes"),
)
TRACE_NAMES = field_names(TRACE_FIELDS)

# ---- energy audit: the powers integrated over the run, and their row names --------------
AUDIT_FIELDS = (
    Field("battery_chemical_J", "J", "U0 times the source current (energy delivered)"),
    Field("battery_resistance_J", "J", "battery internal resistance"),
    Field("cable_J", "J", "power cable"),
    Field("solenoid_J", "J", "solenoid hold-in winding"),
    Field("armature_J", "J", "armature resistance"),
    Field("brushes_J", "J", "brush voltage drop"),
    Field("stray_load_J", "J", "stray-load resistance"),
    Field("motor_core_and_windage_J", "J", "motor viscous damping"),
    Field("motor_friction_J", "J", "motor static friction"),
    Field("planetary_gear_J", "J", "planetary gear losses"),
    Field("motor_hysteresis_J", "J", "motor core hysteresis"),
    Field("motor_eddy_current_J", "J", "motor eddy currents"),
    Field("battery_polarisation_in_J", "J", "into the battery's RC branch (loss + stored)"),
    *(Field(f"engine_{g.name}_J", "J", g.description) for g in GROUP_FIELDS),
    Field("external_load_J", "J", "work done against the external load torque"),
    Field("aid_J", "J", "start aid fed from the battery terminals (glow plugs, intake heater)"),
)
AUDIT_NAMES = field_names(AUDIT_FIELDS)

# ---- the NamedTuples the compiled kernels build by name ---------------------------------
Groups = named_tuple("Groups", GROUP_FIELDS, __name__)
Powers = named_tuple("Powers", AUDIT_FIELDS, __name__)
TraceRow = named_tuple("TraceRow", TRACE_FIELDS, __name__)
