"""The ECU's supply as the integrator steps it (:mod:`cranksim.model.ecu`), against the state
machine of :func:`cranksim.physics.ecu_supply.ecu_supply_history` (tested in
tests/physics/test_ecu_supply.py on the ISO 16750-2 profiles) and the rules of the kernel:
a reset costs the synchronisation, which is re-armed from the crank angle at which the ECU
runs again; the injectors are driven only at or above their minimum voltage."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cranksim.model.ecu import NoEcu, ecu_advance, ecu_over_history, ecu_state, start_ecu
from cranksim.model.operating import operating_point
from cranksim.params.loader import load_params
from cranksim.physics.ecu_supply import ecu_supply_history

SYNC = 6.2832  # [rad] start.sync_angle of the set


def _ecu():
    op = operating_point(load_params("ned-r78m45"), 293.15)
    return start_ecu(op, ecu_state(True, 0.3 + SYNC, 12.5))


def _dip(t: np.ndarray, low: float, t0: float = 0.1, t1: float = 0.12) -> np.ndarray:
    return np.where((t > t0) & (t < t1), low, 12.0)


def test_levels_are_the_regulators_plus_its_drops():
    e = _ecu()
    assert e.reset_voltage == pytest.approx(4.65 + 0.5 + 0.1, rel=1e-12)  # TLE 4271-2 typ
    assert e.release_voltage == pytest.approx(e.reset_voltage + 0.2, rel=1e-12)
    assert e.reboot_time == 0.1 and e.injector_min_voltage == 6.0


def test_a_dip_resets_it_and_it_runs_again_after_the_reboot_time():
    # a 20 ms dip to 4 V on 1 ms samples: the compiled kernel and the physics' history agree
    # sample for sample; the ECU runs again 0.1 s after the supply is back (at 0.22 s)
    e = _ecu()
    t = np.arange(0.0, 0.5, 1e-3)
    u = _dip(t, 4.0)
    states = []
    for k in range(1, len(t)):
        ecu_advance(e, u[k], 1.0 + t[k], t[k], t[k] - t[k - 1])
        states.append(e.state[0]["running"])
    reference, resets = ecu_supply_history(t, u, e.reset_voltage, e.release_voltage, 0.1)
    assert np.array_equal(np.array(states), reference[1:])
    s = e.state[0]
    assert s["resets"] == resets == 1
    assert s["first_reset_time"] == pytest.approx(0.101, abs=1e-12)
    assert s["last_boot_time"] == pytest.approx(0.22, abs=1.01e-3)  # one sample
    assert s["min_voltage"] == 4.0


def test_a_reset_costs_the_synchronisation():
    # in reset the enable angle is infinite (nothing is injected); running again at crank
    # angle theta it is theta + sync_angle
    e = _ecu()
    ecu_advance(e, 4.0, 2.0, 0.01, 1e-3)
    assert e.state[0]["running"] == 0.0 and math.isinf(e.state[0]["enable_angle"])
    ecu_advance(e, 12.0, 3.0, 0.2, 0.2)  # 0.2 s above the release level: boots
    assert e.state[0]["running"] == 1.0
    assert e.state[0]["enable_angle"] == pytest.approx(3.0 + SYNC, rel=1e-15)


@pytest.mark.parametrize("u, driven", [(5.9, 0.0), (6.0, 1.0), (11.0, 1.0)])
def test_injectors_are_driven_from_their_minimum(u, driven):
    # ISO 16750-2 code A: functions from 6 V; 5.9 V is above the reset (5.45 V release) so
    # the ECU runs, but the injectors are not driven
    e = _ecu()
    ecu_advance(e, u, 1.0, 0.01, 1e-3)
    assert e.state[0]["running"] == 1.0 and e.state[0]["driven"] == driven


def test_the_history_of_the_pull_in_is_stepped_by_the_same_kernel():
    e = _ecu()
    t = np.arange(0.0, 0.3, 1e-4)
    u = _dip(t, 3.0, 0.01, 0.02)
    ecu_over_history(e, t, u, 0.3)
    assert e.state[0]["resets"] == 1 and e.state[0]["running"] == 1.0
    assert e.state[0]["enable_angle"] == pytest.approx(0.3 + SYNC, rel=1e-15)


def test_no_ecu_does_nothing():
    assert ecu_advance(NoEcu(), 0.0, 0.0, 0.0, 1e-3) is None
