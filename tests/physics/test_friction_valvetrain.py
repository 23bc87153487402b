"""Tests of the cam/flat-follower friction (boundary regime at the valve-spring load)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import integrate

from cranksim.physics import friction_valvetrain as v
from cranksim.physics import valvetrain as vt

# the set's estimated spring (ned-r78m45 valve_torque_coefficients source): 200 N, 25 N/mm,
# 8 mm lift, 110 deg cam event, base radius 18 mm; f = 0.1
SPRING = dict(max_lift=8e-3, preload=200.0, rate=25e3)
DUR = np.deg2rad(110.0)
RB = 0.018


def test_lift_is_the_plain_python_energy_sine_law():
    # the compiled lift equals valvetrain.valve_lift_profile (a separate implementation of
    # the same law) to round-off; closed valve outside the event
    x = np.linspace(0.0, 1.0, 101)
    h_ref, _ = vt.valve_lift_profile(x, 8e-3, 200.0, 25e3, "energy-sine")
    np.testing.assert_allclose(v.energy_sine_lift(x, **SPRING), h_ref, rtol=1e-13, atol=1e-18)
    assert v.energy_sine_lift(-0.1, **SPRING) == 0.0 and v.energy_sine_lift(1.2, **SPRING) == 0.0


def test_friction_work_per_cam_revolution():
    # work of one lobe over a cam revolution = f int F (r_b + h) dphi over the event plus
    # f F_base r_b over the base circle; the reference integrates the plain-Python lift by
    # Simpson's rule (tol 1e-6). Value: 1.3600 J at f = 0.1 (Winer et al. 1986 measured
    # 1.75-3.9 J per revolution for flat lifters of a heavier pushrod valve train)
    phi = np.linspace(0.0, 2 * np.pi, 400001)
    t = v.flat_follower_friction_torque(phi, DUR, 10.0, **SPRING, base_radius=RB,
                                        coefficient=0.1, base_load=15.0)  # fmt: skip
    work = integrate.simpson(t, x=phi)
    x = np.linspace(0.0, 1.0, 200001)
    h, _ = vt.valve_lift_profile(x, 8e-3, 200.0, 25e3, "energy-sine")
    event = 0.1 * integrate.simpson((200.0 + 25e3 * h) * (RB + h), x=x * DUR)
    base = 0.1 * 15.0 * RB * (2 * np.pi - DUR)
    assert work == pytest.approx(event + base, rel=1e-5)
    assert event == pytest.approx(1.3600, abs=1e-4)


def test_crank_referral_keeps_the_work():
    # over a 4-stroke cycle (4 pi of crank) the crank-side work equals the cam-side work of one
    # cam revolution: T_crank = T_cam / 2 at twice the angle (tol 1e-5)
    th = np.linspace(0.0, 4 * np.pi, 400001)
    tc = v.cam_friction_torque_at_crank(th, 1.0, 2 * DUR, 20.0, **SPRING, base_radius=RB,
                                        coefficient=0.1, base_load=0.0)  # fmt: skip
    phi = np.linspace(0.0, 2 * np.pi, 400001)
    t = v.flat_follower_friction_torque(phi, DUR, 10.0, **SPRING, base_radius=RB,
                                        coefficient=0.1, base_load=0.0)  # fmt: skip
    assert integrate.simpson(tc, x=th) == pytest.approx(integrate.simpson(t, x=phi), rel=1e-5)


def test_sign_nose_value_and_arrays():
    # nose: f (F_0 + k h_max)(r_b + h_max) = 0.1 * 400 * 0.026 = 1.04 N m; odd in the speed
    nose = v.flat_follower_friction_torque(DUR / 2, DUR, 10.0, **SPRING, base_radius=RB,
                                           coefficient=0.1, base_load=0.0)  # fmt: skip
    assert nose == pytest.approx(1.04, rel=1e-12)
    back = v.flat_follower_friction_torque(DUR / 2, DUR, -10.0, **SPRING, base_radius=RB,
                                           coefficient=0.1, base_load=0.0)  # fmt: skip
    assert back == -nose
    th = np.array([-1.0, 0.0, 0.5, 2.0, 7.0, 12.0])
    arr = v.cam_friction_torque_at_crank(th, 0.3, 2 * DUR, 20.0, 8e-3, 200.0, 25e3, RB, 0.1, 5.0)
    scal = [
        v.cam_friction_torque_at_crank(float(a), 0.3, 2 * DUR, 20.0, 8e-3, 200.0, 25e3, RB,
                                       0.1, 5.0)
        for a in th
    ]  # fmt: skip
    np.testing.assert_array_equal(arr, scal)


def test_spring_torque_is_the_lift_law_derivative_and_conservative():
    # the spring's crank torque F dh/dphi_crank of valvetrain.valve_lift_profile (a separate
    # plain-Python lift with dh/dx) at 200 N, 25 N/mm: the closed form E_max (pi/D) sin(2 pi x)
    # to round-off (1e-12 relative); its work over the event is zero (Simpson, 1e-9 of the
    # positive half's work); the friction is cam_friction_torque_at_crank exactly
    d_crank = 2 * DUR
    th = np.linspace(0.0, d_crank, 20001)
    spring, friction = v.flat_follower_torques_at_crank(th, 0.0, d_crank, 20.0, **SPRING,
                                                        base_radius=RB, coefficient=0.1,
                                                        base_load=0.0)  # fmt: skip
    x = th / d_crank
    h, dh_dx = vt.valve_lift_profile(x, 8e-3, 200.0, 25e3, "energy-sine")
    reference = (200.0 + 25e3 * h) * dh_dx / d_crank  # F dh/dtheta_crank
    np.testing.assert_allclose(spring, reference, rtol=1e-12, atol=1e-12)
    half = integrate.simpson(np.maximum(spring, 0.0), x=th)
    assert abs(integrate.simpson(spring, x=th)) < 1e-9 * half
    f_ref = v.cam_friction_torque_at_crank(th, 0.0, d_crank, 20.0, **SPRING, base_radius=RB,
                                           coefficient=0.1, base_load=0.0)  # fmt: skip
    np.testing.assert_allclose(friction, f_ref, rtol=1e-13)
    # outside the event: no spring torque, the base-circle load's friction only
    s, fr = v.flat_follower_torques_at_crank(d_crank + 0.5, 0.0, d_crank, -20.0, **SPRING,
                                             base_radius=RB, coefficient=0.1,
                                             base_load=50.0)  # fmt: skip
    assert s == 0.0 and fr == pytest.approx(-0.5 * 0.1 * 50.0 * RB, rel=1e-15)
