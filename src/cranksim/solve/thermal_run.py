"""Runs with the thermal coupling: a cranking run in chunks, and the hook of a whole start.

:class:`ThermalRun` is a :class:`~cranksim.solve.setup.Run` whose :meth:`~ThermalRun.advance`
integrates in chunks of about ``chunk_time`` (0.05 s; on the recording stride) and, between
them, lets its :class:`~cranksim.solve.thermal.ThermalCoupling` step the temperatures with the
chunk's loss energies and replace the float fields of the system tuple (motor, Kt, battery)
and the source for the next chunk (:meth:`~cranksim.solve.thermal.ThermalCoupling.electrical`).
The compiled integrator is the one every run uses; with the feedback off nothing is
replaced, so the chunked run is the plain run's arithmetic (tests: equal to ``simulate`` to
1e-12).

Runs are composed from the steps of :mod:`cranksim.solve.chain`: :func:`simulate_thermal` is
``simulate``'s chain with the run wrapped; :class:`StartHook` gives
:func:`cranksim.solve.start.simulate_start` the same wrapping for its cranking phases (its
``cranking_hook``), and :func:`start_overrides` the parameter overrides that put the carried
temperatures and charge into the start's operating point (the engagement phase reads it:
the pull-in at the hot solenoid's resistance).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from cranksim.errors import SimulationError
from cranksim.io.limits import check_trace
from cranksim.model.electrical import battery_rest
from cranksim.model.layouts import TRACE_NAMES
from cranksim.model.operating import operating_point
from cranksim.params.loader import LoadedParameters, load_params
from cranksim.physics.battery import open_circuit_voltage
from cranksim.physics.starter_thermal import LOSS_NAMES, NODE_NAMES, SOLENOID
from cranksim.results.result import Result
from cranksim.solve import chain
from cranksim.solve.setup import Run, check_run, with_aid
from cranksim.solve.thermal import ThermalCoupling, ThermalModel, ThermalState

#: [s] simulated time between two exchanges with the thermal network (its fastest mode: 3.8 s)
DEFAULT_CHUNK = 0.05
_MOTOR_SPEED = TRACE_NAMES.index("motor_speed")
_FIELD = NODE_NAMES.index("field")


@dataclass
class ThermalRun(Run):
    """A run that exchanges with a :class:`ThermalCoupling` every ``chunk_time`` [s]."""

    coupling: Any = None
    chunk_time: float = DEFAULT_CHUNK

    def __post_init__(self) -> None:
        super().__post_init__()
        self._elapsed = 0.0  # [s] since the last exchange
        self._speed = 0.0  # [rad] integral of |motor speed| since then
        self._managed: Any = None  # the source this run last set (None: not managed)
        self._checkpoint: tuple | None = None
        self._end_time: float | None = None

    @classmethod
    def of(
        cls, run: Run, coupling: ThermalCoupling, chunk_time: float = DEFAULT_CHUNK
    ) -> ThermalRun:
        """``run`` (not yet advanced) coupled to ``coupling``: with the feedback on, its
        parts and source at the carried states from the first step."""
        if not (math.isfinite(chunk_time) and chunk_time > 0.0):
            raise SimulationError(f"thermal chunk {chunk_time!r} s: must be > 0")
        out = cls(
            run.system,
            run.source,
            run.state,
            run.time_step,
            run.n_cylinders,
            run.audit,
            run.info,
            coupling=coupling,
            chunk_time=float(chunk_time),
        )
        out.percyl = run.percyl
        coupling.attach(out.audit, out.state)
        out._managed = out.source
        if coupling.feedback:
            out._apply()
        return out

    def _apply(self) -> None:
        """The parts and source of the next chunk at the coupling's states. A source that
        someone else replaced (the key released: the main contacts open) stays theirs."""
        motor, kt, battery, src = self.coupling.electrical()
        self.system = self.system._replace(motor=motor, kt=kt, battery=battery)
        cur, managed = self.source, self._managed
        # a start aid set on the managed source between pieces (simulate_start's with_aid:
        # the same cable and hold-in winding) keeps it managed, and the aid's load is kept
        aid_only = (
            managed is not None
            and cur.r_cable == managed.r_cable
            and cur.g_solenoid == managed.g_solenoid
        )
        if cur is managed or aid_only:
            self.source = self._managed = with_aid(src, cur.g_aux) if cur.g_aux > 0.0 else src
        self._stage = None  # the stage values at the state, with the new parts

    def exchange(self) -> None:
        """Step the coupling over the time since the last exchange, then apply it."""
        if self._elapsed <= 0.0:
            return
        self.coupling.exchange(
            self.audit,
            self.state,
            self._elapsed,
            self._speed / self._elapsed,
            self.source,
            self.system.battery,
        )
        self._elapsed = self._speed = 0.0
        if self.coupling.feedback:
            self._apply()

    def finish(self) -> None:
        """The last exchange of a run (the time since the last full chunk)."""
        self.exchange()

    def _save(self) -> tuple:
        return (
            float(self.state[0]["time"]),
            self.coupling.snapshot(),
            self.system,
            self.source,
            self._managed,
            self._elapsed,
            self._speed,
        )

    def _revert_if_restored(self) -> None:
        """A caller that restored the run to the start of the last piece (the whole start
        goes back to stop exactly at an event) gets the coupling of that point back too."""
        if self._end_time is None or self._checkpoint is None:
            return
        t = float(self.state[0]["time"])
        if t >= self._end_time - 1e-12 * max(1.0, abs(t)):
            return
        cp = self._checkpoint
        if abs(t - cp[0]) > 1e-9 * max(1.0, abs(t)):
            raise SimulationError(
                f"thermal run restored to t = {t!r} s, which is not the start of its last "
                f"piece ({cp[0]!r} s): the coupling cannot go back there"
            )
        self.coupling.restore(cp[1])
        self.system, self.source, self._managed, self._elapsed, self._speed = cp[2:]

    def advance(
        self,
        n_steps: int,
        stride: int = 1,
        per_cylinder: bool = False,
        pinion_in: bool = True,
        h: float | None = None,
    ) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`Run.advance` in chunks, exchanging with the coupling between them (the
        rows recorded are those of one call: every chunk but the last is a multiple of
        ``stride`` steps)."""
        self._revert_if_restored()
        self._checkpoint = self._save()
        h = self.time_step if h is None else float(h)
        traces: list[np.ndarray] = []
        percyls: list[np.ndarray] = []
        done = 0
        while True:
            left = max(1, math.ceil((self.chunk_time - self._elapsed) / h - 1e-9))
            n = min(n_steps - done, -(-left // stride) * stride)
            trace, percyl = super().advance(n, stride, per_cylinder, pinion_in, h)
            if n > 0:
                rows = trace[1:, _MOTOR_SPEED] if len(trace) > 1 else trace[:, _MOTOR_SPEED]
                self._elapsed += n * h
                self._speed += float(np.mean(np.abs(rows))) * n * h
            if self._elapsed >= self.chunk_time - 0.5 * h:
                self.exchange()
            first = not traces
            traces.append(trace if first else trace[1:])
            percyls.append(percyl if first or not per_cylinder else percyl[1:])
            done += n
            if done >= n_steps:
                break
        self._end_time = float(self.state[0]["time"])
        return np.vstack(traces), (np.concatenate(percyls) if per_cylinder else percyls[0])


def thermal_coupling(
    params: LoadedParameters | str = "ned-r78m45",
    temperature: float | None = None,
    *,
    oil_temperature: float | None = None,
    engine_temperature: float | None = None,
    state: ThermalState | None = None,
    feedback: bool = True,
    check_range: bool = True,
) -> ThermalCoupling:
    """A :class:`ThermalCoupling` of the set at ``temperature`` [K] (ambient air and the
    cold-soaked starter and battery; the engine boundary at ``engine_temperature`` [K],
    default ``conditions.engine_temperature`` or the ambient), starting from ``state``."""
    loaded = load_params(params) if isinstance(params, str) else params
    op = operating_point(loaded, temperature, oil_temperature, check_range=check_range)
    return ThermalCoupling(ThermalModel(op, engine_temperature), state, feedback=feedback)


def simulate_thermal(
    coupling: ThermalCoupling,
    *,
    duration: float | None = None,
    time_step: float | None = None,
    record_every: int = 1,
    chunk: float = DEFAULT_CHUNK,
    initial_crank_angle: float | None = None,
) -> Result:
    """A cranking run (``simulate``'s chain of steps) coupled to ``coupling``.

    The run starts from rest at the coupling's operating point with the carried states
    (temperatures, charge, polarisation) and exchanges with the thermal network every
    ``chunk`` [s]; the coupling holds the states after it (and their history). Returns the
    run's :class:`~cranksim.results.result.Result` with ``summary["thermal"]``: the states
    at the end [degC] and the heat balance since the coupling began.

    Examples
    --------
    >>> c = thermal_coupling("ned-r78m45", 248.15)
    >>> r = simulate_thermal(c, duration=2.0)
    >>> 0.0 < r.summary["thermal"]["winding_C"] + 25.0 < 20.0  # K of armature heating
    True
    """
    op = coupling.model.op
    loaded, p = op.loaded, op.params
    if loaded is None or p.engine is None or p.oil is None:
        raise SimulationError("a thermal cranking run needs a loaded set with [engine] and [oil]")
    duration = p.simulation.duration if duration is None else float(duration)
    h = p.simulation.time_step if time_step is None else float(time_step)
    theta0 = (
        p.conditions.initial_crank_angle
        if initial_crank_angle is None
        else float(initial_crank_angle)
    )
    check_run(duration, h, theta0)
    if int(record_every) < 1:
        raise SimulationError(f"record_every {record_every!r}: must be an integer >= 1")
    n_steps = int(round(duration / h))
    check_trace(duration, h, int(record_every), False, p.engine.cylinders)
    system = chain.assemble_system(op, theta0)
    run = chain.initial_state(op, system, theta0, h)
    _carry_battery_state(run, coupling)
    trun = ThermalRun.of(run, coupling, chunk)
    trace, _ = chain.integrate(trun, n_steps, int(record_every))
    trun.finish()
    signals = chain.signals(trace, system, with_load=False)
    summary = chain.summary(signals, system, op, duration)
    summary["energy_audit"] = chain.audit(trun)
    info = trun.info[0]
    summary["clutch_separations"] = int(info["separations"])
    summary["clutch_engagements"] = int(info["engagements"])
    summary["time_step_s"] = h
    summary["initial_crank_angle_deg"] = math.degrees(theta0)
    summary["thermal"] = {
        **coupling.state.celsius(),
        "feedback": coupling.feedback,
        "chunk_s": float(chunk),
        "balance": coupling.balance(),
    }
    notes = [*op.warnings, *chain.audit_warnings(summary["energy_audit"], h)]
    if notes:
        summary["warnings"] = notes
    used = chain.parameters_used(
        loaded, op, theta0, simulation={"duration": duration, "time_step": h}
    )
    return Result(signals=signals, summary=summary, parameters=used)


def _carry_battery_state(run: Run, coupling: ThermalCoupling) -> None:
    """A battery with states of its own starts the run at the carried charge and
    polarisation voltage."""
    if coupling.model.battery_kind == "own":
        run.state[0]["state_of_charge"] = coupling.state.state_of_charge
        run.state[0]["polarisation_voltage"] = coupling.state.polarisation_voltage


class StartHook:
    """The ``cranking_hook`` of :func:`cranksim.solve.start.simulate_start` that couples its
    cranking phases to ``coupling``: the engagement phase's heat first (one exact step over
    its duration), then the cranking run as a :class:`ThermalRun` (kept in ``run``; call
    :meth:`finish` after the start for the last exchange)."""

    def __init__(self, coupling: ThermalCoupling, chunk: float = DEFAULT_CHUNK) -> None:
        self.coupling, self.chunk = coupling, chunk
        self.run: ThermalRun | None = None

    def __call__(self, run: Run, engaged: Any) -> Run:
        add_engagement(
            self.coupling,
            engaged.summary.get("energy_audit", {}),
            engaged.time,
            run.system.motor,
            run.system.battery,
        )
        _carry_battery_state(run, self.coupling)
        self.run = ThermalRun.of(run, self.coupling, self.chunk)
        return self.run

    def finish(self) -> None:
        """The last exchange of the start's cranking run (if it ran)."""
        if self.run is not None:
            self.run.finish()


def add_engagement(
    coupling: ThermalCoupling,
    audit: dict[str, float],
    duration: float,
    motor: Any,
    battery: Any,
) -> None:
    """Step ``coupling`` over the engagement phase (``duration`` [s]) with the heat of its
    energy audit [J]: the pull-in and hold-in windings in the solenoid, the motor's
    resistances split as ``ra : r_brush : r_stray`` (armature, brushes, stray load), its
    losses in the core; the battery's resistance and the charge it gave (at its u0).
    The control circuit (relay, wire) and the plunger's stop are outside the network."""
    if not duration > 0.0 or not audit:
        return
    m = motor
    losses = np.zeros(len(LOSS_NAMES))
    r_total = m.ra + m.r_brush + m.r_stray
    r_motor = audit.get("motor_resistance_J", 0.0)
    for name, r in (("armature", m.ra), ("brushes", m.r_brush), ("stray_load", m.r_stray)):
        losses[LOSS_NAMES.index(name)] = r_motor * r / r_total if r_total > 0 else 0.0
    losses[LOSS_NAMES.index("core_and_windage")] = audit.get("motor_losses_J", 0.0)
    losses[LOSS_NAMES.index("pull_in")] = audit.get("pull_in_winding_J", 0.0)
    losses[LOSS_NAMES.index("hold_in")] = audit.get("hold_in_winding_J", 0.0)
    u0 = float(battery_rest(battery)[0])
    charge = audit.get("battery_chemical_J", 0.0) / u0 if u0 > 0.0 else 0.0
    du_dt = coupling.model.params.battery.u0_temperature_coefficient
    heat_b = audit.get("battery_resistance_J", 0.0) - charge * coupling.state.electrolyte * du_dt
    coupling.add_heat(losses, duration, 0.0, heat_b, charge)


def start_overrides(coupling: ThermalCoupling) -> dict[str, float]:
    """Parameter overrides under which the start's operating point (at the ambient
    temperature) has the parts at the carried states: the armature resistance at the
    winding's, Kt at the field's, both solenoid windings at the solenoid's temperature, the
    battery's resistances at the electrolyte's and its source voltage (or state of charge)
    at the charge drawn. Each law is linear in its reference value (copper, ferrite,
    Arrhenius), so the reference is scaled by the law's ratio of the two temperatures."""
    m, s = coupling.model, coupling.state
    p, t_amb = m.params, m.op.temperature

    def scaled(section: str, name: str, ref: str, t: float) -> float:
        value = float(getattr(getattr(p, section), ref))
        return value * m.law(section, name, t) / m.law(section, name, t_amb)

    t_w, t_f, t_s = s.nodes[0], s.nodes[_FIELD], s.nodes[SOLENOID]
    out = {
        "starter.ra_ref": scaled("starter", "ra", "ra_ref", t_w),
        "starter.kt_load_ref": scaled("starter", "kt_load", "kt_load_ref", t_f),
        "starter.kt_no_load_ref": scaled("starter", "kt_no_load", "kt_no_load_ref", t_f),
        "solenoid.hold_in_resistance": scaled(
            "solenoid", "hold_in_resistance", "hold_in_resistance", t_s
        ),
        "solenoid.pull_in_resistance": scaled(
            "solenoid", "pull_in_resistance", "pull_in_resistance", t_s
        ),
    }
    b = p.battery
    hot, cold = m.battery_at(s.electrolyte), m.battery_at(t_amb)
    if m.battery_kind == "counted":
        if cold.r_internal > 0.0:
            out["battery.r_internal_ref"] = b.r_internal_ref * hot.r_internal / cold.r_internal
        d_ocv = open_circuit_voltage(
            s.state_of_charge, b.ocv_empty, b.ocv_full
        ) - open_circuit_voltage(b.state_of_charge, b.ocv_empty, b.ocv_full)
        out["battery.u0_ref"] = b.u0_ref + (hot.u0 - cold.u0) + float(d_ocv)
    elif m.battery_kind == "own":
        out["battery.r_internal_ref"] = (
            b.r_internal_ref * hot.r_internal_full / cold.r_internal_full
        )
        out["battery.r1_ref"] = b.r1_ref * hot.r1_full / cold.r1_full if cold.r1_full else 0.0
        out["battery.state_of_charge"] = s.state_of_charge
    return out
