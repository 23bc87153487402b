"""The co-simulation session's thermal states (issue 22): observed by default (the run is
the native one), fed back on request; a host runs attempts with the solenoid signal."""

from __future__ import annotations

import pytest

from cranksim.solve.cosim import CrankingSession
from cranksim.solve.thermal_run import simulate_thermal, thermal_coupling

T = 248.15


def _attempts(session, crank=3.0, pause=10.0, count=2, dt=0.01):
    ends = []
    for _ in range(count):
        for _ in range(int(round(crank / dt))):
            out = session.do_step(dt)
        ends.append(out)
        for _ in range(int(round(pause / dt))):
            out = session.do_step(dt, solenoid_on=False)
    return ends, out


def test_the_session_reports_what_the_thermal_run_computes():
    # 1 ms communication steps (the set's step): the session's run is the native run and its
    # exchanges every 0.05 s are the chunked run's, so the temperatures agree
    s = CrankingSession("ned-r78m45", T)
    for _ in range(2000):
        out = s.do_step(0.001)
    c = thermal_coupling("ned-r78m45", T, feedback=False)
    simulate_thermal(c, duration=2.0)
    assert out.winding_temperature == pytest.approx(c.state.nodes[0], abs=1e-6)
    assert out.solenoid_temperature == pytest.approx(c.state.nodes[5], abs=1e-6)
    assert out.state_of_charge == pytest.approx(c.state.state_of_charge, abs=1e-9)
    assert out.winding_temperature > T + 3.0


def test_a_host_runs_attempts_and_pauses():
    s = CrankingSession("ned-r78m45", T, thermal_feedback=True)
    ends, last = _attempts(s)
    w = [e.winding_temperature for e in ends]
    assert w[1] > w[0] > T + 3.0
    assert ends[1].state_of_charge < ends[0].state_of_charge < 1.0
    # in the pause the winding gives its heat to the core: colder than at the end of the run
    assert last.winding_temperature < ends[1].winding_temperature
    assert last.state_of_charge == ends[1].state_of_charge  # contacts open: no charge drawn
    assert last.current == 0.0
    bal = s.thermal.balance()
    assert abs(bal["closure_error_J"]) < 1e-6 * bal["heat_in_J"]


def test_the_feedback_changes_the_run_only_when_asked():
    plain = CrankingSession("ned-r78m45", T)
    fed = CrankingSession("ned-r78m45", T, thermal_feedback=True)
    for _ in range(300):
        a, b = plain.do_step(0.01), fed.do_step(0.01)
    assert a.winding_temperature == pytest.approx(b.winding_temperature, abs=0.5)
    # the warmer armature and the hold-in law: a different run (lower current)
    assert b.current != a.current
