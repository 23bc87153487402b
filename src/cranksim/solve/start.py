"""The whole start, key-on to idle: pre-glow, pull-in and engagement, cranking, firing, run-up.

Phases, each a compiled integrator with the state handed on:

0. **Pre-glow** (before key-on, :mod:`cranksim.model.start_aids`): a start aid heats on the
   battery (glow plugs for the glow control's pre-glow time); the ECU runs.
1. **Pull-in and engagement** (:func:`cranksim.solve.engagement.run_engagement`): the key
   energises both solenoid windings; the motor turns slowly through the pull-in winding;
   the plunger pushes the pinion to the ring gear (tooth-on-tooth abutment, engagement
   spring) and closes the main contacts. Ends when the contacts are closed and the pinion
   is in mesh (``time_to_mesh_s``). The aid loads the battery; the ECU sees its voltage.
2. **Cranking and firing** (:mod:`cranksim.solve.integrator`, the cranking model of
   thesis 3.7 and 4.4 with the first-law cylinder gas): the clutch takes up the engine at
   rest (an impact with angular momentum conserved); the ECU (:mod:`cranksim.model.ecu`,
   stepped with the battery voltage) injects the governor's quantity at each cylinder's
   start of injection once synchronised; the spray evaporates and cools the charge; a
   cylinder ignites when its Livengood-Wu integral reaches 1 in the ignition window and then
   releases heat by a Wiebe function (:mod:`cranksim.model.fuel`); the chamber walls warm
   (:mod:`cranksim.model.wall`); a cycle whose window closes unignited is a misfire.
3. **Key release and run-up**: the driver releases the key by ``start.key_release`` (at a
   speed, a delay after the first fire, or at a time), after ``start.max_cranking_time`` of
   cranking in any case; the main contacts open (the motor circuit is open: a 1 MOhm gap)
   and the pinion leaves the mesh (the clutch cannot engage again). The plunger's return is
   not modelled.
4. **Idle**: the start is complete (``started``) when, with the key released, the crank
   speed averaged over the last engine cycle (:func:`cycle_mean_speed`; the instantaneous
   speed of a rough-running engine swings by +-20 %) stays above
   ``idle_speed (1 - idle_tolerance)`` for ``idle_hold_time``;
   ``time_to_idle_s`` is the time it entered that band. A start that fails ends
   ``time_after_release`` after the key is released, with the physical reason.

The cranking phases advance in pieces of :data:`CHUNK_TIME`; between pieces the aid's thermal
state is advanced and its conductance on the battery set for the next piece. Times are from
key-on. The energy audits: :mod:`cranksim.solve.start_result`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from cranksim.errors import SimulationError
from cranksim.model.ecu import ecu_over_history, start_ecu
from cranksim.model.operating import OperatingPoint, operating_point
from cranksim.model.start_aids import NoAid, make_aid, start_gas
from cranksim.model.system import build_system
from cranksim.params.loader import LoadedParameters, apply_overrides, load_params
from cranksim.results.result import Result
from cranksim.results.summary import cycle_mean_speed
from cranksim.solve.engagement import EngagementResult, run_engagement
from cranksim.solve.setup import (
    Run,
    battery_source,
    check_run,
    new_state,
    open_source,
    signals_of,
    with_aid,
)
from cranksim.solve.start_exits import (
    EXIT_NO_FIRE,
    EXIT_RUN_DOWN,
    NO_FIRE_CYCLES,
    no_fire_in_sight,
    running_down,
)
from cranksim.solve.start_result import (
    REASON_COMPRESSION,
    REASON_NO_FUEL,
    REASON_NO_MESH,
    REASON_NO_PULL_IN,
    REASON_NOT_DRIVEN,
    REASON_RUN_UP,
    REASON_SPEED,
    REASON_WEAK_SOLENOID,
    ecu_reset_reason,
    engagement_rows,
    load_test_voltage,
    start_result,
)
from cranksim.units import ZERO_CELSIUS_K

__all__ = [
    "CHUNK_TIME",
    "REASON_COMPRESSION",
    "REASON_NOT_DRIVEN",
    "REASON_NO_FUEL",
    "REASON_NO_MESH",
    "REASON_NO_PULL_IN",
    "REASON_RUN_UP",
    "REASON_SPEED",
    "REASON_WEAK_SOLENOID",
    "ZERO_CELSIUS_K",
    "load_test_voltage",
    "simulate_start",
]

CHUNK_TIME = 0.01  # [s] pieces of the cranking phases (the aid's update, the idle band)
RECORD_TIME = 1.0e-3  # [s] the recorded rows of the cranking phases, by default


def record_stride(h: float) -> int:
    """The recording stride of the cranking phases at step ``h`` [s] by default: a row every
    :data:`RECORD_TIME` (to the nearest step)."""
    return max(1, int(round(RECORD_TIME / h)))


#: columns the start appends to the integrator's trace rows, in this order
EXTRA_COLUMNS = ("key", "aid_current", "glow_plug_temperature")


@dataclass
class _Progress:
    """Where the start is: key, idle band, first fire (times from key-on [s]), and the
    recorded time and crank angle so far (for the speed averaged over an engine cycle)."""

    key_on: bool = True
    t_release: float | None = None
    t_band: float | None = None
    t_idle: float | None = None
    t_first_fire: float | None = None
    times: np.ndarray = field(default_factory=lambda: np.zeros(0))
    angles: np.ndarray = field(default_factory=lambda: np.zeros(0))
    #: the early exit taken (:mod:`cranksim.solve.start_exits`), None when the run went on
    early_exit: str | None = None
    #: while cranking: (crank angle [rad], largest ignition integral, fuel injected [kg])
    ignition: list = field(default_factory=list)
    #: key released: the rows' times [s] and engine-cycle mean speeds [rad/s]
    run_times: np.ndarray = field(default_factory=lambda: np.zeros(0))
    run_speeds: np.ndarray = field(default_factory=lambda: np.zeros(0))


def simulate_start(
    params: LoadedParameters | str = "ned-r78m45",
    temperature: float | None = None,
    *,
    oil_temperature: float | None = None,
    aid: str | None = None,
    initial_crank_angle: float | None = None,
    time_step: float | None = None,
    record_every: int | None = None,
    check_range: bool = True,
    cranking_hook: Callable[[Run, EngagementResult], Run] | None = None,
    chunk_time: float = CHUNK_TIME,
    early_exit: bool = True,
) -> Result:
    """Simulate a whole start from key-on to idle (or to the failed start's end).

    Parameters
    ----------
    params : LoadedParameters or str
        A loaded parameter set, or the name of a built-in set / a TOML path. Needs
        ``models.cylinder_gas = "first_law"`` and ``models.engine = "crank_angle"``.
    temperature : float, optional
        Ambient (and oil) temperature [K]; default ``conditions.temperature``.
    oil_temperature : float, optional
        Oil temperature [K] when it differs (a warm restart: hot oil in a cool day).
    aid : str, optional
        Start aid by name, replacing ``start.aid``: ``none``, ``glow_plugs``,
        ``intake_heater``.
    initial_crank_angle : float, optional
        Crank angle of cylinder 1 from its gas-exchange TDC at rest [rad].
    time_step : float, optional
        Fixed step of the cranking phases [s]; default ``start.time_step``.
    record_every : int, optional
        Record every n-th step of the cranking phases; default the steps of
        :data:`RECORD_TIME` (1 ms: every 5th of the default 0.2 ms step). The pull-in phase
        records every 10th of its own steps.
    check_range : bool
        Refuse temperatures outside the validity range -30..+90 C (default).
    cranking_hook : callable, optional
        Called once with the cranking phases' :class:`~cranksim.solve.setup.Run` (not yet
        advanced) and the engagement phase's result; the run it returns (the same, or a
        ``Run`` subclass) is the one advanced. The attempts study couples the thermal
        network here (:class:`cranksim.solve.thermal_run.StartHook`). Only its ``advance``
        is called; a piece may be restored to its start (:func:`_restore`) and advanced
        again.
    chunk_time : float
        Length of the pieces [s] between which the aid's thermal state is advanced (a
        multiple of ``record_every`` steps; default :data:`CHUNK_TIME`).
    early_exit : bool
        Stop a start whose failure is decided (:mod:`cranksim.solve.start_exits`: no
        ignition in sight while cranking, running down below idle after the key release);
        the outcome is that of the whole run (default). False: every start runs to the
        cranking time limit and ``time_after_release``.

    Returns
    -------
    Result
        Signals from key-on (SI; the cranking trace plus ``plunger_travel``,
        ``pull_in_current``, ``hold_in_current``, ``pinion_travel``, ``key``,
        ``aid_current``, ``glow_plug_temperature``, ``ecu_running``), and a summary with
        ``started``, ``reason``, ``time_to_mesh_s``, ``time_to_first_fire_s``,
        ``time_to_idle_s``, ``misfires``, ``fires``, ``peak_current_A``,
        ``min_battery_voltage_V``, the aid, the ECU, the energy audits and the engagement.

    Examples
    --------
    >>> r = simulate_start("ned-r78m45", 293.15)
    >>> r.summary["started"], r.summary["time_to_idle_s"] < 2.0
    (True, True)
    """
    loaded, op, h, theta0 = _prepare(
        params, temperature, oil_temperature, aid, initial_crank_angle, time_step, check_range
    )
    if record_every is None:  # rows every RECORD_TIME whatever the step
        record_every = record_stride(h)
    if int(record_every) < 1:
        raise SimulationError(f"record_every {record_every!r}: must be an integer >= 1")
    st = op.params.start
    stride = int(record_every)
    chunk = max(stride, int(round(float(chunk_time) / h)) // stride * stride)
    helper = make_aid(op)
    rest = battery_source(op)
    u_key = helper.pre_glow(rest.u0 - rest.v1, rest.r_battery)
    helper.g = helper.conductance(u_key)
    engaged = run_engagement(
        op, theta0, time_step=st.engagement_time_step, aid_conductance=helper.g
    )
    pre = engagement_rows(engaged, op, theta0, helper)
    if engaged.status != "engaged":
        reason = _engagement_failure(engaged, op)
        return start_result(loaded, op, pre, None, engaged, None, _Progress(), reason, h,
                            theta0, helper)  # fmt: skip
    u_eng = pre["battery_voltage"]
    helper.advance(float(np.mean(u_eng)), 0.0, engaged.time, engaged.time, True)
    run = _cranking_run(op, engaged, theta0, h, helper, u_key)
    ecu_over_history(run.system.ecu, pre["time"], u_eng, theta0)
    if cranking_hook is not None:  # e.g. the thermal coupling of the attempts study
        run = cranking_hook(run, engaged)
    prog = _Progress()
    pieces: list[np.ndarray] = []
    arc = _crank_until_release(run, prog, pieces, st, engaged.time, chunk, stride, helper,
                               early_exit)  # fmt: skip
    if prog.early_exit is None:
        _run_up(run, prog, pieces, st, engaged.time, chunk, stride, h, helper, early_exit)
    crank = np.vstack(pieces)
    gas = run.system.engine.gas.state
    prog.t_first_fire = _first_fire_time(crank, gas)
    reason = None if prog.t_idle is not None else _reason(crank, prog, st, run)
    return start_result(loaded, op, pre, crank, engaged, run, prog, reason, h, theta0, helper,
                        arc)  # fmt: skip


def _prepare(
    params: LoadedParameters | str,
    temperature: float | None,
    oil_temperature: float | None,
    aid: str | None,
    initial_crank_angle: float | None,
    time_step: float | None,
    check_range: bool,
) -> tuple[LoadedParameters, OperatingPoint, float, float]:
    """The set (with the aid), its operating point, the step [s] and the rest angle [rad];
    refuses a set that cannot start (no engine, a polytrope, an inertia engine)."""
    loaded = load_params(params) if isinstance(params, str) else params
    if aid is not None:
        loaded = apply_overrides(loaded, {"start.aid": aid})
    p = loaded.params
    if p.engine is None or p.oil is None:
        raise SimulationError(
            f"{loaded.origin} has no [engine]/[oil] section: a start needs the engine (a "
            "starter alone is simulate_bench)"
        )
    if p.models.engine != "crank_angle":
        raise SimulationError(
            f"models.engine = {p.models.engine!r}: a start needs 'crank_angle' (cylinders to fire)"
        )
    if p.models.cylinder_gas != "first_law":
        raise SimulationError(
            f"models.cylinder_gas = {p.models.cylinder_gas!r}: a start needs 'first_law' "
            "(a polytrope has no temperature to ignite)"
        )
    op = operating_point(loaded, temperature, oil_temperature, check_range=check_range)
    st = p.start
    h = st.time_step if time_step is None else float(time_step)
    theta0 = (
        p.conditions.initial_crank_angle
        if initial_crank_angle is None
        else float(initial_crank_angle)
    )
    check_run(st.max_cranking_time + st.time_after_release + 1.0, h, theta0)
    return loaded, op, h, theta0


def _engagement_failure(engaged: EngagementResult, op: OperatingPoint) -> str:
    """Why the engagement phase failed: no mesh, or no pull-in by the battery or the solenoid
    (a battery that holds its load-test voltage did not collapse, so the solenoid's pull is
    too weak for its spring)."""
    if engaged.status != "not pulled in":
        return REASON_NO_MESH
    u_min = float(np.min(engaged.signals["battery_voltage"]))
    weak = u_min >= load_test_voltage(op.temperature, op.params.battery.u0_ref)
    return REASON_WEAK_SOLENOID if weak else REASON_NO_PULL_IN


def _cranking_run(
    op: OperatingPoint, engaged: EngagementResult, theta0: float, h: float, aid: NoAid,
    u_key: float,
) -> Run:  # fmt: skip
    """The run of the cranking phases: the system with the fuel, wall and ECU of the start,
    the aid on the battery, the state handed on by the engagement phase (time, current,
    motor speed; clutch open)."""
    system = build_system(op, theta0)
    engine = system.engine
    gas = start_gas(op, engine.gas, theta0, aid, u_key)
    system = system._replace(engine=engine._replace(gas=gas), ecu=start_ecu(op, gas.fuel.ecu))
    state = new_state(theta0, op.state_of_charge, engaged=False)
    state[0]["time"] = engaged.time
    state[0]["current"] = engaged.current
    state[0]["motor_speed"] = engaged.motor_speed
    return Run(system, with_aid(battery_source(op), aid.g), state, h, len(engine.phases))


def _keep(pieces: list[np.ndarray], trace: np.ndarray, key: float, prog: _Progress, st: Any,
          aid: NoAid) -> None:  # fmt: skip
    """Append a recorded piece (with the :data:`EXTRA_COLUMNS`: the key, the aid's battery
    current at each row's battery voltage, its plug temperature), the first row of a later
    piece being the last of the one before; watch the idle band."""
    rows = trace[1:] if pieces else trace
    u_b = signals_of(rows)["battery_voltage"]
    n = len(rows)
    pieces.append(np.column_stack([rows, np.full(n, key), aid.g * u_b,
                                   np.full(n, aid.plug_temperature)]))  # fmt: skip
    _watch(rows, prog, st)


def _after_piece(run: Run, aid: NoAid, trace: np.ndarray, key_on: bool) -> None:
    """Advance the aid over a piece at its RMS battery voltage (a resistor's power is
    ``U^2 / R``) and mean crank speed, and set its conductance on the battery, its plug and
    intake temperatures for the next piece."""
    if type(aid) is NoAid:  # nothing to advance
        return
    sig = signals_of(trace)
    t = sig["time"]
    dt = float(t[-1] - t[0])
    if dt <= 0.0:
        return
    u_rms = math.sqrt(float(np.trapezoid(sig["battery_voltage"] ** 2, t)) / dt)
    w_mean = float(np.trapezoid(sig["crank_speed"], t)) / dt
    aid.advance(u_rms, w_mean, dt, float(t[-1]), key_on)
    aid.g = aid.conductance(float(sig["battery_voltage"][-1]))
    run.source = with_aid(run.source, aid.g)
    engine = run.system.engine
    gas = engine.gas
    gas = gas._replace(fuel=gas.fuel._replace(plug_temperature=float(aid.plug_temperature)),
                       intake_temperature=float(aid.intake_temperature))  # fmt: skip
    run.system = run.system._replace(engine=engine._replace(gas=gas))


def _crank_until_release(
    run: Run, prog: _Progress, pieces: list, st: Any, t_crank: float, chunk: int, stride: int,
    aid: NoAid, early_exit: bool = False,
) -> float:  # fmt: skip
    """Crank until the key release condition, to the step (or, with ``early_exit``, until no
    ignition is in sight); then open the contacts. Returns the armature's magnetic energy
    the opening contacts spend in the arc [J]."""
    while prog.key_on:
        release = _release_row(st, t_crank, prog, run)
        trace, before = _advance_until(run, chunk, stride, True, release)
        hit = before is not None
        if hit and stride > 1:  # resolve the last recorded interval step by step
            _keep(pieces, trace[:-1], 1.0, prog, st, aid)
            _restore(run, before)
            trace, _ = _advance_until(run, stride, 1, True, release)
        _keep(pieces, trace, 1.0, prog, st, aid)
        if not hit and early_exit and _no_fire_in_sight(run, prog, st, t_crank, trace):
            prog.early_exit = EXIT_NO_FIRE
            hit = True
        if hit:
            s = run.state[0]
            prog.key_on = False
            prog.t_release = float(s["time"])
            run.source = open_source(run.source)
            # the opening contacts break the armature current: its magnetic energy goes
            # into the arc (the current is zero from here)
            arc = 0.5 * float(run.system.motor.inductance) * float(s["current"]) ** 2
            s["current"] = 0.0
            _after_piece(run, aid, trace, False)
            return arc
        _after_piece(run, aid, trace, True)
    return 0.0


def _run_up(
    run: Run, prog: _Progress, pieces: list, st: Any, t_engaged: float, chunk: int,
    stride: int, h: float, aid: NoAid, early_exit: bool = False,
) -> None:  # fmt: skip
    """With the key released: run until the idle hold is complete, or until
    ``time_after_release`` has passed without the engine in the idle band (or, with
    ``early_exit``, until it runs down below idle)."""
    assert prog.t_release is not None
    t_cap = st.max_cranking_time + st.time_after_release + 1.0
    t_end = prog.t_release + st.time_after_release  # a start not in the idle band stops here
    while prog.t_idle is None:
        t = float(run.state[0]["time"])
        left = int(round((t_end - t) / h)) if t < t_end - 0.5 * h else chunk
        n = max(1, min(chunk, left))
        trace, _ = _advance_until(run, n, stride, False, _idle_row(prog, st))
        _keep(pieces, trace, 0.0, prog, st, aid)
        t = float(run.state[0]["time"])
        if prog.t_idle is not None or t >= t_engaged + t_cap:
            break
        if t >= t_end - 0.5 * h and prog.t_band is None:  # not in the idle band: failed
            break
        low = st.idle_speed * (1.0 - st.idle_tolerance)
        if (
            early_exit
            and prog.t_band is None
            and running_down(prog.run_times, prog.run_speeds, prog.t_release, low)
        ):
            prog.early_exit = EXIT_RUN_DOWN
            break
        _after_piece(run, aid, trace, False)


def _time_at_angle(times: np.ndarray, angles: np.ndarray, theta: float) -> float:
    """The time [s] at which the recorded crank angle reached ``theta`` [rad]."""
    return float(np.interp(theta, np.maximum.accumulate(angles), times))


def _first_fire_time(crank: np.ndarray, gas: np.ndarray) -> float | None:
    """The first ignition's time from key-on [s] (its crank angle on the recorded time axis),
    None when no cylinder fired."""
    fired = gas["fires"] > 0.0
    if not fired.any():
        return None
    sig = signals_of(crank[:, : -len(EXTRA_COLUMNS)])
    theta = float(gas["first_ignition_theta"][fired].min())
    return _time_at_angle(sig["time"], sig["crank_angle"], theta)


def _snapshot(run: Run) -> tuple:
    """Everything a piece of the run changes (to go back to it)."""
    gas = run.system.engine.gas.state
    return (run.state.copy(), gas.copy(), run.audit.copy(), run.info.copy(),
            run.system.ecu.state.copy(), run._stage, run._stage_inputs)  # fmt: skip


def _restore(run: Run, saved: tuple) -> None:
    run.state[:], run.system.engine.gas.state[:], run.audit[:], run.info[:] = saved[:4]
    run.system.ecu.state[:] = saved[4]
    run._stage, run._stage_inputs = saved[5], saved[6]


def _advance_until(
    run: Run, n: int, stride: int, pinion_in: bool, first_hit: Any
) -> tuple[np.ndarray, tuple | None]:
    """Advance ``n`` steps recording every ``stride``-th; if ``first_hit(trace)`` names a
    row (>= 1) where the piece should have ended, go back and advance exactly to it (the
    run is deterministic). Returns (trace, the run's snapshot at the row before the hit,
    or None when nothing was hit)."""
    saved = _snapshot(run)
    trace, _ = run.advance(n, stride, pinion_in=pinion_in)
    r = first_hit(trace)
    if r is None:
        return trace, None
    _restore(run, saved)
    head, _ = run.advance((r - 1) * stride, stride, pinion_in=pinion_in) if r > 1 else (
        trace[:1], None)  # fmt: skip
    before = _snapshot(run)
    tail, _ = run.advance(stride, stride, pinion_in=pinion_in)
    return np.vstack([head, tail[1:]]), before


def _release_row(st: Any, t_crank: float, prog: _Progress, run: Run) -> Any:
    """The first row of a trace at which the driver releases the key (``start.key_release``:
    at the release speed, the release delay after the first fire, or the release time from
    key-on; after ``max_cranking_time`` of cranking in any case), None if none."""

    def first(trace: np.ndarray) -> int | None:
        sig = signals_of(trace)
        t = sig["time"][1:]
        due = t - t_crank >= st.max_cranking_time - 1e-9
        if st.key_release == "speed":
            due |= sig["crank_speed"][1:] >= st.key_release_speed
        elif st.key_release == "time":
            due |= t >= st.key_release_time - 1e-9
        else:  # first_fire: the first ignition's time from the gas, on the recorded axis
            gas = run.system.engine.gas.state
            fired = gas["fires"] > 0.0
            if fired.any():
                theta = float(gas["first_ignition_theta"][fired].min())
                times = np.concatenate([prog.times, t])
                angles = np.concatenate([prog.angles, sig["crank_angle"][1:]])
                t_fire = _time_at_angle(times, angles, theta)
                due |= t >= t_fire + st.key_release_delay - 1e-9
        hit = np.nonzero(due)[0]
        return int(hit[0]) + 1 if len(hit) else None

    return first


def _idle_row(prog: _Progress, st: Any) -> Any:
    """The first row of a trace at which the idle hold is complete (None if none), judged
    as :func:`_watch` will, without changing ``prog``."""

    def first(trace: np.ndarray) -> int | None:
        k = _idle_scan(prog, trace[1:], st)[1]
        return None if k is None else k + 1

    return first


def _idle_scan(prog: _Progress, rows: np.ndarray, st: Any) -> tuple:
    """The idle band over new ``rows`` after ``prog``: (time the band was entered or None,
    index of the row that completes the hold or None, the cycle-mean speed [rad/s] of the
    rows (None while the key is on), and the times and angles with the rows appended)."""
    sig = signals_of(rows)
    t = sig["time"]
    k0 = len(prog.times)
    times = np.concatenate([prog.times, t])
    angles = np.concatenate([prog.angles, sig["crank_angle"]])
    t_band = prog.t_band
    if prog.key_on:  # no idle band while cranking: only the history grows
        return t_band, None, None, times, angles
    w = cycle_mean_speed(times, angles, k0)
    low = st.idle_speed * (1.0 - st.idle_tolerance)
    for k in range(len(t)):
        if w[k] >= low:
            if t_band is None:
                t_band = float(t[k])
            if t[k] - t_band >= st.idle_hold_time:
                return t_band, k, w, times, angles
        else:
            t_band = None
    return t_band, None, w, times, angles


def _watch(rows: np.ndarray, prog: _Progress, st: Any) -> None:
    """Update the idle band (on the cycle-mean speed) from new rows."""
    t_band, k, w, prog.times, prog.angles = _idle_scan(prog, rows, st)
    if w is not None and len(w):
        prog.run_times = np.concatenate([prog.run_times, prog.times[-len(w) :]])
        prog.run_speeds = np.concatenate([prog.run_speeds, w])
    prog.t_band = t_band
    if k is not None:
        prog.t_idle = t_band


def _no_fire_in_sight(run: Run, prog: _Progress, st: Any, t_crank: float,
                      trace: np.ndarray) -> bool:  # fmt: skip
    """Record the cranking's ignition trend after a piece and judge it
    (:func:`cranksim.solve.start_exits.no_fire_in_sight`): only while nothing has fired
    and the ECU has never reset."""
    gas = run.system.engine.gas.state
    if float(gas["fires"].sum()) > 0.0 or run.system.ecu.state[0]["resets"] > 0:
        prog.ignition.clear()
        return False
    sig = signals_of(trace)
    prog.ignition.append((float(sig["crank_angle"][-1]), float(gas["ignition_last"].max()),
                          float(gas["fuel_injected"].sum())))  # fmt: skip
    t = float(sig["time"][-1])
    angles = np.asarray(prog.angles)
    # the cycle-mean speed now and NO_FIRE_CYCLES engine cycles ago (NaN before a cycle)
    back = angles[-1] - NO_FIRE_CYCLES * 4.0 * math.pi
    then = min(int(np.searchsorted(np.maximum.accumulate(angles), back)), len(angles) - 1)
    w = cycle_mean_speed(prog.times, angles, then)
    return no_fire_in_sight(prog.ignition, t, t_crank + st.max_cranking_time, float(w[-1]),
                            st.min_cranking_speed, float(w[0]))  # fmt: skip


def _reason(crank: np.ndarray, prog: _Progress, st: Any, run: Run) -> str:
    """Why a start failed, from what the cranking did: an ECU reset that cost the start (the
    ECU still down at the end, or it never injected), injectors the ECU could not drive (no
    fuel injected), then the engine's own reasons."""
    gas = run.system.engine.gas.state
    ecu = run.system.ecu
    e = ecu.state[0]
    injected = float(gas["fuel_injected"].sum()) > 0.0
    if e["resets"] > 0 and (e["running"] < 0.5 or not injected):
        return ecu_reset_reason(ecu.reset_voltage, float(e["first_reset_time"]))
    if prog.t_first_fire is not None:
        return REASON_RUN_UP
    if not injected:
        return REASON_NOT_DRIVEN if e["not_driven"] > 0 else REASON_NO_FUEL
    sig = signals_of(crank[:, : -len(EXTRA_COLUMNS)])
    cranking = crank[:, -len(EXTRA_COLUMNS)] > 0.5
    w = sig["crank_speed"][cranking]
    if len(w) == 0 or float(np.mean(w)) < st.min_cranking_speed:
        return REASON_SPEED
    return REASON_COMPRESSION
