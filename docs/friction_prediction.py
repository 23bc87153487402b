"""Friction of the NED engine predicted by the issue-19 physics, outside the integrator.

Usage (from the repository root)::

    PYTHONPATH=src python docs/friction_prediction.py [SET] [--json]

Cycle means per group at constant crank speed (1440 crank angles over the 4-stroke cycle,
polytropic cylinder pressure with the set's index) for the cases of issue 19: (a) +22 C oil at
245 rpm, (b) -19 C at 160 rpm, (c) -25 C oil heated by its own shear at 600-800 rpm idle, (d)
90 C oil motored at 1000/2000/3000 rpm against Sandoval-Heywood, (e) the decay of motored
friction at 1000 rpm after a -20 C soak between 0.5 s and 10 s.  Every law is a
``cranksim.physics`` function; every value not in the parameter set is in :data:`PROPOSED` with
its source (docs/engine_friction_sources.md, section 8).  Nothing here is fitted.  Not part of
the package or the tests.
"""

from __future__ import annotations

import json
import sys
from dataclasses import dataclass

import numpy as np

import cranksim
from cranksim.physics import accessories as acc
from cranksim.physics import compression as cp
from cranksim.physics import film_temperature as ft
from cranksim.physics import friction_bearings as fb
from cranksim.physics import friction_piston as fp
from cranksim.physics import friction_pnh as pnh
from cranksim.physics import friction_pump as fpump
from cranksim.physics import friction_ring_stribeck as frs
from cranksim.physics import friction_rings as fr
from cranksim.physics import friction_valvetrain as fv
from cranksim.physics import kinematics as kin
from cranksim.physics import lubrication as lub
from cranksim.physics import oil
from cranksim.physics import valvetrain as vt
from cranksim.physics import volumes as vol

N_ANGLES = 1440
RPM = 30.0 / np.pi
MU_REF_SH = 8.8e-3  # Sandoval-Heywood reference oil, 10W-30 of 10.6 mm2/s at 90 C [D]

#: Proposed values (SI) that the set does not hold; sources in engine_friction_sources.md s. 8.
PROPOSED = {
    "bearing_roughness": 0.45e-6,  # composite: journal Rq 0.2 + shell 0.4 um [L]
    "ring_roughness": 0.22e-6,  # liner 0.2 + ring 0.1 um [L, course data of a 2.0 TDI]
    "skirt_roughness": 1.0e-6,  # machined/coated skirt Rq ~1 um with liner 0.2 [L]
    "gt_roughness_parameter": 0.04,  # zeta kappa sigma [L, ring-liner literature]
    "gt_slope_ratio": 1.0e-3,  # sigma / kappa [L]
    "bearing_modulus": 5.87e10,  # E* steel journal on AlSn lining (210/70 GPa) [L]
    "bearing_boundary_coefficient": 0.1,  # [L] thesis eq. 4.20 prepares it, no value
    "skirt_boundary_coefficient": 0.1,  # [L]
    "stribeck_transition_ratio": 2.0,  # Lambda_t, middle of the mixed band 1-3 [L]
    "ring_wetted_lengths": (2.25e-3, 2.0e-3, 0.4e-3),  # faces; oil-ring rails 2 x 0.2 mm [L]
    "cam_coefficient": 0.1,  # flat tappet boundary/mixed [L, Staron-Willermet regime]
    "cam_base_load": 0.0,  # N on the base circle (mechanical clearance assumed) [L]
    "valve_preload": 200.0,  # N, the set's spring model
    "valve_rate": 25e3,  # N/m
    "valve_lift": 8e-3,  # m
    "cam_base_radius": 0.018,  # m
    "shell_thickness": 1.8e-3,  # m [L]
    "shell_conductivity": 45.0,  # W/(m K), steel back [L]
    "contact_conductance": 1.0e4,  # W/(m2 K), shell back to housing [L]
    "film_layer": 3.8e-3,  # shell 1.8 + journal layer 2.0 mm [D]
    "metal_rho_c": 3.6e6,  # J/(m3 K), steel [L]
    "hths": 2.9e-3,  # Pa s, SAE J300 minimum for xW-30 [S]
    "cross_ratio": 0.7,  # mu_inf / mu_0 [L]
    "cross_exponent": 1.0,  # [L]
    "pump_displacement": 12e-6,  # m3/rev [S petrol sibling]
    "pump_volumetric_efficiency": 0.9,  # [L]
    "pump_circuit_resistance": 9e10,  # 1/m3 [D]
    "pump_relief_pressure": 0.48e6,  # Pa [S petrol sibling]
    "pump_mechanical_efficiency": 0.8,  # [D]
    "gerotor_outer_radius": 0.0435,  # m [S comparable crank-driven gerotor, GM 3.6]
    "gerotor_face_inner_radius": 0.025,  # m [L]
    "gerotor_width": 0.0155,  # m [S GM 3.6]
    "gerotor_radial_clearance": 0.165e-3,  # m, mid of 0.10-0.23 [S workshop data]
    "gerotor_axial_clearance": 0.0575e-3,  # m, mid of 0.03-0.085 [S workshop data]
    "gerotor_speed_ratio": 0.9,  # z_i / z_o [L]
    "piston_heat_capacity": 405.0,  # J/K: 0.45 kg aluminium x 900 J/(kg K) [D]
    "piston_conductance": 20.0,  # W/K: piston to liner through the rings, oil [L]
    "pump_rotor_capacity": 184.0,  # J/K: 0.4 kg of steel rotors x 460 J/(kg K) [D]
    "oil_rho_c": 1.7e6,  # J/(m3 K): 850 kg/m3 x 2000 J/(kg K) [L]
}

#: Sensitivities (sourced alternatives or bounds, not fits): name -> all_groups variant.
VARIANTS = {
    "c_h 4.8 (Rezeka-Henein)": {"c_h": 4.8},
    "skirt 120 deg arcs": {"skirt_area": 2.094},
    "main clearance 15.5 um": {"main_clearance": 15.5e-6},
    "the three together": {"c_h": 4.8, "skirt_area": 2.094, "main_clearance": 15.5e-6},
}


@dataclass
class Cycle:
    """Kinematics and polytropic pressure of every cylinder over one cycle, at cylinder 1's
    angle grid (the cylinders in firing order, 4 pi / n apart)."""

    theta: np.ndarray
    g: np.ndarray  # (n_cyl, N)
    g1: np.ndarray
    g3: np.ndarray
    p: np.ndarray
    rod_force: np.ndarray  # signed force along the cylinder axis on the crank pin [N]


def build_cycle(e, p_atm, w):
    n = e.cylinders
    r = e.stroke / 2
    theta = np.linspace(0.0, 4 * np.pi, N_ANGLES, endpoint=False)
    phases = np.zeros(n)
    for position, cyl in enumerate(e.firing_order):
        phases[cyl - 1] = position * 4 * np.pi / n
    phi = kin.pin_offset_angle(r, e.rod_length, e.pin_offset)
    vc = vol.clearance_volume(e.bore, r, e.rod_length, e.pin_offset, e.compression_ratio)
    v_ivc = vol.cylinder_volume(e.ivc, e.bore, r, e.rod_length, e.pin_offset, e.compression_ratio)
    arrays = {k: np.zeros((n, N_ANGLES)) for k in ("g", "g1", "g3", "p", "rod_force")}
    for k in range(n):
        th = np.mod(theta - phases[k], 4 * np.pi)
        g, g1, g3, y = kin.slider_crank_state(th, r, e.rod_length, e.pin_offset, phi)
        volume = vol.cylinder_volume_from_displacement(y, e.bore, vc)
        pc = cp.cylinder_pressure_at_volume(
            th, volume, e.ivc, e.evo, e.polytropic_index, p_atm, v_ivc
        )
        axial = (pc - p_atm) * np.pi * e.bore**2 / 4 - e.reciprocating_mass * g1 * w * w
        arrays["g"][k], arrays["g1"][k], arrays["g3"][k], arrays["p"][k] = g, g1, g3, pc
        arrays["rod_force"][k] = axial / np.sqrt(1.0 - (np.sin(th - phi) * r / e.rod_length) ** 2)
    return Cycle(theta=theta, **arrays)


def film_viscosity(p, temperature, shear_rate):
    """Vogel low-shear viscosity at the film temperature, thinned by the Cross law."""
    o = p.oil
    mu0 = oil.vogel_viscosity(temperature, o.vogel_a, o.vogel_b, o.vogel_t_inf)
    mu150 = float(oil.vogel_viscosity(oil.HTHS_TEMPERATURE, o.vogel_a, o.vogel_b, o.vogel_t_inf))
    x = PROPOSED
    gc150 = oil.cross_critical_shear_rate_from_hths(
        x["hths"], mu150, x["cross_ratio"], x["cross_exponent"]
    )
    gc = oil.cross_critical_shear_rate(gc150, mu150, oil.HTHS_TEMPERATURE, mu0, temperature)
    return oil.cross_viscosity(mu0, x["cross_ratio"], shear_rate, gc, x["cross_exponent"])


def bearing_groups(p, cyc, w, t_main, t_end, t_cam, thinning=True, main_clearance=None):
    """Cycle-mean torque of ONE main, ONE big end and ONE cam bearing [N m] (mixed law)."""
    e, x = p.engine, PROPOSED
    c_main = e.main_bearing_clearance if main_clearance is None else main_clearance
    k_e = lub.asperity_pressure_coefficient(
        x["gt_roughness_parameter"], x["gt_slope_ratio"], x["bearing_modulus"]
    )
    sig, fb_b = x["bearing_roughness"], x["bearing_boundary_coefficient"]
    out = {}
    geo = {
        "main": (e.main_bearing_diameter / 2, e.main_bearing_length, c_main),
        "big_end": (e.big_end_diameter / 2, e.big_end_length, e.big_end_clearance),
        "cam": (e.cam_bearing_diameter / 2, e.cam_bearing_length, e.cam_bearing_clearance),
    }
    temps = {"main": t_main, "big_end": t_end, "cam": t_cam}
    speeds = {"main": w, "big_end": w, "cam": 0.5 * w}
    f = cyc.rod_force
    ends = np.vstack([np.zeros(N_ANGLES), f, np.zeros(N_ANGLES)])
    main_loads = 0.5 * (ends[:-1] + ends[1:])  # n + 1 mains, half of each neighbouring pin
    for name, (rb, lb, c) in geo.items():
        ws = speeds[name]
        shear = ws * rb / c if thinning else 0.0
        mu = float(film_viscosity(p, temps[name], shear))
        if name == "cam":  # light loads: unloaded film
            t = float(fb.bearing_friction_torque(ws, mu, rb, lb, c))
        else:
            loads = main_loads if name == "main" else f
            t = fb.bearing_mixed_friction_torque_loaded(
                ws, mu, rb, lb, c, loads, sig, k_e, fb_b
            ).mean()
            if name == "main":
                t = t * loads.shape[0] / e.main_bearings  # the mean per main of the set's mains
        out[name] = float(t)
    return out


def piston_groups(p, cyc, w, temperature, c_h=1.0, skirt_area=1.0, skirt_mu=None):
    """Cycle-mean ring (ring-by-ring Stribeck) and mixed-skirt torque of all cylinders [N m].

    ``c_h``: hydrodynamic ring coefficient (1 thesis, 4.8 Rezeka-Henein); ``skirt_area``: wetted
    arc over the thesis's one radian per face; ``skirt_mu``: the skirt film's viscosity if not
    the liner's (a heated piston)."""
    e, x = p.engine, PROPOSED
    o = p.oil
    mu = float(oil.vogel_viscosity(temperature, o.vogel_a, o.vogel_b, o.vogel_t_inf))
    mu_s = mu if skirt_mu is None else skirt_mu
    r, p_atm = e.stroke / 2, p.conditions.ambient_pressure
    d_t = frs.ring_duty_transition(
        x["stribeck_transition_ratio"], x["ring_roughness"], np.array(x["ring_wetted_lengths"]), c_h
    )
    rings = frs.ring_pack_stribeck_torque(
        w, mu, cyc.p, p_atm, r, cyc.g, np.array(e.ring_tensions),
        np.array(e.ring_pressure_factors), np.array(e.ring_widths), e.bore,
        e.ring_boundary_coefficient, c_h, d_t,
    )  # fmt: skip
    skirt = skirt_area * fp.skirt_mixed_friction_torque(
        w, mu_s, cyc.p, p_atm, e.bore, e.reciprocating_mass, r, cyc.g, cyc.g1, cyc.g3,
        e.skirt_length, e.skirt_clearance, x["skirt_roughness"], x["skirt_boundary_coefficient"],
        x["stribeck_transition_ratio"],
    )  # fmt: skip
    return {"rings": float(rings.mean(axis=1).sum()), "skirt": float(skirt.mean(axis=1).sum())}


def valvetrain_group(p, w):
    """Cycle-mean cam/flat-follower friction of all valves at the crank [N m]."""
    e, x = p.engine, PROPOSED
    th = np.linspace(0.0, 4 * np.pi, 4 * N_ANGLES, endpoint=False)
    one = 0.0
    for opening in e.valve_events:
        one += fv.cam_friction_torque_at_crank(
            th, opening, 2.0 * e.valve_duration, w, x["valve_lift"], x["valve_preload"],
            x["valve_rate"], x["cam_base_radius"], x["cam_coefficient"], x["cam_base_load"],
        ).mean() * e.valves_per_event  # fmt: skip
    return float(one * e.cylinders)


def pump_and_drive(p, w, temperature, pump_mu=None):
    """Oil pump (hydraulic at the bulk viscosity, gerotor drag at ``pump_mu`` if given) and
    the timing-drive accessories of the set [N m]."""
    e, x = p.engine, PROPOSED
    o = p.oil
    mu = float(oil.vogel_viscosity(temperature, o.vogel_a, o.vogel_b, o.vogel_t_inf))
    mu_drag = mu if pump_mu is None else pump_mu
    hydraulic = acc.oil_pump_hydraulic_torque(
        w, mu, x["pump_displacement"], x["pump_volumetric_efficiency"],
        x["pump_circuit_resistance"], x["pump_relief_pressure"], x["pump_mechanical_efficiency"],
        0.0, 1.0,
    )  # fmt: skip
    drag = fpump.gerotor_drag_torque(
        w, mu_drag, x["gerotor_outer_radius"], x["gerotor_face_inner_radius"], x["gerotor_width"],
        x["gerotor_radial_clearance"], x["gerotor_axial_clearance"], x["gerotor_speed_ratio"],
    )  # fmt: skip
    drive = acc.timing_drive_torque(w, mu, e.timing_drive_torque, e.timing_drive_viscous, 1.0)
    return {"oil_pump": float(hydraulic + drag), "oil_pump_drag": float(drag),
            "timing_drive": float(drive)}  # fmt: skip


def thermal_parameters(p):
    """(C [J/K], G [W/K]) of one main, big-end and cam bearing film node."""
    e, x = p.engine, PROPOSED
    out = {}
    for name, rb, lb in (
        ("main", e.main_bearing_diameter / 2, e.main_bearing_length),
        ("big_end", e.big_end_diameter / 2, e.big_end_length),
        ("cam", e.cam_bearing_diameter / 2, e.cam_bearing_length),
    ):
        cap = ft.bearing_film_capacity(rb, lb, x["film_layer"], x["metal_rho_c"])
        g = ft.bearing_film_conductance(
            rb, lb, x["shell_thickness"], x["shell_conductivity"], x["contact_conductance"]
        )
        out[name] = (float(cap), float(g))
    return out


def all_groups(p, w, soak, films, thinning=True, **variant):
    """Every group [N m]; ``variant``: ``main_clearance`` [m] and the piston_groups options."""
    e = p.engine
    cyc = build_cycle(e, p.conditions.ambient_pressure, w)
    c_main = variant.pop("main_clearance", None)
    pump_mu = variant.pop("pump_mu", None)
    b = bearing_groups(p, cyc, w, films["main"], films["big_end"], films["cam"], thinning, c_main)
    g = piston_groups(p, cyc, w, soak, **variant)
    g["bearings"] = (
        e.main_bearings * b["main"] + e.cylinders * b["big_end"] + 0.5 * e.cam_bearings * b["cam"]
    )
    g["valvetrain"] = valvetrain_group(p, w)
    g.update(pump_and_drive(p, w, soak, pump_mu))
    g["total"] = g["rings"] + g["skirt"] + g["bearings"] + g["valvetrain"] + g["oil_pump"]
    g["total"] += g["timing_drive"]
    g["per_bearing"] = b
    return g


def march_films(p, w, soak, t_end, dt=0.02, report=()):
    """Film temperatures of the bearing families from the soak, cycle-mean power each step."""
    th = thermal_parameters(p)
    films = {k: soak for k in th}
    speeds = {"main": w, "big_end": w, "cam": 0.5 * w}
    out, t = {}, 0.0
    cyc = build_cycle(p.engine, p.conditions.ambient_pressure, w)
    while t < t_end - 1e-12:
        b = bearing_groups(p, cyc, w, films["main"], films["big_end"], films["cam"])
        for k, (cap, g) in th.items():
            power = abs(b[k] * speeds[k])
            films[k] = float(ft.film_temperature_step(films[k], power, soak, cap, g, dt))
        t += dt
        for tr in report:
            if abs(t - tr) < 0.5 * dt:
                out[tr] = dict(films)
    out[t_end] = dict(films)
    return out


def log_mean(a, b):
    """Effective viscosity of a Couette film whose viscosity varies exponentially from ``a`` at
    one wall to ``b`` at the other: 1/mu_eff = mean(1/mu) across the gap gives
    mu_eff = (a - b) / ln(a / b) [D]."""
    return a if abs(a / b - 1) < 1e-12 else (a - b) / np.log(a / b)


def march_piston(p, w, soak, t_end, dt=0.05, report=()):
    """Piston temperature heated by half of its skirt's friction power; the skirt film then has
    the log-mean of the liner's (soak) and the piston's viscosity.  Returns {time: (T_piston,
    mu_skirt)} at ``report`` and ``t_end``."""
    e, x, o = p.engine, PROPOSED, p.oil
    cyc = build_cycle(e, p.conditions.ambient_pressure, w)
    mu_liner = float(oil.vogel_viscosity(soak, o.vogel_a, o.vogel_b, o.vogel_t_inf))

    def skirt_mu(t_p):
        mu_p = float(oil.vogel_viscosity(t_p, o.vogel_a, o.vogel_b, o.vogel_t_inf))
        return log_mean(mu_liner, mu_p)

    t_p, t, out = soak, 0.0, {}
    while t < t_end - 1e-12:
        skirt = piston_groups(p, cyc, w, soak, skirt_mu=skirt_mu(t_p))["skirt"]
        power = 0.5 * skirt * w / e.cylinders
        t_p = float(ft.film_temperature_step(
            t_p, power, soak, x["piston_heat_capacity"], x["piston_conductance"], dt
        ))  # fmt: skip
        t += dt
        for tr in report:
            if abs(t - tr) < 0.5 * dt:
                out[tr] = (t_p, skirt_mu(t_p))
    out[t_end] = (t_p, skirt_mu(t_p))
    return out


def march_pump(p, w, soak, t_end, dt=0.05, report=()):
    """Gerotor film heated by its own drag; the drag heat leaves with the delivered flow
    (conductance rho c Q [D]), the rotors are the heat capacity.  {time: (T_film, mu)}."""
    x, o = PROPOSED, p.oil
    flow = x["pump_volumetric_efficiency"] * x["pump_displacement"] * abs(w) / (2 * np.pi)
    g = x["oil_rho_c"] * flow

    def mu_at(temp):
        return float(oil.vogel_viscosity(temp, o.vogel_a, o.vogel_b, o.vogel_t_inf))

    t_f, t, out = soak, 0.0, {}
    while t < t_end - 1e-12:
        power = pump_and_drive(p, w, soak, mu_at(t_f))["oil_pump_drag"] * abs(w)
        t_f = float(ft.film_temperature_step(t_f, power, soak, x["pump_rotor_capacity"], g, dt))
        t += dt
        for tr in report:
            if abs(t - tr) < 0.5 * dt:
                out[tr] = (t_f, mu_at(t_f))
    out[t_end] = (t_f, mu_at(t_f))
    return out


def thesis_groups(p, w, temperature):
    """The model's current groups with the thesis laws (cranksim 0.3), for comparison."""
    e = p.engine
    o = p.oil
    mu = float(oil.vogel_viscosity(temperature, o.vogel_a, o.vogel_b, o.vogel_t_inf))
    r, p_atm = e.stroke / 2, p.conditions.ambient_pressure
    cyc = build_cycle(e, p_atm, w)
    th = np.mod(cyc.theta, 4 * np.pi)
    rings = fr.ring_friction_torque_from_state(
        th, w, mu, cyc.p, p_atm, r, cyc.g, cyc.g1, cyc.g3, float(np.sum(e.ring_tensions)),
        float(np.dot(e.ring_pressure_factors, e.ring_widths)), e.bore,
        e.ring_boundary_coefficient, e.ring_mixed_window, e.reciprocating_mass,
    )  # fmt: skip
    skirt = fp.skirt_friction_torque_from_lever(
        cyc.g, w, mu, e.bore, e.skirt_length, e.skirt_clearance, r
    )
    brg = e.main_bearings * fb.bearing_friction_torque(
        w, mu, e.main_bearing_diameter / 2, e.main_bearing_length, e.main_bearing_clearance
    ) + e.cylinders * fb.bearing_friction_torque(
        w, mu, e.big_end_diameter / 2, e.big_end_length, e.big_end_clearance
    ) + 0.5 * e.cam_bearings * fb.bearing_friction_torque(
        0.5 * w, mu, e.cam_bearing_diameter / 2, e.cam_bearing_length, e.cam_bearing_clearance
    )  # fmt: skip
    c = e.valve_torque_coefficients
    tv = 0.0
    for opening in e.valve_events:
        tv += vt.valve_torque_at_crank(th, opening, 2.0 * e.valve_duration, *c).mean()
    pump = fpump.oil_pump_torque(w, mu, e.oil_pump_coefficient, e.oil_pump_torque_max)
    drive = acc.timing_drive_torque(w, mu, e.timing_drive_torque, e.timing_drive_viscous, 1.0)
    out = {
        "rings": float(rings.mean(axis=1).sum()),
        "skirt": float(skirt.mean(axis=1).sum()),
        "bearings": float(brg),
        "valvetrain": float(tv * e.valves_per_event * e.cylinders),
        "oil_pump": float(pump),
        "timing_drive": float(drive),
    }
    out["total"] = sum(out.values())
    return out


def correlations(p, w, temperature):
    """PNH and Sandoval-Heywood rubbing + auxiliary friction as a mean torque [N m]."""
    e = p.engine
    o = p.oil
    mu = float(oil.vogel_viscosity(temperature, o.vogel_a, o.vogel_b, o.vogel_t_inf))
    vd = vol.displacement_volume(e.bore, e.stroke / 2, e.rod_length, 0.0) * e.cylinders
    geo = (
        e.bore, e.stroke, e.cylinders, e.main_bearing_diameter, e.main_bearing_length,
        e.main_bearings, e.big_end_diameter, e.big_end_length, e.cam_bearings,
        e.valves_per_event * 2 * e.cylinders, PROPOSED["valve_lift"], 133.0, 0.0, 0.5, 10.7,
        e.compression_ratio, 1.0,
    )  # fmt: skip
    # (DOHC direct acting, flat followers: Sandoval Table 4.2)
    sh = pnh.sandoval_heywood_fmep(w, *geo, mu / MU_REF_SH)
    gas_sh = pnh.pnh_gas_loading_fmep(w, e.stroke, e.compression_ratio, 1.0, mu / MU_REF_SH, 2.0)
    pn = pnh.pnh_total_fmep(w, *geo, 1.0, 1000.0, 1.0, 0.0)
    t = pnh.fmep_to_mean_torque
    return {
        "SH": float(t(sh, vd)),
        "SH_without_gas_loading": float(t(sh - gas_sh, vd)),
        "SH_fmep_bar": float(sh / 1e5),
        "PNH": float(t(pn, vd)),
    }


GROUPS = ("rings", "skirt", "bearings", "valvetrain", "oil_pump", "timing_drive", "total")


def case(p, rpm, t_c, heat_for=None):
    """Groups at the soak film (t = 0) and, if ``heat_for`` [s], after that much heating."""
    w, soak = rpm / RPM, 273.15 + t_c
    films0 = {"main": soak, "big_end": soak, "cam": soak}
    out = {
        "rpm": rpm,
        "oil_C": t_c,
        "soak_film": all_groups(p, w, soak, films0),
        "soak_film_no_thinning": all_groups(p, w, soak, films0, thinning=False),
        "thesis_laws": thesis_groups(p, w, soak),
        "correlations": correlations(p, w, soak),
    }
    out["variants"] = {k: all_groups(p, w, soak, films0, **v) for k, v in VARIANTS.items()}
    e = p.engine
    c_al = float(fb.bearing_clearance_at_temperature(
        e.main_bearing_clearance, e.main_bearing_diameter / 2, 23e-6, 11.5e-6, soak, 293.15
    ))  # fmt: skip
    out["variants"]["mains in Al housing (cold)"] = all_groups(
        p, w, soak, films0, main_clearance=max(c_al, 2e-6)
    )
    if heat_for:
        films = march_films(p, w, soak, heat_for)[heat_for]
        out["heated_film"] = all_groups(p, w, soak, films)
        out["heated_film"]["films_C"] = {k: v - 273.15 for k, v in films.items()}
        out["heated_for_s"] = heat_for
        t_p, mu_s = march_piston(p, w, soak, heat_for)[heat_for]
        t_pump, mu_pump = march_pump(p, w, soak, heat_for)[heat_for]
        out["heated_film_and_piston"] = all_groups(
            p, w, soak, films, skirt_mu=mu_s, pump_mu=mu_pump
        )
        out["heated_film_and_piston"]["piston_C"] = t_p - 273.15
        out["heated_film_and_piston"]["pump_film_C"] = t_pump - 273.15
    return out


def decay(p, rpm=1000.0, t_c=-20.0, times=(0.5, 1.0, 2.0, 5.0, 10.0)):
    """Motored friction after a soak: bearing films only, and with the piston and pump."""
    w, soak = rpm / RPM, 273.15 + t_c
    films = march_films(p, w, soak, max(times), report=times)
    piston = march_piston(p, w, soak, max(times), report=times)
    pump = march_pump(p, w, soak, max(times), report=times)
    rows = {}
    for t in times:
        g = all_groups(p, w, soak, films[t])
        gp = all_groups(p, w, soak, films[t], skirt_mu=piston[t][1], pump_mu=pump[t][1])
        rows[t] = {
            "total": g["total"],
            "bearings": g["bearings"],
            "total_with_piston_pump": gp["total"],
            "skirt_heated": gp["skirt"],
            "pump_heated": gp["oil_pump"],
            "films_C": {k: v - 273.15 for k, v in films[t].items()},
            "piston_C": piston[t][0] - 273.15,
            "pump_film_C": pump[t][0] - 273.15,
        }
    return {"rpm": rpm, "soak_C": t_c, "rows": rows,
            "ratio_10s_over_0p5s": rows[10.0]["total"] / rows[0.5]["total"],
            "ratio_with_piston_pump": rows[10.0]["total_with_piston_pump"]
            / rows[0.5]["total_with_piston_pump"]}  # fmt: skip


def run(set_name="ned-r78m45"):
    p = cranksim.load_params(set_name).params
    return {
        "set": set_name,
        "a_warm_cranking": case(p, 245.0, 22.0, heat_for=5.0),
        "b_cold_cranking": case(p, 160.0, -19.0, heat_for=5.0),
        "c_cold_idle": [case(p, rpm, -25.0, heat_for=60.0) for rpm in (600.0, 700.0, 800.0)],
        "d_hot_motored": [case(p, rpm, 90.0) for rpm in (1000.0, 2000.0, 3000.0)],
        "e_decay": decay(p),
    }


def _row(label, g):
    return f"  {label:<26}" + "".join(f"{g[k]:9.2f}" for k in GROUPS)


def report(res):
    print(f"set {res['set']}; cycle-mean torques [N m] at constant speed")
    print("  " + " " * 26 + "".join(f"{k[:9]:>9}" for k in GROUPS))
    cases = [res["a_warm_cranking"], res["b_cold_cranking"], *res["c_cold_idle"]]
    cases += res["d_hot_motored"]
    for c in cases:
        print(f"-- {c['oil_C']:+.0f} C, {c['rpm']:.0f} rpm")
        print(_row("thesis laws (0.3)", c["thesis_laws"]))
        print(_row("new laws, soak film", c["soak_film"]))
        print(_row("  without shear thinning", c["soak_film_no_thinning"]))
        for name, g in c["variants"].items():
            print(_row("  " + name, g))
        if "heated_film" in c:
            h = c["heated_film"]
            films = ", ".join(f"{k} {v:.1f}" for k, v in h["films_C"].items())
            print(_row(f"  film after {c['heated_for_s']:.0f} s", h) + f"   films C: {films}")
            hp = c["heated_film_and_piston"]
            print(
                _row("   + piston, pump heated", hp)
                + f"   piston {hp['piston_C']:.1f} C, pump film {hp['pump_film_C']:.1f} C"
            )
        cr = c["correlations"]
        print(f"  SH {cr['SH']:.2f} ({cr['SH_fmep_bar']:.2f} bar; without gas loading "
              f"{cr['SH_without_gas_loading']:.2f}), PNH {cr['PNH']:.2f}")  # fmt: skip
    d = res["e_decay"]
    print(f"-- decay after a {d['soak_C']:+.0f} C soak at {d['rpm']:.0f} rpm")
    for t, row in d["rows"].items():
        films = ", ".join(f"{k} {v:.1f}" for k, v in row["films_C"].items())
        print(f"  t = {t:4.1f} s: total {row['total']:7.2f} (bearings {row['bearings']:6.2f}); "
              f"with piston and pump heated {row['total_with_piston_pump']:7.2f} (skirt "
              f"{row['skirt_heated']:6.2f}, pump {row['pump_heated']:5.2f})   films C: {films}, "
              f"piston {row['piston_C']:.1f}, pump {row['pump_film_C']:.1f}")  # fmt: skip
    print(f"  friction(10 s) / friction(0.5 s) = {d['ratio_10s_over_0p5s']:.3f} (bearing films); "
          f"{d['ratio_with_piston_pump']:.3f} (with piston and pump)")  # fmt: skip


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if a != "--json"]
    result = run(*args)
    if "--json" in sys.argv:
        print(json.dumps(result, indent=1, default=float))
    else:
        report(result)
