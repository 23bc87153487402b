"""The whole start, key-on to idle: pull-in and engagement, cranking, firing, run-up, idle.

Phases, each a compiled integrator with the state handed on:

1. **Pull-in and engagement** (:func:`cranksim.solve.engagement.run_engagement`): the key
   energises both solenoid windings; the motor turns slowly through the pull-in winding;
   the plunger pushes the pinion to the ring gear (tooth-on-tooth abutment, engagement
   spring) and closes the main contacts. Ends when the contacts are closed and the pinion
   is in mesh (``time_to_mesh_s``).
2. **Cranking and firing** (:mod:`cranksim.solve.integrator`, the cranking model of
   thesis 3.7 and 4.4 with the first-law cylinder gas): the clutch takes up the engine at
   rest (an impact with angular momentum conserved); the governor injects the start
   quantity at each cylinder's start of injection; a cylinder ignites when its Livengood-Wu
   integral reaches 1 in the ignition window and then releases heat by a Wiebe function
   (:class:`cranksim.model.cylinder_gas.WiebeFuel`); a cycle whose window closes unignited
   is a misfire.
3. **Key release and run-up**: the key is released when the crank speed reaches
   ``start.key_release_speed`` or after ``start.max_cranking_time`` of cranking; the main
   contacts open (the motor circuit is open: a 1 MOhm gap) and the pinion leaves the mesh
   (the clutch cannot engage again). The plunger's return is not modelled.
4. **Idle**: the start is complete (``started``) when, with the key released, the crank
   speed averaged over the last engine cycle (:func:`cycle_mean_speed`; the instantaneous
   speed of a rough-running engine swings by +-20 %) stays above
   ``idle_speed (1 - idle_tolerance)`` for ``idle_hold_time``;
   ``time_to_idle_s`` is the time it entered that band. A start that fails ends
   ``time_after_release`` after the key is released, with the physical reason.

Times are from key-on. The energy audit of the cranking phases is that of
:func:`cranksim.model.audit.energy_audit` with the fuel's released heat added as a source
(``fuel_heat_released_J``) beside the battery; the pull-in phase has its own closed audit
(``engagement_energy_audit``).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from cranksim.errors import SimulationError
from cranksim.model.audit import energy_audit
from cranksim.model.operating import OperatingPoint, operating_point
from cranksim.model.start_aids import start_gas
from cranksim.model.system import build_system
from cranksim.params.loader import LoadedParameters, apply_overrides, load_params
from cranksim.results.result import Result
from cranksim.results.summary import cycle_mean_speed
from cranksim.solve.chain import trace_signals
from cranksim.solve.engagement import EngagementResult, run_engagement
from cranksim.solve.setup import Run, battery_source, check_run, new_state, open_source, signals_of
from cranksim.units import ZERO_CELSIUS_K, rad_s_to_rpm

CHUNK_TIME = 0.01  # [s] pieces after the key release (the idle band is checked per row)
REASON_NO_PULL_IN = "solenoid did not pull in: battery voltage collapsed"
REASON_NO_MESH = "pinion did not mesh"
REASON_SPEED = "cranking speed too low"
REASON_COMPRESSION = "compression temperature too low"
REASON_RUN_UP = "fires but does not run up to idle"
REASON_NO_FUEL = "no fuel injected"
REASON_WEAK_SOLENOID = "solenoid did not pull in: magnetic pull below the return spring"


# minimum voltage of a good 12 V battery after 15 s at half its cold-cranking current, by
# temperature (Kia/Hyundai service load test, e.g. lemon-manuals.org.ua Kia Amanti 2004 and
# 2007 "Load Test"; the common 9.6 V at 21 C of the BCI test): ([degC], [V])
LOAD_TEST_12V = ((-18.0, 8.5), (-12.0, 8.7), (-7.0, 8.9), (-1.0, 9.1), (4.0, 9.3),
                 (10.0, 9.4), (16.0, 9.5), (20.0, 9.6))  # fmt: skip


def load_test_voltage(temperature: float, u0_rated: float) -> float:
    """The load-test minimum [V] of a good battery at ``temperature`` [K]
    (:data:`LOAD_TEST_12V`, held beyond its ends), for a 12 V battery or, when the rated
    open-circuit voltage ``u0_rated`` [V] is above 18 V, a 24 V one (twice the value)."""
    t_c, u = zip(*LOAD_TEST_12V, strict=True)
    scale = 2.0 if u0_rated > 18.0 else 1.0
    return scale * float(np.interp(temperature - ZERO_CELSIUS_K, t_c, u))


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


def simulate_start(
    params: LoadedParameters | str = "ned-r78m45",
    temperature: float | None = None,
    *,
    oil_temperature: float | None = None,
    aid: str | None = None,
    initial_crank_angle: float | None = None,
    time_step: float | None = None,
    record_every: int = 10,
    check_range: bool = True,
    cranking_hook: Callable[[Run, EngagementResult], Run] | None = None,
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
    record_every : int
        Record every n-th step of the cranking phases (the pull-in phase records every
        10th of its own steps).
    check_range : bool
        Refuse temperatures outside the validity range -30..+90 C (default).
    cranking_hook : callable, optional
        Called once with the cranking phases' :class:`~cranksim.solve.setup.Run` (not yet
        advanced) and the engagement phase's result; the run it returns (the same, or a
        ``Run`` subclass) is the one advanced. The attempts study couples the thermal
        network here (:class:`cranksim.solve.thermal_run.StartHook`). Only its ``advance``
        is called; a piece may be restored to its start (:func:`_restore`) and advanced
        again.

    Returns
    -------
    Result
        Signals from key-on (SI; the cranking trace plus ``plunger_travel``,
        ``pull_in_current``, ``hold_in_current``, ``pinion_travel``, ``key``), and a summary
        with ``started``, ``reason``, ``time_to_mesh_s``, ``time_to_first_fire_s``,
        ``time_to_idle_s``, ``misfires``, ``fires``, ``peak_current_A``,
        ``min_battery_voltage_V``, the energy audits and the engagement details.

    Examples
    --------
    >>> r = simulate_start("ned-r78m45", 293.15)
    >>> r.summary["started"], r.summary["time_to_idle_s"] < 2.0
    (True, True)
    """
    loaded, op, h, theta0 = _prepare(
        params, temperature, oil_temperature, aid, initial_crank_angle, time_step, check_range
    )
    if int(record_every) < 1:
        raise SimulationError(f"record_every {record_every!r}: must be an integer >= 1")
    st = op.params.start
    engaged = run_engagement(op, theta0, time_step=st.engagement_time_step)
    pre = _engagement_rows(engaged, op, theta0)
    if engaged.status != "engaged":
        reason = _engagement_failure(engaged, op)
        return _result(loaded, op, pre, None, engaged, None, _Progress(), reason, h, theta0)
    run = _cranking_run(op, engaged, theta0, h)
    if cranking_hook is not None:  # e.g. the thermal coupling of the attempts study
        run = cranking_hook(run, engaged)
    prog = _Progress()
    stride = int(record_every)
    chunk = max(stride, int(round(CHUNK_TIME / h)) // stride * stride)
    pieces: list[np.ndarray] = []
    arc = _crank_until_release(run, prog, pieces, st, engaged.time, chunk, stride)
    _run_up(run, prog, pieces, st, engaged.time, chunk, stride, h)
    crank = np.vstack(pieces)
    gas = run.system.engine.gas.state
    prog.t_first_fire = _first_fire_time(crank, gas)
    reason = None if prog.t_idle is not None else _reason(crank, prog, st, gas)
    return _result(loaded, op, pre, crank, engaged, run, prog, reason, h, theta0, arc)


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


def _cranking_run(op: OperatingPoint, engaged: EngagementResult, theta0: float, h: float) -> Run:
    """The run of the cranking phases: the system with the fuel of the start, the state
    handed on by the engagement phase (time, current, motor speed; clutch open)."""
    system = build_system(op, theta0)
    engine = system.engine
    system = system._replace(engine=engine._replace(gas=start_gas(op, engine.gas, theta0)))
    state = new_state(theta0, op.state_of_charge, engaged=False)
    state[0]["time"] = engaged.time
    state[0]["current"] = engaged.current
    state[0]["motor_speed"] = engaged.motor_speed
    return Run(system, battery_source(op), state, h, len(system.engine.phases))


def _keep(pieces: list[np.ndarray], trace: np.ndarray, key: float, prog: _Progress,
          st: Any) -> None:  # fmt: skip
    """Append a recorded piece (with its key column), the first row of a later piece being
    the last of the one before; watch the idle band."""
    rows = trace[1:] if pieces else trace
    pieces.append(np.column_stack([rows, np.full(len(rows), key)]))
    _watch(rows, prog, st)


def _crank_until_release(
    run: Run, prog: _Progress, pieces: list, st: Any, t_crank: float, chunk: int, stride: int
) -> float:
    """Crank until the key release condition, to the step; then open the contacts. Returns
    the armature's magnetic energy the opening contacts spend in the arc [J]."""
    while prog.key_on:
        trace, before = _advance_until(run, chunk, stride, True, _release_row(st, t_crank))
        hit = before is not None
        if hit and stride > 1:  # resolve the last recorded interval step by step
            _keep(pieces, trace[:-1], 1.0, prog, st)
            _restore(run, before)
            trace, _ = _advance_until(run, stride, 1, True, _release_row(st, t_crank))
        _keep(pieces, trace, 1.0, prog, st)
        if hit:
            s = run.state[0]
            prog.key_on = False
            prog.t_release = float(s["time"])
            run.source = open_source(run.source)
            # the opening contacts break the armature current: its magnetic energy goes
            # into the arc (the current is zero from here)
            arc = 0.5 * float(run.system.motor.inductance) * float(s["current"]) ** 2
            s["current"] = 0.0
            return arc
    return 0.0


def _run_up(
    run: Run, prog: _Progress, pieces: list, st: Any, t_engaged: float, chunk: int,
    stride: int, h: float,
) -> None:  # fmt: skip
    """With the key released: run until the idle hold is complete, or until
    ``time_after_release`` has passed without the engine in the idle band."""
    assert prog.t_release is not None
    t_cap = st.max_cranking_time + st.time_after_release + 1.0
    t_end = prog.t_release + st.time_after_release  # a start not in the idle band stops here
    while prog.t_idle is None:
        t = float(run.state[0]["time"])
        left = int(round((t_end - t) / h)) if t < t_end - 0.5 * h else chunk
        n = max(1, min(chunk, left))
        trace, _ = _advance_until(run, n, stride, False, _idle_row(prog, st))
        _keep(pieces, trace, 0.0, prog, st)
        t = float(run.state[0]["time"])
        if prog.t_idle is not None or t >= t_engaged + t_cap:
            break
        if t >= t_end - 0.5 * h and prog.t_band is None:  # not in the idle band: failed
            break


def _first_fire_time(crank: np.ndarray, gas: np.ndarray) -> float | None:
    """The first ignition's time from key-on [s] (its crank angle on the recorded time axis),
    None when no cylinder fired."""
    fired = gas["fires"] > 0.0
    if not fired.any():
        return None
    theta_fire = float(gas["first_ignition_theta"][fired].min())
    sig = signals_of(crank[:, :-1])
    mono = np.maximum.accumulate(sig["crank_angle"])
    return float(np.interp(theta_fire, mono, sig["time"]))


def _snapshot(run: Run) -> tuple:
    """Everything a piece of the run changes (to go back to it)."""
    gas = run.system.engine.gas.state
    return (run.state.copy(), gas.copy(), run.audit.copy(), run.info.copy(), run._stage,
            run._stage_inputs)  # fmt: skip


def _restore(run: Run, saved: tuple) -> None:
    run.state[:], run.system.engine.gas.state[:], run.audit[:], run.info[:] = saved[:4]
    run._stage, run._stage_inputs = saved[4], saved[5]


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


def _release_row(st: Any, t_crank: float) -> Any:
    """The first row of a trace at the key release condition (None if none)."""

    def first(trace: np.ndarray) -> int | None:
        sig = signals_of(trace)
        hit = np.nonzero(
            (sig["crank_speed"][1:] >= st.key_release_speed)
            | (sig["time"][1:] - t_crank >= st.max_cranking_time - 1e-9)
        )[0]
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
    t_band, k, _, prog.times, prog.angles = _idle_scan(prog, rows, st)
    prog.t_band = t_band
    if k is not None:
        prog.t_idle = t_band


def _reason(crank: np.ndarray, prog: _Progress, st: Any, gas: np.ndarray) -> str:
    """Why a start failed, from what the cranking did."""
    if prog.t_first_fire is not None:
        return REASON_RUN_UP
    if float(gas["fuel_injected"].sum()) <= 0.0:
        return REASON_NO_FUEL
    sig = signals_of(crank[:, :-1])
    cranking = crank[:, -1] > 0.5
    w = sig["crank_speed"][cranking]
    if len(w) == 0 or float(np.mean(w)) < st.min_cranking_speed:
        return REASON_SPEED
    return REASON_COMPRESSION


def _engagement_rows(eng: EngagementResult, op: OperatingPoint, theta0: float) -> dict:
    """The pull-in phase as start signals (engine at rest, starter voltage at the motor)."""
    s = eng.signals
    m = op.parts["motor"]
    kt0 = op.values["starter"]["kt_no_load"]
    n = len(s["time"])
    zero = np.zeros(n)
    return {
        "time": s["time"],
        "crank_angle": np.full(n, theta0),
        "crank_speed": zero,
        "motor_speed": s["motor_speed"],
        "current": s["motor_current"],
        "battery_voltage": s["battery_voltage"],
        # the motor terminal (45): its resistance and back-emf (the pull-in phase's model)
        "starter_voltage": (m.ra + m.r_brush + m.r_stray) * s["motor_current"]
        + kt0 * s["motor_speed"],
        "plunger_travel": s["plunger_travel"],
        "pull_in_current": s["pull_in_current"],
        "hold_in_current": s["hold_in_current"],
        "pinion_travel": s["pinion_travel"],
        "key": np.ones(n),
    }


def _signals(pre: dict, crank: np.ndarray | None, op: OperatingPoint) -> dict[str, np.ndarray]:
    """Pull-in rows, then the cranking rows (the pull-in's own columns continued)."""
    if crank is None:
        return dict(pre)
    sig = trace_signals(crank[:, :-1], with_load=False, with_gas=True, with_fuel=True)
    key = crank[:, -1]
    sol = op.params.solenoid
    sig.update(
        plunger_travel=key * sol.plunger_travel,
        pull_in_current=np.zeros(len(key)),  # shorted by the closed contacts
        hold_in_current=key * op.values["solenoid"]["hold_in_conductance"] * sig["starter_voltage"],
        pinion_travel=key * sol.lever_ratio * sol.plunger_travel,
        key=key,
    )
    n = len(pre["time"])  # the engine is at rest during the pull-in: its columns are 0
    return {k: np.concatenate([pre.get(k, np.zeros(n)), v]) for k, v in sig.items()}


def _result(
    loaded: LoadedParameters,
    op: OperatingPoint,
    pre: dict,
    crank: np.ndarray | None,
    engaged: EngagementResult,
    run: Run | None,
    prog: _Progress,
    reason: str | None,
    h: float,
    theta0: float,
    arc: float = 0.0,
) -> Result:
    signals = _signals(pre, crank, op)
    st = op.params.start
    started = prog.t_idle is not None
    summary: dict[str, Any] = {
        "temperature_C": op.temperature - ZERO_CELSIUS_K,
        "oil_temperature_C": op.oil_temperature - ZERO_CELSIUS_K,
        "aid": st.aid,
        "started": started,
        "reason": reason,
        "time_to_mesh_s": engaged.time if engaged.status == "engaged" else None,
        "time_to_first_fire_s": prog.t_first_fire,
        "time_to_idle_s": prog.t_idle,
        "key_release_s": prog.t_release,
        "peak_current_A": float(np.max(signals["current"])),
        "min_battery_voltage_V": float(np.min(signals["battery_voltage"])),
        "idle_speed_rpm": rad_s_to_rpm(st.idle_speed),
        "end_time_s": float(signals["time"][-1]),
        "end_crank_speed_rpm": rad_s_to_rpm(float(signals["crank_speed"][-1])),
        "end_cycle_mean_speed_rpm": _end_cycle_speed_rpm(signals),
        "time_step_s": h,
        "initial_crank_angle_deg": math.degrees(theta0),
        # an event that did not happen is None (JSON null), never NaN
        "engagement": {
            k: None if isinstance(v, float) and not math.isfinite(v) else v
            for k, v in engaged.summary.items()
            if k != "energy_audit"
        },
        "engagement_energy_audit": engaged.summary.get("energy_audit", {}),
    }
    if crank is not None and run is not None:
        key = crank[:, -1] > 0.5
        w = signals_of(crank[:, :-1])["crank_speed"][key]
        summary["mean_cranking_speed_rpm"] = rad_s_to_rpm(float(np.mean(w))) if len(w) else 0.0
        gas = run.system.engine.gas
        g = gas.state
        summary["fires"] = int(g["fires"].sum())
        summary["misfires"] = int(g["misfires"].sum())
        summary["fuel_injected_g"] = float(g["fuel_injected"].sum()) * 1e3
        summary["plug_temperature_K"] = float(gas.fuel.plug_temperature)
        summary["intake_temperature_K"] = float(gas.intake_temperature)
        info = run.info[0]
        audit = energy_audit(
            run.audit,
            info["clutch_engagement_J"],
            *run.stored_energies(),
            gas_breakdown={
                "wall_heat_J": float(g["wall_heat"].sum()),
                "blowby_enthalpy_J": float(g["blowby_enthalpy"].sum()),
            },
        )
        m = run.system.motor
        handed = (
            0.5 * float(m.inductance) * engaged.current**2
            + 0.5 * float(m.inertia) * engaged.motor_speed**2
        )
        summary["energy_audit"] = _with_fuel(audit, float(g["fuel_heat"].sum()), arc, handed)
        summary["clutch_engagements"] = int(info["engagements"])
    else:
        summary.update(fires=0, misfires=0, fuel_injected_g=0.0, mean_cranking_speed_rpm=0.0)
    if op.warnings:
        summary["warnings"] = list(op.warnings)
    used = loaded.to_dict()
    used["conditions"]["temperature"] = op.temperature
    used["conditions"]["oil_temperature"] = op.oil_temperature
    used["conditions"]["initial_crank_angle"] = theta0
    used["start"]["time_step"] = h
    return Result(signals=signals, summary=summary, parameters=used)


def _end_cycle_speed_rpm(signals: dict[str, np.ndarray]) -> float:
    """The crank speed averaged over the last engine cycle of the run [rpm] (0 before one
    cycle was turned)."""
    t, theta = signals["time"], signals["crank_angle"]
    w = cycle_mean_speed(t, theta, len(t) - 1)
    return rad_s_to_rpm(float(w[-1])) if np.isfinite(w[-1]) else 0.0


def _with_fuel(
    audit: dict[str, Any], fuel_heat: float, arc: float, handed: float
) -> dict[str, Any]:
    """The cranking audit with the fuel's released heat as a second source.

    The mechanical balance (battery chemical energy = losses + work on the gas + stored)
    is the one :func:`energy_audit` closed; burning fuel makes the work on the gas
    (``engine_compression_J``) negative by the indicated work the gas did on the pistons.
    Here the fuel heat enters as a source and the gas's side is split into what the first-law
    gas model accounted (wall heat, blow-by enthalpy) and the rest, the energy that left with
    the exhaust at EVO plus the change of the gas's own energy (a remainder by definition,
    so the closure error is that of the mechanical balance). ``arc`` [J] is the armature's
    magnetic energy when the key opened the main contacts, spent in the contact arc;
    ``handed`` [J] the armature's magnetic and the motor's kinetic energy at the start of
    cranking (from the engagement phase: large after a tooth-on-tooth abutment, when the
    motor spins free before it meshes), a further source.
    """
    out = dict(audit)
    out["engagement_handover_J"] = handed
    out["main_contacts_arc_J"] = arc
    out["closure_error_J"] = audit["closure_error_J"] + handed - arc
    chem = audit["battery_chemical_J"]
    out["closure_error_fraction"] = abs(out["closure_error_J"]) / abs(chem) if chem else 0.0
    work_on_gas = audit["engine_compression_J"]
    wall = audit.get("of_which_gas_wall_heat_J", 0.0)
    blowby = audit.get("of_which_gas_blowby_enthalpy_J", 0.0)
    out["fuel_heat_released_J"] = fuel_heat
    out["indicated_work_of_gas_J"] = -work_on_gas
    out["gas_exhaust_and_stored_J"] = fuel_heat + work_on_gas - wall - blowby
    out["sources_J"] = audit["battery_chemical_J"] + fuel_heat + handed
    return out
