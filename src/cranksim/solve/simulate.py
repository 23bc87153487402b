"""Run a cranking simulation: the steps of :mod:`cranksim.solve.chain` in order.

The public entry points are :func:`simulate` (the whole starting system) and
:func:`simulate_bench` (the starter alone on a test bench); the battery alone under a
prescribed current is :func:`cranksim.solve.battery.simulate_battery`. All build their run
through :mod:`cranksim.solve.setup`, with one set of input rules.
"""

from __future__ import annotations

import math

import numpy as np

from cranksim.errors import SimulationError
from cranksim.io.limits import check_trace
from cranksim.model.electrical import (
    RESISTING_SMOOTH_SPEED,
    ResistingTable,
    StaticBattery,
    battery_rest,
)
from cranksim.model.engine import BenchBrake
from cranksim.model.layouts import GROUP_NAMES
from cranksim.params.loader import LoadedParameters, load_params
from cranksim.results.result import Result
from cranksim.solve import chain
from cranksim.solve.chain import trace_signals
from cranksim.solve.setup import (
    LOAD_RANGE_NM,
    MAX_DURATION,
    SUPPLY_RANGE_V,
    InputSpec,
    check_run,
    external_source,
    input_table,
    signals_of,
)
from cranksim.units import ZERO_CELSIUS_K, rad_s_to_rpm

__all__ = ["simulate", "simulate_bench", "trace_signals"]

ENGINE_GROUPS = GROUP_NAMES  # order of the engine's torque groups
BENCH_TIME_STEP = 1e-5  # [s] the bench run resolves the inrush (L/R ~ 0.4 ms) finely


def simulate(
    params: LoadedParameters | str = "ned-r78m45",
    temperature: float | None = None,
    *,
    oil_temperature: float | None = None,
    duration: float | None = None,
    time_step: float | None = None,
    initial_crank_angle: float | None = None,
    per_cylinder: bool = False,
    record_every: int = 1,
    supply_voltage: InputSpec = None,
    load_torque: InputSpec = None,
    load_resists: bool = False,
    check_range: bool = True,
) -> Result:
    """Simulate a cranking run of the complete starting system.

    Parameters
    ----------
    params : LoadedParameters or str
        A loaded parameter set, or the name of a built-in set / a TOML path.
    temperature : float, optional
        Ambient (and oil) temperature [K]; default the set's ``conditions.temperature``.
    oil_temperature : float, optional
        Oil temperature [K] when it differs from the ambient one (a warm engine in the cold).
    duration : float, optional
        Simulated time [s]; default ``simulation.duration``.
    time_step : float, optional
        Fixed integrator step [s]; default ``simulation.time_step``.
    initial_crank_angle : float, optional
        Crank angle of cylinder 1 from its gas-exchange TDC at rest [rad].
    per_cylinder : bool
        Also record the per-cylinder torques.
    record_every : int
        Record every n-th step (>= 1).
    supply_voltage : (ndarray, ndarray), callable or float, optional
        (times [s], voltages [V]) of a measured battery terminal voltage that drives the
        cable and starter instead of the battery model (the thesis's set-up, 5.3.1);
        linearly interpolated, held at its end values outside the table; or a constant, or
        a function of time sampled at the middle of every step. Each step uses the value
        at its middle; the trace shows the voltages at each row's own time.
    load_torque : (ndarray, ndarray), callable or float, optional
        External load torque at the crank [N m] (positive opposes forward rotation; it is
        applied as given, so a constant also acts at standstill and can turn a stalled engine
        backwards), as a table, a constant or a function of time; with ``models.engine =
        "inertia"`` the only load.
    load_resists : bool
        Make ``load_torque`` a resisting load instead: its values (magnitudes, >= 0) times
        ``tanh(w / 1 rad/s)``, so it always opposes the crank's motion and vanishes at rest
        (a friction brake, a driven accessory).
    check_range : bool
        Refuse temperatures outside the model's validity range -30..+90 C (default); False
        only for forced studies of measurements taken outside it.

    Returns
    -------
    Result
        Signals (SI), summary metrics and energy audit.

    Examples
    --------
    >>> r = simulate("ned-r78m45", 293.15, duration=2.0)
    >>> r.summary["energy_audit"]["closure_error_fraction"] < 0.005
    True
    """
    loaded = load_params(params) if isinstance(params, str) else params
    p = loaded.params
    if p.engine is None or p.oil is None:
        raise SimulationError(
            f"{loaded.origin} has no [engine]/[oil] section: use simulate_bench for a starter alone"
        )
    op = chain.resolve_operating_point(loaded, temperature, oil_temperature, check_range)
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
    check_trace(duration, h, int(record_every), per_cylinder, p.engine.cylinders)
    supply = input_table("supply_voltage", supply_voltage, "V", SUPPLY_RANGE_V, h, n_steps)
    load = input_table("load_torque", load_torque, "N m", LOAD_RANGE_NM, h, n_steps)
    if load is not None and load_resists:
        if np.any(load.values < 0.0):
            raise SimulationError(
                "load_torque with load_resists: the values are magnitudes of a resisting "
                f"torque and must be >= 0 N m (got {float(load.values.min()):g})"
            )
        load = ResistingTable(load.times, load.values, RESISTING_SMOOTH_SPEED)
    system = chain.assemble_system(op, theta0, supply=supply, load=load)
    source = None if supply is None else chain.supply_source(op, supply)
    run = chain.initial_state(op, system, theta0, h, source=source)
    trace, percyl = chain.integrate(run, n_steps, int(record_every), per_cylinder)
    signals = chain.signals(trace, system, with_load=load is not None)
    summary = chain.summary(signals, system, op, duration)
    summary["energy_audit"] = chain.audit(run)
    info = run.info[0]
    summary["clutch_separations"] = int(info["separations"])
    summary["clutch_engagements"] = int(info["engagements"])
    summary["time_step_s"] = h
    summary["initial_crank_angle_deg"] = math.degrees(theta0)
    notes = [*op.warnings, *chain.audit_warnings(summary["energy_audit"], h)]
    if notes:  # e.g. a fitted temperature law extrapolated, an audit that does not close
        summary["warnings"] = notes
    used = chain.parameters_used(
        loaded, op, theta0, simulation={"duration": duration, "time_step": h}
    )
    per_cyl = _per_cylinder(percyl, signals) if per_cylinder else {}
    if per_cylinder and chain.has_gas_state(system):
        per_cyl["cylinder_temperature"] = percyl["gas_temperature"].copy()
    return Result(signals=signals, summary=summary, parameters=used, per_cylinder=per_cyl)


def _per_cylinder(percyl: np.ndarray, signals: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    # theta_ddot from the recorded speed (central differences) for the inertia part
    t = signals["time"]
    acc = np.gradient(signals["crank_speed"], t) if len(t) > 2 else np.zeros_like(t)
    rec = percyl["rec_j"] * acc[:, None] + percyl["rec_v"]
    return {
        "torque_compression": percyl["compression"].copy(),
        "torque_rings": percyl["rings"].copy(),
        "torque_skirt": percyl["skirt"].copy(),
        "torque_big_end": percyl["big_end"].copy(),
        "torque_reciprocating": rec,
        "cylinder_pressure": percyl["pressure"].copy(),
        "cylinder_volume": percyl["volume"].copy(),
    }


def simulate_bench(
    params: LoadedParameters | str = "r78m45-bench",
    temperature: float | None = None,
    *,
    supply_voltage: InputSpec = None,
    source_resistance: float | None = None,
    load_torque: InputSpec = 0.0,
    duration: float = 1.0,
    output_every: float = 1e-4,
    time_step: float = BENCH_TIME_STEP,
) -> Result:
    """Run the starter alone on a test bench: a brake on its output shaft (no engine).

    Parameters
    ----------
    params : LoadedParameters or str
        Parameter set providing the starter (and, by default, the supply).
    temperature : float, optional
        Ambient temperature [K].
    supply_voltage : (ndarray, ndarray), callable or float, optional
        Source voltage [V] against time [s] (table, function of time or constant); default
        the set's source voltage at the temperature (battery/bench supply U0).
    source_resistance : float, optional
        Resistance behind the source [Ohm]; default the set's battery + cable resistance
        (with the polarisation resistance of a one-RC battery: a steady source).
    load_torque : (ndarray, ndarray), callable or float
        Brake torque at the starter output shaft [N m] (positive resists rotation), as a
        table, a function of time or a constant.
    duration : float
        Simulated time [s].
    output_every : float
        Output sampling interval [s] (a multiple of ``time_step``).
    time_step : float
        Integrator step [s].

    Returns
    -------
    Result
        Signals time, motor_speed, output_speed, current, starter_voltage, load_torque.

    Examples
    --------
    >>> r = simulate_bench("r78m45-bench", 293.15, load_torque=10.0, duration=1.0)
    >>> round(r.summary["final_output_speed_rpm"])  # the 10 N m point of the characteristic
    2448
    """
    loaded = load_params(params) if isinstance(params, str) else params
    op = chain.resolve_operating_point(loaded, temperature, None)
    if not (math.isfinite(duration) and 0 < duration <= MAX_DURATION):
        raise SimulationError(f"duration {duration!r} s: allowed 0 < duration <= {MAX_DURATION}")
    check_run(duration, time_step, 0.0)
    stride = max(1, int(round(output_every / time_step)))
    u0, r_batt, r1, _ = battery_rest(op.parts["battery"])
    r_steady = r_batt + r1 + op.values["cable"]["resistance"]
    r_src = r_steady if source_resistance is None else float(source_resistance)
    if not (math.isfinite(r_src) and r_src >= 0):
        raise SimulationError(f"source resistance {r_src!r} Ohm must be >= 0")
    n_steps = int(round(duration / time_step))
    check_trace(duration, time_step, stride)
    supply = input_table("supply_voltage", supply_voltage, "V", SUPPLY_RANGE_V, time_step, n_steps)
    load = input_table("load_torque", load_torque, "N m", LOAD_RANGE_NM, time_step, n_steps)
    system = chain.assemble_system(
        op, 0.0, engine=BenchBrake(0.0), supply=supply, load=load, pinion_ratio=1.0
    )
    u_src = u0 if supply is None else float(supply.values[0])
    # a steady source behind r_src
    system = system._replace(battery=StaticBattery(u0=u_src, r_internal=r_src))
    g = op.values["solenoid"]["hold_in_conductance"]
    run = chain.initial_state(
        op, system, 0.0, time_step, source=external_source(u_src, r_src, 0.0, g)
    )
    trace, _ = chain.integrate(run, n_steps, stride)
    s = signals_of(trace)
    ka = op.parts["gear"].planetary_ratio
    signals = {
        "time": s["time"],
        "motor_speed": s["motor_speed"],
        "output_speed": s["crank_speed"],
        "current": s["current"],
        "starter_voltage": s["starter_voltage"],
        "load_torque": s["load_torque"],
    }
    wm, i, u_in = signals["motor_speed"], signals["current"], signals["starter_voltage"]
    n = len(s["time"])
    tail = slice(n // 2, n)
    summary = {
        "temperature_C": round(op.temperature - ZERO_CELSIUS_K, 10),
        "final_output_speed_rpm": float(rad_s_to_rpm(wm[-1] / ka)),
        "final_current_A": float(i[-1]),
        "final_starter_voltage_V": float(u_in[-1]),
        "mean_current_A": float(i[tail].mean()),
        "peak_current_A": float(i.max()),
    }
    if op.warnings:
        summary["warnings"] = list(op.warnings)
    return Result(signals=signals, summary=summary, parameters=loaded.to_dict())
