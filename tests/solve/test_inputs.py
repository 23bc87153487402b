"""Inputs of a run (issue 23): the load-torque conventions, the supply table sampled at each
row's own time, and the runs whose energy audit cannot close."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from cranksim.errors import AccuracyWarning, ParameterError, SimulationError
from cranksim.params.loader import apply_overrides, load_params
from cranksim.solve.simulate import simulate

C0 = 273.15
# the starter without a source (a 0 V supply, no hold-in winding): only the load acts
NO_STARTER = {"supply_voltage": 0.0}


def _inertia():
    return apply_overrides(
        load_params("ned-r78m45"), {"models.engine": "inertia", "solenoid.enabled": False}
    )


def test_an_applied_load_turns_a_stalled_engine_backwards_as_documented():
    # a constant 20 N m applied against forward rotation acts at standstill (the convention
    # stated in simulate's docstring): the engine at rest turns backwards, dragging the
    # motor through the locked clutch against its own losses
    r = simulate(_inertia(), C0 + 20.0, duration=0.5, load_torque=20.0, **NO_STARTER)
    assert r.signals["crank_speed"][-1] < -0.1


def test_a_resisting_load_never_drives_a_stalled_engine():
    # the same 20 N m as a resisting load: T tanh(w / w_s) is zero at rest, so the engine
    # stays at rest (the sign law cannot start a motion)
    r = simulate(_inertia(), C0 + 20.0, duration=0.5, load_torque=20.0, load_resists=True,
                 **NO_STARTER)  # fmt: skip
    assert np.max(np.abs(r.signals["crank_speed"])) == 0.0


def test_a_resisting_load_brakes_a_turning_engine_like_coulomb_friction():
    # cranking against a 20 N m resisting load: the mean speed lies between the unloaded run
    # and the run with an applied constant 20 N m (they are the same once turning forwards,
    # up to the tanh of the regularisation, w >> w_s = 1 rad/s)
    p = apply_overrides(load_params("ned-r78m45"), {"models.engine": "inertia"})
    applied = simulate(p, C0 + 20.0, duration=2.0, load_torque=20.0)
    resisting = simulate(p, C0 + 20.0, duration=2.0, load_torque=20.0, load_resists=True)
    a = applied.summary["mean_crank_speed_rpm"]
    b = resisting.summary["mean_crank_speed_rpm"]
    assert b == pytest.approx(a, rel=1e-3)


def test_a_resisting_load_takes_magnitudes_only():
    with pytest.raises(SimulationError, match="must be >= 0 N m"):
        simulate(_inertia(), C0 + 20.0, duration=0.1, load_torque=-5.0, load_resists=True,
                 **NO_STARTER)  # fmt: skip


def test_the_trace_shows_a_supply_table_at_each_rows_own_time():
    # a supply ramp u(t) = 8 + 20 t V: with the stiff source the starter terminal voltage is
    # u(t) - r_th i at each row's time t, not at t - h/2 (the step's own mid-step value)
    p = apply_overrides(load_params("ned-r78m45"), {"solenoid.enabled": False})
    times = np.array([0.0, 1.0])
    r = simulate(p, C0 + 20.0, duration=0.2, supply_voltage=(times, 8.0 + 20.0 * times))
    t = r.signals["time"]
    drop = r.signals["battery_voltage"] - (8.0 + 20.0 * t)  # the battery side of the cable
    np.testing.assert_allclose(drop, 0.0, atol=1e-12)


def test_a_degenerate_engine_is_refused_with_the_reason():
    with pytest.raises(ParameterError, match="engine.inertia"):
        load_params("ned-r78m45", ["engine.inertia=1e-9"])
    # a 200 mm stroke: the crank radius 0.1 m, a rod 0.1 um longer than it
    with pytest.raises(ParameterError, match="rod_length .* must be at least 1.5"):
        load_params("ned-r78m45", ["engine.stroke=0.2", f"engine.rod_length={0.1 + 1e-7}"])


def test_a_run_whose_audit_cannot_close_warns_with_its_figure():
    # the smallest inertia the schema allows at a 5 ms step over 2 s, the polytrope gas: the
    # audit is off by 2.58 % (measured), more than its 1 % tolerance, and the run says so in
    # its summary and as an AccuracyWarning (the first-law gas closes the same run to 0.91 %
    # since its Heun step takes the heat transfer at both stages); the default set at its
    # 1 ms step closes and does not warn
    p = load_params("ned-r78m45", ["engine.inertia=0.001", "models.cylinder_gas=polytrope"])
    with pytest.warns(AccuracyWarning, match="energy audit does not close"):
        r = simulate(p, C0 + 20.0, duration=2.0, time_step=5e-3)
    assert r.summary["energy_audit"]["closure_error_fraction"] > 1e-2
    assert any("energy audit does not close" in n for n in r.summary["warnings"])
    with warnings.catch_warnings():
        warnings.simplefilter("error", AccuracyWarning)
        ok = simulate("ned-r78m45", C0 + 20.0, duration=0.5)
    assert ok.summary["energy_audit"]["closure_error_fraction"] < 1e-2
