"""The engine's friction (``models.friction``): the family, its variants, their kernels.

The engine kernel (:func:`cranksim.model.engine.crank_engine_eval`) works out, for every
cylinder, the cycle angle, the slider-crank functions and the cylinder pressure (one record
of :data:`KIN_DTYPE` each), and calls :func:`friction_torques` once per evaluation for the
friction groups. Variants:

* ``components`` -- cylinder by cylinder, from the sourced physics of issue 19
  (docs/engine_friction_sources.md 8): the rings ring by ring with a Stribeck law in the duty
  parameter, the skirt's side-force film with its boundary share, the big ends and mains
  under the rod loads (short-bearing eccentricity, Greenwood-Tripp asperity contact), the
  cam journals (Petroff), the cams on flat (bucket) followers with boundary friction at the
  spring load, the oil pump's hydraulic power at the gallery pressure plus its gerotor's
  drag, the timing-drive accessories. The films of the bearings, the pistons and the pump
  carry their temperature as a state (:mod:`~cranksim.model.friction_films`, a node per kind),
  heated by their friction power and cooled into the metal at the soak temperature; their
  viscosity follows (Vogel, and Cross shear thinning in the bearings).
* ``thesis`` -- the thesis's laws (4.12-4.22) at the bulk oil viscosity, bit for bit what
  cranksim 0.3 computed.
* ``pnh``, ``sandoval_heywood``, ``map`` -- a global FMEP (Patton-Nitschke-Heywood SAE
  890836, Sandoval-Heywood SAE 2003-01-0725, or a measured motoring map over speed and oil
  temperature) spread over the crank angle with the components' shape: the components'
  torques times the ratio of the FMEP's mean torque to the components' cycle mean at the
  crank speed, from a table made once at resolve time (:mod:`cranksim.model.friction_tables`).

Every friction torque is positive when it resists forward rotation; the valve-train group
also holds the (conservative) spring torque, which no correlation scales.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from cranksim.errors import ParameterError, SimulationError
from cranksim.jit import compiled
from cranksim.model.friction_films import (
    BIG_END,
    CAM,
    MAIN,
    PISTON,
    PUMP,
    film_heat_breakdown,
    initial_films,
)
from cranksim.model.layouts import PER_CYLINDER_DTYPE, Field, record_dtype
from cranksim.model.submodel import Family, compiled_tuple, pick, schema_fields
from cranksim.physics.accessories import oil_pump_hydraulic_torque, timing_drive_torque
from cranksim.physics.compression import cylinder_pressure_at_volume
from cranksim.physics.film_temperature import (
    couette_effective_viscosity,
    film_temperature_step,
)
from cranksim.physics.friction_bearings import (
    bearing_friction_torque,
    bearing_mixed_friction_torque_loaded,
)
from cranksim.physics.friction_piston import (
    connecting_rod_force,
    skirt_friction_torque_from_lever,
    skirt_mixed_friction_torque,
)
from cranksim.physics.friction_pump import gerotor_drag_torque, oil_pump_torque
from cranksim.physics.friction_ring_stribeck import ring_duty_transition, ring_pack_stribeck_torque
from cranksim.physics.friction_rings import ring_friction_torque_from_state
from cranksim.physics.friction_valvetrain import flat_follower_torques_at_crank
from cranksim.physics.kinematics import angle_mod, slider_crank_state
from cranksim.physics.lubrication import asperity_pressure_coefficient
from cranksim.physics.oil import (
    HTHS_TEMPERATURE,
    cross_critical_shear_rate,
    cross_critical_shear_rate_from_hths,
    cross_viscosity,
    vogel_viscosity,
)
from cranksim.physics.valvetrain import valve_torque_at_crank
from cranksim.physics.volumes import cylinder_volume_from_displacement

jit = compiled
FOUR_PI = 4.0 * math.pi

#: what the engine kernel hands the friction for each cylinder at one evaluation
KIN_FIELDS = (
    Field("theta", "rad", "cycle angle of the cylinder (cylinder-1 angle minus its phase)"),
    Field("g", "-", "piston lever G"),
    Field("g1", "m", "acceleration term G1"),
    Field("g3", "-", "thrust function G3 = |cot beta|"),
    Field("pressure", "Pa", "cylinder pressure"),
)
KIN_DTYPE = record_dtype(KIN_FIELDS)

FRICTION = Family(
    "friction",
    "the engine's friction: rings, skirts, bearings, valve train, oil pump, accessories",
    resolver_arguments="op, the packed engine",
)


@FRICTION.function
def friction_torques(fr, eng, w, kin, percyl, want_percyl):
    """(rings, skirt, bearings, valve train, oil pump, timing drive) torques [N m] of the
    engine ``eng`` at crank speed ``w`` [rad/s], the cylinders' states in ``kin``
    (:data:`KIN_DTYPE`); fills ``percyl[k].rings/.skirt/.big_end`` when ``want_percyl``."""


@FRICTION.function
def friction_advance(fr, eng, w_a, w_b, dt):
    """Advance the friction's own states (film temperatures) over an accepted step of ``dt``
    [s] from crank speed ``w_a`` to ``w_b`` [rad/s]."""


@FRICTION.function
def friction_outputs(fr):
    """Hottest film temperature [K] (0 without film states)."""


# ---- thesis: the laws of thesis 4.4.1.4 at the bulk viscosity -----------------------------
THESIS_KEYS = (
    "ring_boundary_coefficient", "ring_mixed_window", "skirt_length", "skirt_clearance",
    "main_bearings", "main_bearing_diameter", "main_bearing_length", "main_bearing_clearance",
    "big_end_diameter", "big_end_length", "big_end_clearance", "cam_bearings",
    "cam_bearing_diameter", "cam_bearing_length", "cam_bearing_clearance",
    "oil_pump_coefficient", "oil_pump_torque_max", "scale_rings", "scale_skirt",
    "scale_bearings", "scale_valvetrain", "scale_oil_pump", "timing_drive_torque",
    "timing_drive_viscous",
)  # fmt: skip
ThesisFriction = compiled_tuple(
    "ThesisFriction",
    __name__,
    (
        *schema_fields("engine", THESIS_KEYS),
        Field("ring_tension_total", "N", "sum of the ring tensions"),
        Field("ring_pressure_width_total", "m", "sum of ring pressure factor x ring width"),
    ),
    arrays=(
        Field("valve_torque_coefficients", "N m", "valve-torque polynomial coefficients c0..c5"),
    ),
)


@jit
def _thesis_torques(fr, eng, w, kin, percyl, want_percyl):
    r = eng.crank_radius
    mu = eng.oil_viscosity
    patm = eng.ambient_pressure
    mass = eng.reciprocating_mass * eng.scale_reciprocating
    c = fr.valve_torque_coefficients
    g_ring = 0.0
    g_skirt = 0.0
    g_brg = 0.0
    g_vt = 0.0
    # the big-end bearings see the same speed and oil in every cylinder
    t_be = fr.scale_bearings * bearing_friction_torque(
        w, mu, 0.5 * fr.big_end_diameter, fr.big_end_length, fr.big_end_clearance
    )
    for k in range(eng.phases.shape[0]):
        s = kin[k]
        th = s.theta
        t_ring = fr.scale_rings * ring_friction_torque_from_state(
            th, w, mu, s.pressure, patm, r, s.g, s.g1, s.g3, fr.ring_tension_total,
            fr.ring_pressure_width_total, eng.bore, fr.ring_boundary_coefficient,
            fr.ring_mixed_window, mass,
        )  # fmt: skip
        t_skirt = fr.scale_skirt * skirt_friction_torque_from_lever(
            s.g, w, mu, eng.bore, fr.skirt_length, fr.skirt_clearance, r
        )
        t_vt = 0.0
        for e in range(eng.valve_events.shape[0]):
            t_vt += eng.valves_per_event * valve_torque_at_crank(
                th, eng.valve_events[e], 2.0 * eng.valve_duration, c[0], c[1], c[2], c[3],
                c[4], c[5],
            )  # fmt: skip
        g_ring += t_ring
        g_skirt += t_skirt
        g_brg += t_be
        g_vt += fr.scale_valvetrain * t_vt
        if want_percyl:
            percyl[k].rings = t_ring
            percyl[k].skirt = t_skirt
            percyl[k].big_end = t_be
    t_main = fr.main_bearings * bearing_friction_torque(
        w, mu, 0.5 * fr.main_bearing_diameter, fr.main_bearing_length, fr.main_bearing_clearance
    )
    # cam bearings turn at half crank speed; referred to the crank by power balance (x 1/2)
    t_cam = (
        0.5
        * fr.cam_bearings
        * bearing_friction_torque(
            0.5 * w,
            mu,
            0.5 * fr.cam_bearing_diameter,
            fr.cam_bearing_length,
            fr.cam_bearing_clearance,
        )  # fmt: skip
    )
    bearings = g_brg + fr.scale_bearings * (t_main + t_cam)
    pump = fr.scale_oil_pump * oil_pump_torque(w, mu, fr.oil_pump_coefficient,
                                               fr.oil_pump_torque_max)  # fmt: skip
    drive = timing_drive_torque(
        w, mu, fr.timing_drive_torque, fr.timing_drive_viscous, eng.drag_smooth_speed
    )
    return g_ring, g_skirt, bearings, g_vt, pump, drive


@jit
def _no_advance(fr, eng, w_a, w_b, dt):
    return None


@jit
def _no_outputs(fr):
    return 0.0


def _thesis(op: Any, packed: Any) -> Any:
    e = op.params.engine
    values = dict(e)
    values["ring_tension_total"] = sum(e.ring_tensions)
    values["ring_pressure_width_total"] = sum(
        a * b for a, b in zip(e.ring_pressure_factors, e.ring_widths, strict=True)
    )
    values["valve_torque_coefficients"] = np.array(e.valve_torque_coefficients, dtype=float)
    return pick(ThesisFriction, values)


# ---- components: the sourced physics of issue 19, with film temperatures -------------------
COMPONENT_KEYS = (
    "ring_boundary_coefficient", "ring_hydro_coefficient", "film_transition_ratio",
    "skirt_length", "skirt_clearance", "skirt_roughness", "skirt_boundary_coefficient",
    "main_bearings", "main_bearing_diameter", "main_bearing_length", "main_bearing_clearance",
    "big_end_diameter", "big_end_length", "big_end_clearance", "cam_bearings",
    "cam_bearing_diameter", "cam_bearing_length", "cam_bearing_clearance", "bearing_roughness",
    "bearing_boundary_coefficient", "cam_follower_coefficient", "cam_base_load",
    "valve_spring_preload", "valve_spring_rate", "valve_lift", "cam_base_radius",
    "oil_pump_displacement", "oil_pump_drive_ratio", "oil_pump_volumetric_efficiency",
    "oil_pump_mechanical_efficiency", "oil_circuit_resistance", "oil_pump_relief_pressure",
    "gerotor_outer_radius", "gerotor_face_inner_radius", "gerotor_width",
    "gerotor_radial_clearance", "gerotor_axial_clearance", "gerotor_speed_ratio",
    "scale_rings", "scale_skirt", "scale_bearings", "scale_valvetrain", "scale_oil_pump",
    "timing_drive_torque", "timing_drive_viscous",
)  # fmt: skip
ComponentFriction = compiled_tuple(
    "ComponentFriction",
    __name__,
    (
        *schema_fields("engine", COMPONENT_KEYS),
        *schema_fields(
            "oil", ("vogel_a", "vogel_b", "vogel_t_inf", "cross_ratio", "cross_exponent")
        ),  # fmt: skip
        Field("asperity_coefficient", "Pa", "K E* of the bearings' Greenwood-Tripp pressure"),
        Field("metal_temperature", "K", "temperature of the metal around the films (the soak)"),
        Field("critical_shear_rate_hths", "1/s", "Cross critical shear rate at 150 C (HTHS)"),
        Field("viscosity_hths", "Pa s", "low-shear viscosity at 150 C (Vogel)"),
        Field(
            "pump_flow_heat",
            "J/(K rad)",
            "rho c eta_v V i / (2 pi): the pump film's "
            "conductance per rad/s of crank speed (its heat leaves with the flow)",
        ),
        Field("valve_base_friction", "N m", "cam friction on the base circle at the crank"),
    ),
    arrays=(
        *schema_fields("engine", ("ring_tensions", "ring_pressure_factors", "ring_widths")),
        Field("ring_duty_transitions", "-", "duty parameter D_t of each ring's mixed regime"),
        Field("films", "-", "the film nodes (FILM_DTYPE), a state"),
    ),
)


@jit
def _components_parts(fr, eng, w, kin, percyl, want_percyl):
    """(rings, skirt, bearings, valve springs, valve friction, oil pump, timing drive) [N m];
    writes each film node's friction power per contact."""
    n = eng.phases.shape[0]
    r = eng.crank_radius
    patm = eng.ambient_pressure
    bore = eng.bore
    mass = eng.reciprocating_mass * eng.scale_reciprocating
    films = fr.films
    mu_liner = eng.oil_viscosity
    mu_skirt = films[PISTON].viscosity
    mu_main = films[MAIN].viscosity
    mu_be = films[BIG_END].viscosity
    rb_main, rb_be = 0.5 * fr.main_bearing_diameter, 0.5 * fr.big_end_diameter
    sigma, k_e, f_b = fr.bearing_roughness, fr.asperity_coefficient, fr.bearing_boundary_coefficient
    share = fr.main_bearings / (n + 1.0)  # the mains share the n + 1 positions' loads
    duration = 2.0 * eng.valve_duration
    base = fr.valve_base_friction * np.sign(w)
    g_ring = 0.0
    g_skirt = 0.0
    g_be = 0.0
    g_main = 0.0
    g_spring = 0.0
    g_vf = 0.0
    f_prev = 0.0
    for k in range(n):
        s = kin[k]
        t_ring = fr.scale_rings * ring_pack_stribeck_torque(
            w, mu_liner, s.pressure, patm, r, s.g, fr.ring_tensions, fr.ring_pressure_factors,
            fr.ring_widths, bore, fr.ring_boundary_coefficient, fr.ring_hydro_coefficient,
            fr.ring_duty_transitions,
        )  # fmt: skip
        t_skirt = fr.scale_skirt * skirt_mixed_friction_torque(
            w, mu_skirt, s.pressure, patm, bore, mass, r, s.g, s.g1, s.g3, fr.skirt_length,
            fr.skirt_clearance, fr.skirt_roughness, fr.skirt_boundary_coefficient,
            fr.film_transition_ratio,
        )  # fmt: skip
        f_rod = connecting_rod_force(s.pressure, patm, bore, mass, s.g1, s.g3, w)
        t_be = fr.scale_bearings * bearing_mixed_friction_torque_loaded(
            w, mu_be, rb_be, fr.big_end_length, fr.big_end_clearance, f_rod, sigma, k_e, f_b
        )
        # main k between pins k-1 and k carries half of each (the crank as simply supported)
        g_main += bearing_mixed_friction_torque_loaded(
            w, mu_main, rb_main, fr.main_bearing_length, fr.main_bearing_clearance,
            0.5 * (f_prev + f_rod), sigma, k_e, f_b,
        )  # fmt: skip
        f_prev = f_rod
        spring = 0.0
        friction = 0.0
        for e in range(eng.valve_events.shape[0]):
            if angle_mod(s.theta - eng.valve_events[e], FOUR_PI) <= duration:
                t_s, t_f = flat_follower_torques_at_crank(
                    s.theta, eng.valve_events[e], duration, w, fr.valve_lift,
                    fr.valve_spring_preload, fr.valve_spring_rate, fr.cam_base_radius,
                    fr.cam_follower_coefficient, fr.cam_base_load,
                )  # fmt: skip
                spring += t_s
                friction += t_f
            else:  # on the base circle (zero without a lash adjuster's load)
                friction += base
        g_ring += t_ring
        g_skirt += t_skirt
        g_be += t_be
        g_spring += eng.valves_per_event * spring
        g_vf += eng.valves_per_event * friction
        if want_percyl:
            percyl[k].rings = t_ring
            percyl[k].skirt = t_skirt
            percyl[k].big_end = t_be
    g_main += bearing_mixed_friction_torque_loaded(
        w, mu_main, rb_main, fr.main_bearing_length, fr.main_bearing_clearance, 0.5 * f_prev,
        sigma, k_e, f_b,
    )  # fmt: skip
    g_main *= fr.scale_bearings * share
    # cam journals: light loads, Petroff at half crank speed, referred to the crank (x 1/2)
    t_cam = fr.scale_bearings * 0.5 * fr.cam_bearings * bearing_friction_torque(
        0.5 * w, films[CAM].viscosity, 0.5 * fr.cam_bearing_diameter, fr.cam_bearing_length,
        fr.cam_bearing_clearance,
    )  # fmt: skip
    i = fr.oil_pump_drive_ratio
    hydraulic = oil_pump_hydraulic_torque(
        w, mu_liner, fr.oil_pump_displacement, fr.oil_pump_volumetric_efficiency,
        fr.oil_circuit_resistance, fr.oil_pump_relief_pressure,
        fr.oil_pump_mechanical_efficiency, 0.0, i,
    )  # fmt: skip
    drag = i * gerotor_drag_torque(
        i * w, films[PUMP].viscosity, fr.gerotor_outer_radius, fr.gerotor_face_inner_radius,
        fr.gerotor_width, fr.gerotor_radial_clearance, fr.gerotor_axial_clearance,
        fr.gerotor_speed_ratio,
    )  # fmt: skip
    drive = timing_drive_torque(
        w, mu_liner, fr.timing_drive_torque, fr.timing_drive_viscous, eng.drag_smooth_speed
    )
    # friction power per contact of each node (torque x speed >= 0: every term resists)
    films[MAIN].power = abs(g_main * w) / max(fr.main_bearings, 1.0)
    films[BIG_END].power = abs(g_be * w) / n
    films[CAM].power = abs(t_cam * w) / max(fr.cam_bearings, 1.0)
    films[PISTON].power = 0.5 * abs(g_skirt * w) / n  # half to the piston, half to the liner
    films[PUMP].power = abs(fr.scale_oil_pump * drag * w)
    pump = fr.scale_oil_pump * (hydraulic + drag)
    bearings = g_be + g_main + t_cam
    scale_vt = fr.scale_valvetrain
    return g_ring, g_skirt, bearings, scale_vt * g_spring, scale_vt * g_vf, pump, drive


@jit
def _components_torques(fr, eng, w, kin, percyl, want_percyl):
    rings, skirt, bearings, spring, vfric, pump, drive = _components_parts(
        fr, eng, w, kin, percyl, want_percyl
    )
    return rings, skirt, bearings, spring + vfric, pump, drive


@jit
def film_viscosities(fr, eng, w):
    """Each film node's viscosity at its temperature: Vogel, thinned by the Cross law at the
    journal's shear rate ``omega r / c`` in the bearings (crank speed ``w`` [rad/s]); the
    skirt film the Couette mean of the liner's (bulk) and the piston's viscosity
    (:func:`~cranksim.physics.film_temperature.couette_effective_viscosity`)."""
    films = fr.films
    speeds = (abs(w), abs(w), 0.5 * abs(w))
    radii = (0.5 * fr.main_bearing_diameter, 0.5 * fr.big_end_diameter,
             0.5 * fr.cam_bearing_diameter)  # fmt: skip
    gaps = (fr.main_bearing_clearance, fr.big_end_clearance, fr.cam_bearing_clearance)
    for node in range(3):
        t = films[node].temperature
        mu0 = vogel_viscosity(t, fr.vogel_a, fr.vogel_b, fr.vogel_t_inf)
        gamma_c = cross_critical_shear_rate(
            fr.critical_shear_rate_hths, fr.viscosity_hths, HTHS_TEMPERATURE, mu0, t
        )
        films[node].viscosity = cross_viscosity(
            mu0, fr.cross_ratio, speeds[node] * radii[node] / gaps[node], gamma_c,
            fr.cross_exponent,
        )  # fmt: skip
    t_p = films[PISTON].temperature
    mu_p = vogel_viscosity(t_p, fr.vogel_a, fr.vogel_b, fr.vogel_t_inf)
    films[PISTON].viscosity = couette_effective_viscosity(eng.oil_viscosity, mu_p)
    t_pump = films[PUMP].temperature
    films[PUMP].viscosity = vogel_viscosity(t_pump, fr.vogel_a, fr.vogel_b, fr.vogel_t_inf)


@jit
def _components_advance(fr, eng, w_a, w_b, dt):
    films = fr.films
    # the pump film's heat leaves with the delivered oil: G = rho c Q
    films[PUMP].conductance = fr.pump_flow_heat * abs(w_b)
    for node in range(films.shape[0]):
        f = films[node]
        p = 0.5 * (f.power_prev + f.power)  # trapezoid over the step
        t_new = film_temperature_step(
            f.temperature, p, fr.metal_temperature, f.capacity, f.conductance, dt
        )
        f.heat_in += f.contacts * p * dt
        f.conducted += f.contacts * (p * dt - f.capacity * (t_new - f.temperature))
        f.temperature = t_new
        f.power_prev = f.power
    film_viscosities(fr, eng, w_b)


@jit
def _components_outputs(fr):
    hottest = 0.0
    for node in range(fr.films.shape[0]):
        hottest = max(hottest, fr.films[node].temperature)
    return hottest


def _components(op: Any, packed: Any) -> Any:
    p = op.params
    e, o = p.engine, p.oil
    values: dict[str, Any] = {**dict(e), **dict(o)}
    wet = e.ring_wetted_lengths if e.ring_wetted_lengths is not None else e.ring_widths
    values["ring_duty_transitions"] = np.asarray(
        ring_duty_transition(e.film_transition_ratio, e.ring_roughness,
                             np.asarray(wet, dtype=float), e.ring_hydro_coefficient),
        dtype=float,
    )  # fmt: skip
    for key in ("ring_tensions", "ring_pressure_factors", "ring_widths"):
        values[key] = np.asarray(getattr(e, key), dtype=float)
    values["asperity_coefficient"] = float(
        asperity_pressure_coefficient(
            e.asperity_roughness_parameter, e.asperity_slope_ratio, e.bearing_contact_modulus
        )  # fmt: skip
    )
    values["metal_temperature"] = op.oil_temperature
    mu150 = float(vogel_viscosity(HTHS_TEMPERATURE, o.vogel_a, o.vogel_b, o.vogel_t_inf))
    values["viscosity_hths"] = mu150
    if o.hths <= o.cross_ratio * mu150:
        raise ParameterError(
            f"oil.hths = {o.hths:g} Pa s must lie above oil.cross_ratio x the oil's low-shear "
            f"viscosity at 150 C ({o.cross_ratio:g} x {mu150:.4g} = {o.cross_ratio * mu150:.4g} "
            "Pa s): the Cross law cannot thin below its base-oil plateau"
        )
    values["critical_shear_rate_hths"] = cross_critical_shear_rate_from_hths(
        o.hths, mu150, o.cross_ratio, o.cross_exponent
    )
    values["pump_flow_heat"] = (
        o.volumetric_heat_capacity * e.oil_pump_volumetric_efficiency * e.oil_pump_displacement
        * e.oil_pump_drive_ratio / (2.0 * math.pi)
    )  # fmt: skip
    # the base-circle friction of one valve, from the follower law itself (off the event)
    _, base = flat_follower_torques_at_crank(
        0.5 * FOUR_PI, 0.0, 0.25 * FOUR_PI, 1.0, e.valve_lift, e.valve_spring_preload,
        e.valve_spring_rate, e.cam_base_radius, e.cam_follower_coefficient, e.cam_base_load,
    )  # fmt: skip
    values["valve_base_friction"] = float(base)
    values["films"] = initial_films(e, op.oil_temperature)
    fr = pick(ComponentFriction, values)
    film_viscosities(fr, packed, 0.0)
    return fr


def film_breakdown(fr: Any) -> dict[str, float] | None:
    """Where the friction heat of the film nodes went [J], beside the energy balance
    (:func:`~cranksim.model.friction_films.film_heat_breakdown`); ``None`` for a friction
    without film states."""
    if not FRICTION.traits_of(fr).get("film_state"):
        return None
    return film_heat_breakdown(fr.films, fr.metal_temperature)


FRICTION.variant(
    "thesis", ThesisFriction,
    {friction_torques: _thesis_torques, friction_advance: _no_advance,
     friction_outputs: _no_outputs},
    _thesis, "the thesis's laws at the bulk oil viscosity (4.12-4.22)",
    traits={"film_state": False},
)  # fmt: skip
FRICTION.variant(
    "components", ComponentFriction,
    {friction_torques: _components_torques, friction_advance: _components_advance,
     friction_outputs: _components_outputs},
    _components,
    "ring-by-ring Stribeck rings, mixed skirt, loaded bearings, flat followers, gerotor pump, "
    "film temperatures",
    traits={"film_state": True},
)  # fmt: skip


# ---- pnh, sandoval_heywood, map: a global FMEP with the components' shape -----------------
ScaledFriction = compiled_tuple(
    "ScaledFriction",
    __name__,
    arrays=(
        Field("ratio_speeds", "rad/s", "crank speeds of the ratio table"),
        Field("ratios", "-", "the FMEP's mean torque over the components' cycle mean"),
    ),
    parts=(Field("shape", "-", "the components' tuple: the shape over the crank angle"),),
)
#: crank angles per cycle of the components' cycle means of the ratio table
RATIO_ANGLES = 720


@jit
def _scaled_torques(fr, eng, w, kin, percyl, want_percyl):
    rings, skirt, bearings, spring, vfric, pump, drive = _components_parts(
        fr.shape, eng, w, kin, percyl, want_percyl
    )
    x = np.interp(abs(w), fr.ratio_speeds, fr.ratios)
    if want_percyl:
        for k in range(eng.phases.shape[0]):
            percyl[k].rings *= x
            percyl[k].skirt *= x
            percyl[k].big_end *= x
    return x * rings, x * skirt, x * bearings, spring + x * vfric, x * pump, x * drive


@jit
def cycle_mean_friction(fr, eng, w, kappa, n_angles, kin, percyl):
    """Cycle-mean friction torque [N m] of the components ``fr`` at the constant crank speed
    ``w`` [rad/s], the films as they are, the cylinders on the polytrope ``kappa`` [-] (thesis
    eqs 4.9-4.11), over ``n_angles`` crank angles; the valve springs excluded."""
    total = 0.0
    for j in range(n_angles):
        theta = FOUR_PI * j / n_angles
        for k in range(eng.phases.shape[0]):
            th = theta - eng.phases[k]
            c = angle_mod(th, FOUR_PI)
            g, g1, g3, y = slider_crank_state(
                c, eng.crank_radius, eng.rod_length, eng.pin_offset, eng.pin_offset_angle
            )
            volume = cylinder_volume_from_displacement(y, eng.bore, eng.clearance_volume)
            s = kin[k]
            s.theta, s.g, s.g1, s.g3 = th, g, g1, g3
            s.pressure = cylinder_pressure_at_volume(
                c, volume, eng.ivc, eng.evo, kappa, eng.ambient_pressure, eng.ivc_volume
            )
        rings, skirt, bearings, _, vfric, pump, drive = _components_parts(
            fr, eng, w, kin, percyl, False
        )
        total += rings + skirt + bearings + vfric + pump + drive
    return total / n_angles


def _scaled(variant: str):
    def resolve(op: Any, packed: Any) -> Any:
        from cranksim.model.friction_tables import target_mean_torques

        shape = _components(op, packed)
        speeds, target = target_mean_torques(variant, op)
        n = packed.phases.shape[0]
        kin = np.zeros(n, dtype=KIN_DTYPE)
        percyl = np.zeros(n, dtype=PER_CYLINDER_DTYPE)  # a scratch (not filled)
        kappa = op.params.engine.polytropic_index
        means = np.array([cycle_mean_friction(shape, packed, float(w), kappa, RATIO_ANGLES,
                                              kin, percyl) for w in speeds])  # fmt: skip
        if np.any(~np.isfinite(means)) or np.any(means <= 0.0):
            raise SimulationError(
                f"models.friction = {variant!r}: the components' cycle-mean friction is not "
                "positive at every speed of the table, so it cannot carry the FMEP's shape"
            )
        return ScaledFriction(ratio_speeds=speeds, ratios=target / means, shape=shape)

    return resolve


_SCALED = {friction_torques: _scaled_torques, friction_advance: _no_advance,
           friction_outputs: _no_outputs}  # fmt: skip
FRICTION.variant("pnh", ScaledFriction, _SCALED, _scaled("pnh"),
                 "Patton-Nitschke-Heywood (SAE 890836) FMEP with the components' shape",
                 traits={"film_state": False})  # fmt: skip
FRICTION.variant("sandoval_heywood", ScaledFriction, _SCALED, _scaled("sandoval_heywood"),
                 "Sandoval-Heywood (SAE 2003-01-0725) FMEP with the components' shape",
                 traits={"film_state": False})  # fmt: skip
FRICTION.variant("map", ScaledFriction, _SCALED, _scaled("map"),
                 "a measured motoring FMEP map (engine.friction_map_file), components' shape",
                 traits={"film_state": False})  # fmt: skip
FRICTION.check()
