"""The energy audit: the instantaneous powers the integrator accumulates, and the balance.

``battery_chemical_J`` (U0 times the source current, integrated) must equal the sum of every
loss, the work done on the gas, the valve springs and the external load, and the energy stored
at the end (kinetic energy of engine, reciprocating masses and motor, magnetic energy, the
battery's polarisation branch). Row names and units come from
:data:`cranksim.model.layouts.AUDIT_FIELDS`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from cranksim.jit import compiled
from cranksim.model.electrical import brush_drop, cable_current, core_powers, source_current
from cranksim.model.layouts import AUDIT_NAMES, GROUP_NAMES, Powers
from cranksim.physics.starter import static_friction_torque

jit = compiled

#: audit rows of parts a run may not have, reported only when they took energy
OPTIONAL_ROWS = ("aid_J",)


@jit
def powers(m, brushes, core, gear, src, i, wm, w, t_c, t_load, coupled, groups):
    """Instantaneous powers [W] of the audit rows (:data:`~cranksim.model.layouts.Powers`)."""
    u_in = src.u_th - src.r_th * i
    i_s = source_current(src, i)
    i_c = cable_current(src, i)
    u_b = u_in + src.r_cable * i_c  # the battery terminals (the start aid's voltage)
    hyst, eddy = core_powers(core, wm, m.friction_smooth_speed)
    p_gear = (1.0 - gear.planetary_efficiency) * t_c * wm if coupled else 0.0
    return Powers(
        battery_chemical_J=src.u0 * i_s,
        battery_resistance_J=src.r_battery * i_s * i_s,
        cable_J=src.r_cable * i_c * i_c,
        solenoid_J=src.g_solenoid * u_in * u_in,
        armature_J=m.ra * i * i,
        brushes_J=brush_drop(brushes, i) * i,
        stray_load_J=m.r_stray * i * i,
        motor_core_and_windage_J=m.damping * wm * wm,
        motor_friction_J=static_friction_torque(m.static_friction, wm, m.friction_smooth_speed)
        * wm,
        planetary_gear_J=p_gear,
        motor_hysteresis_J=hyst,
        motor_eddy_current_J=eddy,
        battery_polarisation_in_J=src.v1 * i_s,  # its loss + its stored energy
        engine_compression_J=groups.compression * w,
        engine_rings_J=groups.rings * w,
        engine_skirt_J=groups.skirt * w,
        engine_bearings_J=groups.bearings * w,
        engine_valvetrain_J=groups.valvetrain * w,
        engine_oil_pump_J=groups.oil_pump * w,
        engine_constant_J=groups.constant * w,
        engine_timing_drive_J=groups.timing_drive * w,
        external_load_J=t_load * w,
        aid_J=src.g_aux * u_b * u_b,
    )


@jit
def accumulate(audit, dt, p_a, p_b):
    """Add the trapezoid ``dt (p_a + p_b) / 2`` of every row to ``audit`` [J]."""
    for k in range(len(p_a)):
        audit[k] += 0.5 * dt * (p_a[k] + p_b[k])


def energy_audit(
    audit: np.ndarray,
    clutch_loss: float,
    kinetic_engine: float,
    kinetic_motor: float,
    magnetic: float,
    polarisation_stored: float,
    gas_breakdown: dict[str, float] | None = None,
    friction_breakdown: dict[str, float] | None = None,
) -> dict[str, Any]:
    """Named energies [J] and the closure error of the energy balance.

    ``audit`` holds the integrated powers in :data:`AUDIT_NAMES` order, ``clutch_loss`` the
    engagement impacts [J]; the stored energies at the end [J] close the balance.
    ``gas_breakdown`` (the first-law gas: heat into the walls, enthalpy carried to the
    crankcase) says where the work absorbed by the gas went; it is part of
    ``engine_compression_J`` (with the gas exchange at IVC/EVO and the gas's own energy) and
    is reported beside the balance as ``of_which_gas_*`` rows, not added to it.
    ``friction_breakdown`` (a friction with film temperatures) says where the friction heat of
    the films went (``of_which_friction_*``: into the films, conducted to the metal, stored),
    part of the engine's rubbing and pump rows, beside the balance in the same way.
    """
    acc = dict(zip(AUDIT_NAMES, (float(x) for x in audit), strict=True))
    doc: dict[str, Any] = {"battery_chemical_J": acc["battery_chemical_J"]}
    for name in (
        "battery_resistance_J",
        "cable_J",
        "solenoid_J",
        "armature_J",
        "brushes_J",
        "stray_load_J",
        "motor_core_and_windage_J",
        "motor_friction_J",
        "planetary_gear_J",
    ):
        doc[name] = acc[name]
    doc["clutch_engagement_J"] = float(clutch_loss)
    doc["motor_hysteresis_J"] = acc["motor_hysteresis_J"]
    doc["motor_eddy_current_J"] = acc["motor_eddy_current_J"]
    for g in GROUP_NAMES:
        doc[f"engine_{g}_J"] = acc[f"engine_{g}_J"]
    doc["external_load_J"] = acc["external_load_J"]
    for name in OPTIONAL_ROWS:  # a part the run does not have: no row (not a row of 0 J)
        if acc[name] != 0.0:
            doc[name] = acc[name]
    doc["kinetic_engine_end_J"] = float(kinetic_engine)
    doc["kinetic_motor_end_J"] = float(kinetic_motor)
    doc["magnetic_end_J"] = float(magnetic)
    doc["battery_polarisation_J"] = acc["battery_polarisation_in_J"] - polarisation_stored
    doc["battery_polarisation_end_J"] = float(polarisation_stored)
    spent = sum(v for k, v in doc.items() if k != "battery_chemical_J")
    chem = doc["battery_chemical_J"]
    doc["closure_error_J"] = float(chem - spent)
    doc["closure_error_fraction"] = float(abs(chem - spent) / abs(chem)) if chem else 0.0
    for name, value in (gas_breakdown or {}).items():  # beside the balance, not in it
        doc[f"of_which_gas_{name}"] = float(value)
    for name, value in (friction_breakdown or {}).items():
        doc[f"of_which_friction_{name}"] = float(value)
    return doc
