"""The electrical side as submodel families: battery, torque constant, brushes, core losses,
and the input tables; plus the source seen by the starter.

Each family and its variants are declared here once (:mod:`cranksim.model.submodel`): the
variant's compiled tuple (fields named as in the parameter schema), its resolver from the
operating point and its kernels. The variant's type, chosen by name in ``[models]``, picks the
kernel when the integrator is compiled, never a flag per step. Every relation is a call to
the tested functions of :mod:`cranksim.physics`.
"""

from __future__ import annotations

import typing
from typing import Any

import numpy as np

from cranksim.jit import compiled
from cranksim.model.layouts import Field, named_tuple
from cranksim.model.submodel import Family, compiled_tuple, pick, schema_fields
from cranksim.physics.battery import (
    internal_resistance_at_temperature,
    open_circuit_voltage,
    rc_branch_voltage_after,
    resistance_state_of_charge_factor,
    thevenin_with_shunt,
)
from cranksim.physics.brushes import (
    brush_voltage_drop_diode,
    brush_voltage_drop_diode_slope,
    brush_voltage_drop_linear,
)
from cranksim.physics.cable import resistance_at_temperature
from cranksim.physics.core_losses import core_loss_torque
from cranksim.physics.starter import (
    flux_concentration_slope,
    flux_concentration_torque_constant,
    thesis_torque_constant,
)

jit = compiled

# ---- the source seen by the starter: battery behind the cable, reduced with the hold-in
# winding to its Thevenin equivalent (thesis 2.2, 2.4, 3.7.4); a start aid (glow plugs, an
# intake heater) is a conductance across the battery terminals, before the cable --------------
Source = named_tuple(
    "Source",
    (
        Field("u0", "V", "open-circuit (source) voltage"),
        Field("r_battery", "Ohm", "battery ohmic resistance"),
        Field("r_cable", "Ohm", "cable resistance"),
        Field("g_solenoid", "S", "hold-in winding conductance (0: switched off)"),
        Field("r1", "Ohm", "battery polarisation resistance (one-RC model; 0 otherwise)"),
        Field("v1", "V", "battery polarisation voltage (one-RC model; 0 otherwise)"),
        Field("u_th", "V", "Thevenin voltage at the starter terminals"),
        Field("r_th", "Ohm", "Thevenin resistance at the starter terminals"),
        Field("g_aux", "S", "start aid across the battery terminals (glow plugs, intake "
              "heater; 0: none)"),
    ),
    __name__,
)  # fmt: skip


@jit
def make_source(u_src, r_battery, r_cable, g_solenoid, r1, v1, u0, g_aux):
    """The :data:`Source` of ``u_src`` [V] behind ``r_battery + r_cable`` [Ohm] with the
    hold-in winding (conductance ``g_solenoid`` [S]) across the starter terminals and a load
    of conductance ``g_aux`` [S] (a start aid) across the battery terminals.

    The aid first reduces the battery to its Thevenin equivalent at its terminals,
    ``u_src / (1 + r_b g)`` behind ``r_b / (1 + r_b g)`` (a voltage divider; Thevenin's
    theorem), which the cable and the hold-in winding then see (thesis 3.7.4)."""
    if g_aux > 0.0:
        scale = 1.0 / (1.0 + r_battery * g_aux)
        u_src = u_src * scale
        r_src = r_battery * scale + r_cable
    else:
        r_src = r_battery + r_cable
    if g_solenoid > 0.0:
        u_th, r_th = thevenin_with_shunt(u_src, r_src, 1.0 / g_solenoid)
    else:
        u_th, r_th = u_src, r_src
    return Source(u0, r_battery, r_cable, g_solenoid, r1, v1, u_th, r_th, g_aux)


@jit
def cable_current(src, i):
    """Current in the cable [A]: the armature current plus the hold-in winding's."""
    return i + src.g_solenoid * (src.u_th - src.r_th * i)


@jit
def source_current(src, i):
    """Battery current [A]: the cable's current plus the start aid's at the battery terminals
    (``g_aux`` times the terminal voltage, the starter terminal voltage plus the cable's
    drop)."""
    i_c = i + src.g_solenoid * (src.u_th - src.r_th * i)
    if src.g_aux > 0.0:
        return i_c + src.g_aux * (src.u_th - src.r_th * i + src.r_cable * i_c)
    return i_c


@jit
def battery_terminal_voltage(src, i):
    """Battery terminal voltage [V] at armature current ``i`` [A]: ``u0 - v1 - r_b i_s``."""
    return src.u0 - src.v1 - src.r_battery * source_current(src, i)


# ---- battery (models.battery) -------------------------------------------------------------
BATTERY = Family(
    "battery",
    "the battery: its source voltage and resistances at the operating point, and its slow "
    "states (polarisation voltage, state of charge) during a run",
    resolver_arguments="params, temperature [K]",
)


@BATTERY.function
def battery_rest(battery):
    """(source voltage [V], ohmic resistance [Ohm], polarisation resistance [Ohm], state of
    charge [-]) of the battery at rest at the operating point."""


@BATTERY.function
def battery_source(battery, src, v1, soc):
    """The source at polarisation voltage ``v1`` [V] and state of charge ``soc`` [-]."""


@BATTERY.function
def battery_advance(battery, src, v1, soc, i_s, h):
    """Slow battery states after ``h`` [s] at the step-mean source current ``i_s`` [A]."""


@BATTERY.function
def polarisation_energy(battery, v1):
    """Energy stored in the battery's polarisation branch at its voltage ``v1`` [V] [J]."""


StaticBattery = compiled_tuple(
    "StaticBattery",
    __name__,
    (
        Field("u0", "V", "source voltage U0 at the operating temperature, eq (2.2)"),
        Field("r_internal", "Ohm", "internal resistance Ri at the operating temperature"),
    ),
)
RCBattery = compiled_tuple(
    "RCBattery",
    __name__,
    (
        Field("u0", "V", "open-circuit voltage at the initial state of charge"),
        Field("r_internal", "Ohm", "ohmic resistance R0 at this temperature and initial SoC"),
        Field("r1", "Ohm", "polarisation resistance R1 at this temperature and initial SoC"),
        *schema_fields("battery", ("state_of_charge", "c1", "ocv_empty", "ocv_full")),
        *schema_fields("battery", ("r_soc_coefficient",)),
        Field("charge_capacity", "A s", "rated capacity (battery.capacity x 3600 s/h)"),
        Field("r_internal_full", "Ohm", "ohmic resistance R0 at this temperature, full charge"),
        Field("r1_full", "Ohm", "polarisation resistance R1 at this temperature, full charge"),
    ),
)


def _u0(b: Any, temperature: float) -> float:
    return float(b.u0_ref + b.u0_temperature_coefficient * (temperature - b.t_ref))


def _thesis_battery(params: Any, temperature: float) -> Any:
    b = params.battery  # Ri(T) by Arrhenius (thesis 2.3.1)
    r = internal_resistance_at_temperature(b.r_internal_ref, temperature, b.t_ref,
                                           b.activation_energy)  # fmt: skip
    return StaticBattery(u0=_u0(b, temperature), r_internal=float(r))


def _bench_battery(params: Any, temperature: float) -> Any:
    b = params.battery  # a supplier's bench supply: linear in T
    r = resistance_at_temperature(b.r_internal_ref, temperature, b.t_ref,
                                  b.r_temperature_coefficient)  # fmt: skip
    return StaticBattery(u0=_u0(b, temperature), r_internal=float(r))


def _stiff_battery(params: Any, temperature: float) -> Any:
    # an ideal source (thesis 5.3.1 drove the model with the measured voltage)
    return StaticBattery(u0=_u0(params.battery, temperature), r_internal=0.0)


def _rc_battery(params: Any, temperature: float) -> Any:
    # Ceraolo 2000 / Jackey 2007 one-RC battery: OCV(SoC), R0(T, SoC), R1(T, SoC)
    b = params.battery
    arr = float(internal_resistance_at_temperature(1.0, temperature, b.t_ref,
                                                   b.activation_energy))  # fmt: skip
    f_soc = float(resistance_state_of_charge_factor(b.state_of_charge, b.r_soc_coefficient))
    return RCBattery(
        u0=float(open_circuit_voltage(b.state_of_charge, b.ocv_empty, b.ocv_full)),
        r_internal=b.r_internal_ref * arr * f_soc,
        r1=b.r1_ref * arr * f_soc,
        state_of_charge=b.state_of_charge,
        c1=b.c1,
        ocv_empty=b.ocv_empty,
        ocv_full=b.ocv_full,
        r_soc_coefficient=b.r_soc_coefficient,
        charge_capacity=b.capacity * 3600.0,
        r_internal_full=b.r_internal_ref * arr,
        r1_full=b.r1_ref * arr,
    )


@jit
def _static_rest(battery):
    return battery.u0, battery.r_internal, 0.0, 1.0


@jit
def _static_source(battery, src, v1, soc):
    return src


@jit
def _static_advance(battery, src, v1, soc, i_s, h):
    return v1, soc


@jit
def _static_polarisation(battery, v1):
    return 0.0


@jit
def _rc_polarisation(battery, v1):
    return 0.5 * battery.c1 * v1 * v1


@jit
def _rc_rest(battery):
    return battery.u0, battery.r_internal, battery.r1, battery.state_of_charge


@jit
def _rc_source(battery, src, v1, soc):
    f = resistance_state_of_charge_factor(soc, battery.r_soc_coefficient)
    u0 = open_circuit_voltage(soc, battery.ocv_empty, battery.ocv_full)
    r_batt = battery.r_internal_full * f
    return make_source(u0 - v1, r_batt, src.r_cable, src.g_solenoid, battery.r1_full * f, v1, u0,
                       src.g_aux)  # fmt: skip


@jit
def _rc_advance(battery, src, v1, soc, i_s, h):
    v1_next = rc_branch_voltage_after(v1, i_s, src.r1, battery.c1, h)
    return v1_next, soc - i_s * h / battery.charge_capacity


_STATIC = {battery_rest: _static_rest, battery_source: _static_source,
           battery_advance: _static_advance, polarisation_energy: _static_polarisation}  # fmt: skip
BATTERY.variant("thesis", StaticBattery, _STATIC, _thesis_battery,
                "U0 behind Ri(T) (Arrhenius), thesis 2.3.1")  # fmt: skip
BATTERY.variant("bench", StaticBattery, _STATIC, _bench_battery,
                "U0 behind a linear-in-T resistance (a supplier's bench supply)")  # fmt: skip
BATTERY.variant("stiff", StaticBattery, _STATIC, _stiff_battery, "an ideal source")
BATTERY.variant(
    "thevenin_rc",
    RCBattery,
    {
        battery_rest: _rc_rest,
        battery_source: _rc_source,
        battery_advance: _rc_advance,
        polarisation_energy: _rc_polarisation,
    },  # fmt: skip
    _rc_battery,
    "OCV(SoC) behind R0(T, SoC) and one R1-C1 branch",
)
BATTERY.check()

# ---- torque constant Kt = Ke (models.starter) ---------------------------------------------
STARTER = Family(
    "starter", "the PMDC starter's torque and back-emf constant Kt = Ke",
    resolver_arguments="values of [starter] at the operating point",
)  # fmt: skip


@STARTER.function
def torque_constant(kt, i, coupled):
    """Kt = Ke [N m/A] at current ``i`` [A] with the clutch ``coupled`` (the load state)."""


@STARTER.function
def torque_constant_slope(kt, i):
    """d(Kt)/dI [N m/A^2] (0 for a constant Kt)."""


_KT = (
    Field("kt_load", "N m/A", "Kt = Ke under load at the operating temperature, eq (3.13)"),
    Field("kt_no_load", "N m/A", "Kt = Ke at no load at the operating temperature, eq (3.13)"),
)
ThesisKt = compiled_tuple("ThesisKt", __name__, _KT)
FluxKt = compiled_tuple("FluxKt", __name__, (*_KT, *schema_fields("starter", ("flux_current",))))


@jit
def _thesis_kt(kt, i, coupled):
    # thesis 3.7.3: the load value while loaded (clutch engaged), the no-load value otherwise
    return thesis_torque_constant(1.0 if coupled else 0.0, kt.kt_no_load, kt.kt_load)


@jit
def _flux_kt(kt, i, coupled):
    return flux_concentration_torque_constant(i, kt.kt_no_load, kt.kt_load, kt.flux_current)


@jit
def _thesis_kt_slope(kt, i):
    return 0.0


@jit
def _flux_kt_slope(kt, i):
    return flux_concentration_slope(i, kt.kt_no_load, kt.kt_load, kt.flux_current)


STARTER.variant(
    "thesis", ThesisKt, {torque_constant: _thesis_kt, torque_constant_slope: _thesis_kt_slope},
    lambda values: pick(ThesisKt, values),
    "Kt takes its no-load value running free and its load value when loaded (3.7.3)",
)  # fmt: skip
STARTER.variant(
    "flux_concentration", FluxKt,
    {torque_constant: _flux_kt, torque_constant_slope: _flux_kt_slope},
    lambda values: pick(FluxKt, values),
    "Kt rises smoothly with the current from the no-load to the load value (3.4.3)",
)  # fmt: skip
STARTER.check()

# ---- brushes (models.brushes) -------------------------------------------------------------
BRUSHES = Family("brushes", "the brush voltage drop",
                 resolver_arguments="values of [starter] at the operating point")  # fmt: skip


@BRUSHES.function
def brush_nonlinear_drop(brushes, i):
    """The part of the brush drop beyond the resistance [V] and its slope d/dI [Ohm]."""


@BRUSHES.function
def brush_drop(brushes, i):
    """The whole brush voltage drop [V] at current ``i`` [A]."""


ResistiveBrushes = compiled_tuple(
    "ResistiveBrushes", __name__, schema_fields("starter", ("r_brush",))
)
DiodeBrushes = compiled_tuple(
    "DiodeBrushes",
    __name__,
    schema_fields("starter", ("r_brush", "brush_knee_voltage", "brush_knee_current")),
)


@jit
def _resistive_nonlinear(brushes, i):
    return 0.0, 0.0


@jit
def _diode_nonlinear(brushes, i):
    u, ik = brushes.brush_knee_voltage, brushes.brush_knee_current
    return brush_voltage_drop_diode(u, ik, 0.0, i), brush_voltage_drop_diode_slope(u, ik, 0.0, i)


@jit
def _resistive_drop(brushes, i):
    return brush_voltage_drop_linear(brushes.r_brush, i)


@jit
def _diode_drop(brushes, i):
    return brush_voltage_drop_diode(
        brushes.brush_knee_voltage, brushes.brush_knee_current, brushes.r_brush, i
    )


BRUSHES.variant(
    "resistance", ResistiveBrushes,
    {brush_nonlinear_drop: _resistive_nonlinear, brush_drop: _resistive_drop},
    lambda values: pick(ResistiveBrushes, values), "a constant brush resistance (3.7.7.4)",
)  # fmt: skip
BRUSHES.variant(
    "diode", DiodeBrushes, {brush_nonlinear_drop: _diode_nonlinear, brush_drop: _diode_drop},
    lambda values: pick(DiodeBrushes, values),
    "a diode-like drop u_knee tanh(I/i_knee) plus the resistance (3.9)",
)  # fmt: skip
BRUSHES.check()

# ---- core losses (models.core_losses) -----------------------------------------------------
CORE_LOSSES = Family("core_losses", "the motor's iron (core) losses",
                     resolver_arguments="values of [starter] at the operating point")  # fmt: skip


@CORE_LOSSES.function
def core_torque(core, wm, w_smooth):
    """Core-loss torque at the motor shaft [N m] at speed ``wm`` [rad/s]."""


@CORE_LOSSES.function
def core_powers(core, wm, w_smooth):
    """(hysteresis, eddy-current) loss powers [W] at speed ``wm`` [rad/s]."""


NoCoreLoss = compiled_tuple("NoCoreLoss", __name__)
HysteresisEddy = compiled_tuple(
    "HysteresisEddy",
    __name__,
    (
        Field("hysteresis_torque", "N m", "hysteresis torque at the operating temperature"),
        Field("eddy_damping", "N m s/rad", "eddy-current damping at the operating temperature"),
    ),
)


@jit
def _no_core_torque(core, wm, w_smooth):
    return 0.0


@jit
def _hysteresis_eddy_torque(core, wm, w_smooth):
    return core_loss_torque(core.hysteresis_torque, core.eddy_damping, wm, w_smooth)


@jit
def _no_core_powers(core, wm, w_smooth):
    return 0.0, 0.0


@jit
def _hysteresis_eddy_powers(core, wm, w_smooth):
    hyst = core_loss_torque(core.hysteresis_torque, 0.0, wm, w_smooth) * wm
    return hyst, core.eddy_damping * wm * wm


CORE_LOSSES.variant(
    "damping", NoCoreLoss, {core_torque: _no_core_torque, core_powers: _no_core_powers},
    description="one viscous term d w for core and mechanical losses (3.7.7.2)",
)  # fmt: skip
CORE_LOSSES.variant(
    "hysteresis_eddy", HysteresisEddy,
    {core_torque: _hysteresis_eddy_torque, core_powers: _hysteresis_eddy_powers},
    lambda values: pick(HysteresisEddy, values),
    "a constant hysteresis torque and an eddy damping (3.15, 3.16)",
)  # fmt: skip
CORE_LOSSES.check()

# ---- time tables of the inputs (measured supply voltage, load torque) ---------------------
NoTable = named_tuple("NoTable", (), __name__)


class Table(typing.NamedTuple):
    """A time table of an input: ``times`` [s] increasing, ``values`` in the input's unit;
    linearly interpolated, held at its end values outside."""

    times: np.ndarray
    values: np.ndarray


SUPPLY = Family("supply", "a measured terminal voltage driving the starter instead of the "
                "battery model (thesis 5.3.1)", chosen_by_models=False)  # fmt: skip
LOAD = Family("load", "an external load torque at the crank", chosen_by_models=False)


@SUPPLY.function
def supply_source(supply, src, t):
    """The source at time ``t`` [s]: ``src``, or the voltage of a table behind the
    resistances of ``src`` (a measured terminal voltage: ``r_battery = 0``, thesis 5.3.1)."""


@LOAD.function
def load_at(load, t, w):
    """External load torque at the crank [N m] at time ``t`` [s] and crank speed ``w``
    [rad/s] (0 without a table): the table's value as given (``table``: positive opposes
    forward rotation, and it acts at standstill too, so a constant can turn a stalled engine
    backwards, as a weight on a rope would), or that value times ``tanh(w / w_s)`` (``resisting``:
    a friction-like load that always opposes the motion and vanishes at rest)."""


@jit
def _no_supply(supply, src, t):
    return src


@jit
def _table_supply(supply, src, t):
    u = np.interp(t, supply.times, supply.values)
    return make_source(u, src.r_battery, src.r_cable, src.g_solenoid, 0.0, 0.0, u, src.g_aux)


class ResistingTable(typing.NamedTuple):
    """A load-torque table whose values resist the motion: ``times`` [s], ``values`` [N m]
    (magnitudes), ``smooth_speed`` [rad/s] of the regularised sign ``tanh(w / w_s)``."""

    times: np.ndarray
    values: np.ndarray
    smooth_speed: float


#: [rad/s] the regularisation speed of a resisting load (as the engine's Coulomb drags)
RESISTING_SMOOTH_SPEED = 1.0


@jit
def _no_load(load, t, w):
    return 0.0


@jit
def _table_load(load, t, w):
    return np.interp(t, load.times, load.values)


@jit
def _resisting_load(load, t, w):
    return np.interp(t, load.times, load.values) * np.tanh(w / load.smooth_speed)


SUPPLY.variant("none", NoTable, {supply_source: _no_supply})
SUPPLY.variant("table", Table, {supply_source: _table_supply})
LOAD.variant("none", NoTable, {load_at: _no_load})
LOAD.variant("table", Table, {load_at: _table_load})
LOAD.variant("resisting", ResistingTable, {load_at: _resisting_load})
SUPPLY.check()
LOAD.check()
