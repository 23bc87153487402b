"""Step-by-step (co-simulation) interface to the compiled starting system.

A :class:`CrankingSession` keeps the state of one cranking run and advances it over host
communication steps with inputs held constant over each step (FMI co-simulation semantics):
an optional external supply voltage at the battery side of the cable (a host's own battery
or vehicle-network model drives the starter) and the solenoid signal (off: main contacts
open, no starter current, the pinion out of mesh; on again: it meshes when the motor
catches up with the ring gear). The integrator inside is cranksim's own,
with its own fixed step; a communication step that is not a multiple of it is split into
equal sub-steps no longer than the configured step.

The session carries the starter's and the battery's thermal states
(:class:`~cranksim.solve.thermal.ThermalCoupling`): every ``thermal_chunk`` seconds of
simulated time the loss energies of the run step the starter's network and the battery's
electrolyte node, and the outputs report the winding, commutator and solenoid temperatures,
the electrolyte's and the state of charge, so a host can run attempts and pauses (the
solenoid off) itself. With ``thermal_feedback`` the temperatures also set the armature
resistance, Kt, the hold-in winding and the battery of the following steps; without it (the
default) they are observed only and the run is the native one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from cranksim.errors import SimulationError
from cranksim.model import electrical as el
from cranksim.model.electrical import battery_advance
from cranksim.model.layouts import GROUP_NAMES, TRACE_NAMES
from cranksim.model.operating import operating_point
from cranksim.model.system import build_system
from cranksim.params.loader import LoadedParameters, load_params
from cranksim.physics.starter_thermal import COMMUTATOR, SOLENOID, WINDING
from cranksim.solve.setup import (
    LOAD_RANGE_NM,
    SUPPLY_RANGE_V,
    Run,
    battery_source,
    external_source,
    new_state,
)
from cranksim.solve.thermal import ThermalCoupling, ThermalModel
from cranksim.solve.thermal_run import DEFAULT_CHUNK

OPEN_CIRCUIT_OHM = 1.0e6  # [Ohm] main contacts open
MAX_COMMUNICATION_STEP = 10.0  # [s]
_COL = {name: k for k, name in enumerate(TRACE_NAMES)}
_GROUPS = slice(_COL[f"torque_{GROUP_NAMES[0]}"], _COL[f"torque_{GROUP_NAMES[-1]}"] + 1)


@dataclass(frozen=True)
class Outputs:
    """Signals at the end of a communication step [SI]."""

    time: float  # [s]
    crank_speed: float  # [rad/s]
    motor_speed: float  # [rad/s]
    current: float  # armature current [A]
    starter_voltage: float  # [V]
    battery_voltage: float  # [V]
    drag_torque: float  # sum of the engine loss torques [N m]
    clutch_engaged: bool
    winding_temperature: float = math.nan  # armature winding [K]
    commutator_temperature: float = math.nan  # commutator and brushes [K]
    solenoid_temperature: float = math.nan  # solenoid windings [K]
    battery_temperature: float = math.nan  # plates and electrolyte [K]
    state_of_charge: float = math.nan  # [-]


class CrankingSession:
    """One cranking run advanced in host communication steps.

    Parameters
    ----------
    params : LoadedParameters or str
        Parameter set (built-in name or TOML path, or a loaded set).
    temperature : float, optional
        Ambient and oil temperature [K]; default the set's conditions.
    initial_crank_angle : float, optional
        Crank angle of cylinder 1 from its gas-exchange TDC at rest [rad].
    time_step : float, optional
        Internal fixed integrator step [s]; default ``simulation.time_step``.
    thermal_feedback : bool
        Feed the thermal states back into the run (module docstring); default False.
    thermal_chunk : float
        Simulated time between exchanges with the thermal network [s].

    Examples
    --------
    >>> s = CrankingSession("ned-r78m45", 293.15)
    >>> for _ in range(100):
    ...     out = s.do_step(0.01)
    >>> 20.0 < out.crank_speed < 60.0
    True
    """

    def __init__(
        self,
        params: LoadedParameters | str = "ned-r78m45",
        temperature: float | None = None,
        initial_crank_angle: float | None = None,
        time_step: float | None = None,
        thermal_feedback: bool = False,
        thermal_chunk: float = DEFAULT_CHUNK,
    ) -> None:
        from cranksim.solve.setup import check_run

        loaded = load_params(params) if isinstance(params, str) else params
        p = loaded.params
        if p.engine is None or p.oil is None:
            raise SimulationError(f"{loaded.origin} has no engine: nothing to crank")
        self.loaded = loaded
        self.op = operating_point(loaded, temperature)
        theta0 = (
            p.conditions.initial_crank_angle
            if initial_crank_angle is None
            else float(initial_crank_angle)
        )
        self.h = p.simulation.time_step if time_step is None else float(time_step)
        check_run(10.0 * self.h, self.h, theta0)
        self.system = build_system(self.op, theta0)
        # an external or open source: a static battery passes the source through
        static = el.StaticBattery(u0=0.0, r_internal=0.0)
        self._static = self.system._replace(battery=static)
        self.base_source = battery_source(self.op)
        n_cyl = len(getattr(self.system.engine, "phases", ()))
        state = new_state(theta0, self.op.state_of_charge)
        self.run = Run(self.system, self.base_source, state, self.h, n_cyl)
        self.thermal = ThermalCoupling(ThermalModel(self.op), feedback=thermal_feedback)
        self.thermal.attach(self.run.audit, self.run.state)
        if not (math.isfinite(thermal_chunk) and thermal_chunk > 0.0):
            raise SimulationError(f"thermal chunk {thermal_chunk!r} s: must be > 0")
        self._chunk = float(thermal_chunk)
        self._elapsed = 0.0  # [s] since the last thermal exchange
        self._speed = 0.0  # [rad] integral of |motor speed| since then
        self._battery_in_use = True
        if thermal_feedback:
            self._apply_thermal()
        src = self.base_source
        self._last = Outputs(
            0.0, 0.0, 0.0, 0.0, float(src.u_th), float(src.u0), 0.0, True, **self._thermal_outputs()
        )

    @property
    def time(self) -> float:
        """Simulated time [s]."""
        return float(self.run.state[0]["time"])

    def _inputs(self, supply_voltage: float | None, solenoid_on: bool, load_torque):
        system = self.system
        if load_torque is not None:
            lo, hi = LOAD_RANGE_NM
            if not (math.isfinite(load_torque) and lo <= load_torque <= hi):
                raise SimulationError(
                    f"load torque {load_torque!r} N m: allowed {lo:g} .. {hi:g} N m"
                )
            system = system._replace(load=el.Table(np.array([0.0, 1.0]),
                                                   np.full(2, float(load_torque))))  # fmt: skip
        if not solenoid_on:  # main contacts open, the pinion pulled out of mesh
            source = external_source(0.0, OPEN_CIRCUIT_OHM, 0.0, 0.0)
            return system._replace(battery=self._static.battery), source
        if supply_voltage is not None:  # the host's battery drives the cable
            lo, hi = SUPPLY_RANGE_V
            if not (math.isfinite(supply_voltage) and lo <= supply_voltage <= hi):
                raise SimulationError(
                    f"supply voltage {supply_voltage!r} V: allowed {lo:g} .. {hi:g} V"
                )
            base = self.base_source
            source = external_source(supply_voltage, 0.0, base.r_cable, base.g_solenoid)
            return system._replace(battery=self._static.battery), source
        return system, self.base_source

    def do_step(
        self,
        dt: float,
        supply_voltage: float | None = None,
        solenoid_on: bool = True,
        load_torque: float | None = None,
    ) -> Outputs:
        """Advance by ``dt`` [s] with the inputs held; return the outputs at the end.

        ``load_torque`` [N m] is an external load at the crank held over the step.
        """
        if not (math.isfinite(dt) and 0.0 < dt <= MAX_COMMUNICATION_STEP):
            raise SimulationError(
                f"communication step {dt!r} s: allowed 0 < dt <= {MAX_COMMUNICATION_STEP:g} s"
            )
        in_use = solenoid_on and supply_voltage is None
        if in_use != self._battery_in_use:  # the battery's part of the audit changes owner
            self._exchange_thermal()
            self._battery_in_use = in_use
        self.run.system, self.run.source = self._inputs(supply_voltage, solenoid_on, load_torque)
        n = max(1, math.ceil(dt / self.h - 1e-9))
        trace, _ = self.run.advance(n, n, pinion_in=solenoid_on, h=dt / n)
        if self.run.system.battery is not self.system.battery:
            # the battery carried no current this step (the host's source, or the contacts
            # open): its polarisation relaxes, its charge stays (the same kernel as in a run)
            s = self.run.state[0]
            v1, soc = battery_advance(
                self.system.battery, self.base_source, float(s["polarisation_voltage"]),
                float(s["state_of_charge"]), 0.0, dt,
            )  # fmt: skip
            s["polarisation_voltage"], s["state_of_charge"] = v1, soc
        row = trace[-1]
        c = _COL
        self._last = Outputs(
            time=float(row[c["time"]]),
            crank_speed=float(row[c["crank_speed"]]),
            motor_speed=float(row[c["motor_speed"]]),
            current=float(row[c["current"]]),
            starter_voltage=float(row[c["starter_voltage"]]),
            battery_voltage=float(row[c["battery_voltage"]]),
            drag_torque=float(row[_GROUPS].sum() + row[c["torque_reciprocating"]]),
            clutch_engaged=bool(row[c["clutch_engaged"]] > 0.5),
        )
        self._elapsed += dt
        self._speed += abs(self._last.motor_speed) * dt
        if self._elapsed >= self._chunk * (1.0 - 1e-9):
            self._exchange_thermal()
        self._last = replace(self._last, **self._thermal_outputs())
        return self._last

    def _exchange_thermal(self) -> None:
        """Step the thermal states over the time since the last exchange (the run's audit
        since then), then, with the feedback, set the parts of the next steps."""
        if self._elapsed <= 0.0:
            return
        self.thermal.exchange(
            self.run.audit,
            self.run.state,
            self._elapsed,
            self._speed / self._elapsed,
            self.run.source,
            self.run.system.battery,
            self._battery_in_use,
        )
        self._elapsed = self._speed = 0.0
        if self.thermal.feedback:
            self._apply_thermal()

    def _apply_thermal(self) -> None:
        motor, kt, battery, source = self.thermal.electrical()
        self.system = self.system._replace(motor=motor, kt=kt, battery=battery)
        self.base_source = source
        self.run.system = self.run.system._replace(motor=motor, kt=kt)
        self.run._stage = None  # the stage values at the state, with the new parts

    def _thermal_outputs(self) -> dict[str, float]:
        s = self.thermal.state
        return {
            "winding_temperature": float(s.nodes[WINDING]),
            "commutator_temperature": float(s.nodes[COMMUTATOR]),
            "solenoid_temperature": float(s.nodes[SOLENOID]),
            "battery_temperature": float(s.electrolyte),
            "state_of_charge": float(s.state_of_charge),
        }

    @property
    def outputs(self) -> Outputs:
        """The outputs at the current time."""
        return self._last
