"""Key-on, pull-in and pinion engagement (cranksim.model.engagement, cranksim.solve.engagement)
against independent references: conservation of energy, Ohm's law, the analytic rotation to
the next gap, the published solenoid currents (docs/start_physics_sources.md, section 1) and
step convergence.

The physics functions have their own tests (tests/physics/test_solenoid.py,
test_pinion.py); these check the assembled phase.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from cranksim.model import engagement as eg
from cranksim.model import engagement_layout as egl
from cranksim.model.operating import operating_point
from cranksim.params.loader import apply_overrides, load_params
from cranksim.physics.pinion import abutting, rotation_to_gap
from cranksim.physics.solenoid import winding_currents
from cranksim.solve import engagement as run_eg

C0 = 273.15
MU0 = 4.0e-7 * math.pi  # [H/m], written out here (not imported) for the hand formulas
THETA0 = 1.0  # crank angle at rest [rad] (the set's conditions.initial_crank_angle)


def _op(temperature_c=20.0, **overrides):
    p = load_params("ned-r78m45")
    if overrides:
        p = apply_overrides(p, overrides)
    return operating_point(p, C0 + temperature_c)


def _kernel(eng, h=2e-6, t_max=0.1, stride=1000):
    """Run the compiled kernel on an :data:`Engagement` directly (for modified tuples)."""
    n_max = int(math.ceil(t_max / h - 1e-9))
    trace = np.zeros((n_max // stride + 2, len(egl.ENGAGEMENT_TRACE_FIELDS)))
    audit = np.zeros(len(egl.ENGAGEMENT_AUDIT_FIELDS))
    out = np.zeros(1, dtype=egl.ENGAGEMENT_OUT_DTYPE)
    rows = run_eg.engage(eng, h, n_max, stride, trace, audit, out)
    signals = {n: trace[:rows, k] for k, n in enumerate(egl.ENGAGEMENT_TRACE_NAMES)}
    return out[0], signals, eg.engagement_energy_audit(audit)


def _steady_blocked(eng, back_emf=0.0):
    """Ohm's law of the resistive network with the flux steady (dphi/dt = 0), contacts open:
    i_h = u50/R_h, i_p = (u50 - e)/(R_p + R_m), u50 = u0 - (r_b + r_c)(i_p + i_h), so
    u50 = (u0 + r_s e/R_pm) / (1 + r_s/R_h + r_s/R_pm)."""
    r_s = eng.r_internal + eng.solenoid.control_resistance
    r_pm = eng.solenoid.pull_in_resistance + eng.r_motor
    u50 = (eng.u0 + r_s * back_emf / r_pm) / (
        1.0 + r_s / eng.solenoid.hold_in_resistance + r_s / r_pm
    )
    return u50, (u50 - back_emf) / r_pm, u50 / eng.solenoid.hold_in_resistance


def _force_at_rest(eng, i_p, i_h):
    """Pull at rest by the textbook formula F = mmf^2 / (2 mu0 A R^2) with
    R = R_iron + (gap0 + gap_res)/(mu0 A) (series reluctances, uniform gap)."""
    r = eng.solenoid.iron_reluctance + (eng.solenoid.plunger_travel + eng.solenoid.residual_gap) / (
        MU0 * eng.solenoid.pole_area
    )
    mmf = eng.solenoid.pull_in_turns * i_p + eng.solenoid.hold_in_turns * i_h
    return mmf**2 / (2.0 * MU0 * eng.solenoid.pole_area * r**2)


# ---------------------------------------------------------------- the circuit equations
def test_open_currents_are_winding_currents_without_source_resistance():
    # With r_b = r_c = 0 and R_m put into the pull-in resistance, the closed form must equal
    # cranksim.physics.solenoid.winding_currents (u_supply = u0, u_motor = e): rel 1e-12.
    # With a source resistance the three equations of the module docstring must hold
    # (residuals rel 1e-10 of their terms).
    rng = np.random.default_rng(11)
    for _ in range(50):
        phi, r = rng.uniform(-1e-4, 6e-4), rng.uniform(1e6, 3e7)
        u0, e = rng.uniform(6.0, 14.0), rng.uniform(0.0, 2.0)
        r_pm, n_p = rng.uniform(0.1, 1.0), rng.uniform(50.0, 400.0)
        r_h, n_h = rng.uniform(0.5, 3.0), rng.uniform(50.0, 400.0)
        ip, ih = eg.open_currents(phi, r, u0, 0.0, e, r_pm, n_p, r_h, n_h)
        ip_ref, ih_ref = winding_currents(phi, r, u0, e, r_pm, n_p, r_h, n_h)
        assert ip == pytest.approx(ip_ref, rel=1e-12, abs=1e-12)
        assert ih == pytest.approx(ih_ref, rel=1e-12, abs=1e-12)
        r_s = rng.uniform(0.0, 0.1)
        ip, ih = eg.open_currents(phi, r, u0, r_s, e, r_pm, n_p, r_h, n_h)
        u50 = u0 - r_s * (ip + ih)
        dphi_hold = (u50 - r_h * ih) / n_h
        dphi_pull = (u50 - e - r_pm * ip) / n_p
        assert dphi_pull == pytest.approx(dphi_hold, rel=1e-10, abs=1e-12)
        assert n_p * ip + n_h * ih == pytest.approx(r * phi, rel=1e-10, abs=1e-9)


def test_closed_contacts_short_the_pull_in_winding():
    # Contacts closed (module docstring): 0 = R_p i_p + N_p phi', u50 = R_h i_h + N_h phi'
    # with u50 = u0 - r_b (i + i_h) - r_c i_h, N_p i_p + N_h i_h = R phi, and
    # L di/dt = u0 - r_b (i + i_h) - r_cable i - R_m i - K wm: residuals rel 1e-10.
    eng = eg.engagement_of(_op(), THETA0)
    y = egl.EngagementState(4.5e-4, eng.solenoid.plunger_travel, 0.0, 800.0, 50.0, 0.3)
    c = eg.circuit(eng, y, True)
    assert (
        eng.solenoid.pull_in_resistance * c.i_pull + eng.solenoid.pull_in_turns * c.flux_rate
        == pytest.approx(0.0, abs=1e-9)
    )
    u50 = eng.u0 - eng.r_internal * (800.0 + c.i_hold) - eng.solenoid.control_resistance * c.i_hold
    assert c.u50 == pytest.approx(u50, rel=1e-12)
    assert (
        eng.solenoid.hold_in_resistance * c.i_hold + eng.solenoid.hold_in_turns * c.flux_rate
        == pytest.approx(u50, rel=1e-10)
    )
    r = eng.solenoid.iron_reluctance + eng.solenoid.residual_gap / (MU0 * eng.solenoid.pole_area)
    mmf = eng.solenoid.pull_in_turns * c.i_pull + eng.solenoid.hold_in_turns * c.i_hold
    assert mmf == pytest.approx(r * 4.5e-4, rel=1e-10)
    u_m = eng.u0 - eng.r_internal * (800.0 + c.i_hold) - eng.r_cable * 800.0
    di = (u_m - eng.r_motor * 800.0 - eng.kt_no_load * 50.0) / eng.motor.inductance
    assert c.current_rate == pytest.approx(di, rel=1e-10)


# ---------------------------------------------------------------- conservation of energy
@pytest.mark.parametrize("temperature_c", [20.0, -30.0])
@pytest.mark.parametrize("tooth_phase", [0.0, 0.49])
def test_energy_balance_closes(temperature_c, tooth_phase):
    # Conservation of energy: u0 i_b integrated = resistive and motor losses + event losses
    # + energy stored at the end. The residual is the RK4 truncation error, O((h/tau)^4)
    # with the fastest time constant L/R of the closed motor circuit (about 0.4 ms):
    # (2e-6/4e-4)^4 = 6e-10; tolerance 1e-8 of the input. Measured: about 1e-15 (gap,
    # contacts open throughout) and 3e-13..8e-13 (abutment, motor current up to 1.2 kA).
    r = run_eg.run_engagement(_op(temperature_c, **{"pinion.tooth_phase": tooth_phase}), THETA0)
    assert r.status == "engaged"
    a = r.summary["energy_audit"]
    assert a["battery_chemical_J"] > 1.0
    assert a["closure_error_fraction"] < 1e-8
    # the rows are the right powers: the trapezoid of the recorded trace (every step) gives
    # the same integrals (rel 1e-4: the trapezoid's O(h^2) error and the current jump of the
    # ideally coupled windings in the last interval, when the contacts close)
    r1 = run_eg.run_engagement(
        _op(temperature_c, **{"pinion.tooth_phase": tooth_phase}), THETA0, record_every=1
    )
    s, eng = r1.signals, eg.engagement_of(_op(temperature_c), THETA0)
    chem = np.trapezoid(eng.u0 * s["battery_current"], s["time"])
    pull = np.trapezoid(eng.solenoid.pull_in_resistance * s["pull_in_current"] ** 2, s["time"])
    assert chem == pytest.approx(r1.summary["energy_audit"]["battery_chemical_J"], rel=1e-4)
    assert pull == pytest.approx(r1.summary["energy_audit"]["pull_in_winding_J"], rel=1e-4)


# ---------------------------------------------------------------- pinion in a gap
def test_pinion_arriving_in_a_gap_meshes_without_abutment():
    """tooth_phase = 0: no abutment, mesh when the contacts close (the default geometry puts
    full mesh depth at the end of the plunger stroke, 1.3 x 10 mm = 3 + 10 mm).

    Measured (2 us): pull-in (key-on to contacts closed) 15.05 ms at +20 C and 14.20 ms at
    -30 C (colder copper: lower winding resistance); the doc's stand-alone RK4 gave 15.1 ms
    at 12 V. No published pull-in time was found (docs/start_physics_sources.md), so only
    finiteness and < 100 ms are asserted. Peak pull-in current during the stroke 25.9 A at
    +20 C, 27.7 A at -30 C: the plunger starts to move at 2.1 ms, before the current reaches
    its steady 36.6 A, and the closing gap's motional EMF then lowers it; just before the
    contacts close 2.0 A pull-in and 0.53 A hold-in (the dip of solenoid current traces).
    """
    r = run_eg.run_engagement(_op(), THETA0)
    s = r.summary
    assert r.status == "engaged"
    assert not s["abutted"]
    assert s["abutment_rotation_rad"] == 0.0
    assert s["energy_audit"]["snap_in_J"] == 0.0
    assert not bool(abutting(s["offset_at_arrival"], 0.1))
    assert math.isfinite(s["time_contacts_s"]) and s["time_contacts_s"] < 0.1
    assert s["time_mesh_s"] == s["time_contacts_s"] == s["time_engaged_s"] == r.time
    # meshed with the contacts open at the same step: the engine holds the motor
    assert r.motor_speed == 0.0
    assert list(r.signals) == list(egl.ENGAGEMENT_TRACE_NAMES)
    assert r.signals["time"][-1] == r.time
    # the dynamic peak lies below the steady blocked-plunger current (motional back-EMF)
    eng = eg.engagement_of(_op(), THETA0)
    _, ip_ss, _ = _steady_blocked(eng)
    assert 0.0 < s["peak_pull_in_current_A"] < ip_ss
    # the pinion reaches the stop at full depth: lever x travel = face + mesh depth
    assert r.signals["pinion_travel"][-1] >= eng.pinion.face_travel + eng.pinion.mesh_depth


def test_pull_in_time_converges_as_the_step_halves():
    # Events are detected at step ends, so each time is late by less than one step:
    # |t(h) - t(h/2)| < h at h = 2, 1 us (and the -30 C run likewise).
    for temperature_c in (20.0, -30.0):
        op = _op(temperature_c)
        t = [
            run_eg.run_engagement(op, THETA0, time_step=h).summary["time_contacts_s"]
            for h in (2e-6, 1e-6, 0.5e-6)
        ]
        assert abs(t[0] - t[1]) < 2e-6
        assert abs(t[1] - t[2]) < 1e-6


# ---------------------------------------------------------------- tooth on tooth
@pytest.mark.parametrize("tooth_phase", [0.49, -0.49, 0.45])
def test_abutting_pinion_meshes_after_the_rotation_to_the_gap(tooth_phase):
    # Analytic (cranksim.physics.pinion.rotation_to_gap): the pinion must turn to the next
    # entry-window edge, e.g. 0.6 - 0.49 = 0.11 pitch (0.0691 rad) from +0.49 with 0.1-pitch
    # lands on 10 teeth; the run detects the snap at a step end, so the rotation while
    # abutting exceeds it by less than the pinion rotation of one step, wm h / K_a at the end.
    op = _op(**{"pinion.tooth_phase": tooth_phase})
    eng = eg.engagement_of(op, THETA0)
    r = run_eg.run_engagement(op, THETA0)
    s = r.summary
    assert r.status == "engaged"
    assert s["abutted"]
    d0 = s["offset_at_arrival"]
    assert bool(abutting(d0, eng.pinion.land_sum))
    # the motor barely turns before the face: the arrival offset is the set's within 0.01
    assert d0 == pytest.approx(tooth_phase, abs=0.01)
    expected = rotation_to_gap(d0, eng.pinion.land_sum, eng.pinion.teeth)
    one_step = r.motor_speed * 2e-6 / eng.planetary_ratio
    assert expected <= s["abutment_rotation_rad"] <= expected + one_step * 1.0001
    # the plunger completed its stroke against the spring first, then the free motor turned
    # the pinion in: the released spring energy is F0 c + k c^2 / 2 with c = 1.3 x 10 mm
    # - 3 mm = 10 mm: 10 N x 0.010 m + 0.5 x 3000 N/m x (0.010 m)^2 = 0.25 J (rel 1e-9)
    assert s["time_contacts_s"] < s["time_mesh_s"] == s["time_engaged_s"]
    assert s["energy_audit"]["snap_in_J"] == pytest.approx(0.25, rel=1e-9)
    assert r.motor_speed > 0.0 and r.current > 100.0
    # stopped between contact closure and mesh: "not meshed"
    short = run_eg.run_engagement(op, THETA0, t_max=0.5 * (s["time_contacts_s"] + s["time_mesh_s"]))
    assert short.status == "not meshed"


# ---------------------------------------------------------------- Ohm's law, published values
def _blocked_run(temperature_c=20.0):
    """The plunger held at rest (a return-spring preload of 1 m: 2000 N against a 165 N pull)
    and the motor held (inertia 1e6 kg m^2), run for 0.15 s = 24 flux time constants."""
    eng = eg.engagement_of(_op(temperature_c), THETA0)
    blocked = eng._replace(
        solenoid=eng.solenoid._replace(return_spring_preload=1.0),
        motor=eng.motor._replace(inertia=1e6),
    )
    rec, sig, _ = _kernel(blocked, t_max=0.15)
    return blocked, rec, sig


def test_blocked_plunger_steady_state_is_ohms_law():
    # At a fixed plunger position and constant inputs the flux settles (tau about 6 ms at
    # rest) and the windings are resistors: i_h = u50/R_h, i_p = (u50 - e)/(R_p + R_m), with
    # u50 from the network (_steady_blocked). After 24 time constants: rel 1e-6.
    eng, rec, sig = _blocked_run()
    assert rec["status"] == egl.NOT_PULLED_IN
    assert np.all(sig["plunger_travel"] == 0.0)
    e = eng.kt_no_load * rec["motor_speed_end"]
    u50, ip, ih = _steady_blocked(eng, e)
    assert sig["terminal_50_voltage"][-1] == pytest.approx(u50, rel=1e-6)
    assert sig["hold_in_current"][-1] == pytest.approx(
        sig["terminal_50_voltage"][-1] / eng.solenoid.hold_in_resistance
    )
    assert sig["pull_in_current"][-1] == pytest.approx(ip, rel=1e-6)
    assert sig["hold_in_current"][-1] == pytest.approx(ih, rel=1e-6)


def test_steady_currents_lie_in_the_published_ranges():
    # [L] engineering_estimates.md (via docs/start_physics_sources.md): pull-in 30-50 A and
    # hold-in 8-15 A for a ~2 kW car starter; taken as the steady (blocked-plunger) currents,
    # as in tests/physics/test_solenoid.py. Measured at +20 C: 36.6 A and 9.76 A at
    # u50 = 11.4 V (the 20 mOhm control circuit carries 46 A); at -30 C 43.6 A and 11.6 A at
    # 10.9 V (copper resistance 20 % lower, battery resistance higher).
    for temperature_c in (20.0, -30.0):
        _, _, sig = _blocked_run(temperature_c)
        assert 30.0 <= sig["pull_in_current"][-1] <= 50.0
        assert 8.0 <= sig["hold_in_current"][-1] <= 15.0


@pytest.mark.xfail(
    strict=True,
    reason="the thesis's 1.17 Ohm hold-in winding [S] draws 0.85 A/V at +20 C, below the "
    "1.0-2.0 A/V of the GM bench test (a GM starter, 10-20 A at 10 V)",
)
def test_hold_in_current_in_the_gm_bench_range():
    # [S] GM service manual (Chevrolet Corsica 1996): hold-in 10-20 A at 10 V, scaled to the
    # terminal-50 voltage: 1.0-2.0 A per volt. Measured: 9.76 A at 11.4 V (0.855 A/V) at
    # +20 C; at -30 C the colder copper gives 1.06 A/V, inside.
    _, _, sig = _blocked_run(20.0)
    per_volt = sig["hold_in_current"][-1] / sig["terminal_50_voltage"][-1]
    assert 1.0 <= per_volt <= 2.0


# ---------------------------------------------------------------- a low battery
@pytest.mark.parametrize("u0_ref", [6.0, 3.0])
def test_low_battery_pulls_in_only_if_the_pull_at_rest_beats_the_preload(u0_ref):
    # The largest pull at rest is the steady one (the flux rises monotonically at fixed x,
    # the back-EMF only lowers it): F = mmf^2/(2 mu0 A R^2) with the Ohm's-law currents of
    # the stalled motor. Below the preload k x0 (2000 N/m x 7.5 mm = 15 N) the plunger never
    # moves ("not pulled in"); above it, it pulls in, later than at the full 12.5 V.
    # Measured: 6 V: F = 36.0 N, pull-in 31.1 ms (15.05 ms at 12.5 V); 3 V: F = 9.0 N, no
    # move.
    op = _op(**{"battery.u0_ref": u0_ref})
    eng = eg.engagement_of(op, THETA0)
    _, ip, ih = _steady_blocked(eng)
    f_rest = _force_at_rest(eng, ip, ih)
    preload = eng.solenoid.return_spring_stiffness * eng.solenoid.return_spring_preload
    r = run_eg.run_engagement(op, THETA0, t_max=0.1)
    if f_rest < preload:
        assert r.status == "not pulled in"
        assert np.all(r.signals["plunger_travel"] == 0.0)
        # and the pull it reached stays below the steady one (which it approaches)
        assert r.signals["magnetic_force"].max() <= f_rest * (1.0 + 1e-9)
    else:
        assert r.status == "engaged"
        nominal = run_eg.run_engagement(_op(), THETA0).summary["time_contacts_s"]
        assert r.summary["time_contacts_s"] > 1.5 * nominal
