"""The engine family (``models.engine``) and the cylinder-by-cylinder loss model (thesis 4.4).

:func:`pack_engine` turns the ``[engine]`` section, the oil viscosity and the crank angle at
rest into the compiled :data:`CrankEngine` (fields named as in the schema, plus the derived
geometry); :func:`crank_engine_eval` sums, at one crank angle and speed, the loss torques of
every cylinder placed by the firing order, the main and cam bearings, the valve train (cam at
half crank speed), the oil pump and the timing drive, and returns the configuration-dependent
inertia of the reciprocating masses. Every relation is a call to ``cranksim.physics``: the
same compiled functions the tests check.

Variants: ``crank_angle`` (the thesis's cylinder-by-cylinder loss model) and ``inertia`` (a
pure inertia: bench and machine checks, with the external load torque as its only load); a
bench brake (:data:`BenchBrake`, the starter on its test bench) is dispatched on as well.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from cranksim.jit import compiled
from cranksim.model.cylinder_gas import (
    GAS,
    Polytrope,
    cylinder_pressure,
    gas_advance,
    gas_outputs,
    gas_temperature,
)
from cranksim.model.friction import (
    FRICTION,
    KIN_DTYPE,
    friction_advance,
    friction_outputs,
    friction_torques,
)
from cranksim.model.layouts import Field, Groups, named_tuple
from cranksim.model.submodel import Family, schema_fields
from cranksim.params.schema import Engine
from cranksim.physics.compression import compression_torque_from_lever, valves_closed
from cranksim.physics.kinematics import angle_mod, pin_offset_angle, slider_crank_state
from cranksim.physics.reciprocating import (
    reciprocating_inertia_from_lever,
    reciprocating_velocity_torque_from_state,
)
from cranksim.physics.volumes import (
    clearance_volume,
    cylinder_volume,
    cylinder_volume_from_displacement,
)

FOUR_PI = 4.0 * math.pi
MAX_VALVE_EVENTS = 4

ENGINE_KEYS = (
    "bore", "rod_length", "pin_offset", "compression_ratio", "ivc", "evo", "inertia",
    "reciprocating_mass", "scale_reciprocating", "valves_per_event", "valve_duration",
    "scale_compression", "constant_drag_torque",
)  # fmt: skip
#: the regularisation speed of the engine's Coulomb drags (constant drag, timing drive) [rad/s]
DRAG_SMOOTH_SPEED = 1.0

CrankEngine = named_tuple(
    "CrankEngine",
    (
        *schema_fields("engine", ENGINE_KEYS),
        *schema_fields("conditions", ("ambient_pressure",)),
        Field("crank_radius", "m", "crank radius r = stroke / 2"),
        Field("drag_smooth_speed", "rad/s", "regularisation speed of the Coulomb drags"),
        Field("oil_viscosity", "Pa s", "oil viscosity at the oil temperature, eq (4.22)"),
        Field("ivc_volume", "m^3", "cylinder volume at IVC"),
        Field("pin_offset_angle", "rad", "pin-offset angle phi = arcsin(delta / (r + L))"),
        Field("clearance_volume", "m^3", "clearance volume"),
    ),
    __name__,
    arrays=(
        Field("phases", "rad", "lag of each cylinder's cycle behind cylinder 1's"),
        Field("v_first", "m^3", "trapped-gas reference volume of the first closed period"),
        Field("first_until", "rad", "cylinder-1 crank angle at which that first period ends"),
        Field("valve_events", "rad", "cam-lobe centres of the valve events, crank angle"),
        Field("kin", "-", "each cylinder's state at the last evaluation (friction.KIN_DTYPE)"),
    ),
    parts=(
        Field("gas", "-", "cylinder-gas submodel (Polytrope or FirstLawGas)"),
        Field("friction", "-", "friction submodel (models.friction)"),
    ),
)

InertiaEngine = named_tuple("InertiaEngine", schema_fields("engine", ("inertia",)), __name__)
# the starter on a test bench: a brake rigidly on the output shaft, no inertia of its own
BenchBrake = named_tuple(
    "BenchBrake", (Field("inertia", "kg m^2", "inertia of the brake (0)"),), __name__
)


def pack_engine(
    engine: Engine,
    viscosity: float,
    ambient_pressure: float,
    theta0: float,
    gas: Any | None = None,
    friction: Any | None = None,
) -> CrankEngine:
    """The engine section, the oil viscosity [Pa s] and the crank angle at rest ``theta0``
    [rad] as the compiled :data:`CrankEngine` (fields named as in ``[engine]``); the gas and
    the friction submodels default to the polytrope and none (set them with ``_replace``).

    ``phases[k]`` [rad] is how far cylinder k+1's cycle lags cylinder 1's: the firing order
    places the cylinders ``4 pi / n`` apart (144 deg for five).
    """
    if len(engine.valve_events) > MAX_VALVE_EVENTS:
        raise ValueError(f"at most {MAX_VALVE_EVENTS} valve events per cylinder")
    r = engine.stroke / 2.0
    n = engine.cylinders
    phases = np.zeros(n)
    for position, cylinder in enumerate(engine.firing_order):
        phases[cylinder - 1] = position * FOUR_PI / n
    geometry = (engine.bore, r, engine.rod_length, engine.pin_offset, engine.compression_ratio)
    v_ivc = float(cylinder_volume(engine.ivc, *geometry))
    v_first, first_until = initial_reference_volumes(engine, phases, theta0, v_ivc)
    values = dict(engine)
    values.update(
        ambient_pressure=ambient_pressure,
        crank_radius=r,
        drag_smooth_speed=DRAG_SMOOTH_SPEED,
        oil_viscosity=viscosity,
        ivc_volume=v_ivc,
        # geometry constants of the kinematics, computed once instead of at every evaluation
        pin_offset_angle=float(pin_offset_angle(r, engine.rod_length, engine.pin_offset)),
        clearance_volume=float(clearance_volume(*geometry)),
    )
    scalars = {f.name: float(values[f.name]) for f in CrankEngine.FIELDS[:-7]}
    return CrankEngine(
        **scalars,
        phases=phases,
        v_first=v_first,
        first_until=first_until,
        valve_events=np.array(engine.valve_events, dtype=float),
        kin=np.zeros(n, dtype=KIN_DTYPE),
        gas=Polytrope(engine.polytropic_index) if gas is None else gas,
        friction=friction,
    )


def initial_reference_volumes(
    engine: Engine, phases: np.ndarray, theta0: float, v_ivc: float
) -> tuple[np.ndarray, np.ndarray]:
    """Trapped-gas reference volumes for a cold-soaked engine at rest at ``theta0`` [rad].

    A cylinder whose valves are closed at rest holds gas at atmospheric pressure at its
    current volume (leakage has equalised it), not the gas trapped at IVC. Returns
    (v_first, first_until): that volume, and the cylinder-1 crank angle at which the
    cylinder's first EVO ends the special case (-inf where it does not apply).
    """
    n = len(phases)
    r = engine.stroke / 2.0
    v_first = np.full(n, v_ivc)
    first_until = np.full(n, -np.inf)
    for k in range(n):
        c = (theta0 - phases[k]) % FOUR_PI
        if engine.ivc < c < engine.evo:
            v_first[k] = float(
                cylinder_volume(
                    c, engine.bore, r, engine.rod_length, engine.pin_offset,
                    engine.compression_ratio,
                )
            )  # fmt: skip
            first_until[k] = theta0 + (engine.evo - c)
    return v_first, first_until


@compiled
def crank_engine_eval(eng, theta, w, percyl, want_percyl):
    """Loss torques of the :data:`CrankEngine` at crank angle ``theta`` [rad] (cylinder 1)
    and speed ``w`` [rad/s] (thesis 4.4: eqs 4.9-4.22 per cylinder and per bearing).

    Returns (:data:`~cranksim.model.layouts.Groups` [N m], positive = resisting;
    reciprocating inertia sum M (r G)^2 [kg m^2]; reciprocating velocity torque
    sum M r G G1 w^2 [N m]) so that the reciprocating torque of eq (4.2) is
    ``j_rec * theta_ddot + t_rec_v``; fills the per-cylinder record array ``percyl`` when
    ``want_percyl``. The gas and the reciprocating masses are worked out here, cylinder by
    cylinder; each cylinder's state (cycle angle, ``G``, ``G1``, ``G3``, pressure) goes to
    the friction submodel in ``eng.kin`` (:func:`cranksim.model.friction.friction_torques`).

    Cost (this runs twice per integrator step): the slider-crank functions of a cylinder are
    evaluated once (:func:`slider_crank_state`) and passed to the torque functions; the gas
    volume is evaluated only while the valves are closed, the one place it matters, at the
    cycle angle reduced to ``[0, 4 pi)`` as :func:`cylinder_pressure` does.
    """
    r = eng.crank_radius
    patm = eng.ambient_pressure
    mass = eng.reciprocating_mass * eng.scale_reciprocating
    j_rec = 0.0
    t_rec_v = 0.0
    p_max = patm
    g_cp = 0.0
    kin = eng.kin
    for k in range(eng.phases.shape[0]):
        th = theta - eng.phases[k]
        v_ref = eng.ivc_volume
        if theta < eng.first_until[k]:
            v_ref = eng.v_first[k]
        g, g1, g3, _ = slider_crank_state(
            th, r, eng.rod_length, eng.pin_offset, eng.pin_offset_angle
        )
        volume = v_ref  # any volume while the valves are open: the pressure is p_atm then
        if valves_closed(th, eng.ivc, eng.evo):
            _, _, _, y = slider_crank_state(
                angle_mod(th, FOUR_PI), r, eng.rod_length, eng.pin_offset, eng.pin_offset_angle
            )
            volume = cylinder_volume_from_displacement(y, eng.bore, eng.clearance_volume)
        p = cylinder_pressure(eng.gas, eng, k, th, theta, volume, v_ref)
        if p > p_max:
            p_max = p
        t_cp = eng.scale_compression * compression_torque_from_lever(g, p, patm, eng.bore, r)
        jk = reciprocating_inertia_from_lever(g, mass, r)
        tvk = reciprocating_velocity_torque_from_state(g, g1, w, mass, r)
        j_rec += jk
        t_rec_v += tvk
        g_cp += t_cp
        s = kin[k]
        s.theta, s.g, s.g1, s.g3, s.pressure = th, g, g1, g3, p
        if want_percyl:
            percyl[k].compression = t_cp
            percyl[k].rec_j = jk
            percyl[k].rec_v = tvk
            percyl[k].pressure = p
            _, _, _, y_k = slider_crank_state(angle_mod(th, FOUR_PI), r, eng.rod_length,
                                              eng.pin_offset, eng.pin_offset_angle)  # fmt: skip
            v_k = cylinder_volume_from_displacement(y_k, eng.bore, eng.clearance_volume)
            percyl[k].volume = v_k
            percyl[k].gas_temperature = gas_temperature(eng.gas, eng, k, th, p, v_k)
    rings, skirt, bearings, valvetrain, pump, drive = friction_torques(
        eng.friction, eng, w, kin, percyl, want_percyl
    )
    t_const = eng.constant_drag_torque
    # no tanh for a zero constant drag (the default); np.divide: no exception path (see the
    # note on divisions in cranksim.physics.kinematics)
    constant = 0.0 if t_const == 0.0 else t_const * np.tanh(np.divide(w, eng.drag_smooth_speed))
    groups = Groups(
        compression=g_cp,
        rings=rings,
        skirt=skirt,
        bearings=bearings,
        valvetrain=valvetrain,
        oil_pump=pump,
        constant=constant,
        timing_drive=drive,
    )
    return groups, j_rec, t_rec_v, p_max


# ---- the engine family (models.engine) ------------------------------------------------------
ENGINE = Family(
    "engine",
    "what the starter turns: the cylinder-by-cylinder engine, or an inertia alone",
    resolver_arguments="op, theta0 [rad]",
)


@ENGINE.function
def engine_torques(eng, theta, w, percyl, want_percyl):
    """(groups [N m], reciprocating inertia [kg m^2], reciprocating velocity torque [N m],
    highest cylinder pressure [Pa]) of the engine submodel at crank angle ``theta`` [rad]
    and speed ``w`` [rad/s]."""


@ENGINE.function
def engine_inertia(eng, theta):
    """Engine inertia including the reciprocating masses at crank angle ``theta`` [rad]
    [kg m^2] (eq 4.2's ``J + J_rec(theta)``): bit for bit the ``j_eng`` of a stage at
    ``theta``, without the loss torques (for the clutch's engagement impact and the stored
    energies)."""


@ENGINE.function
def starter_loaded(eng, coupled, t_load):
    """The load state of the starter (for the thesis's Kt switch, 3.7.3): the clutch carries
    torque to an engine; on the bench, a brake torque is applied."""


@ENGINE.function
def clutch_can_release(eng):
    """False when the load is rigidly on the output shaft (a bench brake)."""


@ENGINE.function
def engine_advance(eng, theta_a, w_a, theta_b, w_b, dt):
    """Advance the engine's own states (the cylinder gas) over an accepted step of ``dt``
    [s] from (``theta_a``, ``w_a``) to (``theta_b``, ``w_b``) [rad, rad/s]."""


@ENGINE.function
def engine_gas_outputs(eng):
    """(mean compression-TDC gas temperature [K], mean blow-by fraction [-], smallest
    ignition integral of the last cycles [-], combustion heat release rate [W]); 0 when the
    engine has no such states."""


@ENGINE.function
def engine_friction_outputs(eng):
    """Hottest film temperature of the friction's film nodes [K] (0 without film states)."""


@compiled
def _crank_inertia(eng, theta):
    r = eng.crank_radius
    mass = eng.reciprocating_mass * eng.scale_reciprocating
    j_rec = 0.0  # summed as crank_engine_eval sums it, cylinder by cylinder
    for k in range(eng.phases.shape[0]):
        g, _, _, _ = slider_crank_state(
            theta - eng.phases[k], r, eng.rod_length, eng.pin_offset, eng.pin_offset_angle
        )
        j_rec += reciprocating_inertia_from_lever(g, mass, r)
    return eng.inertia + j_rec


@compiled
def _rigid_inertia(eng, theta):
    return eng.inertia + 0.0


@compiled
def _inertia_engine_eval(eng, theta, w, percyl, want_percyl):
    return Groups(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0), 0.0, 0.0, 0.0


@compiled
def _loaded_when_coupled(eng, coupled, t_load):
    return coupled


@compiled
def _loaded_when_braked(eng, coupled, t_load):
    return t_load > 0.0


@compiled
def _releases(eng):
    return True


@compiled
def _rigid(eng):
    return False


@compiled
def _crank_advance(eng, theta_a, w_a, theta_b, w_b, dt):
    gas_advance(eng.gas, eng, theta_a, w_a, theta_b, w_b, dt)
    friction_advance(eng.friction, eng, w_a, w_b, dt)


@compiled
def _no_advance(eng, theta_a, w_a, theta_b, w_b, dt):
    return None


@compiled
def _crank_gas_outputs(eng):
    return gas_outputs(eng.gas)


@compiled
def _no_gas_outputs(eng):
    return 0.0, 0.0, 0.0, 0.0


@compiled
def _crank_friction_outputs(eng):
    return friction_outputs(eng.friction)


@compiled
def _no_friction_outputs(eng):
    return 0.0


def _crank_engine(op: Any, theta0: float) -> Any:
    p = op.params
    packed = pack_engine(p.engine, op.oil_viscosity, p.conditions.ambient_pressure, theta0)
    packed = packed._replace(gas=GAS.resolve(p.models.cylinder_gas, op, packed, theta0))
    return packed._replace(friction=FRICTION.resolve(p.models.friction, op, packed))


def _inertia_engine(op: Any, theta0: float) -> Any:
    return InertiaEngine(inertia=op.params.engine.inertia)


_INERT = {engine_torques: _inertia_engine_eval, engine_inertia: _rigid_inertia,
          starter_loaded: _loaded_when_coupled,
          clutch_can_release: _releases, engine_advance: _no_advance,
          engine_gas_outputs: _no_gas_outputs,
          engine_friction_outputs: _no_friction_outputs}  # fmt: skip
ENGINE.variant(
    "crank_angle",
    CrankEngine,
    {engine_torques: crank_engine_eval, engine_inertia: _crank_inertia,
     starter_loaded: _loaded_when_coupled, clutch_can_release: _releases,
     engine_advance: _crank_advance,
     engine_gas_outputs: _crank_gas_outputs,
     engine_friction_outputs: _crank_friction_outputs},
    _crank_engine,
    "cylinder-by-cylinder, crank-angle resolved (thesis 4.4)",
    traits={"cylinders": True},
)  # fmt: skip
ENGINE.variant("inertia", InertiaEngine, _INERT, _inertia_engine,
               "the engine's rotating inertia alone, loaded by an external load torque",
               traits={"cylinders": False})  # fmt: skip
ENGINE.types(BenchBrake, {**_INERT, starter_loaded: _loaded_when_braked,
                          clutch_can_release: _rigid}, traits={"cylinders": False})  # fmt: skip
ENGINE.check()


@compiled
def total_loss(groups):
    """Sum of the loss torques of ``groups`` [N m], in table order."""
    total = 0.0
    for gi in range(len(groups)):
        total += groups[gi]
    return total
