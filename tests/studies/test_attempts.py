"""Repeated attempts (cranksim.studies.attempts, issue 22): the -25 C sequence of the
acceptance, the battery's recovery in the pauses against its RC relaxation, the insulation
warnings and failures, a solenoid that no longer pulls in hot."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cranksim.errors import SimulationError
from cranksim.model.operating import operating_point
from cranksim.params.loader import apply_overrides, load_params
from cranksim.physics.solenoid import circuit_reluctance, magnetic_force, magnetomotive_force
from cranksim.solve.start import REASON_COMPRESSION, REASON_WEAK_SOLENOID
from cranksim.solve.thermal import ThermalState
from cranksim.studies.attempts import attempts, history_table

T = 248.15  # -25 C


@pytest.fixture(scope="module")
def five():
    """Five 10 s cranking runs with 30 s pauses at -25 C, the default set with the friction
    laws of 0.3 (``models.friction = "thesis"``), on which the phase-1 prototype's numbers
    below were computed (the default components friction draws about 5 % less current at
    -25 C: 78.9 C winding and 0.937 after the fifth, README)."""
    p = apply_overrides(load_params("ned-r78m45"), {"models.friction": "thesis"})
    return attempts(p, T, crank=10.0, pause=30.0, count=5, start=False)


def test_the_armature_warms_and_the_charge_falls_attempt_by_attempt(five):
    rows = five.attempts
    assert len(rows) == 5 and five.stopped is None and five.failure is None
    winding = [a.end_C["winding_C"] for a in rows]
    soc = [a.state_of_charge for a in rows]
    assert all(b > a + 10.0 for a, b in zip(winding, winding[1:], strict=False))
    assert all(b < a for a, b in zip(soc, soc[1:], strict=False))
    # the warmer battery (electrolyte) and hotter armature lift the lowest voltage
    u = [a.min_battery_voltage_V for a in rows]
    assert all(b > a for a, b in zip(u, u[1:], strict=False))
    # against the phase-1 prototype (docs/starter_thermal_attempts.py: an independent
    # computation, one simulate per attempt with the states as overrides and the network
    # stepped after it at 1 ms): winding 82.0 C, commutator 101.1 C, SoC 0.934, electrolyte
    # -22.48 C after the fifth attempt. The coupled run feeds the heating back within the
    # attempt too (Kt, hold-in): 1 K, 0.002 and 0.1 K allowed
    last = rows[-1]
    assert last.end_C["winding_C"] == pytest.approx(82.0, abs=1.0)
    assert last.end_C["commutator_C"] == pytest.approx(101.1, abs=1.5)
    assert last.state_of_charge == pytest.approx(0.934, abs=0.002)
    assert last.end_C["electrolyte_C"] == pytest.approx(-22.48, abs=0.1)
    assert last.hottest_winding == "winding" and not five.warnings


def test_the_sequence_closes_its_heat_balance(five):
    bal = five.balance
    assert abs(bal["closure_error_J"]) < 1e-6 * bal["heat_in_J"]
    # 12.7-13 kJ a 10 s attempt into the starter (phase 1: 12.7 kJ)
    assert 5 * 12.0e3 < bal["heat_in_J"] < 5 * 14.0e3


def test_the_time_constants_against_the_estimates_from_the_masses(five):
    tc = five.time_constants
    est = tc["estimates_from_masses"]
    rest = tc["rest"]
    # the slowest mode is the rotor's escape to the stator: the group estimate sum C/sum G
    # is its order (the stator warms meanwhile, so the mode is slower); the fastest is the
    # winding against core and commutator, between the two-body estimates
    assert est["rotor_to_stator"] < rest[0] < 1.5 * est["rotor_to_stator"]
    assert 0.5 * est["winding_core"] < rest[-1] < est["winding_core"]
    assert tc["cranking"][0] < rest[0]  # the air gap conducts better when turning


def test_the_history_covers_the_sequence(five):
    h = five.history
    assert np.all(np.diff(h["time"]) > 0.0)
    end = five.windows[-1][1] + 30.0
    assert h["time"][-1] == pytest.approx(end, abs=1e-6)
    table = history_table(h)
    assert table["winding_C"][0] == pytest.approx(-25.0)
    assert table["state_of_charge"][-1] == pytest.approx(five.attempts[-1].state_of_charge)
    # the pauses begin 30 s apart from the end of each run
    starts = [w[0] for w in five.windows]
    ends = [w[1] for w in five.windows]
    np.testing.assert_allclose(np.array(starts[1:]) - np.array(ends[:-1]), 30.0, atol=1e-9)


def test_whole_starts_carry_the_states_through_the_start():
    r = attempts("ned-r78m45", T, crank=3.0, pause=30.0, count=2, start=True)
    a, b = r.attempts
    assert a.started is False and a.reason == REASON_COMPRESSION  # -25 C, no aid
    assert b.peak_C["winding_C"] > a.peak_C["winding_C"] > -20.0
    assert b.state_of_charge < a.state_of_charge < 1.0
    # the pause is counted from the key release (the start runs 2 s after it)
    assert r.windows[1][0] - r.windows[0][1] == pytest.approx(30.0 - 2.0, abs=0.01)
    assert abs(r.balance["closure_error_J"]) < 1e-6 * r.balance["heat_in_J"]


def test_the_battery_recovers_as_its_rc_branch_in_the_pauses():
    # the one-RC battery of ned-r78m45-improved: after an attempt its polarisation relaxes
    # as v1 exp(-t / R1 C1), R1 by hand at the electrolyte temperature and state of charge
    # (Arrhenius, Ea 10 kJ/mol; 1 + k (1 - soc)^2 / soc)
    name = "ned-r78m45-improved"
    r = attempts(name, T, crank=2.0, pause=10.0, count=2, start=False, pause_samples=9)
    b = load_params(name).params.battery
    h = r.history
    t_end = r.windows[0][1]
    k = int(np.argmin(np.abs(h["time"] - t_end)))
    v_end, t_e, soc = h["polarisation_voltage"][k], h["electrolyte"][k], h["state_of_charge"][k]
    assert v_end > 0.1  # 2 s at ~370 A charged the branch
    r1 = b.r1_ref * math.exp(b.activation_energy / 8.314462618 * (1 / t_e - 1 / b.t_ref))
    r1 *= 1.0 + b.r_soc_coefficient * (1.0 - soc) ** 2 / soc
    pause = slice(k + 1, k + 11)
    dt = h["time"][pause] - t_end
    np.testing.assert_allclose(
        h["polarisation_voltage"][pause], v_end * np.exp(-dt / (r1 * b.c1)), rtol=1e-9
    )
    assert r.attempts[1].state_of_charge < r.attempts[0].state_of_charge


def test_insulation_warning_and_failure():
    hot = ThermalState(np.array([363.15, 363.15, 363.15, T, T, T]), T, 1.0)
    loaded = apply_overrides(
        load_params("ned-r78m45"),
        {
            "starter_thermal.winding_insulation_limit": 373.15,
            "starter_thermal.winding_insulation_failure": 523.15,
        },
    )
    warned = attempts(loaded, T, crank=5.0, count=2, start=False, initial=hot)
    assert warned.failure is None and len(warned.attempts) == 2
    assert warned.warnings and "armature winding" in warned.warnings[0]
    assert "100 C" in warned.warnings[0]
    failing = apply_overrides(loaded, {"starter_thermal.winding_insulation_failure": 376.15})
    failed = attempts(failing, T, crank=5.0, count=3, start=False, initial=hot)
    assert len(failed.attempts) == 1 and failed.stopped.startswith("failure at attempt 1")
    assert "failure limit 103 C" in failed.failure


def _static_pull_in_force(loaded, t_solenoid):
    """Magnetic pull at the rest gap with the steady currents of both windings, the motor
    stalled (the pull-in winding in series with it, the hold-in across the supply behind the
    battery and control resistances), each winding at ``t_solenoid`` [K] by the copper law
    (thesis 3.5.2, 3.7.4; reluctance model of physics/solenoid.py)."""
    op = operating_point(loaded, T)
    sol = loaded.params.solenoid
    warm = 1.0 + sol.winding_alpha * (t_solenoid - sol.winding_t_ref)
    r_p, r_h = sol.pull_in_resistance * warm, sol.hold_in_resistance * warm
    b, m = op.parts["battery"], op.parts["motor"]
    r_m = m.ra + m.r_brush + m.r_stray
    u50 = b.u0 / (1.0 + (b.r_internal + sol.control_resistance) * (1 / (r_p + r_m) + 1 / r_h))
    mmf = magnetomotive_force(sol.pull_in_turns, u50 / (r_p + r_m), sol.hold_in_turns, u50 / r_h)
    rel = circuit_reluctance(
        0.0, sol.plunger_travel, sol.residual_gap, sol.pole_area, sol.iron_reluctance
    )
    return float(magnetic_force(mmf, rel, sol.pole_area))


def test_a_hot_solenoid_no_longer_pulls_in():
    base = load_params("ned-r78m45")
    cold, hot = _static_pull_in_force(base, T), _static_pull_in_force(base, 423.15)
    assert hot < 0.5 * cold  # 150 C: both windings 1.69 x their -25 C resistance
    k = 3000.0  # a return spring preloaded to the geometric mean of the two pulls
    spring = apply_overrides(
        base,
        {
            "solenoid.return_spring_stiffness": k,
            "solenoid.return_spring_preload": math.sqrt(cold * hot) / k,
        },
    )
    ok = attempts(spring, T, crank=1.0, count=1, start=False)
    assert ok.failure is None and ok.attempts[0].mean_crank_speed_rpm > 100.0
    state = ThermalState(np.array([T, T, T, T, T, 423.15]), T, 1.0)
    bad = attempts(spring, T, crank=1.0, count=3, start=False, initial=state)
    assert len(bad.attempts) == 1 and bad.attempts[0].reason == REASON_WEAK_SOLENOID
    assert bad.failure.startswith(REASON_WEAK_SOLENOID) and "150.0 C" in bad.failure
    assert bad.attempts[0].mean_current_A is None  # it never cranked


@pytest.mark.parametrize(
    "kw, field",
    [
        ({"crank": 0.0}, "crank"),
        ({"pause": -1.0}, "pause"),
        ({"count": 0}, "count"),
        ({"crank": 100.0, "start": True}, "crank"),
    ],
)
def test_bad_arguments_are_refused(kw, field):
    args = {"crank": 1.0, "pause": 1.0, "count": 1, "start": False, **kw}
    with pytest.raises(SimulationError, match=field):
        attempts("ned-r78m45", T, **args)
