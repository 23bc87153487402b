"""The stop-start duty (cranksim.studies.duty): warm restarts with driving between them."""

from __future__ import annotations

import numpy as np
import pytest

from cranksim.errors import SimulationError
from cranksim.studies.duty import duty


@pytest.fixture(scope="module")
def hour():
    """30 warm cranking restarts (1 s) an hour at +20 C, engine and oil at 90 C."""
    return duty("ned-r78m45", 293.15, 30.0, start=False)


def test_the_starter_warms_from_its_equilibrium_on_the_warm_engine(hour):
    assert len(hour.restarts) == 30
    peaks = [r["peak_C"]["winding_C"] for r in hour.restarts]
    assert all(b > a for a, b in zip(peaks[:10], peaks[1:11], strict=True))  # rising from the start
    # the rise per cycle shrinks towards a periodic state: the last five within 1 K
    assert max(peaks[-5:]) - min(peaks[-5:]) < 1.0 < peaks[5] - peaks[0]
    # between the air (+20 C) and the engine (+90 C) before the first restart
    first = hour.history
    t0 = np.array([first[n][0] for n in ("field", "housing")]) - 273.15
    assert np.all((20.0 < t0) & (t0 < 90.0))
    assert not hour.warnings  # about 100 C: far below class F
    assert abs(hour.balance["closure_error_J"]) < 1e-6 * abs(hour.balance["heat_in_J"])


def test_the_charge_balance(hour):
    # each restart draws ~0.11 A h; 10 A for the ~119 s to the next one returns 0.33 A h
    drawn = sum(r["charge_Ah"] for r in hour.restarts)
    assert hour.charge_drawn_Ah == pytest.approx(drawn, rel=1e-9)
    assert hour.recharge_available_Ah == pytest.approx(
        10.0 * (3600.0 - 30 * 1.014) / 3600, rel=1e-3
    )
    assert hour.charge_balance_Ah > 0.0 and hour.final_state_of_charge == 1.0
    weak = duty("ned-r78m45", 293.15, 30.0, hours=0.5, start=False, recharge_current=1.0)
    assert weak.charge_balance_Ah < 0.0 and weak.final_state_of_charge < 1.0
    assert weak.final_state_of_charge == pytest.approx(
        1.0 - (weak.charge_drawn_Ah - weak.charge_recharged_Ah) / 80.0, rel=1e-9
    )


def test_bad_duty_arguments():
    with pytest.raises(SimulationError, match="restarts_per_hour"):
        duty("ned-r78m45", 293.15, 0.0)
    with pytest.raises(SimulationError, match="recharge current"):
        duty("ned-r78m45", 293.15, 10.0, recharge_current=-1.0)
