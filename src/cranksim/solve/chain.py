"""One run as a chain of named steps, which every entry point composes.

As pvlib's ``ModelChain.run_model`` is a sequence of named steps, a cranksim run is:

1. :func:`resolve_operating_point` -- the parameter set at its temperatures, the temperature
   laws applied once (:func:`cranksim.model.operating.operating_point`);
2. :func:`assemble_system` -- the compiled parts, each submodel chosen by name
   (:func:`cranksim.model.system.build_system`);
3. :func:`initial_state` -- the resumable state at rest and the source of the battery;
4. :func:`integrate` -- the compiled integrator (:meth:`cranksim.solve.setup.Run.advance`);
5. :func:`signals` -- the trace columns by their glossary names, the ones the system has;
6. :func:`summary` -- the metrics in display units;
7. :func:`audit` -- the energy balance;
8. :func:`parameters_used` -- the exact parameters of the run, its arguments included.

:func:`cranksim.solve.simulate.simulate` runs them in this order; the bench
(:func:`~cranksim.solve.simulate.simulate_bench`), the co-simulation session
(:class:`~cranksim.solve.cosim.CrankingSession`) and the whole start
(:func:`~cranksim.solve.start.simulate_start`) compose the same steps with their own
inputs. What a step needs to know about a submodel (does the engine have cylinders, does the
gas carry a state) it asks the submodel's declared traits, never its type.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from cranksim.model.audit import energy_audit
from cranksim.model.cylinder_gas import GAS
from cranksim.model.engine import ENGINE
from cranksim.model.friction import FRICTION, film_breakdown
from cranksim.model.operating import OperatingPoint, operating_point
from cranksim.model.system import System, build_system
from cranksim.params.loader import LoadedParameters
from cranksim.results.glossary import TORQUE_GROUPS
from cranksim.results.summary import summarize
from cranksim.solve.setup import Run, battery_source, external_source, new_state, signals_of

#: the steps in the order :func:`cranksim.solve.simulate.simulate` runs them
STEPS = (
    "resolve_operating_point",
    "assemble_system",
    "initial_state",
    "integrate",
    "signals",
    "summary",
    "audit",
    "parameters_used",
)


def resolve_operating_point(
    loaded: LoadedParameters,
    temperature: float | None,
    oil_temperature: float | None,
    check_range: bool = True,
) -> OperatingPoint:
    """Step 1: the operating point (:func:`cranksim.model.operating.operating_point`)."""
    return operating_point(loaded, temperature, oil_temperature, check_range=check_range)


def assemble_system(op: OperatingPoint, theta0: float, **inputs: Any) -> System:
    """Step 2: the compiled system (:func:`cranksim.model.system.build_system`; ``inputs``:
    ``engine``, ``supply``, ``load``, ``pinion_ratio``)."""
    return build_system(op, theta0, **inputs)


def has_cylinders(system: System) -> bool:
    """True when the system's engine has cylinders (its variant's ``cylinders`` trait)."""
    return bool(ENGINE.traits_of(system.engine).get("cylinders", False))


def has_gas_state(system: System) -> bool:
    """True when the engine's cylinder gas carries a state (temperature, leakage)."""
    return has_cylinders(system) and bool(GAS.traits_of(system.engine.gas).get("gas_state"))


def has_film_state(system: System) -> bool:
    """True when the engine's friction carries film temperatures (``components``)."""
    return has_cylinders(system) and bool(
        FRICTION.traits_of(system.engine.friction).get("film_state")
    )


def cylinder_phases(system: System) -> np.ndarray:
    """The cylinders' phases [rad] (empty for an engine without cylinders)."""
    return np.asarray(system.engine.phases) if has_cylinders(system) else np.zeros(0)


def initial_state(
    op: OperatingPoint,
    system: System,
    theta0: float,
    h: float,
    *,
    engaged: bool = True,
    source: Any | None = None,
) -> Run:
    """Step 3: the run at rest (:class:`cranksim.solve.setup.Run`): the state at ``theta0``
    [rad] with the battery's initial state of charge, the battery's source at rest (or
    ``source``), step ``h`` [s]."""  # fmt: skip
    if source is None:
        source = battery_source(op)
    state = new_state(theta0, op.state_of_charge, engaged=engaged)
    return Run(system, source, state, h, len(cylinder_phases(system)))


def supply_source(op: OperatingPoint, supply: Any) -> Any:
    """The source of a measured terminal voltage table: its first value behind the cable, no
    battery resistance (thesis 5.3.1)."""
    base = battery_source(op)
    return external_source(supply.values[0], 0.0, base.r_cable, base.g_solenoid)


def integrate(
    run: Run, n_steps: int, stride: int = 1, per_cylinder: bool = False, pinion_in: bool = True
) -> tuple[np.ndarray, np.ndarray]:
    """Step 4: ``n_steps`` steps of the compiled integrator; (trace, per-cylinder trace)."""
    return run.advance(n_steps, stride, per_cylinder, pinion_in=pinion_in)


def signals(
    trace: np.ndarray,
    system: System,
    *,
    with_load: bool,
    with_fuel: bool = False,
) -> dict[str, np.ndarray]:
    """Step 5: the trace columns by their glossary names, without the ones the system has no
    use for (a load torque, the gas's, the cylinders', the fuel's, the friction films'), and
    ``torque_total``."""
    return trace_signals(trace, with_load, has_gas_state(system), has_cylinders(system),
                         with_fuel, with_films=has_film_state(system))  # fmt: skip


def trace_signals(
    trace: np.ndarray,
    with_load: bool,
    with_gas: bool,
    with_cylinders: bool = True,
    with_fuel: bool = False,
    with_films: bool = False,
) -> dict[str, np.ndarray]:
    """The trace columns of a run by their glossary names, without the ones it has no use
    for (a load torque, the gas's, the cylinders', the fuel's, the friction films'), and
    ``torque_total``."""
    s = signals_of(trace)
    if not with_films:  # a friction without film temperatures
        del s["film_temperature_max"]
    if not with_cylinders:  # an engine without cylinders has no pressure
        del s["peak_cylinder_pressure"]
    if not with_load:
        del s["load_torque"]
    if not with_gas:  # the polytrope has no temperature and no leakage
        del s["compression_tdc_temperature"], s["blowby_fraction"], s["ignition_integral"]
    if not with_fuel:  # a cranking run: no combustion
        del s["heat_release_rate"]
    s["torque_total"] = sum(s[f"torque_{g}"] for g in TORQUE_GROUPS)
    return s


def summary(
    sig: dict[str, np.ndarray], system: System, op: OperatingPoint, duration: float
) -> dict[str, Any]:
    """Step 6: the summary metrics in display units (:func:`cranksim.results.summary.summarize`)."""
    fraction = op.params.simulation.settled_start_fraction
    return summarize(sig, cylinder_phases(system), op, duration, fraction)


def gas_breakdown(system: System) -> dict[str, float] | None:
    """Where the work on the first-law gas went (wall heat, blow-by enthalpy) [J], or None."""
    if not has_gas_state(system):
        return None
    state = system.engine.gas.state
    return {
        "wall_heat_J": float(state["wall_heat"].sum()),
        "blowby_enthalpy_J": float(state["blowby_enthalpy"].sum()),
    }


def friction_breakdown(system: System) -> dict[str, float] | None:
    """Where the friction heat of the film nodes went [J], or None (no film states)."""
    if not has_cylinders(system):
        return None
    return film_breakdown(system.engine.friction)


def audit(run: Run) -> dict[str, Any]:
    """Step 7: the energy balance of the run (:func:`cranksim.model.audit.energy_audit`)."""
    info = run.info[0]
    return energy_audit(
        run.audit, info["clutch_engagement_J"], *run.stored_energies(),
        gas_breakdown=gas_breakdown(run.system),
        friction_breakdown=friction_breakdown(run.system),
    )  # fmt: skip


#: an energy audit off by more than this fraction of the battery's energy warns (the step
#: does not resolve the parameters). A resolved run closes to a few 1e-4 over 1 s and more;
#: the inrush alone leaves 0.2-0.3 % in a 50 ms run (measured), so 1 % marks a failure
AUDIT_TOLERANCE = 1e-2


def audit_warnings(energy: dict[str, Any], time_step: float) -> list[str]:
    """The warning of a run whose energy audit does not close within :data:`AUDIT_TOLERANCE`
    (issued as an :class:`~cranksim.errors.AccuracyWarning` too), else none."""
    import warnings

    from cranksim.errors import AccuracyWarning

    off = float(energy.get("closure_error_fraction", 0.0))
    if not off > AUDIT_TOLERANCE:
        return []
    note = (
        f"the energy audit does not close: off by {off:.3%} of the battery's energy (more than "
        f"{AUDIT_TOLERANCE:.1%}); the time step {time_step:g} s does not resolve these "
        "parameters (a very small inertia, a nearly degenerate crank train?): rerun with a "
        "smaller simulation.time_step and compare"
    )
    warnings.warn(note, AccuracyWarning, stacklevel=3)
    return [note]


def parameters_used(
    loaded: LoadedParameters, op: OperatingPoint, theta0: float, **sections: dict[str, Any]
) -> dict[str, Any]:
    """Step 8: the exact parameters of the run: the set with the run's temperatures and rest
    angle, and ``sections`` (e.g. ``simulation={"duration": 4.0}``) written over it."""
    used = loaded.to_dict()
    used["conditions"]["temperature"] = op.temperature
    used["conditions"]["oil_temperature"] = op.oil_temperature
    used["conditions"]["initial_crank_angle"] = theta0
    for name, values in sections.items():
        used.setdefault(name, {}).update(values)
    return used
