"""Tests of the lumped film-temperature balance against analytic solutions.

Reference: the adiabatic Couette film. A film of thickness h sheared at speed U, with no heat
conducted away, heats by its own dissipation: rho c h dT/dt = mu(T) U**2 / h. For an
exponential viscosity mu0 exp(-beta (T - T0)) the solution is T = T0 + ln(1 + a beta t) / beta
with a = mu0 U**2 / (rho c h**2); for the Vogel law A exp(B / (T - T_inf)) the time to reach T is
t = [Phi(T - T_inf) - Phi(T0 - T_inf)] / k with Phi(x) = x exp(-B/x) - B E1(B/x) and
k = A U**2 / (rho c h**2) (d Phi / dx = exp(-B/x)). Both are derived by separation of variables.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import special

from cranksim.physics import film_temperature as ft
from cranksim.physics import oil

# a D5 main-bearing film at 200 rpm: U = 0.68 m/s, h = 15.5 um; oil rho c = 850 * 2000
U, H, AREA, RHO_C = 0.68, 15.5e-6, 4.084e-3, 1.7e6
CAP = RHO_C * H * AREA  # heat capacity of the film alone [J/K]
VOGEL = (3.377e-5, 1354.9, 125.25)  # the set's 0W-30


def _integrate(mu_of_t, t0, t_end, n, conductance=0.0, metal=253.15):
    """March the film with film_temperature_step, the Couette power re-evaluated each step."""
    dt = t_end / n
    temp = t0
    for _ in range(n):
        power = ft.couette_shear_power(mu_of_t(temp), U, H, AREA)
        temp = ft.film_temperature_step(temp, power, metal, CAP, conductance, dt)
    return temp


def test_adiabatic_couette_exponential_viscosity():
    # mu0 = 1 Pa s at T0 = 253.15 K, beta = 0.04 /K: a = 1 * 0.4624 / (1.7e6 * 2.4025e-10)
    # = 1132.2 K/s; at t = 0.05 s: T = T0 + ln(1 + 0.04 * 1132.2 * 0.05) / 0.04 = T0 + 29.576 K
    t0, beta, mu0 = 253.15, 0.04, 1.0
    a = mu0 * U**2 / (RHO_C * H**2)
    t_end = 0.05
    exact = t0 + np.log1p(a * beta * t_end) / beta
    assert exact - t0 == pytest.approx(29.576, abs=0.001)

    def mu(temp):
        return mu0 * np.exp(-beta * (temp - t0))

    coarse = _integrate(mu, t0, t_end, 2000)
    fine = _integrate(mu, t0, t_end, 4000)
    # first order in dt: the error halves with the step (ratio 2 +- 5 %), 0.01 K at 4000 steps
    assert abs(fine - exact) < 0.01
    assert (coarse - exact) / (fine - exact) == pytest.approx(2.0, rel=0.05)


def test_adiabatic_couette_vogel_viscosity():
    # the 0W-30 film from -20 C: time to reach +10 C by the E1 solution, then the marched
    # temperature at that time (tol 0.02 K with 4000 steps)
    a_v, b_v, t_inf = VOGEL
    k = a_v * U**2 / (RHO_C * H**2)

    def phi(x):
        return x * np.exp(-b_v / x) - b_v * special.exp1(b_v / x)

    t0, t1 = 253.15, 283.15
    t_end = (phi(t1 - t_inf) - phi(t0 - t_inf)) / k
    assert 0.005 < t_end < 0.1  # a few tens of milliseconds: a bare film heats fast

    def mu(temp):
        return oil.vogel_viscosity(temp, *VOGEL)

    assert _integrate(mu, t0, t_end, 4000) == pytest.approx(t1, abs=0.02)


def test_step_is_exact_for_a_constant_power():
    # T(t) = T_eq + (T0 - T_eq) exp(-G t / C), T_eq = T_m + P / G (tol 1e-12 K)
    c, g, p, tm = 55.8, 29.2, 600.0, 253.15
    for dt in (1e-3, 0.1, 1.0, 30.0):
        exact = tm + p / g + (253.15 - tm - p / g) * np.exp(-g * dt / c)
        assert ft.film_temperature_step(253.15, p, tm, c, g, dt) == pytest.approx(exact, abs=1e-12)
    # composition: two half steps are one step (the exact flow of a linear ODE)
    half = ft.film_temperature_step(253.15, p, tm, c, g, 0.5)
    assert ft.film_temperature_step(half, p, tm, c, g, 0.5) == pytest.approx(
        ft.film_temperature_step(253.15, p, tm, c, g, 1.0), abs=1e-12
    )
    # steady state: no change at T_eq; the adiabatic limit is T + P dt / C, continuous in G
    assert ft.film_temperature_step(tm + p / g, p, tm, c, g, 5.0) == pytest.approx(tm + p / g)
    assert ft.film_temperature_step(253.15, p, tm, c, 0.0, 0.5) == 253.15 + p * 0.5 / c
    assert ft.film_temperature_step(253.15, p, tm, c, 1e-9, 0.5) == pytest.approx(
        253.15 + p * 0.5 / c, rel=1e-12
    )


def test_rate_and_lumped_parameters():
    # rate: (P - G (T - T_m)) / C; capacity and conductance hand values (docstrings)
    assert ft.film_temperature_rate(273.15, 600.0, 253.15, 55.8, 29.2) == pytest.approx(
        16.0 / 55.8, rel=1e-12
    )
    area = 2 * np.pi * 0.0325 * 0.02
    assert ft.bearing_film_capacity(0.0325, 0.02, 3.8e-3, 3.6e6) == pytest.approx(
        area * 3.8e-3 * 3.6e6, rel=1e-14
    )
    assert ft.bearing_film_conductance(0.0325, 0.02, 1.8e-3, 45.0, 1e4) == pytest.approx(
        area / 1.4e-4, rel=1e-12
    )
    # Couette: shear stress mu U / h times U A
    assert ft.couette_shear_power(0.1, U, H, AREA) == pytest.approx(0.1 * U / H * U * AREA)


def test_float_and_array_identical():
    temp = np.array([253.15, 260.0, 300.0, 350.0])
    for func in (
        lambda t: ft.film_temperature_step(t, 500.0, 253.15, 55.8, 29.2, 0.01),
        lambda t: ft.film_temperature_rate(t, 500.0, 253.15, 55.8, 29.2),
        lambda t: ft.couette_shear_power(oil.vogel_viscosity(t, *VOGEL), U, H, AREA),
    ):
        arr = func(temp)
        assert isinstance(arr, np.ndarray)
        np.testing.assert_array_equal(arr, [func(float(t)) for t in temp])


def test_couette_effective_viscosity_is_the_harmonic_mean_across_the_gap():
    # uniform shear stress: mu_eff = 1 / int_0^1 dz / mu(z) with ln mu linear across the gap,
    # mu(z) = mu_1 (mu_2 / mu_1)**z (quadrature, 1e-12); equal walls give the wall value
    from scipy.integrate import quad

    for m1, m2 in ((2.0, 0.9), (0.05, 0.3), (1.0, 1.0 + 1e-12)):
        inv = quad(lambda z, a=m1, b=m2: 1.0 / (a * (b / a) ** z), 0.0, 1.0, epsabs=1e-15)[0]
        assert ft.couette_effective_viscosity(m1, m2) == pytest.approx(1.0 / inv, rel=1e-12)
    assert ft.couette_effective_viscosity(1.3, 1.3) == 1.3
    arr = ft.couette_effective_viscosity(np.array([2.0, 1.3]), np.array([0.9, 1.3]))
    assert arr[1] == 1.3 and arr[0] == ft.couette_effective_viscosity(2.0, 0.9)
