"""One run set-up for every entry point: input rules, initial state, buffers, the call.

:func:`simulate`, :func:`simulate_bench` and :class:`CrankingSession` all build a
:class:`Run` here, so a supply voltage or a load torque is checked by the same rules
everywhere: a ``(times, values)`` table (1-D, equal lengths >= 2, finite, times strictly
increasing, values inside the input's range), a constant, or a callable of time (sampled at
the middle of every integrator step).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from cranksim.errors import SimulationError
from cranksim.model import electrical as el
from cranksim.model.engine import engine_inertia
from cranksim.model.layouts import (
    AUDIT_NAMES,
    INFO_DTYPE,
    PER_CYLINDER_DTYPE,
    STATE_DTYPE,
    TRACE_NAMES,
)
from cranksim.model.operating import OperatingPoint, source_thevenin
from cranksim.solve import integrator

MAX_DURATION = 120.0  # [s]
MIN_TIME_STEP = 1e-6  # [s]
MAX_TIME_STEP = 5e-3  # [s]
SUPPLY_RANGE_V = (0.0, 60.0)  # a 12 V or 24 V system, measured or imposed
LOAD_RANGE_NM = (-1.0e4, 1.0e4)  # external load torque at the crank

InputSpec = tuple[Any, Any] | Callable[[float], float] | float | None


def check_run(duration: float, time_step: float, theta0: float) -> None:
    """Refuse a duration, time step or initial crank angle outside what the model allows."""
    if not (math.isfinite(duration) and 0.0 < duration <= MAX_DURATION):
        raise SimulationError(f"duration {duration!r} s: allowed 0 < duration <= {MAX_DURATION} s")
    if not (
        math.isfinite(time_step)
        and MIN_TIME_STEP <= time_step <= MAX_TIME_STEP
        and time_step <= duration / 10
    ):
        raise SimulationError(
            f"time step {time_step!r} s: allowed {MIN_TIME_STEP:g} .. {MAX_TIME_STEP:g} s and "
            "at most duration/10"
        )
    if not (math.isfinite(theta0) and 0.0 <= theta0 <= 4 * math.pi):
        raise SimulationError(
            f"initial crank angle {theta0!r} rad: allowed 0 .. 4 pi (0 .. 720 deg)"
        )


def input_table(
    name: str, spec: InputSpec, unit: str, bounds: tuple[float, float], h: float, n_steps: int
) -> Any | None:
    """The compiled :class:`~cranksim.model.electrical.Table` of an input, or None.

    ``spec`` is a ``(times [s], values)`` pair of 1-D arrays, a constant, or a callable of
    time [s] sampled at the middle of each of ``n_steps`` steps of ``h`` [s].
    """
    if spec is None:
        return None
    lo, hi = bounds
    if callable(spec):
        times = (np.arange(n_steps) + 0.5) * h
        try:
            values = np.array([float(spec(float(t))) for t in times])
        except Exception as exc:  # a user's function: say which input failed and how
            raise SimulationError(f"{name}: calling the function failed: {exc}") from None
    elif isinstance(spec, (int, float)) and not isinstance(spec, bool):
        times, values = np.array([0.0, 1.0]), np.full(2, float(spec))
    else:
        try:
            times, values = (np.asarray(a, dtype=float) for a in spec)
        except (TypeError, ValueError):
            raise SimulationError(
                f"{name} must be (times [s], values [{unit}]) arrays, a constant or a "
                "function of time"
            ) from None
        if times.ndim != 1 or times.shape != values.shape or len(times) < 2:
            raise SimulationError(f"{name} must be two 1-D arrays of equal length >= 2")
        if not (np.all(np.isfinite(times)) and np.all(np.diff(times) > 0)):
            raise SimulationError(f"{name}: times must increase and all values be finite")
    if not np.all(np.isfinite(values)):
        raise SimulationError(f"{name}: times must increase and all values be finite")
    if np.any(values < lo) or np.any(values > hi):
        raise SimulationError(f"{name}: values must lie in {lo:g} .. {hi:g} {unit}")
    return el.Table(np.ascontiguousarray(times), np.ascontiguousarray(values))


def battery_source(op: OperatingPoint, steady: bool = False) -> Any:
    """The :data:`~cranksim.model.electrical.Source` of the battery model at rest."""
    u0, r_batt, r1, _ = el.battery_rest(op.parts["battery"])
    u_th, r_th = source_thevenin(op, steady=steady)
    r_battery = r_batt + (r1 if steady else 0.0)
    r_cable = op.values["cable"]["resistance"]
    g = op.values["solenoid"]["hold_in_conductance"]
    return el.Source(u0, r_battery, r_cable, g, r1, 0.0, u_th, r_th, 0.0)


def external_source(
    u: float, r_battery: float, r_cable: float, g_solenoid: float, g_aux: float = 0.0
) -> Any:
    """The Source of a voltage ``u`` [V] behind ``r_battery`` and ``r_cable`` [Ohm] (a start
    aid of conductance ``g_aux`` [S] across the battery terminals)."""
    return el.make_source(float(u), float(r_battery), float(r_cable), float(g_solenoid), 0.0,
                          0.0, float(u), float(g_aux))  # fmt: skip


OPEN_CONTACTS_RESISTANCE = 1.0e6  # [Ohm] the gap of the open main contacts


def open_source(src: Any) -> Any:
    """``src`` behind the open main contacts (key released): the gap in series with the
    cable (``OPEN_CONTACTS_RESISTANCE``, so the armature current decays to micro-amperes
    within a step) and the hold-in winding switched off."""
    return el.make_source(src.u0 - src.v1, src.r_battery, OPEN_CONTACTS_RESISTANCE, 0.0,
                          src.r1, src.v1, src.u0, src.g_aux)  # fmt: skip


def with_aid(src: Any, g_aux: float) -> Any:
    """``src`` with a start aid of conductance ``g_aux`` [S] across the battery terminals
    (the cable, the hold-in winding and the battery's state unchanged)."""
    return el.make_source(src.u0 - src.v1, src.r_battery, src.r_cable, src.g_solenoid, src.r1,
                          src.v1, src.u0, float(g_aux))  # fmt: skip


def new_state(theta0: float, state_of_charge: float, engaged: bool = True) -> np.ndarray:
    """The resumable state at rest: engaged, t = 0, battery relaxed."""
    state = np.zeros(1, dtype=STATE_DTYPE)
    state[0]["crank_angle"] = theta0
    state[0]["engaged"] = 1.0 if engaged else 0.0
    state[0]["state_of_charge"] = state_of_charge
    return state


@dataclass
class Run:
    """Everything the compiled integrator needs for one run, and its results buffers."""

    system: Any
    source: Any
    state: np.ndarray
    time_step: float
    n_cylinders: int
    audit: np.ndarray = field(default_factory=lambda: np.zeros(len(AUDIT_NAMES)))
    info: np.ndarray = field(default_factory=lambda: np.zeros(1, dtype=INFO_DTYPE))

    def __post_init__(self) -> None:
        self.percyl = np.zeros(self.n_cylinders, dtype=PER_CYLINDER_DTYPE)
        self._stage: Any = None  # (stage, groups) where the last piece ended
        self._stage_inputs: tuple = ()

    def advance(
        self,
        n_steps: int,
        stride: int = 1,
        per_cylinder: bool = False,
        pinion_in: bool = True,
        h: float | None = None,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Integrate ``n_steps`` steps; return (trace, per-cylinder trace) of every
        ``stride``-th step. Raises :class:`SimulationError` when the run diverges."""
        h = self.time_step if h is None else h
        rows = n_steps // stride + 1
        trace = np.zeros((rows, len(TRACE_NAMES)))
        percyl_trace = np.zeros((rows if per_cylinder else 1, self.n_cylinders),
                                dtype=PER_CYLINDER_DTYPE)  # fmt: skip
        inputs = (id(self.system.load), pinion_in)
        fresh = self._stage is None or per_cylinder or inputs != self._stage_inputs
        status, self._stage = integrator.integrate(
            self.system, self.source, self.state, h, n_steps, stride, pinion_in, per_cylinder,
            trace, percyl_trace, self.percyl, self.audit, self.info,
            integrator.NO_STAGE if fresh else self._stage, fresh,
        )  # fmt: skip
        self._stage_inputs = inputs
        if status != integrator.OK:
            s = self.state[0]
            m = self.system.motor
            tau = m.inductance / (self.source.r_th + m.ra + m.r_brush + m.r_stray)
            raise SimulationError(
                f"simulation diverged at t = {s['time']:.4g} s (state: current "
                f"{s['current']:.4g} A, motor speed {s['motor_speed']:.4g} rad/s, crank angle "
                f"{s['crank_angle']:.4g} rad, crank speed {s['crank_speed']:.4g} rad/s). "
                f"Likely cause: a time step too large for the parameters (step {h:g} s; the "
                f"circuit time constant is {tau:.3g} s) or non-physical parameter values"
            )
        return trace, percyl_trace

    def engine_inertia(self) -> float:
        """Engine inertia with the reciprocating masses at the current state [kg m^2]."""
        s = self.state[0]
        return float(engine_inertia(self.system.engine, float(s["crank_angle"])))

    def stored_energies(self) -> tuple[float, float, float, float]:
        """(engine kinetic, motor kinetic, magnetic, battery polarisation) energies [J]."""
        s = self.state[0]
        w, wm, i, v1 = s["crank_speed"], s["motor_speed"], s["current"], s["polarisation_voltage"]
        m = self.system.motor
        stored = el.polarisation_energy(self.system.battery, float(v1))
        return (
            0.5 * self.engine_inertia() * w * w,
            0.5 * float(m.inertia) * wm * wm,
            0.5 * float(m.inductance) * i * i,
            float(stored),
        )


def signals_of(trace: np.ndarray) -> dict[str, np.ndarray]:
    """The trace columns by their glossary names."""
    return {name: trace[:, k] for k, name in enumerate(TRACE_NAMES)}
