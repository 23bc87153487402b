"""The thermal coupling of a run (cranksim.solve.thermal_run): the chunked run is the plain
run's arithmetic with the feedback off, the chunk length converges, heat in = stored + out,
the hold-in current follows the copper law in the assembled run, the whole start's hook."""

from __future__ import annotations

import numpy as np
import pytest

from cranksim.params.loader import load_params
from cranksim.physics.starter_thermal import SOLENOID
from cranksim.solve.simulate import simulate
from cranksim.solve.start import simulate_start
from cranksim.solve.thermal import LOSS_ROWS
from cranksim.solve.thermal_run import (
    StartHook,
    simulate_thermal,
    start_overrides,
    thermal_coupling,
)

T_COLD = 248.15  # -25 C, the attempts' temperature of issue 22


def _max_relative(a: dict, b: dict) -> float:
    return max(float(np.max(np.abs(a[k] - b[k]) / (1.0 + np.abs(a[k])))) for k in a)


@pytest.mark.parametrize("name", ["ned-r78m45", "ned-r78m45-improved"])
def test_without_feedback_the_chunked_run_is_simulate(name):
    # same arithmetic: the integrator resumed every 0.05 s with nothing replaced; the time
    # column is t0 + k h summed in pieces (last-digit differences), hence 1e-12, not 0
    plain = simulate(name, T_COLD, duration=3.0)
    coupling = thermal_coupling(name, T_COLD, feedback=False)
    chunked = simulate_thermal(coupling, duration=3.0)
    assert set(chunked.signals) == set(plain.signals)
    assert _max_relative(plain.signals, chunked.signals) < 1e-12
    a, b = plain.summary["energy_audit"], chunked.summary["energy_audit"]
    assert max(abs(a[k] - b[k]) / (1.0 + abs(a[k])) for k in a) < 1e-12
    for key in ("mean_crank_speed_rpm", "mean_current_A", "min_battery_voltage_V"):
        assert chunked.summary[key] == pytest.approx(plain.summary[key], rel=1e-12)
    # ... and it still observed the temperatures: the armature warmed
    assert chunked.summary["thermal"]["winding_C"] > -25.0 + 5.0


@pytest.fixture(scope="module")
def heated():
    """10 s cranking runs at -25 C with the feedback, chunks of 0.05 s and of 0.0125 s."""
    out = {}
    for chunk in (0.05, 0.0125):
        c = thermal_coupling("ned-r78m45", T_COLD)
        out[chunk] = (c, simulate_thermal(c, duration=10.0, chunk=chunk))
    return out


def test_the_chunk_length_converges(heated):
    # explicit coupling, first order in the chunk: the nodes' largest difference from the
    # 0.0125 s run was 9.5e-3, 4.2e-3, 1.9e-3, 6.5e-4 K at 0.2, 0.1, 0.05, 0.025 s; the means
    # moved by < 6e-5 relative (the engine's clutch events). Tolerances: 0.02 K and 1e-4
    (c1, r1), (c4, r4) = heated[0.05], heated[0.0125]
    assert np.max(np.abs(c1.state.nodes - c4.state.nodes)) < 0.02
    for key in ("mean_crank_speed_rpm", "mean_current_A", "min_battery_voltage_V"):
        assert r1.summary[key] == pytest.approx(r4.summary[key], rel=1e-4)
    assert c1.state.state_of_charge == pytest.approx(c4.state.state_of_charge, abs=1e-6)


def test_heat_in_equals_stored_plus_out_and_the_audit(heated):
    coupling, result = heated[0.05]
    bal = coupling.balance()
    # the network's balance (exact steps, step-mean boundary flows): 1e-6 required
    assert abs(bal["closure_error_J"]) < 1e-6 * bal["heat_in_J"]
    assert bal["stored_J"] > 0.0 and bal["out_air_J"] > 0.0 and bal["out_engine_J"] > 0.0
    # the heat in is the run's own audit: the starter's loss rows (conservation of the map)
    audit = result.summary["energy_audit"]
    starter = sum(audit[row] for row in LOSS_ROWS)
    assert bal["heat_in_J"] == pytest.approx(starter, rel=1e-12)
    # and the battery node took the ohmic loss less the entropic cooling (Bernardi 1985)
    assert 0.0 < bal["battery_heat_J"] < audit["battery_resistance_J"]


def test_the_feedback_raises_the_armature_resistance_and_lowers_the_inrush():
    # a warm winding carries less current for the same voltage: the second run's peak is
    # lower than the first's, as the thesis's copper law (3.17) makes it
    c = thermal_coupling("ned-r78m45", T_COLD)
    r1 = simulate_thermal(c, duration=2.0)
    r2 = simulate_thermal(c, duration=2.0)
    assert c.state.nodes[0] > T_COLD + 5.0
    assert r2.summary["peak_current_A"] < r1.summary["peak_current_A"]


def _hold_in_conductance(result, loaded):
    """The hold-in winding's conductance the run used [S], measured on the circuit: battery
    current from the thesis battery's terminal voltage, u_b = u0 - R_i i_s, minus the
    armature current, over the starter terminal voltage."""
    from cranksim.model.operating import operating_point

    op = operating_point(loaded, T_COLD)
    b = op.parts["battery"]
    s = result.signals
    i_s = (b.u0 - s["battery_voltage"]) / b.r_internal
    g = (i_s - s["current"]) / s["starter_voltage"]
    return float(np.median(g[len(g) // 2 :]))


def test_the_hold_in_current_falls_with_the_solenoid_temperature_by_the_copper_law():
    loaded = load_params("ned-r78m45")
    sol = loaded.params.solenoid
    g = {}
    for t_c in (20.0, 120.0):
        c = thermal_coupling(loaded, T_COLD)
        c.state.nodes[SOLENOID] = 273.15 + t_c
        # one chunk longer than the run: the conductance stays at the initial temperature
        g[t_c] = _hold_in_conductance(simulate_thermal(c, duration=0.5, chunk=1.0), loaded)
    # copper law (thesis 3.7.4 hold-in 1.17 Ohm at 20 C, alpha 0.00393 /K): at 120 C the
    # winding is 1.393 x 1.17 Ohm; the measured conductance to 1e-6 (the voltages are rows)
    r20 = sol.hold_in_resistance * (1.0 + sol.winding_alpha * (293.15 - sol.winding_t_ref))
    r120 = sol.hold_in_resistance * (1.0 + sol.winding_alpha * (393.15 - sol.winding_t_ref))
    assert g[20.0] == pytest.approx(1.0 / r20, rel=1e-6)
    assert g[120.0] == pytest.approx(1.0 / r120, rel=1e-6)
    assert g[120.0] / g[20.0] == pytest.approx(1.0 / 1.393, rel=1e-9)


def test_the_start_overrides_put_the_carried_states_into_the_operating_point():
    from cranksim.model.operating import operating_point
    from cranksim.params.loader import apply_overrides

    loaded = load_params("ned-r78m45")
    c = thermal_coupling(loaded, T_COLD)
    c.state.nodes[:] = 273.15 + np.array([100.0, 80.0, 120.0, -10.0, 0.0, 50.0])
    c.state.electrolyte = 273.15 - 20.0
    c.state.state_of_charge = 0.9
    op = operating_point(apply_overrides(loaded, start_overrides(c)), T_COLD)
    s, sol, b = loaded.params.starter, loaded.params.solenoid, loaded.params.battery
    # by hand: copper (3.17), ferrite Kt (3.13), Arrhenius Ri (thesis 2.3.1), U0 along the
    # set's OCV line (0.76 V x the charge drawn)
    assert op.values["starter"]["ra"] == pytest.approx(s.ra_ref * (1 + 0.0039 * 80.0))
    # the field at -10 C: Kt = K(0 C) (1 - 0.002 (-10)) = 1.02 K(0 C)
    assert op.values["starter"]["kt_load"] == pytest.approx(1.02 * s.kt_load_ref)
    assert op.values["starter"]["kt_no_load"] == pytest.approx(1.02 * s.kt_no_load_ref)
    r_hold = sol.hold_in_resistance * (1 + sol.winding_alpha * 30.0)
    assert op.values["solenoid"]["hold_in_resistance"] == pytest.approx(r_hold)
    arr = np.exp(b.activation_energy / 8.314462618 * (1 / 253.15 - 1 / b.t_ref))
    u0, r_i = op.parts["battery"]
    assert r_i == pytest.approx(b.r_internal_ref * arr, rel=1e-9)
    u_expected = b.u0_ref + b.u0_temperature_coefficient * (253.15 - b.t_ref) - 0.1 * 0.76
    assert u0 == pytest.approx(u_expected, abs=1e-9)


@pytest.mark.parametrize("feedback", [False, True])
def test_the_start_hook(feedback):
    # +20 C: the engine starts, so the whole start goes back to events (the key release,
    # the idle hold) and the thermal run must go back with it
    plain = simulate_start("ned-r78m45", 293.15)
    c = thermal_coupling("ned-r78m45", 293.15, feedback=feedback)
    hook = StartHook(c)
    res = simulate_start("ned-r78m45", 293.15, cranking_hook=hook)
    hook.finish()
    assert hook.run is not None
    if not feedback:  # observed only: the start is the plain start
        assert _max_relative(plain.signals, res.signals) == 0.0
        assert res.summary["time_to_idle_s"] == plain.summary["time_to_idle_s"]
    else:
        assert res.summary["started"]
    # heat in = the cranking audit's starter rows + the engagement's windings and motor:
    # counted once, whatever the start went back to
    audit, eng = res.summary["energy_audit"], res.summary["engagement_energy_audit"]
    cranking = sum(audit[r] for r in LOSS_ROWS)
    engagement = sum(
        eng[k]
        for k in ("pull_in_winding_J", "hold_in_winding_J", "motor_resistance_J", "motor_losses_J")
    )
    bal = c.balance()
    assert bal["heat_in_J"] == pytest.approx(cranking + engagement, rel=1e-12)
    assert abs(bal["closure_error_J"]) < 1e-6 * bal["heat_in_J"]
    assert c.time == pytest.approx(res.summary["end_time_s"], abs=1e-9)


def test_the_start_aid_stays_on_the_battery_with_the_feedback():
    # the glow plugs' load (Source.g_aux, set by simulate_start between 10 ms pieces) must
    # survive the thermal run's source replacements: without it the -25 C cranking voltage
    # before the first fire is 0.26 V higher (docs/start_acceptance.md); the feedback itself
    # moves it by far less in the first 0.3 s (the winding warms by a few K)
    plain = simulate_start("ned-r78m45", T_COLD, aid="glow_plugs")
    c = thermal_coupling("ned-r78m45", T_COLD, feedback=True)
    hook = StartHook(c)
    res = simulate_start("ned-r78m45", T_COLD, aid="glow_plugs", cranking_hook=hook)
    hook.finish()

    def voltage_at(r, t):
        s = r.signals
        return float(np.interp(t, s["time"], s["battery_voltage"]))

    for t in (0.2, 0.3):
        assert voltage_at(res, t) == pytest.approx(voltage_at(plain, t), abs=0.05)
    assert res.summary["started"] == plain.summary["started"]
