"""Tests of the journal-bearing friction laws (thesis eqs. 4.18-4.20, short-bearing eccentricity,
asperity contact, clearance against temperature).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import integrate

from cranksim.physics import friction_bearings as f
from cranksim.physics import lubrication as lub
from tests.physics.test_lubrication import exact_f

MU_20C = 0.144  # 5W-30 at +20 C [Pa s] (engineering_estimates.md)


def test_petroff_hand_value():
    # 2 pi * 0.144 * 21 = 19.000352; 0.0325**3 = 3.4328125e-5; * 0.02 / 25e-6 = * 800:
    # 19.000352 * 3.4328125e-5 * 800 = 0.521797 N m; tol 1e-6 relative
    t = f.bearing_friction_torque(21.0, 0.144, 0.0325, 0.02, 25e-6)
    assert t == pytest.approx(0.521797, rel=1e-6)
    assert f.bearing_friction_torque(-21.0, 0.144, 0.0325, 0.02, 25e-6) == pytest.approx(-t)


def test_petroff_engine_total_matches_estimate():
    # engineering_estimates.md: 6 mains D65/L20/c25 um + 5 big ends D50/L18/c20 um, 5W-30 at
    # +20 C, 200 rpm: 4.4 N m  (tol 2 %, the table value is rounded to 2 digits)
    w = 200 * 2 * np.pi / 60
    mains = 6 * f.bearing_friction_torque(w, MU_20C, 0.0325, 0.020, 25e-6)
    ends = 5 * f.bearing_friction_torque(w, MU_20C, 0.025, 0.018, 20e-6)
    assert mains + ends == pytest.approx(4.4, rel=0.02)


def test_eccentric_bearing():
    args = (21.0, 0.144, 0.0325, 0.02, 25e-6)
    # eccentricity zero -> Petroff (eq. 4.19), any load; tol 1e-15
    assert f.bearing_friction_torque_eccentric(*args, 5000.0, 0.0) == pytest.approx(
        f.bearing_friction_torque(*args), rel=1e-15
    )
    # eps = 5 um (0.2 c): 1000 * 5e-6 / 2 + 0.521797 / sqrt(1 - 0.04)
    # = 0.0025 + 0.532557 = 0.535057 N m; tol 1e-6
    assert f.bearing_friction_torque_eccentric(*args, 1000.0, 5e-6) == pytest.approx(
        0.535057, rel=1e-6
    )
    # odd in the speed
    assert f.bearing_friction_torque_eccentric(
        -21.0, 0.144, 0.0325, 0.02, 25e-6, 1000.0, 5e-6
    ) == pytest.approx(-0.535057, rel=1e-6)
    # eccentricity at/over the clearance stays finite
    assert np.isfinite(f.bearing_friction_torque_eccentric(*args, 1000.0, 30e-6))


def test_mixed_bearing():
    # 0.1 * 0.0325 * 2000 = 6.5 N m; sign follows omega; magnitude of the force
    assert f.bearing_mixed_friction_torque(0.1, 0.0325, 2000.0) == pytest.approx(6.5, rel=1e-15)
    assert f.bearing_mixed_friction_torque(0.1, 0.0325, -2000.0) == pytest.approx(6.5, rel=1e-15)
    assert f.bearing_mixed_friction_torque(0.1, 0.0325, 2000.0, -3.0) == pytest.approx(-6.5)


# ---- loaded journal bearings, clearance vs temperature -------------------------------------

BRG = (21.0, MU_20C, 0.0325, 0.020, 25e-6)  # omega, mu, r_b, L_b, c_r of a D5 main bearing


def test_loaded_bearing_zero_load_is_petroff():
    # eps -> 0 gives eq. 4.19 exactly (tol 1e-15)
    assert f.bearing_friction_torque_loaded(*BRG, 0.0) == pytest.approx(
        f.bearing_friction_torque(*BRG), rel=1e-15
    )


def test_short_bearing_small_load_linear_limit():
    # small eps: load number = pi eps / 4 (1 + 2.31 eps**2 + ...), so eps = 4 W c**2 /
    # (pi mu U L**3) with U = omega r_b; W = 0.01 N gives eps = 1.0e-5 (tol 1e-8 relative: the
    # next term is 2.3e-10)
    w, mu, rb, lb, c = BRG
    eps = f.short_bearing_eccentricity_ratio(0.01, w, mu, rb, lb, c)
    assert eps == pytest.approx(0.04 * c**2 / (np.pi * mu * w * rb * lb**3), rel=1e-8)


def test_short_bearing_eccentricity_solves_load_equation():
    # round trip through the Ocvirk load capacity for loads 1 N .. 100 kN; tol 1e-5 (two
    # Newton steps: 2e-6 relative in 1 - eps, times d ln W / d ln(1 - eps) <= 4 here)
    w, mu, rb, lb, c = BRG
    load = np.geomspace(1.0, 1e5, 41)
    eps = f.short_bearing_eccentricity_ratio(load, w, mu, rb, lb, c)
    target = load * c**2 / (mu * w * rb * lb**3)
    np.testing.assert_allclose(f.short_bearing_load_number(eps), target, rtol=1e-5)
    assert np.all(np.diff(eps) > 0) and eps[-1] < 1
    # torque grows with the load, never below Petroff; sign follows omega
    t = f.bearing_friction_torque_loaded(w, mu, rb, lb, c, load)
    assert np.all(t >= f.bearing_friction_torque(*BRG)) and np.all(np.diff(t) > 0)
    assert f.bearing_friction_torque_loaded(-w, mu, rb, lb, c, 5e3) == pytest.approx(
        -f.bearing_friction_torque_loaded(w, mu, rb, lb, c, 5e3), rel=1e-12
    )
    # at rest under load: eps at its cap, torque zero (no NaN)
    assert f.bearing_friction_torque_loaded(0.0, mu, rb, lb, c, 5e3) == 0.0


def test_short_bearing_eccentricity_against_a_root_finder():
    # the load equation solved by brentq (xtol 1e-17) for load numbers 1e-8 .. 1e6: the two
    # Newton steps from the explicit start are within 3e-7 in eps and 2e-6 relative in 1 - eps
    from scipy.optimize import brentq

    s = np.geomspace(1e-8, 1e6, 401)
    exact = np.array(
        [brentq(lambda e, t=t: f.short_bearing_load_number(e) - t, 0.0, 1 - 1e-15, xtol=1e-17)
         for t in s]
    )  # fmt: skip
    eps = f.short_bearing_eccentricity_ratio(s, 1.0, 1.0, 1.0, 1.0, 1.0)  # W c^2/(mu w r L^3)
    assert np.max(np.abs(eps - exact)) < 3e-7
    assert np.max(np.abs(eps - exact) / (1 - exact)) < 2e-6


def test_short_bearing_load_number_hand_value():
    # eps = 0.5: 0.5 sqrt(16 * 0.25 + pi**2 * 0.75) / (4 * 0.75**2) = 0.750381; tol 1e-6
    assert f.short_bearing_load_number(0.5) == pytest.approx(0.750381, rel=1e-6)


def test_clearance_at_temperature():
    # unchanged at the reference temperature or for equal expansion coefficients (tol 0)
    assert f.bearing_clearance_at_temperature(25e-6, 0.0325, 23e-6, 11.5e-6, 293.15, 293.15) == (
        25e-6
    )
    assert f.bearing_clearance_at_temperature(25e-6, 0.0325, 11.5e-6, 11.5e-6, 250.0, 293.15) == (
        25e-6
    )
    # aluminium bore on a steel journal, +20 C -> -19 C: 0.0325 * 11.5e-6 * 39 = 14.576 um less
    c = f.bearing_clearance_at_temperature(25e-6, 0.0325, 23e-6, 11.5e-6, 254.15, 293.15)
    assert c == pytest.approx(25e-6 - 14.57625e-6, rel=1e-12)


# ---- mixed lubrication: minimum film, Greenwood-Tripp asperity load -------------------------

C_MAIN = 15.5e-6  # D5 main bearing radial clearance (petrol sibling, docs)
SIGMA = 0.45e-6  # composite roughness journal 0.2 + shell 0.4 um
K_E = 2.7667e7  # K E* of steel on steel with 0.04 / 0.001 (test_lubrication.py)


def _asperity_load_by_quadrature(eps, f52):
    """W_a = K E* r L int F_5/2(h(psi) / sigma) cos(psi) dpsi with the exact gap c (1 - eps
    cos psi) (psi from the minimum film): no parabolic approximation, cosine kept."""

    def integrand(psi):
        lam = C_MAIN * (1.0 - eps * np.cos(psi)) / SIGMA
        return f52(lam) * np.cos(psi)

    val = integrate.quad(integrand, -np.pi / 2, np.pi / 2, limit=200, epsabs=1e-14)[0]
    return K_E * 0.0325 * 0.02 * val


def test_minimum_film():
    # c (1 - eps): 20 um, eps 0.9 -> 2 um; eps 0 -> the clearance (tol 1e-15)
    assert f.bearing_minimum_film(0.9, 20e-6) == pytest.approx(2e-6, rel=1e-12)
    assert f.bearing_minimum_film(0.0, 20e-6) == 20e-6


@pytest.mark.parametrize("eps", [0.95, 0.96, 0.97, 0.98])
def test_journal_asperity_load_against_the_arc_integral(eps):
    # the closed form (parabolic gap, cos psi = 1) against quadrature of the exact gap with the
    # same F_5/2 fit: within 3 % (Lambda_min 1.7 .. 0.69)
    closed = f.journal_asperity_load(eps, C_MAIN, SIGMA, 0.0325, 0.02, K_E)
    quad = _asperity_load_by_quadrature(eps, lambda x: lub.greenwood_tripp_f52(x))
    assert closed == pytest.approx(quad, rel=0.03)


@pytest.mark.parametrize("eps", [0.955, 0.97])
def test_journal_asperity_load_against_exact_greenwood_tripp(eps):
    # against the exact F_5/2 integral (test_lubrication.exact_f) over the exact gap: within
    # 15 % where the contact matters (Lambda_min 1.55 and 1.03; the fit is 4-9 % low there)
    closed = f.journal_asperity_load(eps, C_MAIN, SIGMA, 0.0325, 0.02, K_E)
    quad = _asperity_load_by_quadrature(eps, lambda x: exact_f(2.5, x))
    assert closed == pytest.approx(quad, rel=0.15)


def test_no_asperity_load_with_a_thick_film():
    # Lambda_min >= 4: none (eps 0.88 leaves 1.86 um = 4.13 sigma)
    assert f.journal_asperity_load(0.88, C_MAIN, SIGMA, 0.0325, 0.02, K_E) == 0.0
    # then the mixed torque is the hydrodynamic one of the loaded bearing (tol 0)
    args = (21.0, MU_20C, 0.0325, 0.02, C_MAIN, 3000.0)
    assert f.bearing_mixed_friction_torque_loaded(*args, SIGMA, K_E, 0.1) == (
        f.bearing_friction_torque_loaded(*args)
    )


def test_mixed_bearing_tends_to_boundary_friction_at_rest():
    # omega -> 0+: the journal settles on the shell (eps -> 1, Lambda_min -> 0) and the film
    # torque vanishes with the speed. Below the asperity load at Lambda_min = 0 (K E* r L
    # 4.4086e-5 4**7.304 B(1/2, 7.804) / sqrt(c / (2 sigma)) = 3.08 kN here) the asperities
    # carry the whole load: T -> f_b |W| r_b (thesis eq. 4.20); 2 kN, f_b 0.1: 6.5 N m (1 %)
    at_contact = f.journal_asperity_load(1.0, C_MAIN, SIGMA, 0.0325, 0.02, K_E)
    assert at_contact == pytest.approx(3077.0, rel=0.01)
    t = f.bearing_mixed_friction_torque_loaded(
        1e-4, MU_20C, 0.0325, 0.02, C_MAIN, 2000.0, SIGMA, K_E, 0.1
    )
    assert t == pytest.approx(f.bearing_mixed_friction_torque(0.1, 0.0325, 2000.0), rel=0.01)
    # above it the rigid one-way model leaves the rest to the film: f_b min(W, W_a(0)) r_b
    t5 = f.bearing_mixed_friction_torque_loaded(
        1e-8, MU_20C, 0.0325, 0.02, C_MAIN, 5000.0, SIGMA, K_E, 0.1
    )
    assert t5 == pytest.approx(0.1 * at_contact * 0.0325, rel=0.02)
    # odd in the speed, zero at rest
    assert f.bearing_mixed_friction_torque_loaded(
        -1e-4, MU_20C, 0.0325, 0.02, C_MAIN, 2000.0, SIGMA, K_E, 0.1
    ) == pytest.approx(-t, rel=1e-12)
    assert (
        f.bearing_mixed_friction_torque_loaded(
            0.0, MU_20C, 0.0325, 0.02, C_MAIN, 2000.0, SIGMA, K_E, 0.1
        )
        == 0.0
    )


def test_mixed_bearing_stribeck_curve():
    # at a fixed load the torque over the speed falls from the boundary value, passes a
    # minimum (mixed) and rises with the film (hydrodynamic): a Stribeck curve in the Hersey
    # number mu omega / P
    w = np.geomspace(1e-3, 1e3, 301)
    t = f.bearing_mixed_friction_torque_loaded(
        w, 0.008, 0.0325, 0.02, C_MAIN, 2000.0, SIGMA, K_E, 0.1
    )
    coeff = t / (2000.0 * 0.0325)
    i = np.argmin(coeff)
    assert 0 < i < len(w) - 1
    assert coeff[0] == pytest.approx(0.1, rel=0.02) and coeff[i] < 0.02
    # boundary plateau (f_b plus the vanishing film share, < 1e-4 above it), then falling
    # through the mixed regime to the minimum, rising with the film after it
    plateau = coeff < 0.0999
    first = np.argmax(plateau)
    assert np.all(coeff[:first] < 0.1 + 1e-4)
    assert np.all(np.diff(coeff[first : i + 1]) <= 0) and np.all(np.diff(coeff[i:]) >= 0)


def test_bearing_float_and_array_identical():
    th = np.array([-1.0, 0.0, 0.2, 1.5, np.pi, 4.0, 9.0])
    p = np.array([1e5, 4e6, 2e6, 3e5, 1e5, 1.5e5, 1e5])
    funcs = [
        lambda t, pc: f.bearing_friction_torque(t, MU_20C, 0.0325, 0.02, 25e-6),
        lambda t, pc: f.bearing_friction_torque_eccentric(
            t, MU_20C, 0.0325, 0.02, 25e-6, pc / 1e3, 5e-6
        ),
        lambda t, pc: f.bearing_mixed_friction_torque(0.1, 0.0325, pc / 1e3, t),
        lambda t, pc: f.bearing_friction_torque_loaded(
            t * 5, MU_20C, 0.0325, 0.02, 25e-6, pc / 1e3
        ),
        lambda t, pc: f.bearing_clearance_at_temperature(
            25e-6, 0.0325, 23e-6, 11.5e-6, pc / 1e4, 293.15
        ),
        lambda t, pc: f.journal_asperity_load(np.abs(t) / 10, C_MAIN, SIGMA, 0.0325, 0.02, K_E),
        lambda t, pc: f.bearing_mixed_friction_torque_loaded(
            t, 0.008, 0.0325, 0.02, C_MAIN, pc / 1e3, SIGMA, K_E, 0.1
        ),
    ]
    for func in funcs:
        arr = func(th, p)
        assert isinstance(arr, np.ndarray)
        scal = [func(float(a), float(b)) for a, b in zip(th, p, strict=True)]
        assert all(isinstance(s, float) for s in scal)
        np.testing.assert_array_equal(arr, scal)
