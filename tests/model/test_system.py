"""Checks of the assembled starting system (issue: transient simulation).

Every expected number comes from an independent source: a conservation law (the energy
audit), the directly solved steady state (characteristic), the analytic solution of the
linear DC motor, or monotonicity that physics demands.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import expm

from cranksim.errors import SimulationError
from cranksim.model.operating import operating_point
from cranksim.params.loader import apply_overrides, load_params
from cranksim.solve.simulate import simulate, simulate_bench
from cranksim.studies.characteristic import characteristic, source_thevenin

C0 = 273.15
NED = load_params("ned-r78m45")

# Engine reduced to its inertia: no compression, no reciprocating mass, no friction.
BARE = {
    "engine.scale_compression": 0.0,
    "engine.scale_reciprocating": 0.0,
    "engine.scale_rings": 0.0,
    "engine.scale_skirt": 0.0,
    "engine.scale_bearings": 0.0,
    "engine.scale_valvetrain": 0.0,
    "engine.scale_oil_pump": 0.0,
    "engine.timing_drive_torque": 0.0,
    "engine.timing_drive_viscous": 0.0,
}


@pytest.mark.parametrize(
    ("temperature_C", "overrides"),
    [
        (-30.0, {}),
        (-19.0, {}),
        (22.0, {}),
        (90.0, {}),
        (22.0, {"models.battery": "stiff", "solenoid.enabled": False}),
        (-19.0, {"gear.planetary_efficiency": 0.9}),
        (-30.0, "ned-r78m45-improved"),
        (22.0, "ned-r78m45-improved"),
    ],
)
def test_energy_audit_closes(temperature_C, overrides):
    # Conservation of energy: the battery's chemical energy equals all losses + work on the
    # gas and valve springs + energy stored at the end; tolerance 0.5 % (issue 3, section 4).
    params = (
        load_params(overrides) if isinstance(overrides, str) else apply_overrides(NED, overrides)
    )
    r = simulate(params, C0 + temperature_C, duration=3.0)
    audit = r.summary["energy_audit"]
    assert audit["battery_chemical_J"] > 0
    assert audit["closure_error_fraction"] < 0.005
    for name, value in audit.items():
        assert math.isfinite(value), name
    for name in ("armature_J", "brushes_J", "engine_bearings_J", "engine_rings_J"):
        assert audit[name] > 0


def test_constant_load_settles_on_the_characteristic():
    # With compression and reciprocating mass off and the engine friction replaced by a
    # constant torque, the settled speed must equal the directly solved steady state of the
    # characteristic for that load (issue 3: within 1 %).
    drag = 90.0  # [N m] at the crank
    p = apply_overrides(NED, {**BARE, "engine.constant_drag_torque": drag})
    r = simulate(p, C0 + 20.0, duration=4.0)
    ks = p.params.gear.pinion_ratio
    row = characteristic(p, C0 + 20.0, [drag / ks]).rows[0]
    w_end = r.signals["crank_speed"][-1]
    assert w_end * ks == pytest.approx(row.output_speed, rel=0.01)
    assert r.signals["current"][-1] == pytest.approx(row.current, rel=0.01)
    assert r.signals["starter_voltage"][-1] == pytest.approx(row.input_voltage, rel=0.01)


def _linear_motor_solution(a: np.ndarray, b: np.ndarray, t: np.ndarray) -> np.ndarray:
    """x(t) of dx/dt = A x + b, x(0) = 0: exactly A^-1 (e^{At} - I) b."""
    ainv = np.linalg.inv(a)
    return np.array([ainv @ (expm(a * tt) - np.eye(len(b))) @ b for tt in t])


def test_linear_dc_motor_matches_analytic_solution_on_the_bench():
    # No losses (d = 0, Sft = 0), constant source, no load: L di/dt = U - R i - K w,
    # J dw/dt = K i. The solution of this linear ODE is x = A^-1 (e^{At} - I) b.
    p = apply_overrides(
        load_params("r78m45-bench"), {"starter.damping": 0.0, "starter.static_friction": 0.0}
    )
    r = simulate_bench(p, C0 + 20.0, duration=0.3, output_every=1e-3)
    op = operating_point(p, C0 + 20.0)
    u, r_src = source_thevenin(op)
    m = op.parts["motor"]
    rr, k, ll, j = (
        r_src + (m.ra + m.r_brush + m.r_stray),
        op.parts["starter"].kt_no_load,
        m.inductance,
        m.inertia,
    )
    a = np.array([[-rr / ll, -k / ll], [k / j, 0.0]])
    exact = _linear_motor_solution(a, np.array([u / ll, 0.0]), r.signals["time"])
    np.testing.assert_allclose(r.signals["current"], exact[:, 0], rtol=1e-4, atol=1e-3 * 900)
    np.testing.assert_allclose(r.signals["motor_speed"], exact[:, 1], rtol=1e-4, atol=0.05)


@pytest.mark.parametrize(("h", "tol"), [(1e-3, 2e-3), (2e-4, 1e-4)])
def test_compiled_integrator_matches_analytic_linear_system(h, tol):
    # The full compiled system with the engine reduced to its rotating inertia and a
    # lossless motor is linear: L di/dt = U_th - R i - K n w, (J + n^2 Jm) dw/dt = n K i.
    # The clutch stays engaged (always accelerating). Tolerance: relative to the peak value,
    # 2e-3 at 1 ms and 1e-4 at 0.2 ms (second order: ~25x smaller for a 5x smaller step).
    p = apply_overrides(NED, {**BARE, "starter.damping": 0.0, "starter.static_friction": 0.0})
    r = simulate(p, C0 + 20.0, duration=0.5, time_step=h)
    assert np.all(r.signals["clutch_engaged"] == 1.0)
    op = operating_point(p, C0 + 20.0)
    u, r_th = source_thevenin(op)
    m, g = op.parts["motor"], op.parts["gear"]
    n = g.planetary_ratio * g.pinion_ratio
    jt = p.params.engine.inertia + n * n * m.inertia
    rr, k, ll = r_th + (m.ra + m.r_brush + m.r_stray), op.parts["starter"].kt_load, m.inductance
    a = np.array([[-rr / ll, -k * n / ll], [n * k / jt, 0.0]])
    exact = _linear_motor_solution(a, np.array([u / ll, 0.0]), r.signals["time"])
    i_err = np.abs(r.signals["current"] - exact[:, 0]).max() / np.abs(exact[:, 0]).max()
    w_err = np.abs(r.signals["crank_speed"] - exact[:, 1]).max() / np.abs(exact[:, 1]).max()
    assert i_err < tol * 10  # the inrush (tau = L/R ~ 0.4 ms) is the hardest part
    assert w_err < tol


def test_bench_constant_load_settles_on_characteristic_point():
    # A bench run with a constant load settles on the directly solved characteristic point.
    p = load_params("r78m45-bench")
    for load in (5.0, 15.0):
        r = simulate_bench(p, C0 + 20.0, load_torque=load, duration=1.5)
        row = characteristic(p, C0 + 20.0, [load]).rows[0]
        assert r.signals["output_speed"][-1] == pytest.approx(row.output_speed, rel=2e-3)
        assert r.signals["current"][-1] == pytest.approx(row.current, rel=2e-3)


def test_colder_oil_never_cranks_faster():
    # Everything else equal (ambient 20 C), a colder oil is more viscous (Vogel law) and
    # every friction term grows with viscosity: the mean speed must not increase.
    speeds = [
        simulate(NED, C0 + 20.0, oil_temperature=C0 + t, duration=4.0).summary[
            "mean_crank_speed_rpm"
        ]
        for t in (90.0, 40.0, 0.0, -20.0, -30.0)
    ]
    assert all(b <= a for a, b in zip(speeds, speeds[1:], strict=False)), speeds


def test_stiffer_battery_never_cranks_slower():
    speeds = [
        simulate(
            apply_overrides(NED, {"battery.r_internal_ref": r}), C0 - 10.0, duration=4.0
        ).summary["mean_crank_speed_rpm"]
        for r in (0.008, 0.005, 0.003, 0.001, 0.0)
    ]
    assert all(b >= a for a, b in zip(speeds, speeds[1:], strict=False)), speeds


def test_time_step_convergence_of_mean_speed():
    # Second-order integrator: halving the step changes the mean speed by far less than the
    # 0.5 % the benchmark comparison allows; 1 ms against 0.25 ms within 0.1 %.
    a = simulate(NED, C0 - 19.0, duration=4.0, time_step=1e-3).summary
    b = simulate(NED, C0 - 19.0, duration=4.0, time_step=2.5e-4).summary
    assert a["mean_crank_speed_rpm"] == pytest.approx(b["mean_crank_speed_rpm"], rel=1e-3)
    assert a["mean_current_A"] == pytest.approx(b["mean_current_A"], rel=2e-3)


def test_clutch_overruns_on_expansion_strokes_when_warm():
    # Warm, the expanding gas drives the crank faster than the starter: the overrunning
    # clutch separates and re-engages (thesis 3.5.4). Signals stay physical.
    r = simulate(NED, C0 + 22.0, duration=3.0)
    assert r.summary["clutch_separations"] > 10
    assert abs(r.summary["clutch_separations"] - r.summary["clutch_engagements"]) <= 1
    engaged = r.signals["clutch_engaged"] == 1.0
    n = NED.params.gear.planetary_ratio * NED.params.gear.pinion_ratio
    np.testing.assert_allclose(
        r.signals["motor_speed"][engaged],
        n * r.signals["crank_speed"][engaged],
        rtol=1e-9,
        atol=1e-9,
    )
    # overrunning: the motor never runs faster than the ring gear drives it (beyond the
    # event-location error of one step)
    slip = r.signals["motor_speed"][~engaged] - n * r.signals["crank_speed"][~engaged]
    assert np.all(slip < 0.02 * n * r.signals["crank_speed"].max())
    assert np.all(r.signals["torque_starter"] >= -1e-9)


def test_no_nan_and_summary_keys():
    r = simulate(NED, C0 - 30.0, duration=2.0)
    for name, x in r.signals.items():
        assert np.all(np.isfinite(x)), name
    for key in (
        "mean_crank_speed_rpm",
        "min_crank_speed_rpm",
        "max_crank_speed_rpm",
        "peak_current_A",
        "peak_current_time_s",
        "mean_current_A",
        "min_battery_voltage_V",
        "settled_window_s",
        "energy_audit",
        "time_to_first_compression_tdc_s",
    ):
        assert key in r.summary
    assert r.summary["settled_window_s"] == [1.0, 2.0]


def test_initial_angle_changes_the_first_compression():
    # Cylinders are 144 deg apart: the first compression TDC comes later when the engine
    # rests just after one (here cylinder 1 at 370 deg, i.e. 10 deg after its TDC).
    early = simulate(NED, C0 + 20.0, duration=1.0, initial_crank_angle=math.radians(330))
    late = simulate(NED, C0 + 20.0, duration=1.0, initial_crank_angle=math.radians(370))
    assert (
        early.summary["time_to_first_compression_tdc_s"]
        < late.summary["time_to_first_compression_tdc_s"]
    )


def test_per_cylinder_torques_add_up_to_groups():
    r = simulate(NED, C0 + 0.0, duration=1.0, per_cylinder=True)
    pc = r.per_cylinder
    np.testing.assert_allclose(
        pc["torque_compression"].sum(axis=1), r.signals["torque_compression"], rtol=1e-9, atol=1e-9
    )
    np.testing.assert_allclose(
        pc["torque_rings"].sum(axis=1), r.signals["torque_rings"], rtol=1e-9, atol=1e-9
    )


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"duration": 0.0}, "duration"),
        ({"duration": 1e4}, "duration"),
        ({"time_step": 0.1}, "time step"),
        ({"initial_crank_angle": -1.0}, "initial crank angle"),
        ({"temperature": C0 - 40.0}, "validity range"),
    ],
)
def test_out_of_range_requests_are_refused(kwargs, match):
    with pytest.raises(SimulationError, match=match):
        simulate(NED, **kwargs)


def test_divergence_is_reported_with_time_and_state():
    # A motor inertia of 1e-9 kg m^2 (with the smallest engine inertia the schema allows)
    # makes the mechanics far stiffer than the 2 ms step can follow; the run must stop with
    # a SimulationError naming the time and state.
    p = apply_overrides(
        NED, {"engine.inertia": 1e-3, "engine.scale_reciprocating": 0.0, "starter.inertia": 1e-9}
    )
    with pytest.raises(SimulationError, match=r"diverged at t = .* crank speed"):
        simulate(p, C0 - 30.0, duration=1.0, time_step=2e-3)


def test_driving_with_its_own_battery_voltage_reproduces_the_run():
    # Replacing the battery model by the battery terminal voltage it produced (the thesis's
    # set-up with a measured voltage, 5.3.1) must give the same run: the terminal voltage
    # is all the cable and starter see. Tolerance 0.1 % (the voltage is sampled at the
    # recorded 1 ms grid and interpolated at mid-step).
    base = simulate(NED, C0 - 19.0, duration=3.0)
    t, u = base.signals["time"], base.signals["battery_voltage"]
    driven = simulate(NED, C0 - 19.0, duration=3.0, supply_voltage=(t, u))
    assert driven.summary["mean_crank_speed_rpm"] == pytest.approx(
        base.summary["mean_crank_speed_rpm"], rel=1e-3
    )
    assert driven.summary["mean_current_A"] == pytest.approx(
        base.summary["mean_current_A"], rel=2e-3
    )
    assert driven.summary["energy_audit"]["closure_error_fraction"] < 0.005


@pytest.mark.parametrize(
    "supply",
    [
        (np.array([0.0]), np.array([12.0])),
        (np.array([0.0, 1.0, 0.5]), np.array([12.0, 12.0, 12.0])),
        (np.array([0.0, 1.0]), np.array([12.0, np.nan])),
        (np.array([0.0, 1.0]), np.array([12.0, 120.0])),
    ],
)
def test_bad_supply_tables_are_refused(supply):
    with pytest.raises(SimulationError, match="supply_voltage"):
        simulate(NED, C0, duration=0.1, supply_voltage=supply)


def test_improved_models_converge_with_the_step():
    # Flux-concentration Kt(I) and the diode brush drop are linearised inside the exponential
    # step; halving the step four times changes the mean speed by < 0.1 %.
    p = load_params("ned-r78m45-improved")
    a = simulate(p, C0 - 19.0, duration=3.0, time_step=1e-3).summary
    b = simulate(p, C0 - 19.0, duration=3.0, time_step=2.5e-4).summary
    assert a["mean_crank_speed_rpm"] == pytest.approx(b["mean_crank_speed_rpm"], rel=1e-3)
    assert a["peak_current_A"] == pytest.approx(b["peak_current_A"], rel=1e-2)


def test_battery_state_of_charge_falls_and_lowers_the_speed():
    p = load_params("ned-r78m45-improved")
    full = simulate(p, C0 - 19.0, duration=3.0).summary["mean_crank_speed_rpm"]
    half = simulate(
        apply_overrides(p, {"battery.state_of_charge": 0.4}), C0 - 19.0, duration=3.0
    ).summary["mean_crank_speed_rpm"]
    assert half < full
