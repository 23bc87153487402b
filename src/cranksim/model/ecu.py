"""The engine control unit's supply during a start: a family the run chooses (a cranking run
has no ECU, ``NoEcu``; a whole start has ``SupplyEcu``), declared here with its kernel.

``SupplyEcu`` is stepped by the integrator after every step with the battery terminal voltage
(:func:`ecu_advance`): the undervoltage reset with its hysteresis and reboot time
(:func:`cranksim.physics.ecu_supply.ecu_supply_step`; a reset costs the synchronisation on the
crank and cam signals, which is re-armed when the ECU runs again: ``enable_angle`` becomes
the crank angle then plus ``start.sync_angle``), and whether the injector drivers can open
the injectors (:func:`cranksim.physics.ecu_supply.injectors_driven`). Its state is one record
(:data:`ECU_STATE_DTYPE`) that the fuel of the start (:class:`cranksim.model.fuel.WiebeFuel`)
holds too: the governor injects only once the ECU is synchronised and the drivers are
supplied.

Why per step and not per 10 ms piece of the start (as the glow plugs are): the regulator's
reset reacts within microseconds, the ISO 16750-2 starting profiles dip for 5-20 ms, the
reset delay is 8-18 ms and an injection happens every 24 ms at 250 rpm (five cylinders), all
at or below the length of a piece (docs/start.md, "The ECU and the injectors").
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from cranksim.jit import compiled
from cranksim.model.layouts import Field, record_dtype
from cranksim.model.submodel import Family, compiled_tuple
from cranksim.physics.ecu_supply import ecu_reset_supply_voltage, ecu_supply_step, injectors_driven

ECU = Family(
    "ecu",
    "the engine control unit's supply: undervoltage reset, reboot, injector drivers",
    chosen_by_models=False,
    resolver_arguments="op, theta0 [rad] (a start: cranksim.model.ecu.start_ecu)",
)


@ECU.function
def ecu_advance(ecu, u_battery, theta, t, h):
    """Step the ECU over ``h`` [s] ending at time ``t`` [s] and cylinder-1 crank angle
    ``theta`` [rad], with the battery terminal voltage ``u_battery`` [V] during the step."""


ECU_STATE_FIELDS = (
    Field("running", "-", "1 while the ECU runs, 0 in reset or booting"),
    Field("timer", "s", "time spent above the release voltage since the reset"),
    Field("enable_angle", "rad", "cylinder-1 crank angle from which the ECU injects (inf: "
          "in reset)"),
    Field("driven", "-", "1 while the injector drivers can open the injectors"),
    Field("resets", "-", "undervoltage resets, cumulative"),
    Field("first_reset_time", "s", "time of the first reset (-1: none)"),
    Field("last_boot_time", "s", "time the ECU last ran again after a reset (-1: none)"),
    Field("min_voltage", "V", "lowest battery voltage the ECU saw"),
    Field("not_driven", "-", "injections the governor asked for that were not driven"),
)  # fmt: skip
ECU_STATE_DTYPE = record_dtype(ECU_STATE_FIELDS)

NoEcu = compiled_tuple("NoEcu", __name__)
SupplyEcu = compiled_tuple(
    "SupplyEcu",
    __name__,
    (
        Field("reset_voltage", "V", "battery voltage below which the ECU resets "
              "(ecu_reset_threshold + ecu_regulator_drop + ecu_feed_drop)"),
        Field("release_voltage", "V", "battery voltage above which a reset ECU boots "
              "(reset_voltage + ecu_reset_hysteresis)"),
        Field("reboot_time", "s", "time above the release voltage to run again"),
        Field("injector_min_voltage", "V", "lowest battery voltage at which the injectors "
              "are driven"),
        Field("sync_angle", "rad", "crank rotation to synchronise after key-on or a reset"),
    ),
    arrays=(Field("state", "-", "the ECU's state record (ECU_STATE_FIELDS)"),),
)  # fmt: skip


@compiled
def _no_ecu(ecu, u_battery, theta, t, h):
    return None


@compiled
def _supply_ecu(ecu, u_battery, theta, t, h):
    s = ecu.state[0]
    before = s.running
    state, timer = ecu_supply_step(
        s.running, s.timer, u_battery, h, ecu.reset_voltage, ecu.release_voltage,
        ecu.reboot_time,
    )  # fmt: skip
    if before > 0.5 and state < 0.5:  # reset: the synchronisation is lost
        s.resets += 1.0
        if s.first_reset_time < 0.0:
            s.first_reset_time = t
        s.enable_angle = math.inf
    elif before < 0.5 and state > 0.5:  # running again: synchronise once more
        s.enable_angle = theta + ecu.sync_angle
        s.last_boot_time = t
    s.running, s.timer = state, timer
    s.driven = injectors_driven(state, u_battery, ecu.injector_min_voltage)
    if u_battery < s.min_voltage:
        s.min_voltage = u_battery
    return None


ECU.variant("none", NoEcu, {ecu_advance: _no_ecu}, description="no ECU (a cranking run)")
ECU.variant(
    "supply",
    SupplyEcu,
    {ecu_advance: _supply_ecu},
    description="undervoltage reset with hysteresis and reboot, injector drivers' minimum "
    "supply (ISO 16750-2, TLE 4271-2)",
)
ECU.check()


def ecu_state(running: bool, enable_angle: float, u_battery: float) -> np.ndarray:
    """A fresh ECU state record: ``running`` (booted before key-on: the pre-glow) and
    synchronising until ``enable_angle`` [rad], at the battery voltage ``u_battery`` [V]."""
    state = np.zeros(1, dtype=ECU_STATE_DTYPE)
    s = state[0]
    s["running"] = 1.0 if running else 0.0
    s["enable_angle"] = enable_angle if running else math.inf
    s["driven"] = 1.0 if running else 0.0
    s["first_reset_time"] = -1.0
    s["last_boot_time"] = -1.0
    s["min_voltage"] = u_battery
    return state


def start_ecu(op: Any, state: np.ndarray) -> Any:
    """The :data:`SupplyEcu` of ``[start]`` with the state record ``state`` (the one the fuel
    of the start holds: :func:`ecu_state`)."""
    st = op.params.start
    reset = float(
        ecu_reset_supply_voltage(st.ecu_reset_threshold, st.ecu_regulator_drop, st.ecu_feed_drop)
    )
    return SupplyEcu(
        reset_voltage=reset,
        release_voltage=reset + st.ecu_reset_hysteresis,
        reboot_time=st.ecu_reboot_time,
        injector_min_voltage=st.injector_min_voltage,
        sync_angle=st.sync_angle,
        state=state,
    )


@compiled
def ecu_over_history(ecu, times, voltages, theta):
    """Step the ECU over a sampled battery-voltage history (``times`` [s], ``voltages`` [V];
    the voltage of each interval taken at its end sample), the crank at rest at ``theta``
    [rad]: the pull-in phase, before the cranking integrator takes over."""
    for k in range(1, times.shape[0]):
        ecu_advance(ecu, voltages[k], theta, times[k], times[k] - times[k - 1])
    return None
