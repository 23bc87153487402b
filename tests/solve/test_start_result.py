"""The result of a start (:mod:`cranksim.solve.start_result`): the reasons' wording, the
load-test voltage, the signals a start adds and the summary of a start whose pull-in
failed (the ECU then judged on the recorded voltage)."""

from __future__ import annotations

import pytest

from cranksim.params.loader import apply_overrides, load_params
from cranksim.solve.start import simulate_start
from cranksim.solve.start_result import (
    LOAD_TEST_12V,
    REASON_NOT_DRIVEN,
    ecu_reset_reason,
    load_test_voltage,
)


def test_the_ecu_reason_names_the_level_and_the_time():
    assert ecu_reset_reason(5.25, 0.0164) == "ECU reset: battery below 5.25 V at 0.016 s"
    assert REASON_NOT_DRIVEN == "injectors not driven"


@pytest.mark.parametrize("t_c, u", [(20.0, 9.6), (-18.0, 8.5), (-30.0, 8.5), (4.0, 9.3)])
def test_load_test_voltage_is_the_table(t_c, u):
    assert dict(LOAD_TEST_12V).get(t_c, u) == u
    assert load_test_voltage(273.15 + t_c, 12.6) == pytest.approx(u)
    assert load_test_voltage(273.15 + t_c, 25.2) == pytest.approx(2.0 * u)  # a 24 V battery


def test_a_start_adds_the_aid_and_ecu_signals():
    r = simulate_start("ned-r78m45", 293.15)
    for name in ("key", "aid_current", "glow_plug_temperature", "ecu_running"):
        assert len(r.signals[name]) == len(r.signals["time"]), name
    assert r.summary["aid_detail"]["pre_glow_s"] == 0.0
    assert r.summary["ecu"]["resets"] == 0


def test_a_failed_pull_in_still_reports_the_ecu():
    # a battery of 3 V cannot pull the solenoid in; the ECU, judged on the recorded battery
    # voltage, is in reset from the start (3 V < 5.45 V release)
    p = apply_overrides(load_params("ned-r78m45"), {"battery.u0_ref": 3.0})
    s = simulate_start(p, 293.15).summary
    assert s["engagement"]["status"] == "not pulled in"
    assert s["ecu"]["running_at_end"] is False and s["fires"] == 0
