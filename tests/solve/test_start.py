"""The whole start, key-on to idle (:func:`cranksim.solve.start.simulate_start`), against
independent references: conservation of energy, the fuel's heating value, Ohm's law, the
solenoid's force balance at rest, the air-standard cycle, published start times, and the
run's own convergence in the step and the recording stride.

The phases have their own tests (tests/model/test_engagement.py for the pull-in,
tests/model/test_start_combustion.py for injection, ignition and heat release); these check
the assembled start. Every run here is a few tens of milliseconds except the failed cold
start, which cranks the full ``start.max_cranking_time`` (10 s simulated, about 1 s wall).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import pytest

import cranksim.solve.start as start_module
from cranksim.errors import CranksimError, ParameterError, SimulationError
from cranksim.model import start_aids
from cranksim.model.operating import operating_point
from cranksim.params.loader import apply_overrides, load_params
from cranksim.results.result import Result
from cranksim.solve.start import (
    REASON_COMPRESSION,
    REASON_NO_FUEL,
    REASON_NO_PULL_IN,
    REASON_WEAK_SOLENOID,
    RECORD_TIME,
    load_test_voltage,
    simulate_start,
)

C0 = 273.15
SET = "ned-r78m45"
MU0 = 4.0e-7 * math.pi  # [H/m], written out here (not imported) for the hand formulas
H = 2.0e-4  # [s] the set's start.time_step (asserted in test_default_step_is_the_sets)
RPM = 60.0 / (2.0 * math.pi)


@dataclass
class Start:
    """A start and the first-law gas it ran with (the Result does not carry the gas state:
    ``simulate_start`` reads it from its local ``Run``; the spy below keeps the same tuple,
    whose per-cylinder state array the compiled run mutates in place)."""

    result: Result
    gas: Any

    @property
    def summary(self) -> dict[str, Any]:
        return self.result.summary


def _start(params: Any = SET, temperature_c: float = 20.0, **kwargs: Any) -> Start:
    captured = []

    def spy(op, gas, theta0, *more):
        g = start_aids.start_gas(op, gas, theta0, *more)
        captured.append(g)
        return g

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(start_module, "start_gas", spy)
        r = simulate_start(params, C0 + temperature_c, **kwargs)
    return Start(r, captured[-1] if captured else None)


def _with(**overrides: Any):
    return apply_overrides(load_params(SET), overrides)


@pytest.fixture(scope="module")
def warm() -> Start:
    """+20 C, the default set, default step and recording."""
    return _start()


@pytest.fixture(scope="module")
def warm_fine() -> Start:
    """+20 C, every step recorded (the times resolved to one step)."""
    return _start(record_every=1)


@pytest.fixture(scope="module")
def tooth_on_tooth() -> Start:
    """+20 C, the pinion arriving almost tooth on tooth (0.49 pitch off a gap)."""
    return _start(_with(**{"pinion.tooth_phase": 0.49}))


def test_default_step_is_the_sets(warm):
    assert warm.summary["time_step_s"] == H == load_params(SET).params.start.time_step


# ---------------------------------------------------------------- a warm start
def test_warm_start_starts_and_its_times_are_ordered(warm):
    # Measured: mesh 15.05 ms, first fire 371.0 ms, key release 771.0 ms, idle 772.0 ms.
    s = warm.summary
    assert s["started"] is True and s["reason"] is None
    # causality: the engine cannot fire before it turns (the pinion meshes first); the
    # driver releases the key start.key_release_delay after the first fire (the default
    # rule 'first_fire'), resolved to the step; idle is looked for only with the key
    # released (so key release <= idle holds by construction)
    st = load_params(SET).params.start
    assert st.key_release == "first_fire" and s["key_release_rule"] == "first_fire"
    assert s["time_to_mesh_s"] < s["time_to_first_fire_s"]
    assert s["time_to_first_fire_s"] <= s["key_release_s"] <= s["time_to_idle_s"]
    release = s["time_to_first_fire_s"] + st.key_release_delay
    assert release - 1e-9 <= s["key_release_s"] <= release + H + 1e-9
    # the definition of "started", read back from the trace: from time_to_idle_s the speed
    # stays above idle_speed (1 - idle_tolerance) for idle_hold_time
    st = load_params(SET).params.start
    t, w = warm.result.signals["time"], warm.result.signals["crank_speed"]
    hold = (t >= s["time_to_idle_s"]) & (t <= s["time_to_idle_s"] + st.idle_hold_time)
    assert t[-1] >= s["time_to_idle_s"] + st.idle_hold_time - 1e-9
    assert np.all(w[hold] >= st.idle_speed * (1.0 - st.idle_tolerance))
    # key released: the key signal is 0 and the armature current is that of the open
    # contacts, |u0 - e| / 1 MOhm < 30 uA (Ohm's law; e < 15 V at any speed reached here)
    after = t > s["key_release_s"]
    assert np.all(warm.result.signals["key"][after] == 0.0)
    assert np.all(np.abs(warm.result.signals["current"][after]) < 30e-6)


def test_energy_audits_close(warm):
    # Conservation of energy. Cranking phases: battery chemical energy = losses + work on
    # the gas + stored at the end + the contact arc, closure < 1e-3 of the input (the
    # ETD2 step and the located clutch events; measured 1.45e-5 of 2256 J). Pull-in phase:
    # the RK4 truncation error, < 1e-8 (as tests/model/test_engagement.py; measured 1.2e-15
    # of 4.33 J).
    a = warm.summary["energy_audit"]
    assert a["battery_chemical_J"] > 100.0  # a real balance, not 0 = 0
    assert abs(a["closure_error_fraction"]) < 1e-3
    e = warm.summary["engagement_energy_audit"]
    assert e["battery_chemical_J"] > 1.0
    assert abs(e["closure_error_fraction"]) < 1e-8


def test_fuel_heat_is_the_cylinders_sum_and_below_the_fuel_energy(warm):
    # The summary's heat is the sum of the cylinders' cumulative fuel_heat (the same numbers,
    # rel 1e-12); each cylinder released less than its injected fuel x LHV x combustion
    # efficiency, since the Wiebe fraction 1 - exp(-a y^(m+1)) < 1 (Heywood 1988 eq 9.23) and
    # a misfired charge releases nothing. Measured: 9518 J of 10234 J (0.930: the air limit
    # and the Wiebe tail).
    g = warm.gas.state
    s = warm.summary
    st = load_params(SET).params.start
    heat_per_kg = st.lower_heating_value * st.combustion_efficiency
    a = s["energy_audit"]
    assert a["fuel_heat_released_J"] == pytest.approx(float(g["fuel_heat"].sum()), rel=1e-12)
    assert s["fuel_injected_g"] == pytest.approx(float(g["fuel_injected"].sum()) * 1e3, rel=1e-12)
    assert s["fires"] == int(g["fires"].sum()) and s["misfires"] == int(g["misfires"].sum())
    assert np.all(g["fuel_heat"] <= g["fuel_injected"] * heat_per_kg)  # equal when unfuelled
    assert a["fuel_heat_released_J"] < s["fuel_injected_g"] * 1e-3 * heat_per_kg
    # it fired, so it released heat
    assert s["fires"] > 0 and a["fuel_heat_released_J"] > 0.0


def test_indicated_work_is_below_the_air_standard_efficiency(warm):
    # Second law, air-standard bound: no cycle of compression ratio r with heat added to an
    # ideal gas of gamma <= 1.4 converts more than the constant-volume cycle's
    # 1 - r^(1 - gamma) of the heat (Heywood 1988 eq 5.31: 0.686 at r = 18); wall heat,
    # blow-by, late burning and the motored cycles only lower it. It is positive: the engine
    # ran up to idle with the starter disengaged. Measured: 2528 J of 9518 J (0.266).
    r = load_params(SET).params.engine.compression_ratio
    a = warm.summary["energy_audit"]
    w, q = a["indicated_work_of_gas_J"], a["fuel_heat_released_J"]
    assert 0.0 < w < (1.0 - r ** (1.0 - 1.4)) * q


def test_peak_current_is_below_the_stall_current(warm):
    # Ohm's law: with the back-EMF >= 0 (the motor never turns backwards) and the hold-in
    # current only adding to the battery's drop, L di/dt <= u0 - (r_b + r_cable + R_m) i, so
    # a current starting below u0 / (r_b + r_cable + R_m) stays below it. Measured 1216.5 A
    # against 1248.6 A.
    op = operating_point(load_params(SET), C0 + 20.0)
    b, m = op.parts["battery"], op.parts["motor"]
    r_motor = m.ra + m.r_brush + m.r_stray
    stall = b.u0 / (b.r_internal + op.values["cable"]["resistance"] + r_motor)
    assert 0.0 < warm.summary["peak_current_A"] < stall


def test_time_to_idle_lies_in_the_published_range(warm):
    # Published key-on to idle times of car engines, 0.35-2.0 s:
    # - Mazda i-stop (combustion restart) 0.35 s, "about half of the time taken by
    #   conventional starter-motor idling stop systems"
    #   (https://archive.is/20151206221002/http:/www2.mazda.com/en/technology/env/i-stop/);
    # - Valeo i-StARS restart of PSA HDi diesels 400 ms;
    # - GM 2019 Cadillac CTS autostart: "If the crank time exceeds 2 s, a manual ignition
    #   switch restart will be necessary".
    # Measured: 0.518 s.
    assert 0.35 <= warm.summary["time_to_idle_s"] <= 2.0


def test_hold_in_current_while_cranking_is_the_published_one(warm):
    # Nuckolls, "Let's Talk About Starter Solenoids" (studylib.net/doc/18071280): the coil
    # "might typically draw 8 to 10 amps during engine cranking". The cranking mean of the
    # hold-in current (thesis 1.17 Ohm across the sagging starter voltage), from the mesh to
    # the first fire, must lie inside (measured 8.94 A at +20 C).
    s = warm.result.signals
    cranking = (s["key"] > 0.5) & (s["time"] > warm.summary["time_to_mesh_s"])
    cranking &= s["time"] < warm.summary["time_to_first_fire_s"]
    assert 8.0 <= float(np.mean(s["hold_in_current"][cranking])) <= 10.0


def test_two_runs_are_identical(warm):
    # determinism: fixed steps, no random input, compiled code: bit for bit
    again = _start()
    assert json.dumps(again.summary, sort_keys=True) == json.dumps(warm.summary, sort_keys=True)
    assert again.result.signals.keys() == warm.result.signals.keys()
    for name, x in warm.result.signals.items():
        assert np.array_equal(again.result.signals[name], x), name


# ---------------------------------------------------------------- recording and the step
@pytest.mark.parametrize("record_every", [7, 30])
def test_record_every_moves_the_times_by_at_most_one_recorded_interval(warm_fine, record_every):
    # The key release is resolved to the step and the first fire comes from the gas state
    # (its crank angle, on the recorded time axis); the idle band is judged on recorded rows,
    # so recording every n-th step can move it by less than n steps (n h). The pull-in phase
    # does not depend on it. Measured (every step, every 7th, every 30th): first fire
    # 371.366, 371.366, 371.360 ms; idle 517.05, 517.05, 519.55 ms.
    ref = warm_fine.summary
    s = _start(record_every=record_every).summary
    interval = record_every * H
    assert s["time_to_mesh_s"] == ref["time_to_mesh_s"]
    assert abs(s["time_to_first_fire_s"] - ref["time_to_first_fire_s"]) <= interval + 1e-12
    assert abs(s["time_to_idle_s"] - ref["time_to_idle_s"]) <= interval + 1e-12


def test_key_is_released_at_the_recorded_row_that_reaches_the_release_speed():
    # start.key_release = 'speed': "the key is released when the crank speed reaches
    # start.key_release_speed"; every step recorded, so within one step of it
    st = load_params(SET).params.start
    run = _start(_with(**{"start.key_release": "speed"}), record_every=1)
    s = run.summary
    sig = run.result.signals
    t, w = sig["time"], sig["crank_speed"]
    reached = np.nonzero((t > s["time_to_mesh_s"]) & (w >= st.key_release_speed))[0]
    t_cross = float(t[reached[0]])
    assert 0.0 <= s["key_release_s"] - t_cross <= H + 1e-12


def test_times_converge_as_the_step_halves(warm_fine):
    # Step convergence: halving the cranking step moves the first fire and the idle time by
    # less than 2 ms (both recorded on every step, so resolved to one step). Measured:
    # first fire 373.021 ms (2e-4 s) and 373.020 ms (1e-4 s), idle 773.246 and 773.146 ms.
    fine = _start(time_step=H / 2, record_every=1).summary
    ref = warm_fine.summary
    assert fine["started"] and ref["started"]
    assert abs(fine["time_to_first_fire_s"] - ref["time_to_first_fire_s"]) < 2e-3
    assert abs(fine["time_to_idle_s"] - ref["time_to_idle_s"]) < 2e-3


# ---------------------------------------------------------------- tooth on tooth
def test_tooth_on_tooth_start_meshes_later_and_still_starts(warm, tooth_on_tooth):
    # The pinion abuts and meshes only after the motor has turned it into a gap, so later
    # than a pinion arriving in a gap (phase 0). Measured: 20.94 ms against 15.05 ms; idle
    # at 0.519 s.
    s = tooth_on_tooth.summary
    assert warm.summary["engagement"]["abutted"] is False
    assert s["engagement"]["abutted"] is True
    assert s["time_to_mesh_s"] > warm.summary["time_to_mesh_s"]
    assert s["started"] is True and s["reason"] is None
    # conservation of energy of the pull-in phase with the abutment and the snap-in
    # (measured 3.9e-13)
    assert abs(s["engagement_energy_audit"]["closure_error_fraction"]) < 1e-8


def test_tooth_on_tooth_cranking_audit_closes(tooth_on_tooth):
    # conservation of energy of the cranking phases, as for the pinion arriving in a gap
    assert abs(tooth_on_tooth.summary["energy_audit"]["closure_error_fraction"]) < 1e-3


# ---------------------------------------------------------------- a low battery
def _pull_in_threshold(temperature_k: float) -> float:
    """Source voltage u0 [V] below which the solenoid can never pull in at rest.

    At rest (x = 0) the flux rises monotonically to its steady value, and the motor's
    back-EMF only lowers the pull-in current, so the largest pull at rest is the steady one
    with the motor stalled: the windings are resistors, i_h = u50 / R_h,
    i_p = u50 / (R_p + R_m), u50 = u0 / (1 + r_s / R_h + r_s / (R_p + R_m)) with
    r_s = r_b + r_c (the control resistance carries both). The pull is
    F = mmf^2 / (2 mu0 A R^2), R = R_iron + (gap0 + gap_res) / (mu0 A); it must beat the
    spring preload k x0 (15 N here).
    """
    p = load_params(SET).params
    op = operating_point(load_params(SET), temperature_k)
    m = op.parts["motor"]
    r_motor = m.ra + m.r_brush + m.r_stray
    s = p.solenoid

    def copper(r_ref):
        return r_ref * (1.0 + s.winding_alpha * (temperature_k - s.winding_t_ref))

    r_pm = copper(s.pull_in_resistance) + r_motor
    r_h = copper(s.hold_in_resistance)
    r_s = op.parts["battery"].r_internal + s.control_resistance
    rel = s.iron_reluctance + (s.plunger_travel + s.residual_gap) / (MU0 * s.pole_area)
    mmf = rel * math.sqrt(2.0 * MU0 * s.pole_area * s.return_spring_stiffness
                          * s.return_spring_preload)  # fmt: skip
    u50 = mmf / (s.pull_in_turns / r_pm + s.hold_in_turns / r_h)
    return u50 * (1.0 + r_s / r_pm + r_s / r_h)


def _battery_at(u0: float, temperature_k: float, **more: Any):
    """The set with u0_ref chosen so that the source voltage at temperature_k is u0."""
    b = load_params(SET).params.battery
    ref = u0 - b.u0_temperature_coefficient * (temperature_k - b.t_ref)
    return _with(**{"battery.u0_ref": ref, **more})


def test_battery_too_low_to_pull_in_the_solenoid():
    # Threshold 3.87 V at +20 C (mmf 2872 A, u50 3.54 V); at 0.8 of it the plunger never
    # leaves its rest stop and the start fails for that reason.
    t = C0 + 20.0
    u_min = _pull_in_threshold(t)
    params = _battery_at(0.8 * u_min, t)
    assert operating_point(params, t).parts["battery"].u0 == pytest.approx(0.8 * u_min, rel=1e-12)
    r = simulate_start(params, t)
    s = r.summary
    assert s["started"] is False
    assert s["reason"] == REASON_NO_PULL_IN == "solenoid did not pull in: battery voltage collapsed"
    assert s["engagement"]["status"] == "not pulled in"
    assert s["engagement"]["time_contacts_s"] is None  # JSON null, never NaN
    assert np.all(r.signals["plunger_travel"] == 0.0)
    assert s["fires"] == 0 and s["time_to_mesh_s"] is None  # never meshed


def test_a_solenoid_too_weak_for_its_spring_is_not_blamed_on_the_battery():
    # a reluctance 300x the design's cannot pull against the 15 N preload at any battery
    # voltage; the battery then holds above its load-test minimum (9.6 V at 20 C, the
    # service load test), so the reason names the solenoid, not the battery
    p = apply_overrides(load_params(SET), {"solenoid.iron_reluctance": 1e8})
    s = simulate_start(p, C0 + 20.0).summary
    assert s["started"] is False and s["reason"] == REASON_WEAK_SOLENOID
    assert s["min_battery_voltage_V"] > load_test_voltage(C0 + 20.0, 12.6) == 9.6


def test_no_fuel_is_its_own_reason():
    p = apply_overrides(
        load_params(SET), {"start.fuel_per_stroke": 0.0, "start.max_cranking_time": 1.0}
    )
    s = simulate_start(p, C0 + 20.0).summary
    assert s["started"] is False and s["reason"] == REASON_NO_FUEL and s["fires"] == 0


def test_battery_just_above_the_threshold_pulls_in():
    # the other side of the threshold: at 1.2 of it the pull at rest beats the preload and
    # the contacts close (later than the 15 ms at 12.5 V); cranking at 4.6 V then fails
    # otherwise. The cranking is shortened (0.5 s, 0.1 s after release) to keep this cheap.
    # Measured: contacts at 49.3 ms, "cranking speed too low" (47 rpm).
    t = C0 + 20.0
    params = _battery_at(
        1.2 * _pull_in_threshold(t),
        t,
        **{"start.max_cranking_time": 0.5, "start.time_after_release": 0.1},
    )
    s = simulate_start(params, t).summary
    assert s["engagement"]["status"] == "engaged"
    assert s["engagement"]["time_contacts_s"] > 0.015
    assert s["reason"] != REASON_NO_PULL_IN


# ---------------------------------------------------------------- cold starts
def test_cold_unaided_start_fails_on_compression_temperature():
    # -20 C without a start aid: the charge does not reach the ignition temperature; every
    # injection misfires. Measured: 0 fires, 82 misfires, 4.108 g injected, mean cranking
    # speed 203 rpm, key released after 10.01 s of cranking.
    r = simulate_start(SET, C0 - 20.0, early_exit=False)  # the whole 10 s of cranking
    s = r.summary
    st = load_params(SET).params.start
    n_cyl = load_params(SET).params.engine.cylinders
    assert s["started"] is False
    assert s["reason"] == REASON_COMPRESSION == "compression temperature too low"
    assert s["fires"] == 0 and s["misfires"] > 0
    # mass balance: below idle speed every injection is the full start quantity, and each
    # one misfired (the window closed without ignition), so injected = misfires x m_f
    m_f = st.fuel_per_stroke * st.fuel_density
    assert s["fuel_injected_g"] * 1e-3 == pytest.approx(s["misfires"] * m_f, rel=1e-9)
    # one injection per cylinder per 720 deg after the ECU's synchronisation angle: n_cyl
    # (turned / 4 pi) within [-2 n_cyl, +n_cyl] (whole cycles at the two ends; the last
    # window may still be open at the end). Measured: 82 against 82.09.
    theta = r.signals["crank_angle"]
    cycles = (theta[-1] - (theta[0] + st.sync_angle)) / (4.0 * math.pi)
    assert n_cyl * (cycles - 2.0) <= s["misfires"] <= n_cyl * (cycles + 1.0)
    # the key was released by the cranking time limit, on the first recorded row past it
    # (rows every RECORD_TIME = 1 ms by default; 1e-6 s of summed-step round-off)
    cranked = s["key_release_s"] - s["time_to_mesh_s"]
    row = RECORD_TIME
    assert st.max_cranking_time - 1e-6 <= cranked <= st.max_cranking_time + row + 1e-6


def test_glow_plugs_make_it_fire_at_minus_20():
    # the same start with glow plugs: the film temperature at the plug ignites the charge.
    # Measured: 24 fires, 0 misfires, started, idle at 0.646 s.
    s = simulate_start(SET, C0 - 20.0, aid="glow_plugs").summary
    assert s["aid"] == "glow_plugs"
    assert s["fires"] > 0
    assert s["energy_audit"]["fuel_heat_released_J"] > 0.0


# ---------------------------------------------------------------- bad input
def test_unknown_aid_is_a_parameter_error_naming_the_field():
    with pytest.raises(ParameterError, match=r"start\.aid.*nonsense") as info:
        simulate_start(SET, C0 + 20.0, aid="nonsense")
    assert isinstance(info.value, CranksimError)


def test_polytrope_gas_is_refused_by_name():
    params = _with(**{"models.cylinder_gas": "polytrope"})
    with pytest.raises(SimulationError, match=r"cylinder_gas.*polytrope"):
        simulate_start(params, C0 + 20.0)


@pytest.mark.parametrize("temperature_c", [-31.0, 91.0])
def test_temperature_outside_the_validity_range_is_refused(temperature_c):
    # the thesis's validity range -30..+90 C (cranksim.units.T_MIN_K, T_MAX_K)
    with pytest.raises(SimulationError, match="validity range"):
        simulate_start(SET, C0 + temperature_c)


def test_record_every_below_one_is_refused():
    with pytest.raises(SimulationError, match="record_every"):
        simulate_start(SET, C0 + 20.0, record_every=0)


# ---------------------------------------------------------------- the key release rules
def test_key_released_at_the_time_of_the_time_rule():
    # start.key_release = 'time': released at key_release_time from key-on, to the step (the
    # last recorded interval resolved step by step)
    p = _with(**{"start.key_release": "time", "start.key_release_time": 0.55})
    s = _start(p).summary
    assert s["key_release_rule"] == "time"
    assert 0.55 - 1e-9 <= s["key_release_s"] <= 0.55 + H + 1e-9


def test_first_fire_rule_keeps_the_starter_on_for_the_delay():
    # a longer delay keeps the key on longer after the same first fire (the cranking before
    # the first fire is the same run, so the first fire does not move)
    a = _start(_with(**{"start.key_release_delay": 0.2})).summary
    b = _start(_with(**{"start.key_release_delay": 0.6})).summary
    assert a["time_to_first_fire_s"] == pytest.approx(b["time_to_first_fire_s"], abs=1e-12)
    for s, d in ((a, 0.2), (b, 0.6)):
        assert abs(s["key_release_s"] - (s["time_to_first_fire_s"] + d)) <= H + 1e-9


# ---------------------------------------------------------------- the glow plugs on the battery
@pytest.fixture(scope="module")
def cold_plugs() -> Start:
    """-25 C with glow plugs (the pre-glow of the Saab table, 12.5 s)."""
    return _start(temperature_c=-25.0, aid="glow_plugs")


def test_glow_plugs_draw_their_current_through_the_battery(cold_plugs):
    # Ohm's law at the battery, row by row: u_b = u_src - r_b (i_cable + i_aid), with the
    # cable's current the motor's plus the hold-in winding's and the aid's the recorded
    # aid current; exact (the trace is the source's own algebra), 1e-9 V
    op = operating_point(load_params(SET), C0 - 25.0)
    u0, r_b = op.parts["battery"].u0, op.parts["battery"].r_internal
    sig = cold_plugs.result.signals
    s = cold_plugs.summary
    crank = (sig["time"] > s["time_to_mesh_s"]) & (sig["key"] > 0.5)
    i_c = sig["current"] + sig["hold_in_current"]
    expected = u0 - r_b * (i_c + sig["aid_current"])
    # the plugs are on while cranking (starter heating: off once the engine ran 400 rpm)
    assert np.all(sig["aid_current"][crank & (sig["time"] < s["time_to_first_fire_s"])] > 10.0)
    assert np.max(np.abs(sig["battery_voltage"][crank] - expected[crank])) < 1e-9
    # the pre-glow: 12.5 s at -25 C (Saab: 10 s at -20 C, 15 s at -30 C), the plug hot
    d = s["aid_detail"]
    assert d["pre_glow_s"] == pytest.approx(12.5, rel=1e-12)
    assert 1150.0 < s["plug_temperature_K"] < 1400.0  # 880-1130 C (Duraterm 1000-1100 C)
    # the energy audit books the plugs' energy and still closes
    a = s["energy_audit"]
    assert a["aid_J"] > 100.0 and abs(a["closure_error_fraction"]) < 1e-3


def test_glow_plug_current_lowers_the_cranking_voltage_by_ohms_law(cold_plugs, monkeypatch):
    # The same start with the plugs' load taken off the battery (the plug temperature, hence
    # the ignition, as before): over the cranking before the first fire the mean battery
    # voltage is lower with the plugs by between the two Ohm's-law limits of their mean
    # current I: r_b R_s / (r_b + R_s) I (the motor's current free to follow, R_s = cable +
    # motor + the hold-in winding across it) and r_b I (the starter's current held).
    # Measured: 0.260 V for 49.1 A; limits 0.146 and 0.332 V.
    from cranksim.model.start_aids import GlowPlugs

    s = cold_plugs.summary
    with monkeypatch.context() as mp:
        mp.setattr(GlowPlugs, "conductance", lambda self, u: 0.0)
        unloaded = _start(temperature_c=-25.0, aid="glow_plugs")
    end = min(s["time_to_first_fire_s"], unloaded.summary["time_to_first_fire_s"])

    def window(r: Start) -> np.ndarray:
        t = r.result.signals["time"]
        return (t > s["time_to_mesh_s"] + 0.01) & (t < end)

    sig, sig0 = cold_plugs.result.signals, unloaded.result.signals
    drop = float(np.mean(sig0["battery_voltage"][window(unloaded)]) -
                 np.mean(sig["battery_voltage"][window(cold_plugs)]))  # fmt: skip
    i_aid = float(np.mean(sig["aid_current"][window(cold_plugs)]))
    op = operating_point(load_params(SET), C0 - 25.0)
    m = op.parts["motor"]
    r_b = op.parts["battery"].r_internal
    r_m = op.values["cable"]["resistance"] + m.ra + m.r_brush + m.r_stray
    r_s = 1.0 / (1.0 / r_m + op.values["solenoid"]["hold_in_conductance"])
    assert r_b * r_s / (r_b + r_s) * i_aid < drop < r_b * i_aid


def test_the_plugs_advanced_in_pieces_converge_with_the_piece(cold_plugs):
    # The plugs' thermal state is advanced between the pieces of the run (their time
    # constant, 2.5-4.5 s, is 250 times a 10 ms piece; tests/model/test_start_aids.py holds
    # the pieces against steps of 0.1 ms): pieces of 2 ms instead of 10 ms move the first
    # fire by less than 1 ms, the battery voltage before it by less than 10 mV and the plug
    # temperature by less than 2.5 K (a 10 ms piece holds it while it cools at up to
    # 200 K/s). Measured: 3 us, 1.6 mV, 1.2 K.
    a = cold_plugs.result
    b = simulate_start(SET, C0 - 25.0, aid="glow_plugs", chunk_time=0.002)
    t_fire = a.summary["time_to_first_fire_s"]
    assert abs(t_fire - b.summary["time_to_first_fire_s"]) < 1e-3
    grid = np.linspace(a.summary["time_to_mesh_s"], t_fire, 300)
    for name, tol in (("battery_voltage", 0.01), ("glow_plug_temperature", 2.5)):
        x = np.interp(grid, a.signals["time"], a.signals[name])
        y = np.interp(grid, b.signals["time"], b.signals[name])
        assert np.max(np.abs(x - y)) < tol, name


# ---------------------------------------------------------------- the ECU's supply
def test_the_default_battery_does_not_reset_the_ecu_at_plus_20(warm):
    e = warm.summary["ecu"]
    # the reset level of the TLE 4271-2 (4.65 V) with the regulator's and the feed's drops
    assert e["reset_voltage_V"] == pytest.approx(4.65 + 0.5 + 0.1, rel=1e-12)
    assert e["resets"] == 0 and e["running_at_end"] and e["injections_not_driven"] == 0
    assert warm.summary["min_battery_voltage_V"] > e["reset_voltage_V"] + 3.0
    assert np.all(warm.result.signals["ecu_running"] == 1.0)


def test_a_weak_battery_resets_the_ecu_and_costs_the_synchronisation():
    # A worn battery (three times the internal resistance) at +20 C: the inrush pulls the
    # battery below the reset level; the ECU boots again after its reboot time above the
    # release level and must synchronise once more (start.sync_angle from the crank angle
    # then), so no cylinder is injected before that angle. Measured: reset at 16.5 ms
    # (5.23 V), running again at 121.5 ms; it still starts.
    p = _with(**{"battery.r_internal_ref": 0.009})
    r = _start(p)
    s, e = r.summary, r.summary["ecu"]
    st = load_params(SET).params.start
    assert e["resets"] >= 1 and s["min_battery_voltage_V"] < e["reset_voltage_V"]
    assert e["last_boot_s"] - e["first_reset_s"] >= st.ecu_reboot_time - 1e-9
    sig = r.result.signals
    theta_boot = float(np.interp(e["last_boot_s"], sig["time"], sig["crank_angle"]))
    # the first injection is at a start of injection after the re-armed enable angle
    gas = r.gas.state
    assert float(gas["fuel_injected"].sum()) > 0.0
    theta_fire = float(gas["first_ignition_theta"][gas["fires"] > 0].min())
    assert theta_fire > theta_boot + st.sync_angle
    # the figure's ECU signal (the same state machine on the recorded voltage) agrees
    assert np.any(sig["ecu_running"] == 0.0)


def test_an_ecu_reset_that_ends_the_start_is_the_reason():
    # four times the internal resistance at -15 C: the ECU resets at the inrush and again
    # and again, never injects; the reason names the reset level and the time
    p = _with(**{"battery.r_internal_ref": 0.012, "start.max_cranking_time": 1.5,
                 "start.time_after_release": 0.2})  # fmt: skip
    s = simulate_start(p, C0 - 15.0).summary
    e = s["ecu"]
    assert s["started"] is False and s["fuel_injected_g"] == 0.0
    assert s["reason"] == f"ECU reset: battery below 5.25 V at {e['first_reset_s']:.3f} s"


def test_injectors_not_driven_is_its_own_reason():
    # injector drivers specified only from 12 V (a parameter study: the default is the 6 V
    # of ISO 16750-2 code A) on a battery whose rest voltage is 11.8 V never open the
    # injectors, key on or off; the ECU itself runs (far above its reset level)
    p = _battery_at(11.8, C0 + 20.0, **{"start.injector_min_voltage": 12.0,
                                        "start.max_cranking_time": 1.0,
                                        "start.time_after_release": 0.2})  # fmt: skip
    s = simulate_start(p, C0 + 20.0).summary
    assert s["started"] is False and s["reason"] == "injectors not driven"
    assert s["ecu"]["resets"] == 0 and s["ecu"]["injections_not_driven"] > 0
    assert s["fuel_injected_g"] == 0.0


# ---------------------------------------------------------------- the chamber walls, the spray
def test_the_walls_warm_by_no_more_than_the_heat_they_took(warm):
    # each cylinder's node (C, G per area over the TDC area A) ends above the soak and below
    # what all the heat the gas gave it could raise it to, C A dT <= Q (some leaks to the
    # deep metal). Measured at +20 C: +2.6 to +4.6 K after 17 fires.
    from cranksim.model.wall import lumped_wall

    op = operating_point(load_params(SET), C0 + 20.0)
    wall = lumped_wall(op)
    g = warm.gas.state
    rise = g["wall_temperature"] - wall.deep_temperature
    assert np.all(rise > 0.0)
    assert np.all(wall.heat_capacity * wall.area * rise <= g["wall_heat"])
    assert warm.summary["wall_temperature_end_K"] == pytest.approx(list(g["wall_temperature"]))


def test_the_spray_takes_heat_and_the_audit_books_it(warm):
    # every injected kilogram (all of it evaporates) took e(T) from the charge: the liquid's
    # sensible heat + the latent heat - R_v T_s + the vapour's heating to the gas (section
    # 8), between e at the evaporation temperature and e at 2000 K (droplets still
    # evaporating in burning gas). The audit's remainder (exhaust and stored) is what the
    # fuel heat leaves after the work, the walls, the blow-by and the spray.
    # Measured: 404.5 J for 0.358 g, 1.13 MJ/kg.
    from cranksim.physics.evaporation import evaporation_energy

    st = load_params(SET).params.start
    args = (C0 + 20.0, st.fuel_evaporation_temperature, st.fuel_density / 999.0,
            st.fuel_vapour_cv, st.fuel_vapour_gas_constant)  # fmt: skip
    low = float(evaporation_energy(st.fuel_evaporation_temperature, *args))
    high = float(evaporation_energy(2000.0, *args))
    a = warm.summary["energy_audit"]
    injected = warm.summary["fuel_injected_g"] * 1e-3
    assert low * injected < a["of_which_gas_evaporation_J"] < high * injected
    rest = (a["fuel_heat_released_J"] - a["indicated_work_of_gas_J"] - a["of_which_gas_wall_heat_J"]
            - a["of_which_gas_blowby_enthalpy_J"] - a["of_which_gas_evaporation_J"])  # fmt: skip
    assert a["gas_exhaust_and_stored_J"] == pytest.approx(rest, rel=1e-12)
