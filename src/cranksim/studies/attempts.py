"""Repeated start attempts (issue 22): starter and battery heating, recovery in the pauses,
thermal protection.

:func:`attempts` runs ``count`` attempts of ``crank`` seconds with ``pause`` seconds between
them at one ambient temperature, carrying the starter's node temperatures, the battery's
electrolyte temperature, charge and polarisation from one to the next
(:mod:`cranksim.solve.thermal`): each attempt a whole start
(:func:`cranksim.solve.start.simulate_start`, its cranking phases coupled to the thermal
network through its ``cranking_hook``, the engagement phase at the carried states through
parameter overrides) or, with ``start=False``, a cranking run of ``crank`` seconds
(:func:`cranksim.solve.thermal_run.simulate_thermal`) after a pull-in check (the engagement
phase at the hot solenoid's resistance). The pause is one exact step of the network at
rest, the electrolyte cooling and the polarisation relaxing (exact RC). The sequence stops
at the first start, at a failure (a winding beyond its insulation's failure limit, a
solenoid that no longer pulls in, a flat battery) or after ``count`` attempts.

The stop-start duty (many warm restarts an hour with driving in between) is
:func:`cranksim.studies.duty.duty`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from cranksim.errors import SimulationError
from cranksim.model.operating import operating_point
from cranksim.params.loader import LoadedParameters, apply_overrides, load_params
from cranksim.physics.starter_thermal import NODE_NAMES, SOLENOID, WINDING
from cranksim.solve.engagement import run_engagement
from cranksim.solve.start import (
    REASON_NO_MESH,
    REASON_NO_PULL_IN,
    REASON_WEAK_SOLENOID,
    load_test_voltage,
    simulate_start,
)
from cranksim.solve.thermal import ThermalCoupling, ThermalState
from cranksim.solve.thermal_run import (
    DEFAULT_CHUNK,
    StartHook,
    add_engagement,
    simulate_thermal,
    start_overrides,
    thermal_coupling,
)
from cranksim.units import ZERO_CELSIUS_K, rad_s_to_rpm

#: the lowest state of charge the battery is taken to (the schema's bound of
#: ``battery.state_of_charge``): below it the sequence stops, the battery is flat
MIN_STATE_OF_CHARGE = 0.05
MAX_ATTEMPTS = 100
PAUSE_SAMPLES = 30  # states recorded inside each pause (the figure's cooling curves)
FAILED_PULL_IN = (REASON_NO_PULL_IN, REASON_WEAK_SOLENOID, REASON_NO_MESH)


@dataclass
class Attempt:
    """One attempt: what it did and the states it left [SI; temperatures in degC]."""

    number: int
    start_time_s: float  # in the sequence
    duration_s: float  # key-on to the end of the run
    started: bool | None  # None: a cranking run (no combustion)
    reason: str | None  # why it did not start (or why it did not crank)
    mean_crank_speed_rpm: float
    mean_current_A: float | None  # None: it did not crank
    peak_current_A: float | None
    min_battery_voltage_V: float | None
    charge_Ah: float
    state_of_charge: float
    end_C: dict[str, float]  # every node, the electrolyte, at the end of the run
    peak_C: dict[str, float]  # the highest of every node during the attempt
    hottest_winding: str  # "winding" (armature) or "solenoid"
    hottest_winding_C: float
    after_pause_C: dict[str, float] | None = None
    warnings: list[str] = field(default_factory=list)
    failure: str | None = None

    def as_dict(self) -> dict[str, Any]:
        return dict(self.__dict__)


@dataclass
class AttemptsResult:
    """The sequence: its attempts, the states over time, why it stopped, the heat balance
    and the network's time constants (with the analytic estimates from the masses)."""

    temperature_C: float
    crank_s: float
    pause_s: float
    count: int
    whole_start: bool
    aid: str | None
    attempts: list[Attempt]
    history: dict[str, np.ndarray]
    windows: list[tuple[float, float]]  # (start, end) of every attempt [s]
    stopped: str | None
    balance: dict[str, float]
    time_constants: dict[str, Any]
    parameters: dict[str, Any] = field(default_factory=dict)

    @property
    def warnings(self) -> list[str]:
        return [w for a in self.attempts for w in a.warnings]

    @property
    def failure(self) -> str | None:
        return next((a.failure for a in self.attempts if a.failure), None)

    def display_table(self) -> dict[str, np.ndarray]:
        """The history in display units (:func:`history_table`): the trace of the folder."""
        return history_table(self.history)

    def table_columns(self) -> dict[str, dict[str, str]]:
        return history_columns()

    @property
    def summary(self) -> dict[str, Any]:
        """Everything but the history, JSON-ready (temperatures in degC)."""
        return {
            "temperature_C": self.temperature_C,
            "crank_s": self.crank_s,
            "pause_s": self.pause_s,
            "count": self.count,
            "whole_start": self.whole_start,
            "aid": self.aid,
            "attempts": [a.as_dict() for a in self.attempts],
            "stopped": self.stopped,
            "warnings": self.warnings,
            "failure": self.failure,
            "heat_balance_J": self.balance,
            "time_constants_s": self.time_constants,
        }


def attempts(
    params: LoadedParameters | str = "ned-r78m45",
    temperature: float | None = None,
    crank: float = 10.0,
    pause: float = 30.0,
    count: int = 5,
    aid: str | None = None,
    start: bool = True,
    *,
    oil_temperature: float | None = None,
    engine_temperature: float | None = None,
    initial: ThermalState | None = None,
    feedback: bool = True,
    chunk: float = DEFAULT_CHUNK,
    pause_samples: int = PAUSE_SAMPLES,
    check_range: bool = True,
) -> AttemptsResult:
    """Repeated attempts at ``temperature`` [K] (module docstring).

    Parameters
    ----------
    params : LoadedParameters or str
        The parameter set (its ``[starter_thermal]`` network and ``[battery]`` masses).
    temperature : float, optional
        Ambient temperature [K] (air, cold-soaked starter, battery and engine).
    crank : float
        Cranking time of an attempt [s] (a whole start: ``start.max_cranking_time``).
    pause : float
        Pause after each attempt [s] (from the key release).
    count : int
        Attempts at most.
    aid : str, optional
        Start aid of the whole starts (``none``, ``glow_plugs``, ``intake_heater``).
    start : bool
        Whole starts (True) or cranking runs without combustion (False).
    oil_temperature, engine_temperature : float, optional
        Oil [K] and engine block at the flange [K] when they differ from the ambient.
    initial : ThermalState, optional
        The states at the start (default: everything at the ambient, the set's charge).
    feedback : bool
        Feed the temperatures back into the runs (False: observe them only).
    chunk : float
        Simulated time between exchanges with the thermal network [s].
    pause_samples : int
        States recorded inside each pause (the history).
    check_range : bool
        Refuse temperatures outside the validity range -30..+90 C.

    Examples
    --------
    >>> r = attempts("ned-r78m45", 248.15, crank=2.0, pause=10.0, count=2, start=False)
    >>> w = [a.end_C["winding_C"] for a in r.attempts]
    >>> w[1] > w[0] > -25.0
    True
    """
    loaded = load_params(params) if isinstance(params, str) else params
    check_attempt(crank, pause, count, start)
    kw = {"oil_temperature": oil_temperature, "check_range": check_range}
    coupling = thermal_coupling(
        loaded, temperature, engine_temperature=engine_temperature, state=initial,
        feedback=feedback, **kw,
    )  # fmt: skip
    op = coupling.model.op
    base = _start_set(loaded, crank, aid) if start else loaded
    kw["chunk"] = chunk
    rows: list[Attempt] = []
    windows: list[tuple[float, float]] = []
    stopped = None
    for number in range(1, int(count) + 1):
        if coupling.state.state_of_charge < MIN_STATE_OF_CHARGE:
            stopped = f"battery flat: state of charge below {MIN_STATE_OF_CHARGE:g}"
            break
        row, rest_from = run_attempt(coupling, base, number, crank, start, **kw)
        rows.append(row)
        windows.append((row.start_time_s, coupling.time))
        if row.started:
            stopped = f"started at attempt {number}"
            break
        if row.failure is not None:
            stopped = f"failure at attempt {number}: {row.failure}"
            break
        coupling.rest(max(0.0, pause - rest_from), pause_samples)
        row.after_pause_C = celsius(coupling)
    return AttemptsResult(
        temperature_C=op.temperature - ZERO_CELSIUS_K,
        crank_s=float(crank),
        pause_s=float(pause),
        count=int(count),
        whole_start=bool(start),
        aid=aid,
        attempts=rows,
        history=coupling.history(),
        windows=windows,
        stopped=stopped,
        balance=coupling.balance(),
        time_constants=time_constants(coupling, rows),
        parameters=loaded.to_dict(),
    )


def _start_set(loaded: LoadedParameters, crank: float, aid: str | None) -> LoadedParameters:
    """The set of the whole starts: the cranking time as the key's limit, the aid."""
    extra: dict[str, Any] = {"start.max_cranking_time": float(crank)}
    if aid is not None:
        extra["start.aid"] = aid
    return apply_overrides(loaded, extra)


def run_attempt(
    coupling: ThermalCoupling,
    params: LoadedParameters,
    number: int,
    crank: float,
    start: bool,
    *,
    oil_temperature: float | None = None,
    chunk: float = DEFAULT_CHUNK,
    check_range: bool = True,
) -> tuple[Attempt, float]:
    """One attempt at the coupling's states (a whole start of ``params``, whose
    ``start.max_cranking_time`` is the cranking time, or a cranking run of ``crank`` [s]),
    the coupling advanced through it; (its row, the part of the pause already spent in the
    run: from the key release to its end [s])."""
    t0, soc0 = coupling.time, coupling.state.state_of_charge
    coupling.reset_peaks()
    kw = {"oil": oil_temperature, "chunk": chunk, "check_range": check_range}
    t_amb = coupling.model.op.temperature
    if start:
        done, spent = _whole_start(params, t_amb, coupling, **kw)
    else:
        done, spent = _cranking(params, t_amb, crank, coupling, **kw)
    return _row(number, t0, soc0, coupling, done), spent


def check_attempt(crank: float, pause: float, count: int, start: bool) -> None:
    """Refuse a cranking time, pause or count the study cannot run, naming the value."""
    lo, hi = (0.5, 60.0) if start else (0.01, 120.0)
    if not (isinstance(crank, (int, float)) and math.isfinite(crank) and lo <= crank <= hi):
        raise SimulationError(f"crank {crank!r} s: allowed {lo:g} .. {hi:g} s")
    if not (isinstance(pause, (int, float)) and math.isfinite(pause) and 0.0 <= pause <= 86400):
        raise SimulationError(f"pause {pause!r} s: allowed 0 .. 86400 s")
    if isinstance(count, bool) or not isinstance(count, int) or not 1 <= count <= MAX_ATTEMPTS:
        raise SimulationError(f"count {count!r}: an integer 1 .. {MAX_ATTEMPTS}")


def celsius(coupling: ThermalCoupling) -> dict[str, float]:
    """The coupling's temperatures [degC] by name (nodes and electrolyte)."""
    return {k: v for k, v in coupling.state.celsius().items() if k.endswith("_C")}


@dataclass
class _Done:
    """What a run left for its row: its signals' metrics and outcome."""

    started: bool | None
    reason: str | None
    metrics: dict[str, float]
    pull_in_failed: bool = False


def _whole_start(
    base: LoadedParameters,
    t_amb: float,
    coupling: ThermalCoupling,
    *,
    oil: float | None,
    chunk: float,
    check_range: bool,
) -> tuple[_Done, float]:
    """One whole start at the carried states; (what it did, time of the sequence already
    spent of the pause: from the key release to the end of the run [s])."""
    hot = apply_overrides(base, start_overrides(coupling)) if coupling.feedback else base
    hook = StartHook(coupling, chunk)
    res = simulate_start(
        hot, t_amb, oil_temperature=oil, cranking_hook=hook, check_range=check_range
    )
    s = res.summary
    if hook.run is None:  # the engagement failed: only its own heat
        motor, _, battery, _ = coupling.electrical()
        add_engagement(
            coupling, s["engagement_energy_audit"], s["engagement"]["time_end_s"], motor, battery
        )
    hook.finish()
    sig = res.signals
    key = sig["key"] > 0.5
    if s["time_to_mesh_s"] is not None:
        key &= sig["time"] >= s["time_to_mesh_s"]
    metrics = _metrics(sig, key)
    release = s["key_release_s"]
    spent = s["end_time_s"] - release if release is not None else 0.0
    return _Done(bool(s["started"]), s["reason"], metrics, s["reason"] in FAILED_PULL_IN), spent


def _cranking(
    loaded: LoadedParameters,
    t_amb: float,
    crank: float,
    coupling: ThermalCoupling,
    *,
    oil: float | None,
    chunk: float,
    check_range: bool,
) -> tuple[_Done, float]:
    """The pull-in check (the engagement phase at the carried states), then a cranking run
    of ``crank`` seconds coupled to the network."""
    hot = apply_overrides(loaded, start_overrides(coupling)) if coupling.feedback else loaded
    op = operating_point(hot, t_amb, oil, check_range=check_range)
    st = op.params.start
    engaged = run_engagement(
        op, op.params.conditions.initial_crank_angle, time_step=st.engagement_time_step
    )
    motor, _, battery, _ = coupling.electrical()
    add_engagement(coupling, engaged.summary.get("energy_audit", {}), engaged.time, motor, battery)
    if engaged.status != "engaged":
        reason = REASON_NO_MESH
        if engaged.status == "not pulled in":
            u_min = float(np.min(engaged.signals["battery_voltage"]))
            weak = u_min >= load_test_voltage(op.temperature, op.params.battery.u0_ref)
            reason = REASON_WEAK_SOLENOID if weak else REASON_NO_PULL_IN
        metrics = {"speed": 0.0, "current": None, "peak": None, "u_min": None}
        return _Done(None, reason, metrics, True), 0.0
    res = simulate_thermal(coupling, duration=crank, chunk=chunk)
    return _Done(None, None, _metrics(res.signals, np.ones(len(res.signals["time"]), bool))), 0.0


def _metrics(sig: dict[str, np.ndarray], mask: np.ndarray) -> dict[str, float]:
    """Time means of crank speed and current over the masked rows, peak current, lowest
    battery voltage (of the whole run)."""
    t = sig["time"][mask]
    span = float(t[-1] - t[0]) if len(t) > 1 else 0.0

    def mean(x: np.ndarray) -> float:
        x = x[mask]
        return float(np.trapezoid(x, t) / span) if span > 0 else float(np.mean(x))

    return {
        "speed": mean(sig["crank_speed"]),
        "current": mean(sig["current"]),
        "peak": float(np.max(sig["current"])),
        "u_min": float(np.min(sig["battery_voltage"])),
    }


def _row(number: int, t0: float, soc0: float, coupling: ThermalCoupling, done: _Done) -> Attempt:
    """The attempt's row, with its warnings and failure (insulation limits, pull-in)."""
    th = coupling.model.params.starter_thermal
    peaks = coupling.peaks
    peak_c = {f"{n}_C": float(t - ZERO_CELSIUS_K) for n, t in zip(NODE_NAMES, peaks, strict=True)}
    windings = {"winding": peaks[WINDING], "solenoid": peaks[SOLENOID]}
    hottest = max(windings, key=windings.get)
    warnings, failure = [], None
    for name, label, warn, fail in (
        ("winding", "armature winding", th.winding_insulation_limit, th.winding_insulation_failure),
        (
            "solenoid",
            "solenoid winding",
            th.solenoid_insulation_limit,
            th.solenoid_insulation_failure,
        ),
    ):
        t = windings[name]
        if t > fail:
            failure = failure or (
                f"{label} at {t - ZERO_CELSIUS_K:.1f} C, beyond its "
                f"insulation's failure limit {fail - ZERO_CELSIUS_K:.0f} C"
            )
        elif t > warn:
            warnings.append(
                f"attempt {number}: {label} at {t - ZERO_CELSIUS_K:.1f} C, above "
                f"its insulation class's limit {warn - ZERO_CELSIUS_K:.0f} C"
            )
    if done.pull_in_failed:
        failure = failure or f"{done.reason} (solenoid at {peak_c['solenoid_C']:.1f} C)"
    soc = coupling.state.state_of_charge
    capacity_ah = coupling.model.params.battery.capacity
    m = done.metrics
    return Attempt(
        number=number,
        start_time_s=t0,
        duration_s=coupling.time - t0,
        started=done.started,
        reason=done.reason,
        mean_crank_speed_rpm=float(rad_s_to_rpm(m["speed"])),
        mean_current_A=m["current"],
        peak_current_A=m["peak"],
        min_battery_voltage_V=m["u_min"],
        charge_Ah=(soc0 - soc) * capacity_ah,
        state_of_charge=soc,
        end_C=celsius(coupling),
        peak_C=peak_c,
        hottest_winding=hottest,
        hottest_winding_C=float(windings[hottest] - ZERO_CELSIUS_K),
        warnings=warnings,
        failure=failure,
    )


def time_constants(coupling: ThermalCoupling, rows: list[Attempt]) -> dict[str, Any]:
    """The network's time constants at rest and cranking (the first attempt's mean motor
    speed), and the analytic estimates from the masses (two-body ``1/(G (1/C1 + 1/C2))``
    and group ``sum C / sum G`` forms, docs/starter_thermal_sources.md 6) [s]."""
    m = coupling.model
    p = m.params
    n = p.gear.planetary_ratio * p.gear.pinion_ratio
    w = rows[0].mean_crank_speed_rpm * math.pi / 30.0 * n if rows else 0.0
    net = m.network(0.0)
    c = dict(zip(NODE_NAMES, net.capacitance, strict=True))
    g = dict(zip(net.edge_names, net.edge_conductance, strict=True))

    def pair(c1: float, c2: float, g12: float) -> float:
        return 1.0 / (g12 * (1.0 / c1 + 1.0 / c2)) if g12 > 0 else math.inf

    rotor_out = sum(
        g[k]
        for k in (
            "air_gap_conductance",
            "core_housing_conductance",
            "winding_housing_conductance",
            "commutator_housing_conductance",
        )
    )
    return {
        "rest": m.time_constants(0.0).tolist(),
        "cranking": m.time_constants(w).tolist(),
        "cranking_motor_speed_rad_s": w,
        "estimates_from_masses": {
            "rotor_to_stator": (c["winding"] + c["core"] + c["commutator"]) / rotor_out,
            "stator_to_surroundings": (c["field"] + c["housing"])
            / float(net.boundary_conductance.sum()),
            "field_housing": pair(c["field"], c["housing"], g["field_housing_conductance"]),
            "solenoid_to_housing": c["solenoid"] / g["solenoid_housing_conductance"],
            "commutator_winding": pair(
                c["commutator"], c["winding"], g["winding_commutator_conductance"]
            ),
            "winding_core": pair(c["winding"], c["core"], g["winding_core_conductance"]),
        },
    }


#: the columns of a sequence's history table: display name -> (history key, factor,
#: offset, unit, description); temperatures in degC
HISTORY_COLUMNS = {
    "time_s": ("time", 1.0, 0.0, "s", "Time of the sequence"),
    **{
        f"{n}_C": (n, 1.0, -ZERO_CELSIUS_K, "degC", f"Starter node temperature: {n}")
        for n in NODE_NAMES
    },
    "electrolyte_C": (
        "electrolyte",
        1.0,
        -ZERO_CELSIUS_K,
        "degC",
        "Battery plates and electrolyte temperature",
    ),
    "state_of_charge": ("state_of_charge", 1.0, 0.0, "-", "Battery state of charge"),
    "polarisation_voltage_V": (
        "polarisation_voltage",
        1.0,
        0.0,
        "V",
        "Battery polarisation (RC branch) voltage",
    ),
}


def history_table(history: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The history in display units, by the names of :data:`HISTORY_COLUMNS`."""
    return {name: history[key] * f + off for name, (key, f, off, _, _) in HISTORY_COLUMNS.items()}


def history_columns() -> dict[str, dict[str, str]]:
    """Unit and description of each column of :func:`history_table`."""
    return {
        name: {"unit": u, "description": d} for name, (_, _, _, u, d) in HISTORY_COLUMNS.items()
    }
