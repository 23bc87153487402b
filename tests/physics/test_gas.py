"""Tests of the orifice flow and of the first law of the trapped cylinder gas."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from cranksim.physics import gas as g
from cranksim.physics import heat_transfer as ht
from cranksim.physics import kinematics as k
from cranksim.physics import thermo as th
from cranksim.physics import volumes
from tests.reference_models.motored_cycle import motored_cycle

R = th.R_AIR
GAMMA = 1.4
CV = R / (GAMMA - 1.0)  # 717.625 J/(kg K): constant-property air
CP = GAMMA * CV

# NED geometry (ned-r78m45.toml)
BORE, STROKE, ROD, CR = 0.081, 0.0932, 0.147, 18.0
IVC, EVO = 3.5954, 8.7266


def _rk4(f, y0, t0, t1, n):
    """Classical RK4 of dy/dt = f(t, y) on n equal steps; returns the final state."""
    y = np.array(y0, dtype=float)
    h = (t1 - t0) / n
    t = t0
    for _ in range(n):
        k1 = f(t, y)
        k2 = f(t + 0.5 * h, y + 0.5 * h * k1)
        k3 = f(t + 0.5 * h, y + 0.5 * h * k2)
        k4 = f(t + h, y + h * k3)
        y = y + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        t += h
    return y


# ---------------------------------------------------------------- orifice flow


def _isentropic_nozzle(cd, area, p0, t0, pt, gamma, r):
    """Throat flow from the isentropic relations (Mach number form), independent of psi."""
    pt = max(pt, p0 * (2.0 / (gamma + 1.0)) ** (gamma / (gamma - 1.0)))
    mach = np.sqrt(2.0 / (gamma - 1.0) * ((p0 / pt) ** ((gamma - 1.0) / gamma) - 1.0))
    t_throat = t0 / (1.0 + 0.5 * (gamma - 1.0) * mach**2)
    rho = pt / (r * t_throat)
    return cd * area * rho * mach * np.sqrt(gamma * r * t_throat)


def test_critical_ratio():
    # (2/2.4)^3.5 = 0.528282 (Heywood eq. C.9, gamma 1.4); tol 1e-6
    assert g.critical_pressure_ratio(1.4) == pytest.approx(0.528282, abs=1e-6)


def test_choked_flow_equals_analytic():
    # choked: Cd A p0 / sqrt(R T0) sqrt(gamma) (2/(gamma+1))^((gamma+1)/(2(gamma-1)))
    # = 0.7 * 1e-7 * 36e5 / sqrt(287.05 * 640) * 1.183216 * 0.578704 = 4.02578e-4 kg/s
    # (Heywood eq. C.9); tol 1e-12 relative for every downstream pressure below critical
    choked = 0.7 * 1e-7 * 36e5 / np.sqrt(R * 640.0) * np.sqrt(1.4) * (2 / 2.4) ** 3.0
    assert choked == pytest.approx(4.02578e-4, rel=1e-5)
    for p_down in (0.0, 1e5, 10e5, 0.528 * 36e5):
        mdot = g.orifice_mass_flow(0.7, 1e-7, 36e5, 640.0, p_down, 293.15, 1.4, R)
        assert mdot == pytest.approx(choked, rel=1e-12)


@pytest.mark.parametrize("ratio", [0.55, 0.6, 0.7, 0.8, 0.9, 0.95, 0.99, 0.9999])
def test_subsonic_flow_equals_isentropic_nozzle(ratio):
    # subsonic branch (Heywood eq. C.8) against the Mach-number form of the same isentropic
    # flow; tol 1e-10 relative
    p0, t0 = 20e5, 500.0
    mdot = g.orifice_mass_flow(0.8, 2e-7, p0, t0, ratio * p0, 293.15, GAMMA, R)
    ref = _isentropic_nozzle(0.8, 2e-7, p0, t0, ratio * p0, GAMMA, R)
    assert mdot == pytest.approx(ref, rel=1e-10)


def test_flow_continuous_at_critical_ratio_and_zero_at_equal_pressure():
    crit = g.critical_pressure_ratio(GAMMA)
    p0 = 20e5
    below = g.orifice_mass_flow(1.0, 1e-7, p0, 500.0, (crit - 1e-9) * p0, 300.0, GAMMA, R)
    above = g.orifice_mass_flow(1.0, 1e-7, p0, 500.0, (crit + 1e-9) * p0, 300.0, GAMMA, R)
    # the slope of psi is zero at the critical ratio (its maximum): difference ~ 1e-18 relative
    assert above == pytest.approx(below, rel=1e-12)
    assert g.orifice_mass_flow(1.0, 1e-7, p0, 500.0, p0, 300.0, GAMMA, R) == 0.0


def test_flow_direction_and_upstream_state():
    # reverse flow takes side 2 as upstream: same magnitude as the mirrored call; tol 1e-15
    fwd = g.orifice_mass_flow(0.7, 1e-7, 5e5, 293.15, 1e5, 400.0, GAMMA, R)
    rev = g.orifice_mass_flow(0.7, 1e-7, 1e5, 400.0, 5e5, 293.15, GAMMA, R)
    assert fwd > 0
    assert rev == pytest.approx(-fwd, rel=1e-15)
    # mass flow rises monotonically with the upstream pressure
    p1 = np.linspace(1.0e5, 40e5, 200)
    assert np.all(np.diff(g.orifice_mass_flow(0.7, 1e-7, p1, 500.0, 1e5, 293.0, GAMMA, R)) > 0)


def test_orifice_float_and_array_identical():
    p1 = np.array([0.5e5, 1e5, 1.5e5, 3e5, 36e5])
    arr = g.orifice_mass_flow(0.7, 1e-7, p1, 600.0, 1e5, 293.0, GAMMA, R)
    sc = [g.orifice_mass_flow(0.7, 1e-7, float(p), 600.0, 1e5, 293.0, GAMMA, R) for p in p1]
    assert all(isinstance(x, float) for x in sc)
    np.testing.assert_array_equal(arr, sc)


# ---------------------------------------------------------------- first law


def _rates_const(m, t, v, dvdt, q, mbb, vcr, tw):
    """closed_zone_rates with constant cp, cv (h = cp T, u = cv T)."""
    return g.closed_zone_rates(m, t, v, dvdt, q, mbb, vcr, tw, R, CV, CP * tw - CV * t)


def test_state_helpers_hand_values():
    # p = m R T / V: 5.8e-4 * 287.05 * 293.15 / 491.2e-6 = 99361.26 Pa; m_cr = p V_cr / (R T_w):
    # 36e5 * 1.2e-6 / (287.05 * 293.15) = 5.133769e-5 kg; tol 1e-6 relative
    assert g.gas_pressure(5.8e-4, 293.15, 491.2e-6) == pytest.approx(99361.26, rel=1e-6)
    assert g.crevice_mass(36e5, 1.2e-6, 293.15) == pytest.approx(5.133769e-5, rel=1e-6)
    p = np.array([1e5, 36e5])
    np.testing.assert_array_equal(
        g.crevice_mass(p, 1.2e-6, 293.15), [g.crevice_mass(float(x), 1.2e-6, 293.15) for x in p]
    )


def test_no_leak_rates_are_the_closed_first_law():
    # V_cr = 0, mdot_bb = 0: m cv dT/dt = Q - p dV/dt, dm/dt = 0 (exact up to round-off)
    m, t, v, dvdt, q = 5.8e-4, 450.0, 200e-6, -0.04, -300.0
    p = m * R * t / v
    dm, dt, dcr = _rates_const(m, t, v, dvdt, q, 0.0, 0.0, 293.0)
    assert dm == 0.0 and dcr == 0.0
    assert dt == pytest.approx((q - p * dvdt) / (m * CV), rel=1e-14)


@pytest.mark.parametrize(("t1", "v_ratio"), [(293.15, 17.39), (400.0, 30.0)])
def test_adiabatic_compression_constant_properties_is_polytrope(t1, v_ratio):
    # dV/dt constant from V1 to V2 = V1 / ratio; 4000 RK4 steps; p V^gamma = const and
    # T V^(gamma-1) = const (analytic); tol 1e-9 relative
    v1 = 491.2e-6
    v2 = v1 / v_ratio
    m = 1e5 * v1 / (R * t1)

    def f(tau, y):
        v = v1 + (v2 - v1) * tau
        dm, dt, _ = _rates_const(y[0], y[1], v, v2 - v1, 0.0, 0.0, 0.0, 293.15)
        return np.array([dm, dt])

    mf, tf = _rk4(f, [m, t1], 0.0, 1.0, 4000)
    assert mf == m
    assert tf == pytest.approx(t1 * v_ratio ** (GAMMA - 1.0), rel=1e-9)
    assert mf * R * tf / v2 == pytest.approx(1e5 * v_ratio**GAMMA, rel=1e-9)


@pytest.mark.parametrize(("t1", "v_ratio"), [(293.15, 17.39), (400.0, 30.0)])
def test_adiabatic_compression_variable_cv_is_isentrope(t1, v_ratio):
    # with cv(T): the isentrope of an ideal gas at fixed mass, s0(T) - R ln T + R ln V = const
    # (s = s0(T) - R ln p, p = m R T / V), solved for T2 by bisection.  The second case crosses
    # the 1000 K joint of the polynomials.  4000 RK4 steps; tol 1e-8 relative
    v1 = 491.2e-6
    v2 = v1 / v_ratio
    m = 1e5 * v1 / (R * t1)

    def f(tau, y):
        v = v1 + (v2 - v1) * tau
        dm, dt, _ = g.cylinder_gas_rates(y[0], y[1], v, v2 - v1, 0.0, 0.0, 0.0, 293.15)
        return np.array([dm, dt])

    mf, tf = _rk4(f, [m, t1], 0.0, 1.0, 4000)
    # the entropy s = s0(T) - R ln p is the same at both ends (tol 1e-7 of cv = 0.07 J/(kg K))
    pf = mf * R * tf / v2
    assert th.s0_air(tf) - R * np.log(pf) == pytest.approx(
        th.s0_air(t1) - R * np.log(1e5), abs=1e-7 * CV
    )

    def entropy_gap(t2):
        return (
            th.s0_air(t2) - R * np.log(t2) - (th.s0_air(t1) - R * np.log(t1) + R * np.log(v_ratio))
        )

    t2 = brentq(entropy_gap, t1, 3000.0, xtol=1e-12)
    assert tf == pytest.approx(t2, rel=1e-8)
    # and cv(T) makes the end temperature lower than the constant-gamma 1.4 polytrope
    assert tf < t1 * v_ratio**0.4


def test_heat_relaxation_at_rest_is_exponential():
    # dV/dt = 0, constant h and cv, no leaks: T = Tw + (T0 - Tw) exp(-h A t / (m cv));
    # h = 400 W/(m2 K), A = 0.0125 m2, m = 5.8e-4 kg: time constant m cv / (h A) = 83.24 ms.
    # RK4, 2000 steps over 0.2 s; tol 1e-10 relative on T
    m, t0, tw, h, area, v = 5.8e-4, 700.0, 293.15, 400.0, 0.0125, 30e-6

    def f(time, y):
        q = ht.wall_heat_flow(h, area, y[1], tw)
        dm, dt, _ = _rates_const(y[0], y[1], v, 0.0, q, 0.0, 0.0, tw)
        return np.array([dm, dt])

    tau = m * CV / (h * area)
    assert tau == pytest.approx(0.083242, rel=1e-4)
    for t_end in (0.01, 0.05, 0.2):
        _, tf = _rk4(f, [m, t0], 0.0, t_end, 2000)
        assert tf == pytest.approx(tw + (t0 - tw) * np.exp(-t_end / tau), rel=1e-10)


def _stroke_rhs(omega, a_bb, cd, vcr, tw, law):
    """Right-hand side in crank angle of (m, T, m_bb, int p dV, int Q, int H_bb, int H_cr,
    m_cr integral) for a motored NED cylinder with the real properties."""
    r = 0.5 * STROKE
    ap = 0.25 * np.pi * BORE**2
    vc = volumes.clearance_volume(BORE, r, ROD, 0.0, CR)
    sp = ht.mean_piston_speed(STROKE, omega)

    def f(theta, y):
        m, t = y[0], y[1]
        yd = k.piston_displacement(theta, r, ROD, 0.0)
        v = vc + ap * yd
        dvdt = ap * r * k.g_lever(theta, r, ROD, 0.0) * omega
        p = m * R * t / v
        hw = ht.hohenberg_coefficient(v, p, t, sp) if law else 0.0
        q = ht.wall_heat_flow(hw, ht.wall_area(yd + 0.8e-3, BORE, 1.4, 1.0), t, tw)
        mbb = g.orifice_mass_flow(cd, a_bb, p, t, 1e5, tw, th.gamma_air(t), R)
        dm, dt, mcr = g.cylinder_gas_rates(m, t, v, dvdt, q, mbb, vcr, tw)
        h_bb = th.h_air(t) if mbb >= 0 else th.h_air(tw)
        h_cr = th.h_air(t) if mcr >= 0 else th.h_air(tw)
        return np.array([dm, dt, mbb, p * dvdt, q, h_bb * mbb, h_cr * mcr, mcr]) / omega

    return f, vc, ap, r


def _ivc_state(vcr, tw, t_ivc=293.15):
    r = 0.5 * STROKE
    v0 = volumes.cylinder_volume(IVC, BORE, r, ROD, 0.0, CR)
    m0 = 1e5 * v0 / (R * t_ivc)
    return [m0, t_ivc, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], m0, 1e5 * vcr / (R * tw)


def test_mass_conservation_with_blowby_and_crevice():
    # cylinder + crevice + blow-by = trapped mass at IVC over IVC..TDC with a large leak
    # (0.5 mm2) and crevice (2 cm3) so that both terms matter: the crevice mass is recomputed
    # from the final pressure, p V_cr / (R T_w), not from the integrated crevice flow.
    # 3000 RK4 steps; tol 1e-10 of the trapped mass
    omega = 200 * np.pi / 30
    vcr, tw = 2e-6, 293.15
    f, vc, ap, r = _stroke_rhs(omega, 0.5e-6, 0.7, vcr, tw, True)
    y0, m0, mcr0 = _ivc_state(vcr, tw)
    y = _rk4(f, y0, IVC, 2 * np.pi, 3000)
    p = y[0] * R * y[1] / vc
    mcr = p * vcr / (R * tw)
    assert y[0] + mcr + y[2] == pytest.approx(m0 + mcr0, rel=1e-10)
    # the integrated crevice flow equals the change of the algebraic crevice mass (tol 1e-9)
    assert y[7] == pytest.approx(mcr - mcr0, rel=1e-9)
    # both losses are visible: blow-by > 5 % of the charge, crevice holds > 4 % at TDC
    assert y[2] > 0.05 * m0
    assert mcr > 0.04 * m0


def test_energy_balance_over_a_closed_period():
    # d(m u) of the cylinder zone = -int p dV + int Q_w - int h_bb mdot_bb - int h_cr mdot_cr
    # over IVC..EVO at 200 rpm, Hohenberg heat, 0.2 mm2 leak and 1.2 cm3 crevice.  All terms
    # integrated with the same RK4 (3000 steps); tol 1e-7 of the heat (the largest term,
    # about 90 J); the run must see heat, work and leak terms of that size.
    omega = 200 * np.pi / 30
    vcr, tw = 1.2e-6, 293.15
    f, vc, ap, r = _stroke_rhs(omega, 0.2e-6, 0.7, vcr, tw, True)
    y0, m0, _ = _ivc_state(vcr, tw)
    y = _rk4(f, y0, IVC, EVO, 3000)
    du = y[0] * th.u_air(y[1]) - m0 * th.u_air(293.15)
    rhs = -y[3] + y[4] - y[5] - y[6]
    assert abs(y[4]) > 50.0
    assert abs(y[5]) > 1.0
    assert du == pytest.approx(rhs, abs=1e-7 * abs(y[4]))


def test_crevice_fills_on_compression_and_empties_on_expansion():
    # with rising pressure the crevice takes gas (positive flow), with falling pressure it
    # returns it; at rest in equilibrium (dV/dt = 0, Q = 0, no blow-by) there is no flow
    m, t, v, tw, vcr = 5.8e-4, 600.0, 60e-6, 293.15, 1.2e-6
    _, _, comp = g.cylinder_gas_rates(m, t, v, -0.03, 0.0, 0.0, vcr, tw)
    _, _, expa = g.cylinder_gas_rates(m, t, v, 0.03, 0.0, 0.0, vcr, tw)
    _, dt0, rest = g.cylinder_gas_rates(m, t, v, 0.0, 0.0, 0.0, vcr, tw)
    assert comp > 0 > expa
    assert rest == 0.0 and dt0 == 0.0
    # the crevice slows the pressure rise: dp/dt with the crevice is smaller (compression)
    dm1, dt1, _ = g.cylinder_gas_rates(m, t, v, -0.03, 0.0, 0.0, vcr, tw)
    dm0, dt0, _ = g.cylinder_gas_rates(m, t, v, -0.03, 0.0, 0.0, 0.0, tw)
    p = m * R * t / v
    dp1 = p * (dm1 / m + dt1 / t + 0.03 / v)
    dp0 = p * (dm0 / m + dt0 / t + 0.03 / v)
    assert 0 < dp1 < dp0


def test_rates_float_and_array_identical():
    m = np.array([5.8e-4, 5.0e-4, 4.0e-4])
    t = np.array([300.0, 600.0, 900.0])
    dvdt = np.array([-0.03, 0.0, 0.02])
    mbb = np.array([1e-5, -1e-6, 0.0])
    arr = g.cylinder_gas_rates(m, t, 60e-6, dvdt, -200.0, mbb, 1.2e-6, 293.15)
    for i in range(3):
        sc = g.cylinder_gas_rates(
            float(m[i]), float(t[i]), 60e-6, float(dvdt[i]), -200.0, float(mbb[i]), 1.2e-6, 293.15
        )
        assert all(isinstance(x, float) for x in sc)
        for j in range(3):
            assert arr[j][i] == sc[j]


# ---------------------------------------------------------------- motored cycle


def test_motored_cycle_without_losses_is_the_isentrope():
    # no heat, no leaks: the closed period is isentropic; the work absorbed is
    # -int (p - p_cc) dV = m (u(T_evo) - u(T_ivc)) + p_cc (V_evo - V_ivc), with T_evo on the
    # isentrope of V_evo/V_ivc; peak at TDC.  0.1 deg RK4 steps; tol 1e-6 of the compression
    # work scale (about 150 J) on the net work, 1e-7 relative on T
    res = motored_cycle(heat_law="none", blowby_area=0.0, crevice_volume=0.0)
    r = 0.5 * STROKE
    v0 = volumes.cylinder_volume(IVC, BORE, r, ROD, 0.0, CR)
    ve = volumes.cylinder_volume(EVO, BORE, r, ROD, 0.0, CR)
    vc = volumes.clearance_volume(BORE, r, ROD, 0.0, CR)
    m0 = 1e5 * v0 / (R * 293.15)

    def t_on_isentrope(v):
        s_ref = th.s0_air(293.15) - R * np.log(293.15)
        return brentq(
            lambda t2: th.s0_air(t2) - R * np.log(t2) - s_ref - R * np.log(v0 / v), 150.0, 3000.0
        )

    te = t_on_isentrope(ve)
    work = m0 * (th.u_air(te) - th.u_air(293.15)) + 1e5 * (ve - v0)
    assert res["net_work"] == pytest.approx(work, abs=1.5e-4)
    assert res["tdc_temperature"] == pytest.approx(t_on_isentrope(vc), rel=1e-7)
    assert res["peak_angle"] == pytest.approx(2 * np.pi, abs=np.deg2rad(0.1))
    assert res["blowby_fraction"] == 0.0


def test_motored_cycle_losses_absorb_work():
    # heat loss and blow-by each make the closed period absorb net work (second law: the
    # reversible cycle is the only one that returns it); more of either absorbs more
    base = motored_cycle(heat_law="none", blowby_area=0.0, crevice_volume=0.0)["net_work"]
    heat = motored_cycle(blowby_area=0.0, crevice_volume=0.0, step_deg=0.5)
    leak = motored_cycle(heat_law="none", crevice_volume=0.0, step_deg=0.5)
    more_leak = motored_cycle(heat_law="none", crevice_volume=0.0, blowby_area=0.3e-6, step_deg=0.5)
    assert heat["net_work"] > base + 10.0
    assert leak["net_work"] > base + 1.0
    assert more_leak["net_work"] > leak["net_work"]
    assert more_leak["blowby_fraction"] > leak["blowby_fraction"] > 0
    assert heat["heat"] < 0
    # heat loss lowers the TDC temperature and pressure below the isentrope
    assert (
        heat["tdc_temperature"]
        < 0.9
        * motored_cycle(heat_law="none", blowby_area=0.0, crevice_volume=0.0, step_deg=0.5)[
            "tdc_temperature"
        ]
    )
    # mean torque bookkeeping: 5 cylinders, one cycle = 4 pi
    assert heat["mean_torque"] == pytest.approx(5 * heat["net_work"] / (4 * np.pi), rel=1e-12)


def test_residual_gas_blowdown_is_the_isentrope():
    # ideal gas, constant gamma: p^((1-g)/g) T is constant along an isentrope (Heywood 3.4)
    from cranksim.physics.gas import residual_gas_temperature

    t1, p1, p2, g = 950.0, 3.2e5, 1.013e5, 1.34
    t2 = float(residual_gas_temperature(t1, p1, p2, g))
    assert t2 * p2 ** ((1 - g) / g) == pytest.approx(t1 * p1 ** ((1 - g) / g), rel=1e-12)
    # no expansion when the cylinder is already below the exhaust pressure
    assert float(residual_gas_temperature(400.0, 0.9e5, 1.0e5, 1.4)) == 400.0


def test_residual_mixture_conserves_mass_and_enthalpy():
    # the residual fills V_r at T_r, the fresh air the rest at T_in, both at the same p:
    # masses p V / (R T); the mixture at the same p fills V_ivc (mass conserved) and its
    # temperature is the mass-weighted mean (enthalpy conserved with equal cp)
    from cranksim.physics.gas import residual_mixture_temperature

    p, v_ivc, v_r, t_in, t_r = 1.013e5, 5.0e-4, 2.8e-5, 263.15, 720.0
    m_f = p * (v_ivc - v_r) / (R * t_in)
    m_r = p * v_r / (R * t_r)
    t_mix = float(residual_mixture_temperature(t_in, t_r, v_ivc, v_r))
    assert p * v_ivc / (R * t_mix) == pytest.approx(m_f + m_r, rel=1e-12)
    assert t_mix == pytest.approx((m_f * t_in + m_r * t_r) / (m_f + m_r), rel=1e-12)
