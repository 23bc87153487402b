"""The start aids as loads on the battery (:mod:`cranksim.model.start_aids`): the glow plugs'
pre-glow against the closed-form heating time, the 10 ms pieces of a run against steps of
0.1 ms, the glow control's phases (Saab 9-5 3.0 TiD glow duration control), the intake
heater's resistance, and the gas of a start."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cranksim.model.fuel import WiebeDryFuel, WiebeFuel
from cranksim.model.operating import operating_point
from cranksim.model.start_aids import (
    GlowPlugs,
    IntakeHeater,
    NoAid,
    make_aid,
    pre_glow_time,
    start_gas,
)
from cranksim.model.system import build_system
from cranksim.model.wall import ConstantWall, LumpedWall
from cranksim.params.loader import apply_overrides, load_params
from cranksim.physics.glow_plug import glow_plug_heating_time, glow_plug_resistance

SET = "ned-r78m45"
C0 = 273.15


def _plugs(temperature_c: float = -25.0, **overrides) -> GlowPlugs:
    p = apply_overrides(load_params(SET), {"start.aid": "glow_plugs", **overrides})
    aid = make_aid(operating_point(p, C0 + temperature_c))
    assert isinstance(aid, GlowPlugs)
    return aid


@pytest.mark.parametrize("t_c, seconds", [(-35.0, 15.0), (-30.0, 15.0), (-25.0, 12.5),
                                          (-10.0, 5.0), (0.0, 5.0 / 3.0), (5.0, 0.0),
                                          (20.0, 0.0)])  # fmt: skip
def test_pre_glow_time_is_the_glow_controls_table(t_c, seconds):
    # Saab 9-5 3.0 TiD: 15 s at -30 C, 10 s at -20 C, 5 s at -10 C, not active at +5 C,
    # linear between (0 C: 5 (5 / 15) = 1.667 s), held beyond the ends
    st = load_params(SET).params.start
    assert pre_glow_time(st, C0 + t_c) == pytest.approx(seconds, rel=1e-12)


def test_a_given_pre_glow_time_replaces_the_table():
    st = apply_overrides(load_params(SET), {"start.pre_glow_time": 2.0}).params.start
    assert pre_glow_time(st, C0 - 25.0) == 2.0


def test_pre_glow_on_a_stiff_supply_takes_the_closed_form_time():
    # with no battery resistance the plugs see a constant voltage: the tip temperature after
    # the pre-glow must be the one whose closed-form heating time (separation of variables,
    # physics.glow_plug_heating_time) is the pre-glow time; 10 ms exponential-Euler steps:
    # 0.1 % of the time
    aid = _plugs()
    u = 12.4
    aid.pre_glow(u, 0.0)
    st = aid.st
    n = st.glow_plug_count
    # the bank's feed drop: each plug sees u R / (R + n R_feed), which changes with T; the
    # closed form needs a constant plug voltage, so compare without the feed resistance
    aid0 = _plugs(**{"start.glow_feed_resistance": 0.0})
    aid0.pre_glow(u, 0.0)
    law = (st.glow_plug_cold_resistance, st.glow_plug_reference_temperature, st.glow_plug_alpha)
    t = float(glow_plug_heating_time(aid0.plug_temperature, aid0.environment, u, 1.0, *law,
                                     st.glow_plug_heat_capacity, st.glow_plug_conductance,
                                     aid0.environment))  # fmt: skip
    assert t == pytest.approx(aid0.pre_glow_s, rel=1e-3)
    # the feed resistance costs a little of the plug's voltage: a cooler tip
    assert aid.plug_temperature < aid0.plug_temperature
    r = float(glow_plug_resistance(aid.plug_temperature, *law))
    assert aid.conductance(u) == pytest.approx(1.0 / (r / n + st.glow_feed_resistance), rel=1e-12)


def test_pieces_of_10_ms_follow_steps_of_a_tenth_of_a_millisecond():
    # the choice of the start (pieces, not steps): under a cranking-like voltage (8 +- 1.5 V
    # at 20 Hz, the compressions) for 2 s the piecewise update at each piece's RMS voltage
    # (the plug's power is U^2 / R) ends within 0.2 K of the stepwise one (measured
    # 0.002 K; at the mean voltage instead it would be 0.36 K low). The plug's time constant
    # C / (G + P alpha R_cold / R) is 2.5-4.5 s (computed below).
    a, b = _plugs(), _plugs()
    for aid in (a, b):
        aid.pre_glow(12.0, 0.0068)

    def u(t):
        return 8.0 + 1.5 * np.sin(2.0 * np.pi * 20.0 * t)

    for k in range(200):  # pieces of 10 ms at their mean voltage
        t = np.linspace(k * 0.01, (k + 1) * 0.01, 101)
        a.advance(math.sqrt(float(np.trapezoid(u(t) ** 2, t)) / 0.01), 0.0, 0.01,
                  (k + 1) * 0.01, True)  # fmt: skip
    for k in range(20000):
        b.advance(float(u((k + 0.5) * 1e-4)), 0.0, 1e-4, (k + 1) * 1e-4, True)
    assert a.plug_temperature == pytest.approx(b.plug_temperature, abs=0.2)
    st = a.st
    r = float(
        glow_plug_resistance(
            a.plug_temperature,
            st.glow_plug_cold_resistance,
            st.glow_plug_reference_temperature,
            st.glow_plug_alpha,
        )
    )
    power = 8.0**2 / r
    tau = st.glow_plug_heat_capacity / (st.glow_plug_conductance + power * st.glow_plug_alpha
                                        * st.glow_plug_cold_resistance / r)  # fmt: skip
    assert 2.5 < tau < 4.6 and tau / 0.01 > 250.0


def test_the_glow_control_phases():
    # Saab: starter heating while the starter is engaged, off once the engine exceeds
    # 400 rpm; after-heating once it exceeds 750 rpm, for its time
    aid = _plugs()
    w400, w750 = aid.st.glow_off_speed, aid.st.after_glow_speed
    assert math.isclose(w400 * 30 / math.pi, 400.0, rel_tol=1e-3)
    assert math.isclose(w750 * 30 / math.pi, 750.0, rel_tol=1e-3)
    aid.advance(8.0, 0.5 * w400, 0.01, 0.1, True)
    assert aid.on and aid.conductance(8.0) > 0.0
    aid.advance(8.0, 1.1 * w400, 0.01, 0.2, True)  # the first fire lifts it past 400 rpm
    assert not aid.on and aid.conductance(8.0) == 0.0
    aid.advance(8.0, 0.9 * w400, 0.01, 0.3, True)  # off for good while the key is on
    assert not aid.on
    aid.advance(12.0, 1.1 * w750, 0.01, 0.4, False)  # running: after-glow
    assert aid.on and aid.after_glow_from == 0.4
    aid.advance(12.0, 0.5 * w750, 0.01, 0.4 + aid.st.after_glow_time + 0.01, False)
    assert not aid.on


def test_relay_and_pwm_duty():
    relay = _plugs()
    pwm = _plugs(**{"start.glow_control": "pwm_voltage"})
    for aid in (relay, pwm):
        aid.pre_glow(12.4, 0.0)
    assert relay.duty(12.4) == 1.0
    # a PWM unit holds 11 V RMS at the plugs: D = (11 / U_plug)^2
    u_plug = pwm._plug_voltage(12.4)
    assert pwm.duty(12.4) == pytest.approx((11.0 / u_plug) ** 2, rel=1e-12)
    assert pwm.duty(8.0) == 1.0  # below the rated voltage: full on


def test_the_intake_heater_is_a_resistance():
    p = apply_overrides(load_params(SET), {"start.aid": "intake_heater"})
    aid = make_aid(operating_point(p, C0 - 10.0))
    assert isinstance(aid, IntakeHeater)
    # 1 kW at 12 V: 1/R = 1000 / 144 S; at 9 V it takes 562.5 W and heats the air less
    assert aid.conductance(9.0) == pytest.approx(1000.0 / 144.0, rel=1e-12)
    aid.advance(12.0, 0.0, 0.01, 0.01, True)
    hot = aid.intake_temperature
    aid.advance(9.0, 0.0, 0.01, 0.02, True)
    assert C0 - 10.0 < aid.intake_temperature < hot


def test_no_aid_loads_nothing():
    aid = make_aid(operating_point(load_params(SET), C0 + 20.0))
    assert type(aid) is NoAid and aid.conductance(12.0) == 0.0 and aid.plug_temperature == 0.0


def test_the_gas_of_a_start():
    op = operating_point(load_params(SET), C0 - 10.0)
    gas = build_system(op, 0.3).engine.gas
    g = start_gas(op, gas, 0.3)
    assert isinstance(g.fuel, WiebeFuel) and isinstance(g.wall, LumpedWall)
    assert g.fuel.ecu[0]["enable_angle"] == pytest.approx(0.3 + op.params.start.sync_angle)
    assert g.fuel.fuel_temperature == op.temperature  # the fuel of a soaked engine
    p = apply_overrides(load_params(SET), {"start.evaporation": "none",
                                           "start.wall_model": "constant"})  # fmt: skip
    op2 = operating_point(p, C0 - 10.0)
    g2 = start_gas(op2, build_system(op2, 0.3).engine.gas, 0.3)
    assert isinstance(g2.fuel, WiebeDryFuel) and isinstance(g2.wall, ConstantWall)
