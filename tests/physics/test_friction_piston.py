"""Tests of the piston-skirt friction laws (thesis eqs. 4.12 side force, 4.17 skirt) and the
mixed-regime skirt.
"""

from __future__ import annotations

import numpy as np
import pytest

from cranksim.physics import friction_piston as f
from cranksim.physics import kinematics as k

BORE = 0.081
R = 0.0466
L = 0.147
MU_20C = 0.144  # 5W-30 at +20 C [Pa s] (engineering_estimates.md)
P_ATM = 1.0e5
THETA = np.linspace(-2 * np.pi, 4 * np.pi, 3001)


def test_skirt_hand_value_and_symmetry():
    # 0.144 * (0.0466 * 20) / 20e-6 * (0.081 * 0.05) * 0.0466
    # = 6710.4 Pa * 4.05e-3 m2 * 0.0466 m = 1.2664538 N m; tol 1e-6 relative
    t = f.skirt_friction_torque(np.pi / 2, 20.0, 0.144, BORE, 0.05, 20e-6, R, L, 0.0)
    assert t == pytest.approx(1.2664538, rel=1e-6)
    ts = f.skirt_friction_torque(THETA, 20.0, 0.144, BORE, 0.05, 20e-6, R, L, 1e-3)
    assert np.all(ts >= 0)
    np.testing.assert_allclose(
        f.skirt_friction_torque(THETA, -20.0, 0.144, BORE, 0.05, 20e-6, R, L, 1e-3), -ts, rtol=1e-15
    )
    # zero at TDC (G = 0), tol 1e-20
    assert f.skirt_friction_torque(0.0, 20.0, 0.144, BORE, 0.05, 20e-6, R, L, 1e-3) == (
        pytest.approx(0.0, abs=1e-20)
    )


@pytest.mark.parametrize("delta", [0.0, 1e-3])
def test_skirt_torque_from_lever_equals_original(delta):
    # mu (r G w) / O_c * d L_s * r G from a precomputed G; tol 1e-12 relative
    ref = f.skirt_friction_torque(THETA, 20.0, 0.144, BORE, 0.05, 20e-6, R, L, delta)
    got = f.skirt_friction_torque_from_lever(
        k.g_lever(THETA, R, L, delta), 20.0, 0.144, BORE, 0.05, 20e-6, R
    )
    np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())
    # hand value at mid-stroke (G = 1): 1.2664538 N m (see test_skirt_hand_value_and_symmetry)
    assert f.skirt_friction_torque_from_lever(
        1.0, 20.0, 0.144, BORE, 0.05, 20e-6, R
    ) == pytest.approx(1.2664538, rel=1e-6)


def test_side_force_term_equals_thesis_thrust_term():
    # the third term of eq. 4.12 on its own, hand value: theta = pi/2, delta = 0, 11 bar, 1 kg,
    # eta = 0.1: axial 5152.997 + 0.0155759 * 400 = 5159.227 N, side force 5159.227 /
    # (0.1 + 2.9918073) = 1668.675 N, T = 0.1 * 0.0466 * 1668.675 = 7.77603 N m; tol 1e-5
    t = f.piston_side_force_friction_torque(
        20.0, 0.1, 1.1e6, 1e5, BORE, 1.0, R, 1.0, -0.0155759, 2.9918073
    )
    assert t == pytest.approx(7.77603, rel=1e-5)
    # with eta and G, G1, G3 of the thesis example (eta = 0.00801442), the thrust part of the
    # thesis example torque: 0.00801442 * 0.0466 * 1719.846 = 0.642318 N m (test above)
    t = f.piston_side_force_friction_torque(
        20.0, 0.00801442, 1.1e6, 1e5, BORE, 1.0, R, 1.0, -0.0155759, 2.9918073
    )
    assert t == pytest.approx(0.00801442 * R * 1719.846, rel=1e-5)
    assert f.piston_side_force_friction_torque(
        -20.0, 0.1, 1.1e6, 1e5, BORE, 1.0, R, 1.0, -0.0155759, 2.9918073
    ) == pytest.approx(-7.77603, rel=1e-5)


# ---- the mixed-regime skirt ---------------------------------------------------------------

G_MID = (1.0, -0.0155759, 2.9918073)  # G, G1, G3 at theta = pi/2, delta = 0 (kinematics)


def _skirt(theta_dot, p_cyl, g=G_MID, mu=MU_20C, clearance=20e-6, sigma=1e-6):
    return f.skirt_mixed_friction_torque(
        theta_dot, mu, p_cyl, P_ATM, BORE, 1.0, R, *g, 0.05, clearance, sigma, 0.1, 2.0
    )


def test_side_force_is_the_rod_force_component():
    # two-force rod: side = axial tan(beta) = axial / G3; hand value 5159.227 / 2.9918073
    # = 1724.452 N (tol 1e-6)
    assert f.piston_side_force(1.1e6, P_ATM, BORE, 1.0, *G_MID[1:], 20.0) == pytest.approx(
        1724.452, rel=1e-6
    )


def test_rod_force_is_the_hypotenuse_of_axial_and_side_forces():
    # the rod as a two-force member: |F_rod|**2 = F_ax**2 + N**2 with the side force N of
    # piston_side_force (tol 1e-12); the sign of the axial force (compression positive)
    axial = (1.1e6 - P_ATM) * np.pi * BORE**2 / 4 - 1.0 * G_MID[1] * 20.0**2
    side = f.piston_side_force(1.1e6, P_ATM, BORE, 1.0, *G_MID[1:], 20.0)
    rod = f.connecting_rod_force(1.1e6, P_ATM, BORE, 1.0, *G_MID[1:], 20.0)
    assert rod == pytest.approx(np.hypot(axial, side), rel=1e-12)
    assert f.connecting_rod_force(0.0, P_ATM, BORE, 1.0, *G_MID[1:], 20.0) < 0.0  # tension


def test_skirt_load_film_round_trip_with_the_slider_load():
    # h from the side force, then the fixed-incline slider load 0.1602 mu U L**2 b / h**2 with
    # b = d/2 gives the side force back (tol 1e-12)
    n, mu, u = 1500.0, 0.1, 0.64
    h = f.skirt_load_film_thickness(n, mu, u, BORE, 0.04, 1.0)
    assert 0.1602 * mu * u * 0.04**2 * (BORE / 2) / h**2 == pytest.approx(n, rel=1e-12)
    # capped at the clearance for light loads and at rest without load
    assert f.skirt_load_film_thickness(1.0, mu, u, BORE, 0.04, 30e-6) == 30e-6
    assert f.skirt_load_film_thickness(0.0, mu, u, BORE, 0.04, 30e-6) == 30e-6


def test_mixed_skirt_is_the_thesis_skirt_when_centred():
    # light load (film at the clearance): exactly thesis eq. 4.17 at any angle (tol 1e-12)
    theta = np.linspace(0.05, np.pi - 0.05, 50)
    g = k.g_lever(theta, R, L, 0.0)
    g1 = k.g1_accel(theta, R, L, 0.0)
    g3 = k.g3_thrust(theta, R, L, 0.0)
    t = _skirt(20.0, P_ATM, (g, g1, g3), sigma=1e-9)
    ref = f.skirt_friction_torque_from_lever(g, 20.0, MU_20C, BORE, 0.05, 20e-6, R)
    np.testing.assert_allclose(t, ref, rtol=1e-12)


def test_mixed_skirt_boundary_limit_and_sign():
    # theta_dot -> 0+: the load film vanishes, Lambda -> 0, T -> f_b N r |G| with the static
    # side force (inertia term ~ theta_dot**2 -> 0): 0.1 * (5152.997 / 2.9918073) * 0.0466
    n = (1.1e6 - P_ATM) * np.pi * BORE**2 / 4 / G_MID[2]
    assert _skirt(1e-9, 1.1e6) == pytest.approx(0.1 * n * R, rel=1e-6)
    # odd in the speed, dissipative
    assert _skirt(-20.0, 3e6) == pytest.approx(-_skirt(20.0, 3e6), rel=1e-14)
    assert _skirt(20.0, 3e6) > 0 and _skirt(0.0, 3e6) == 0.0
    # a heavier side force thins the film and raises the viscous part (sigma tiny: no boundary)
    assert _skirt(20.0, 6e6, sigma=1e-12) > _skirt(20.0, 1e5, sigma=1e-12)


def test_piston_float_and_array_identical():
    th = np.array([-1.0, 0.0, 0.2, 1.5, np.pi, 4.0, 9.0])
    p = np.array([1e5, 4e6, 2e6, 3e5, 1e5, 1.5e5, 1e5])

    def geo(t):
        return k.g_lever(t, R, L, 0.0), k.g1_accel(t, R, L, 0.0), k.g3_thrust(t, R, L, 0.0)

    funcs = [
        lambda t, pc: f.skirt_friction_torque(t, 20.0, MU_20C, BORE, 0.05, 2e-5, R, L, 1e-3),
        lambda t, pc: f.piston_side_force_friction_torque(
            20.0, 0.1, pc, P_ATM, BORE, 1.0, R, *geo(t)
        ),
        lambda t, pc: f.piston_side_force(pc, P_ATM, BORE, 1.0, *geo(t)[1:], 20.0),
        lambda t, pc: _skirt(20.0, pc, geo(t)),
    ]
    for func in funcs:
        arr = func(th, p)
        assert isinstance(arr, np.ndarray)
        scal = [func(float(a), float(b)) for a, b in zip(th, p, strict=True)]
        assert all(isinstance(s, float) for s in scal)
        np.testing.assert_allclose(arr, scal, rtol=1e-15, atol=0)
