"""Injection, ignition and heat release inside the compiled first-law gas (issue 11).

The physics functions (Wiebe, delays, glow plug) have their own tests in tests/physics; these
check the coupling in :func:`cranksim.model.cylinder_gas._first_law_advance`: the heat the
gas receives over a cycle is the Wiebe integral of the fuel heat, the governor's law, the
ignition event and the misfire count.
"""

from __future__ import annotations

import math

import numba
import numpy as np
import pytest

from cranksim.model import cylinder_gas as cg
from cranksim.model.operating import operating_point
from cranksim.model.start_aids import start_gas
from cranksim.model.system import build_system
from cranksim.params.loader import apply_overrides, load_params
from cranksim.physics.combustion import (
    STOICHIOMETRIC_AIR_FUEL_RATIO,
    burnable_fuel,
    wiebe_burned_fraction,
)

C0 = 273.15


def _engine(temperature_c, overrides=()):
    p = apply_overrides(load_params("ned-r78m45"), dict(overrides))
    op = operating_point(p, C0 + temperature_c)
    eng = build_system(op, 0.3).engine
    return eng._replace(gas=start_gas(op, eng.gas, -100.0)), op  # synchronised


def _cycle(eng, k, w=30.0, dt=5e-5):
    """Drive cylinder ``k`` at constant speed ``w`` [rad/s] from its IVC to its EVO; return
    the (cycle angle, state) after each step."""
    gas = eng.gas
    theta = eng.ivc + eng.phases[k] + 1e-6
    cg._first_law_advance(gas, eng, theta - w * dt, w, theta, w, dt)
    out = []
    while (theta + w * dt - eng.phases[k]) % (4 * math.pi) < eng.evo - 1e-3:
        cg._first_law_advance(gas, eng, theta, w, theta + w * dt, w, dt)
        theta += w * dt
        out.append(((theta - eng.phases[k]) % (4 * math.pi), gas.state[k].copy()))
    return out


def test_heat_released_in_a_cycle_is_the_wiebe_integral_of_the_fuel_heat():
    # Reference: Q = m_b LHV eta x_b(theta_EVO) (Wiebe 1970, Heywood eq 9.23) with m_b the
    # fuel the governor injected, limited to what the trapped air can burn (Heywood 3.3),
    # and the ignition angle the model found; the trapezoid of the rate over 0.09 deg steps
    # matches the closed form to 2e-5: the step in which the ignition is found releases
    # nothing (the rate is evaluated before the ignition is known), at most the Wiebe
    # fraction burned over one step, 1 - exp(-a (1.571e-3 / 1.047)^2) = 1.56e-5 (m = 1); the
    # rest is the trapezoid's, second order in the step. Measured: 1.6e-5 (the ignition late
    # in its step), 0.5e-5 before the gas's Heun stages moved the ignition angle.
    eng, op = _engine(20.0, {"start.aid": "glow_plugs"})  # the plug makes it ignite surely
    k = 1
    states = _cycle(eng, k)
    c_end, s = states[-1]
    assert s["fires"] == 1 and s["misfires"] == 0
    fuel = eng.gas.fuel
    burned = burnable_fuel(s["fuel"], s["air"], STOICHIOMETRIC_AIR_FUEL_RATIO)
    expected = (
        burned
        * fuel.heat_per_kg
        * wiebe_burned_fraction(c_end, s["ignition_angle"], fuel.burn_duration, fuel.wiebe_a,
                                fuel.wiebe_m)
    )  # fmt: skip
    assert s["fuel_heat"] == pytest.approx(expected, rel=2e-5)
    # below idle speed the governor injects the full start quantity (start.fuel_per_stroke)
    st = op.params.start
    assert s["fuel"] == pytest.approx(st.fuel_per_stroke * st.fuel_density, rel=1e-12)
    # the trapped air at +20 C (592 mg) burns only 40.8 mg of the 50.1 mg: a rich start
    assert s["air"] == pytest.approx(
        eng.ambient_pressure * eng.ivc_volume / (287.0 * 293.15), rel=5e-3
    )
    assert burned < s["fuel"]
    # it ignites after the start of injection, inside the window
    assert eng.gas.injection_start < s["ignition_angle"] < eng.gas.ignition_end


def test_combustion_heats_the_gas_the_motored_cycle_does_not():
    # first law: the heat released raises the expansion temperature far above the motored
    # cycle's at the same angle (which has only lost heat to the walls)
    burned, _ = _engine(20.0, {"start.aid": "glow_plugs"})
    p = load_params("ned-r78m45")
    motored = build_system(operating_point(p, C0 + 20.0), 0.3).engine
    a = dict((round(c, 3), s["temperature"]) for c, s in _cycle(burned, 1))
    b = dict((round(c, 3), s["temperature"]) for c, s in _cycle(motored, 1))
    c = min(a, key=lambda x: abs(x - (2 * math.pi + 0.5)))  # about 29 deg ATDC
    assert a[c] > b[c] + 500.0


@numba.njit(cache=True)
def _governed(fuel, w, theta=1e3):
    return cg.injected_fuel(fuel, w, theta)


@pytest.mark.parametrize("fraction, share", [(0.5, 1.0), (1.0, 1.0), (1.05, 0.5), (1.2, 0.0)])
def test_governor_is_a_proportional_band_above_idle(fraction, share):
    # the law of start.governor_band (0.1): full fuel up to idle, linear to zero at 1.1 idle
    eng, op = _engine(20.0)
    fuel = eng.gas.fuel
    w = op.params.start.idle_speed * fraction
    assert _governed(fuel, w) == pytest.approx(share * fuel.fuel_mass, rel=1e-12)
    # before the ECU has synchronised (cylinder-1 angle below its enable_angle) nothing
    assert _governed(fuel, w, float(fuel.ecu[0]["enable_angle"]) - 1e-9) == 0.0


def test_a_cold_charge_misfires_every_injection():
    # at -20 C the compression temperature (about 600 K at 30 rpm drive) gives a Wolfer delay
    # far longer than the window (docs/start_physics_sources.md, section 3): the fuel of the
    # cycle is counted as a misfire and releases no heat
    eng, _ = _engine(-20.0)
    k = 1
    s = _cycle(eng, k)[-1][1]
    assert s["fuel"] > 0.0
    assert s["fires"] == 0 and s["misfires"] == 1 and s["fuel_heat"] == 0.0
    assert s["ignition_integral"] < 1.0


def test_motored_gas_injects_nothing():
    # NoFuel (every cranking run): no fuel, no heat, no counts -- the thesis's engine
    p = load_params("ned-r78m45")
    eng = build_system(operating_point(p, C0 + 20.0), 0.3).engine
    s = _cycle(eng, 1)[-1][1]
    assert s["fuel"] == 0.0 and s["fuel_heat"] == 0.0 and s["fires"] == 0 == s["misfires"]
    assert isinstance(eng.gas.fuel, cg.NoFuel)
    assert np.all(eng.gas.state["ignition_angle"] == -1.0)


def test_a_trimmed_injection_below_the_threshold_is_not_a_misfire():
    # issue 23: the governor trims the injection towards zero near its cut speed; a cycle of a
    # fraction of a milligram that does not ignite is not counted (cg.MISFIRE_MIN_FUEL, 1 mg),
    # one of 1 mg or more is. The same cold charge as above, driven at the same speed: only
    # the governor's quantity differs (a smaller start quantity stands for the trimmed one).
    rho = load_params("ned-r78m45").params.start.fuel_density  # fuel_per_stroke is a volume
    small = 0.5 * cg.MISFIRE_MIN_FUEL / rho  # 0.5 mg as a volume [m^3]
    eng, _ = _engine(-20.0, {"start.fuel_per_stroke": small})
    s = _cycle(eng, 1)[-1][1]
    assert 0.0 < s["fuel"] < cg.MISFIRE_MIN_FUEL
    assert s["fires"] == 0 and s["ignition_integral"] < 1.0  # unignited, as the full one
    assert s["misfires"] == 0
    eng, _ = _engine(-20.0, {"start.fuel_per_stroke": 4 * small})  # 2 mg
    s = _cycle(eng, 1)[-1][1]
    assert s["fuel"] >= cg.MISFIRE_MIN_FUEL and s["fires"] == 0 and s["misfires"] == 1
