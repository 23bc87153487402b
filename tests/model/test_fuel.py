"""The spray's evaporation inside the compiled first-law gas (:mod:`cranksim.model.fuel`,
driven by :func:`cranksim.model.cylinder_gas._first_law_advance`), against the energy balance
of a closed charge done by hand, the d^2 law's closed form and the definition of the delay's
state.

A closed, adiabatic charge at constant volume (no heat transfer, no leak, no crevice; the
crank turning 1e-6 rad/s, so the volume does not change) with the start quantity's droplets
in it: the kernel's rate form ``(m cv_air + m_v cv_v) dT/dt = -mdot_v e(T)`` must end where
the first law puts it, ``m (u(T2) - u(T1)) + m_f e(T2) = 0`` with the air's internal energy
of Burcat's polynomials and ``e`` of :func:`cranksim.physics.evaporation.evaporation_energy`
(docs/start_physics_sources.md 8: about -80 K at a cranking TDC).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from cranksim.model import cylinder_gas as cg
from cranksim.model.operating import operating_point
from cranksim.model.start_aids import start_gas
from cranksim.model.system import build_system
from cranksim.params.loader import apply_overrides, load_params
from cranksim.physics.evaporation import (
    d2_evaporated_fraction,
    droplet_evaporation_constant,
    evaporation_energy,
    sauter_mean_diameter,
)
from cranksim.physics.heat_transfer import air_conductivity
from cranksim.physics.thermo import R_AIR, cp_air, gamma_air, u_air

CLOSED = {"models.heat_transfer": "none", "engine.blowby_area": 0.0, "engine.crevice_volume": 0.0}
WALLS = {"models.heat_transfer": "hohenberg"}  # the charge loses heat to the walls
C_START = 4.5  # [rad] cycle angle after IVC (3.60) and before the start of injection (6.1)


def _charge(t1: float = 650.0, m: float = 0.62e-3, fuel: float | None = None, **more):
    """A start's engine with cylinder 1 closed at C_START holding ``m`` [kg] of air (the
    charge trapped at -10 C) at ``t1`` [K] and a fresh spray of ``fuel`` [kg] (default the
    start quantity) at the start quantity's Sauter diameter."""
    p = apply_overrides(load_params("ned-r78m45"), {**CLOSED, **more})
    op = operating_point(p, 263.15)
    eng = build_system(op, 0.3).engine
    eng = eng._replace(gas=start_gas(op, eng.gas, -100.0))
    gas = eng.gas
    v, _, _ = cg._volume(eng, C_START)
    p1 = m * R_AIR * t1 / v
    s = gas.state[0]
    f = gas.fuel
    m_f = f.fuel_mass if fuel is None else fuel
    v_f = f.fuel_mass / f.fuel_density  # the start quantity's droplets
    smd = float(sauter_mean_diameter(f.injection_pressure_drop, m / v, v_f,
                                     f.spray_nozzle_constant))  # fmt: skip
    s["mass"], s["temperature"], s["closed"] = m, t1, 1.0
    s["p0"], s["v0"], s["theta0"] = p1, v, C_START
    s["gamma0"], s["k_theta"] = float(gamma_air(t1)), 0.0
    s["trapped"], s["air"], s["lost"] = m, m, 0.0
    s["fuel"], s["ignition_angle"] = m_f, -1.0
    s["droplet"], s["droplet_d0sq"], s["vapour"], s["dry_temperature"] = 1.0, smd**2, 0.0, t1
    return eng, m, m_f


def _run(eng, seconds: float, dt: float = 2e-5) -> None:
    w = 1e-6  # [rad/s]: the volume is constant to 1e-12
    theta = C_START
    for _ in range(int(round(seconds / dt))):
        cg._first_law_advance(eng.gas, eng, theta, w, theta + w * dt, w, dt)
        theta += w * dt


def test_a_closed_charge_cools_as_the_first_law_done_by_hand_says():
    eng, m, m_f = _charge()
    f = eng.gas.fuel
    t1 = 650.0
    _run(eng, 0.05)  # the droplets' lifetime is about 6 ms here
    s = eng.gas.state[0]
    assert s["droplet"] == 0.0 and s["vapour"] == pytest.approx(m_f, rel=1e-12)

    def balance(t2: float) -> float:
        e = evaporation_energy(t2, f.fuel_temperature, f.fuel_evaporation_temperature,
                               f.specific_gravity, f.fuel_vapour_cv,
                               f.fuel_vapour_gas_constant)  # fmt: skip
        return m * (float(u_air(t2)) - float(u_air(t1))) + m_f * float(e)

    t2 = brentq(balance, 300.0, t1)
    # Heun's second order at 20 us steps: 2 mK; the cooling itself is about 80 K
    assert s["temperature"] == pytest.approx(t2, abs=0.02)
    assert 50.0 < t1 - t2 < 120.0
    # the heat the charge gave the spray is booked for the audit: it equals the air's loss
    # of internal energy plus what warmed the vapour (the vapour's cv in the charge)
    assert s["evaporation_heat"] > m * (float(u_air(t1)) - float(u_air(t2)))


def test_the_delay_sees_the_charge_without_the_evaporation():
    # the charge without the spray, integrated beside the real one from the start of
    # injection, stays at 650 K in a closed adiabatic constant volume; the delay sees it
    eng, _, _ = _charge()
    _run(eng, 0.05)
    s = eng.gas.state[0]
    assert s["dry_temperature"] == pytest.approx(650.0, rel=1e-6)
    p_d, t_d = cg.delay_state(eng.gas.fuel, s, s["p0"], s["temperature"])
    p1 = s["mass"] * R_AIR * 650.0 / s["v0"]
    assert t_d == pytest.approx(650.0, rel=1e-4) and p_d == pytest.approx(p1, rel=1e-4)
    # with the share 0 the delay sees the cooled bulk
    eng0, _, _ = _charge(**{"start.delay_includes_evaporation": 0.0})
    _run(eng0, 0.05)
    s0 = eng0.gas.state[0]
    _, t0 = cg.delay_state(eng0.gas.fuel, s0, s0["p0"], s0["temperature"])
    assert t0 == s0["temperature"] < 600.0


def test_the_dry_charge_is_the_charge_without_the_spray_with_wall_heat():
    # with heat transfer the cooled charge loses less heat to the walls than the charge
    # without the spray would: the delay must see that charge, not the cooled one scaled
    # back. Against a run with start.evaporation = 'none' (the real charge without any
    # spray): within 0.05 K after 20 ms, against a cooling of about 90 K (the same equations;
    # the mass is the real charge's)
    wet, _, _ = _charge(**WALLS)
    dry, _, _ = _charge(**WALLS, **{"start.evaporation": "none"})
    _run(wet, 0.02)
    _run(dry, 0.02)
    s, s_dry = wet.gas.state[0], dry.gas.state[0]
    assert s_dry["temperature"] < 650.0 - 1.0  # it lost heat to the walls
    assert s["dry_temperature"] == pytest.approx(s_dry["temperature"], abs=0.05)
    assert s["temperature"] < s_dry["temperature"] - 50.0


def test_the_droplets_follow_the_d2_law():
    # a trace of fuel (1e-12 kg, in droplets of the start quantity's size) does not cool the
    # charge: K is constant and the kernel's
    # Euler step of d^2 is exact; the evaporated fraction is 1 - (1 - t / t_d)^(3/2)
    eng, m, m_f = _charge(fuel=1e-12)
    f = eng.gas.fuel
    ts = f.fuel_evaporation_temperature
    film = 0.5 * (650.0 + ts)
    k = float(droplet_evaporation_constant(650.0, ts, f.latent_heat, float(cp_air(film)),
                                           float(air_conductivity(film)),
                                           f.fuel_liquid_density))  # fmt: skip
    life = eng.gas.state[0]["droplet_d0sq"] / k
    _run(eng, 0.5 * life, dt=life / 500.0)
    x = eng.gas.state[0]["vapour"] / m_f
    assert x == pytest.approx(float(d2_evaporated_fraction(0.5 * life, life)), rel=1e-7)
    assert 1e-3 < life < 0.05  # milliseconds: shorter than the cranking delays


def test_the_spray_evaporates_from_the_start_of_injection_on():
    # A step that straddles the start of injection: the droplets evaporate over the part of
    # the step after it, not over the whole step (a first-order error in the step before
    # the fix). One step of 0.1 ms at 20 rad/s, a quarter of it before the start of
    # injection: the d^2 law's Euler step at the step's starting temperature, K(650 K) x
    # 0.75 dt / d0^2, to round-off (rel 1e-12).
    eng, m, _ = _charge()
    gas = eng.gas
    s = gas.state[0]
    s["fuel"], s["droplet"], s["vapour"], s["dry_temperature"] = 0.0, 0.0, 0.0, 0.0
    w, dt = 20.0, 1e-4
    c_a = gas.injection_start - 0.25 * w * dt
    theta_a = c_a + eng.phases[0]
    v_a, _, _ = cg._volume(eng, c_a)
    s["p0"], s["v0"], s["theta0"] = m * R_AIR * 650.0 / v_a, v_a, theta_a
    cg._first_law_advance(gas, eng, theta_a, w, theta_a + w * dt, w, dt)
    assert s["fuel"] == pytest.approx(gas.fuel.fuel_mass, rel=1e-12)  # the start quantity
    f = gas.fuel
    ts = f.fuel_evaporation_temperature
    film = 0.5 * (650.0 + ts)
    k = float(droplet_evaporation_constant(650.0, ts, f.latent_heat, float(cp_air(film)),
                                           float(air_conductivity(film)),
                                           f.fuel_liquid_density))  # fmt: skip
    y = 1.0 - k * 0.75 * dt / s["droplet_d0sq"]
    assert s["droplet"] == pytest.approx(y, rel=1e-12)
    assert s["vapour"] == pytest.approx(s["fuel"] * (1.0 - y**1.5), rel=1e-9)


def test_without_evaporation_nothing_cools():
    eng, _, _ = _charge(**{"start.evaporation": "none"})
    _run(eng, 0.02)
    s = eng.gas.state[0]
    assert s["vapour"] == 0.0 and s["evaporation_heat"] == 0.0
    assert s["temperature"] == pytest.approx(650.0, abs=1e-4)  # the 1e-8 of volume change


def test_the_motored_gas_has_no_spray():
    p = load_params("ned-r78m45")
    eng = build_system(operating_point(p, 293.15), 0.3).engine
    assert isinstance(eng.gas.fuel, cg.NoFuel)
    assert cg.spray_energy(eng.gas.fuel, 600.0) == (0.0, 0.0)
    state = np.zeros(1, dtype=cg.GAS_STATE_DTYPE)
    assert cg.delay_state(eng.gas.fuel, state[0], 1e6, 600.0) == (1e6, 600.0)
