"""Early exits of a whole start (:mod:`cranksim.solve.start_exits`): the two judges on
constructed histories, and the proof the lead asked for: the outcome of a start (started,
reason, first fire, time to idle) with the exits is that of the whole run without them, on
starts that take each exit and on starts near the limits (a late first fire, a start that
just idles, one that just fails).

Measured with and without (outcome identical in every case; end of the run [s]):
+2 C unaided no ignition in sight 3.34 against 12.02; -25 C glow plugs running down 1.39
against 2.91; -20 C glow plugs without pre-glow first fire at 1.858 s in both (the plugs heat
while cranking: the trend judge must not stop it); +8.5 C idles at 0.785 s, +8 C fails.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from cranksim.params.loader import apply_overrides, load_params
from cranksim.solve.start import simulate_start
from cranksim.solve.start_exits import (
    EXIT_NO_FIRE,
    EXIT_RUN_DOWN,
    NO_FIRE_CYCLES,
    no_fire_in_sight,
    running_down,
)

C0 = 273.15
SET = "ned-r78m45"
CYCLE = 4.0 * math.pi
OUTCOME = ("started", "reason", "time_to_first_fire_s", "time_to_idle_s")


def _history(integrals, fuel_step=1e-5):
    return [(k * CYCLE, i, k * fuel_step) for k, i in enumerate(integrals)]


def test_no_fire_judge_needs_every_cycle_injected_and_enough_cycles():
    flat = [0.2] * (NO_FIRE_CYCLES + 2)
    assert no_fire_in_sight(_history(flat), 1.0, 10.0, 25.0, 8.38)
    # too few cycles to judge a trend
    assert not no_fire_in_sight(_history(flat[:NO_FIRE_CYCLES]), 1.0, 10.0, 25.0, 8.38)
    # a cycle without injection (the ECU not driving): no judgement
    h = _history(flat)
    h[-2] = (h[-2][0], h[-2][1], h[-3][2])
    assert not no_fire_in_sight(h, 1.0, 10.0, 25.0, 8.38)
    # cranking too slowly: the failure's reason could change with the mean speed
    assert not no_fire_in_sight(_history(flat), 1.0, 10.0, 1.2 * 8.38, 8.38)


def test_no_fire_judge_extrapolates_the_log_growth_twice():
    # ln I grows by g per cycle; 9 s at 25 rad/s left = 17.9 cycles; it exits when
    # ln I_now + 2 g 17.9 < 0. With I_now = 0.2 (ln -1.609): g < 0.0449 exits
    n_left = 9.0 * 25.0 / CYCLE
    for g, exits in ((0.040, True), (0.050, False)):
        i = [0.2 * math.exp(g * (k - NO_FIRE_CYCLES - 1)) for k in range(NO_FIRE_CYCLES + 2)]
        assert (math.log(0.2) + 2.0 * g * n_left < 0.0) is exits
        assert no_fire_in_sight(_history(i), 1.0, 10.0, 25.0, 8.38) is exits


def test_run_down_judge_wants_two_whole_cycles_below_the_band_not_rising():
    t = np.linspace(1.0, 3.0, 2001)
    low = 75.0
    assert running_down(t, np.full_like(t, 50.0), 0.9, low)  # holding below the band
    # a cycle at 50 rad/s takes 0.251 s: two whole cycles need 0.503 s after the release
    assert not running_down(t, np.full_like(t, 50.0), 2.6, low)
    w = 50.0 + 10.0 * (t > 2.9)  # rising in the last cycle
    assert not running_down(t, w, 0.9, low)
    w = np.where(t > 2.8, 80.0, 50.0)  # in the band during the last cycle
    assert not running_down(t, w, 0.9, low)


def _both(t_c, aid="none", **over):
    p = apply_overrides(load_params(SET), over)
    return [simulate_start(p, C0 + t_c, aid=aid, early_exit=e).summary for e in (False, True)]


@pytest.mark.parametrize(
    ("t_c", "aid", "over", "taken"),
    [
        (20.0, "none", {}, None),
        (8.5, "none", {}, None),
        (8.0, "none", {}, None),
        # the cranking speeds up as the films heat: no no-fire judgement in its 10 s; after
        # the key release it runs down (measured: the exit at 10.76 s, the full run to 12.01 s)
        (2.0, "none", {}, EXIT_RUN_DOWN),
        (-25.0, "none", {}, EXIT_NO_FIRE),
        (-25.0, "glow_plugs", {}, None),  # starts with the friction of issue 19
        (-20.0, "glow_plugs", {"start.pre_glow_time": 0.0}, None),
    ],
)
def test_the_exits_do_not_change_the_outcome(t_c, aid, over, taken):
    full, short = _both(t_c, aid, **over)
    assert full["early_exit"] is None
    assert {k: short[k] for k in OUTCOME} == {k: full[k] for k in OUTCOME}
    assert short["early_exit"] == taken
    if taken is not None:  # the exit saved simulated time
        assert short["end_time_s"] < full["end_time_s"] - 0.5


def test_no_fire_judge_waits_while_the_cranking_speeds_up():
    # the oil films heat by their own shear: a rising cranking speed means the charge warms
    # later than the judged cycles show (found at +2 C: a fire at 10.04 s after an exit);
    # the same flat history is judged only when the speed has not risen
    flat = [0.2] * (NO_FIRE_CYCLES + 2)
    assert no_fire_in_sight(_history(flat), 1.0, 10.0, 25.0, 8.38, 25.0)
    assert no_fire_in_sight(_history(flat), 1.0, 10.0, 25.0, 8.38, 26.0)  # slowing down
    assert not no_fire_in_sight(_history(flat), 1.0, 10.0, 25.0, 8.38, 24.0)  # speeding up
