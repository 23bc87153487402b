"""The starter's and the battery's temperatures and charge, carried through runs and pauses.

A :class:`ThermalModel` is a parameter set's thermal network at one operating point (the
six-node starter network of :mod:`cranksim.physics.starter_thermal` with its air and engine
boundaries, the battery's plates and electrolyte as one node), built once. A
:class:`ThermalCoupling` carries the :class:`ThermalState` (node temperatures, electrolyte
temperature, state of charge, polarisation voltage) through a sequence of runs and pauses:

* **during a run**, between chunks of the compiled integrator (it is resumable,
  :meth:`cranksim.solve.setup.Run.advance`), :meth:`ThermalCoupling.exchange` takes the loss
  energies the energy audit accumulated over the chunk (per row), maps them to the nodes
  (:func:`~cranksim.physics.starter_thermal.loss_to_node_matrix`) and steps the network
  exactly over the chunk at its mean power
  (:func:`~cranksim.physics.thermal_network.network_step`, the propagator of the chunk's mean
  motor speed: the air gap's conductance follows it), and the battery node likewise (the
  terms of :func:`~cranksim.physics.battery_thermal.battery_heat_rate` from the audit);
  :meth:`ThermalCoupling.electrical` then gives the parts of the next chunk at the new
  temperatures, each by the set's own law of
  :data:`cranksim.model.operating.TEMPERATURE_LAWS` (armature resistance at the winding's,
  Kt at the field's, the hold-in winding at the solenoid's temperature) and the battery by
  its variant's resolver at the electrolyte temperature, its source voltage at the charge
  drawn. The compiled kernels are unchanged: only float fields of the system tuple and the
  source are replaced between chunks (:mod:`cranksim.solve.thermal_run`). The coupling is
  explicit (the values of a chunk are those at its start); the network's fastest mode is
  3.8 s, so chunks of 0.05 s converge (tests/solve/test_thermal_run.py).
* **between runs**, :meth:`ThermalCoupling.rest` steps the network at rest exactly over the
  pause, cools the electrolyte and relaxes the polarisation branch (exact RC).

The battery's states follow its variant (:data:`BATTERY_STATES`): the one-RC battery carries
its charge and polarisation in the run's own state; the thesis battery (no state of its
own) has its charge counted here, and its source voltage lowered along the set's
open-circuit line ``ocv_empty .. ocv_full`` as charge is drawn; a bench supply and an ideal
source carry nothing. Heat in = stored + out closes to round-off (:meth:`balance`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from cranksim.errors import SimulationError
from cranksim.model.electrical import (
    BATTERY,
    battery_rest,
    make_source,
    polarisation_energy,
)
from cranksim.model.layouts import AUDIT_NAMES
from cranksim.model.operating import TEMPERATURE_LAWS, OperatingPoint
from cranksim.physics.battery import (
    open_circuit_voltage,
    rc_branch_voltage_after,
    resistance_state_of_charge_factor,
)
from cranksim.physics.battery_thermal import (
    battery_heat_capacity,
    battery_heat_rate,
    state_of_charge_after,
)
from cranksim.physics.starter_thermal import (
    LOSS_NAMES,
    NODE_NAMES,
    SOLENOID,
    StarterThermalDesign,
    loss_to_node_matrix,
    starter_network,
)
from cranksim.physics.thermal_network import (
    boundary_heat_flow,
    network_forcing,
    network_modes,
    network_propagator,
    network_step,
    network_time_constants,
    node_temperature_after,
)
from cranksim.solve.setup import battery_source
from cranksim.units import ZERO_CELSIUS_K

#: the audit rows that heat the starter, in the order of the columns of
#: :func:`~cranksim.physics.starter_thermal.loss_to_node_matrix` (``LOSS_NAMES``; the pull-in
#: winding carries no current in a cranking run: its heat comes from the engagement phase)
LOSS_ROWS = (
    "armature_J",
    "brushes_J",
    "stray_load_J",
    "motor_core_and_windage_J",
    "motor_friction_J",
    "motor_hysteresis_J",
    "motor_eddy_current_J",
    "planetary_gear_J",
    "solenoid_J",
)
_LOSS_INDEX = np.array([AUDIT_NAMES.index(r) for r in LOSS_ROWS])
_CHEM = AUDIT_NAMES.index("battery_chemical_J")
_R_BATT = AUDIT_NAMES.index("battery_resistance_J")
_POL_IN = AUDIT_NAMES.index("battery_polarisation_in_J")
#: how the battery of each ``models.battery`` variant carries its states across runs:
#: ``"counted"`` (charge counted here, source voltage along the set's open-circuit line),
#: ``"own"`` (state of charge and polarisation in the run's state), None (nothing: a supply)
BATTERY_STATES = {"thesis": "counted", "thevenin_rc": "own", "bench": None, "stiff": None}
#: [rad/s] the motor speed of a chunk is rounded to this to pick its (cached) propagator
SPEED_BIN = 10.0
_LAWS = {(law.section, law.name): law for law in TEMPERATURE_LAWS}


@dataclass
class ThermalState:
    """The carried states: ``nodes`` [K] (:data:`NODE_NAMES` order), the electrolyte [K],
    the state of charge [-] and the battery's polarisation voltage [V]."""

    nodes: np.ndarray
    electrolyte: float
    state_of_charge: float
    polarisation_voltage: float = 0.0

    def copy(self) -> ThermalState:
        return ThermalState(
            self.nodes.copy(), self.electrolyte, self.state_of_charge, self.polarisation_voltage
        )

    def celsius(self) -> dict[str, float]:
        """Every temperature [degC] by name (``winding_C`` ...), and the state of charge."""
        out = {
            f"{n}_C": float(t - ZERO_CELSIUS_K) for n, t in zip(NODE_NAMES, self.nodes, strict=True)
        }
        out["electrolyte_C"] = float(self.electrolyte - ZERO_CELSIUS_K)
        out["state_of_charge"] = float(self.state_of_charge)
        out["polarisation_voltage_V"] = float(self.polarisation_voltage)
        return out


def design_of(section: Any) -> StarterThermalDesign:
    """The :class:`StarterThermalDesign` of a ``[starter_thermal]`` section (same names)."""
    return StarterThermalDesign(
        **{k: float(getattr(section, k)) for k in StarterThermalDesign._fields}
    )


@dataclass
class ThermalModel:
    """The thermal network and the temperature laws of a set at one operating point.

    ``op`` is the operating point at the ambient temperature (air boundary and electrolyte
    surroundings); ``engine_temperature`` [K] the engine boundary (default
    ``conditions.engine_temperature``, else the ambient: a cold-soaked block).
    """

    op: OperatingPoint
    engine_temperature: float | None = None
    _cache: dict = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        p = self.op.params
        self.params = p
        self.design = design_of(p.starter_thermal)
        self.loss_map = loss_to_node_matrix(self.design.stray_winding_share)
        if self.engine_temperature is None:
            t_eng = p.conditions.engine_temperature
            self.engine_temperature = self.op.temperature if t_eng is None else t_eng
        self.boundary = np.array([self.op.temperature, float(self.engine_temperature)])
        self.pressure = p.conditions.ambient_pressure
        b = p.battery
        self.battery_kind = BATTERY_STATES[p.models.battery]
        self.battery_capacitance = float(
            battery_heat_capacity(
                b.lead_mass, b.electrolyte_mass, b.lead_specific_heat, b.electrolyte_specific_heat
            )
        )
        self.battery_conductance = b.ambient_conductance
        self.capacity = b.capacity * 3600.0  # [A s]
        rates = 1.0 / self.time_constants(0.0)
        if not np.all(np.isfinite(rates)) or rates.min() <= 0.0:
            raise SimulationError(
                "starter_thermal: the network has a node without a path to the air or the "
                "engine (every conductance on its way is 0); give it a conductance > 0"
            )

    @property
    def capacitance(self) -> np.ndarray:
        """The nodes' heat capacities [J/K]."""
        return self.network(0.0).capacitance

    def network(self, motor_speed: float) -> Any:
        """The starter's network at the motor speed [rad/s] (rounded to :data:`SPEED_BIN`)."""
        key = ("net", round(abs(motor_speed) / SPEED_BIN))
        if key not in self._cache:
            w = key[1] * SPEED_BIN
            self._cache[key] = starter_network(self.design, self.op.temperature, w, self.pressure)
        return self._cache[key]

    def propagator(self, motor_speed: float, dt: float) -> tuple[np.ndarray, ...]:
        """The exact step matrices (end, step mean) over ``dt`` [s] at the motor speed."""
        key = ("prop", round(abs(motor_speed) / SPEED_BIN), round(dt, 12))
        if key not in self._cache:
            net = self.network(motor_speed)
            modes = network_modes(net.capacitance, net.k_matrix)
            self._cache[key] = network_propagator(*modes, net.capacitance, dt)
        return self._cache[key]

    def time_constants(self, motor_speed: float) -> np.ndarray:
        """The network's time constants at the motor speed, longest first [s]."""
        net = self.network(motor_speed)
        return np.asarray(network_time_constants(net.capacitance, net.k_matrix))

    def steady_state(self) -> np.ndarray:
        """The node temperatures at rest with no heat, in equilibrium with the boundaries [K]
        (a starter that has sat on a warm engine long enough)."""
        net = self.network(0.0)
        return np.linalg.solve(net.k_matrix, net.boundary_conductance @ self.boundary)

    def initial_state(self, nodes: np.ndarray | None = None) -> ThermalState:
        """The starter at ``nodes`` [K] (default: all at the ambient, a cold soak), the
        electrolyte at the ambient, the set's initial state of charge, polarisation 0."""
        t = np.full(len(NODE_NAMES), self.op.temperature) if nodes is None else nodes
        return ThermalState(
            np.array(t, dtype=float),
            self.op.temperature,
            float(self.params.battery.state_of_charge),
            0.0,
        )

    def law(self, section: str, name: str, temperature: float) -> float:
        """``section.name`` by the set's temperature law at ``temperature`` [K]."""
        return float(_LAWS[section, name].value(self.params, temperature, self.op.oil_temperature))

    def battery_at(self, temperature: float) -> Any:
        """The battery's compiled tuple at the electrolyte ``temperature`` [K] (its variant's
        resolver; the operating point's own for a battery that carries nothing)."""
        if self.battery_kind is None:
            return self.op.parts["battery"]
        return BATTERY.resolve(self.params.models.battery, self.params, temperature)

    def hold_in_conductance(self, temperature: float) -> float:
        """The hold-in winding's conductance at the solenoid's temperature [S] (0 disabled)."""
        if not self.params.solenoid.enabled:
            return 0.0
        return 1.0 / self.law("solenoid", "hold_in_resistance", temperature)


@dataclass
class Exchange:
    """What the coupling accumulated: heat into the starter, out through each boundary, the
    battery's heat [J], and the times and states at every exchange (the history)."""

    heat_in: float = 0.0
    heat_out: np.ndarray = field(default_factory=lambda: np.zeros(2))
    battery_heat: float = 0.0
    battery_out: float = 0.0
    times: list = field(default_factory=list)
    rows: list = field(default_factory=list)  # nodes (6), electrolyte, soc, v1


class ThermalCoupling:
    """The thermal and charge states carried through runs and pauses (module docstring).

    Parameters
    ----------
    model : ThermalModel
        The network and laws.
    state : ThermalState, optional
        The states at the start (default :meth:`ThermalModel.initial_state`).
    feedback : bool
        Feed the temperatures back into the run (the parts of each chunk at the nodes'
        temperatures); False only observes them (the run is the plain run).
    time : float
        Time of the sequence at the start [s] (the history's time axis).
    """

    def __init__(
        self,
        model: ThermalModel,
        state: ThermalState | None = None,
        *,
        feedback: bool = True,
        time: float = 0.0,
    ) -> None:
        self.model = model
        self.state = model.initial_state() if state is None else state.copy()
        self.feedback = bool(feedback)
        self.time = float(time)
        self.acc = Exchange()
        self.start = self.state.copy()
        self.peaks = self.state.nodes.copy()
        self._audit: np.ndarray | None = None
        self._soc_run = 0.0
        self._v1_run = 0.0
        self._record()

    def reset(self, state: ThermalState) -> None:
        """Carry ``state`` from now on, the heat balance and the peaks starting from it."""
        self.state = state.copy()
        self.start = self.state.copy()
        self.peaks = self.state.nodes.copy()
        self.acc = Exchange()
        self._record()

    # ---- the parts of a run at the carried states ------------------------------------
    def electrical(self) -> tuple[Any, Any, Any, Any]:
        """(motor, Kt, battery, source) at the current states: the armature resistance at
        the winding's temperature, Kt at the field's, the hold-in winding at the solenoid's,
        the battery at the electrolyte's temperature and the charge drawn."""
        m, s = self.model, self.state
        op = m.op
        if not self.feedback:
            return op.parts["motor"], op.parts["starter"], op.parts["battery"], battery_source(op)
        motor = op.parts["motor"]._replace(ra=m.law("starter", "ra", s.nodes[0]))
        t_field = s.nodes[NODE_NAMES.index("field")]
        kt = op.parts["starter"]._replace(
            kt_load=m.law("starter", "kt_load", t_field),
            kt_no_load=m.law("starter", "kt_no_load", t_field),
        )
        battery = m.battery_at(s.electrolyte)
        u0, r_batt, r1, _ = battery_rest(battery)
        if m.battery_kind == "counted":  # the thesis battery: along the set's OCV line
            b = m.params.battery
            u0 += float(
                open_circuit_voltage(s.state_of_charge, b.ocv_empty, b.ocv_full)
                - open_circuit_voltage(b.state_of_charge, b.ocv_empty, b.ocv_full)
            )
            battery = battery._replace(u0=u0)
        g = m.hold_in_conductance(s.nodes[SOLENOID])
        src = make_source(u0, r_batt, op.values["cable"]["resistance"], g, r1, 0.0, u0, 0.0)
        return motor, kt, battery, src

    # ---- a run ------------------------------------------------------------------------
    def attach(self, audit: np.ndarray, run_state: np.ndarray) -> None:
        """Start counting from a run's audit [J] and state (its energies so far are not
        this coupling's)."""
        self._audit = np.array(audit, dtype=float)
        self._soc_run = float(run_state[0]["state_of_charge"])
        self._v1_run = float(run_state[0]["polarisation_voltage"])

    def exchange(
        self,
        audit: np.ndarray,
        run_state: np.ndarray,
        dt: float,
        motor_speed: float,
        source: Any,
        battery: Any,
        battery_in_use: bool = True,
    ) -> None:
        """Step the states over the last ``dt`` [s] of a run: the audit's energies since the
        last exchange [J] as constant powers, the network at the chunk's mean ``motor_speed``
        [rad/s]; ``source`` and ``battery`` are the ones the chunk used (the source voltage
        of a counted charge, the polarisation capacitance)."""
        assert self._audit is not None, "attach() the run first"
        audit = np.asarray(audit, dtype=float)
        d = audit - self._audit
        self._audit = audit.copy()
        losses = np.zeros(len(LOSS_NAMES))
        losses[: len(LOSS_ROWS)] = d[_LOSS_INDEX]
        run = run_state[0]
        soc_run, v1_run = float(run["state_of_charge"]), float(run["polarisation_voltage"])
        heat_b = 0.0
        s, m = self.state, self.model
        if m.battery_kind is not None and battery_in_use:
            if m.battery_kind == "own":
                charge = (self._soc_run - soc_run) * m.capacity
            else:
                charge = d[_CHEM] / source.u0 if source.u0 > 0.0 else 0.0
            stored = float(polarisation_energy(battery, v1_run)) - float(
                polarisation_energy(battery, self._v1_run)
            )
            entropic = charge * s.electrolyte * m.params.battery.u0_temperature_coefficient
            heat_b = float(d[_R_BATT] + d[_POL_IN] - stored - entropic)
            if m.battery_kind == "counted":
                s.state_of_charge = float(
                    state_of_charge_after(s.state_of_charge, charge, m.capacity)
                )
        if m.battery_kind == "own":
            s.state_of_charge, s.polarisation_voltage = soc_run, v1_run
        self._soc_run, self._v1_run = soc_run, v1_run
        self._step(losses, dt, motor_speed, heat_b)

    def add_heat(
        self,
        losses: np.ndarray,
        dt: float,
        motor_speed: float = 0.0,
        battery_heat: float = 0.0,
        charge: float = 0.0,
    ) -> None:
        """Step the states over ``dt`` [s] with loss energies [J] (:data:`LOSS_NAMES` order),
        battery heat [J] and charge drawn [C] from outside a run (the engagement phase)."""
        if self.model.battery_kind is not None:
            s = self.state
            s.state_of_charge = float(
                state_of_charge_after(s.state_of_charge, charge, self.model.capacity)
            )
        self._step(np.asarray(losses, dtype=float), dt, motor_speed, battery_heat)

    def _step(self, losses: np.ndarray, dt: float, motor_speed: float, heat_b: float) -> None:
        m, s = self.model, self.state
        heat = m.loss_map @ losses  # [J] per node over dt
        e_m, f_m, em_m, fm_m = m.propagator(motor_speed, dt)
        gb = m.network(motor_speed).boundary_conductance
        q = network_forcing(heat / dt, gb, m.boundary)
        mean = network_step(s.nodes, q, em_m, fm_m)
        s.nodes = np.asarray(network_step(s.nodes, q, e_m, f_m))
        self.acc.heat_in += float(heat.sum())
        self.acc.heat_out += np.asarray(boundary_heat_flow(mean, gb, m.boundary)) * dt
        self._battery_step(heat_b, dt)
        self.time += dt
        np.maximum(self.peaks, s.nodes, out=self.peaks)
        self._record()

    def _battery_step(self, heat: float, dt: float) -> None:
        """The electrolyte node over ``dt`` [s] with ``heat`` [J]; its heat out is the
        balance of the exact single-node solution (stored change subtracted)."""
        m, s = self.model, self.state
        if m.battery_kind is None:
            return
        t0 = s.electrolyte
        s.electrolyte = float(
            node_temperature_after(
                t0, heat / dt, m.battery_capacitance, m.battery_conductance, m.op.temperature, dt
            )
        )
        self.acc.battery_heat += heat
        self.acc.battery_out += heat - m.battery_capacitance * (s.electrolyte - t0)

    # ---- a pause ----------------------------------------------------------------------
    def rest(self, duration: float, samples: int = 0, current: float = 0.0) -> None:
        """A pause of ``duration`` [s]: the network at rest stepped exactly (recorded at
        ``samples`` intermediate times too), the electrolyte node exactly with the heat of a
        constant battery ``current`` [A] (positive discharging; 0 at rest, negative: an
        alternator charging), the polarisation branch ``v1`` exactly (``v1 exp(-t/R1 C1)``
        at no current) and the charge. R0, R1 are those at the electrolyte temperature and
        state of charge at the start of the pause."""
        if not duration > 0.0:
            return
        m, s = self.model, self.state
        battery = m.battery_at(s.electrolyte)
        r1, c1 = self._polarisation_rc(battery)
        start = s.copy()
        gb = m.network(0.0).boundary_conductance
        q = network_forcing(np.zeros(len(NODE_NAMES)), gb, m.boundary)
        heat_rate = 0.0
        if m.battery_kind is not None and current != 0.0:
            r0 = float(battery_rest(battery)[1])
            heat_rate = float(
                battery_heat_rate(
                    current,
                    r0,
                    0.0,
                    0.0,
                    start.electrolyte,
                    m.params.battery.u0_temperature_coefficient,
                )
            )
        t0 = self.time
        for k in range(1, samples + 2):
            dt = duration * k / (samples + 1)
            e_m, f_m, _, _ = m.propagator(0.0, dt)
            s.nodes = np.asarray(network_step(start.nodes, q, e_m, f_m))
            if m.battery_kind is not None:
                s.electrolyte = float(
                    node_temperature_after(
                        start.electrolyte,
                        heat_rate,
                        m.battery_capacitance,
                        m.battery_conductance,
                        m.op.temperature,
                        dt,
                    )
                )
                s.state_of_charge = min(
                    1.0,
                    float(state_of_charge_after(start.state_of_charge, current * dt, m.capacity)),
                )
            if r1 > 0.0:
                s.polarisation_voltage = float(
                    rc_branch_voltage_after(start.polarisation_voltage, current, r1, c1, dt)
                )
            self.time = t0 + dt
            self._record()
        _, _, em_m, fm_m = m.propagator(0.0, duration)
        mean = network_step(start.nodes, q, em_m, fm_m)
        self.acc.heat_out += np.asarray(boundary_heat_flow(mean, gb, m.boundary)) * duration
        if m.battery_kind is not None:
            heat = heat_rate * duration
            self.acc.battery_heat += heat
            self.acc.battery_out += heat - m.battery_capacitance * (
                s.electrolyte - start.electrolyte
            )

    def _polarisation_rc(self, battery: Any) -> tuple[float, float]:
        """(R1 [Ohm], C1 [F]) of the battery at its state of charge (0, 0 without a branch)."""
        _, _, r1, _ = battery_rest(battery)
        if self.model.battery_kind != "own" or r1 <= 0.0:
            return 0.0, 0.0
        b = self.model.params.battery
        f = float(
            resistance_state_of_charge_factor(self.state.state_of_charge, b.r_soc_coefficient)
        )
        return float(battery.r1_full) * f, float(battery.c1)

    def charge(self, current: float, duration: float, samples: int = 0) -> None:
        """Driving for ``duration`` [s]: an alternator charging the battery with ``current``
        [A] until it is full, then resting at full charge; the starter rests throughout."""
        m, s = self.model, self.state
        t_full = duration
        if m.battery_kind is not None and current > 0.0:
            t_full = min(duration, max(0.0, (1.0 - s.state_of_charge) * m.capacity / current))
        if t_full > 0.0:
            self.rest(t_full, samples, current=-current)
        self.rest(duration - t_full, samples if t_full <= 0.0 else 0)

    # ---- what the coupling accumulated -------------------------------------------------
    def _record(self) -> None:
        s = self.state
        self.acc.times.append(self.time)
        self.acc.rows.append((*s.nodes, s.electrolyte, s.state_of_charge, s.polarisation_voltage))

    def history(self) -> dict[str, np.ndarray]:
        """The states at every exchange and pause sample: ``time`` [s], ``<node>`` [K],
        ``electrolyte`` [K], ``state_of_charge`` [-], ``polarisation_voltage`` [V]."""
        rows = np.array(self.acc.rows)
        out = {"time": np.array(self.acc.times)}
        for k, name in enumerate(
            (*NODE_NAMES, "electrolyte", "state_of_charge", "polarisation_voltage")
        ):
            out[name] = rows[:, k]
        return out

    def snapshot(self) -> tuple:
        """Everything :meth:`exchange` changes (to go back to it: :meth:`restore`)."""
        a = self.acc
        return (
            self.state.copy(),
            self.time,
            self.peaks.copy(),
            None if self._audit is None else self._audit.copy(),
            self._soc_run,
            self._v1_run,
            a.heat_in,
            a.heat_out.copy(),
            a.battery_heat,
            a.battery_out,
            len(a.times),
        )

    def restore(self, snap: tuple) -> None:
        """Go back to a :meth:`snapshot`."""
        a = self.acc
        (
            state,
            self.time,
            peaks,
            audit,
            self._soc_run,
            self._v1_run,
            a.heat_in,
            out,
            a.battery_heat,
            a.battery_out,
            n,
        ) = snap
        self.state, self.peaks = state.copy(), peaks.copy()
        self._audit = None if audit is None else audit.copy()
        a.heat_out = out.copy()
        del a.times[n:], a.rows[n:]

    def reset_peaks(self) -> None:
        """Start the peak temperatures afresh (an attempt's hottest values)."""
        self.peaks = self.state.nodes.copy()

    def balance(self) -> dict[str, float]:
        """The starter's heat balance since the coupling began [J]: heat in, stored, out to
        the air and to the engine, and the closure error (in - stored - out)."""
        c = self.model.capacitance
        stored = float(np.sum(c * (self.state.nodes - self.start.nodes)))
        out = self.acc.heat_out
        err = self.acc.heat_in - stored - float(out.sum())
        scale = max(abs(self.acc.heat_in), 1e-300)
        return {
            "heat_in_J": self.acc.heat_in,
            "stored_J": stored,
            "out_air_J": float(out[0]),
            "out_engine_J": float(out[1]),
            "closure_error_J": err,
            "closure_error_fraction": abs(err) / scale,
            "battery_heat_J": self.acc.battery_heat,
            "battery_out_J": self.acc.battery_out,
        }
