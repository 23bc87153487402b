"""Early exits of a whole start (``simulate_start(..., early_exit=True)``, the default): stop a
start whose failure is already decided, for the band studies that run thousands of them.

Two exits, each judged between the 10 ms pieces of the run:

* **No ignition in sight** (while cranking, nothing has fired yet): once the ECU has injected
  in every one of the last :data:`NO_FIRE_CYCLES` engine cycles without a reset, and the
  largest Livengood-Wu integral of the cylinders' last injected cycles, extrapolated to the
  cranking time limit with :data:`GROWTH_SAFETY` times the growth of its logarithm per cycle
  over those cycles, stays below 1, the key is released there. Why the logarithm: the
  integral grows about exponentially with the charge temperature, and every slow change of
  a cranking engine that would warm the charge (the walls, the plug tip, the intake heater)
  is a first-order approach to a steady state, so the logarithm grows more slowly later than
  over the cycles measured; the factor covers what is not. Only while the engine cranks at
  :data:`SPEED_MARGIN` times ``start.min_cranking_speed`` or more (the failure's reason, by
  the mean cranking speed, cannot change), and not while the cranking speed is still rising
  (the friction's oil films heat by their own shear over the first seconds: the speed, and
  with it the charge temperature, rise later than the cycles measured show; found at +2 C,
  where a start fired at 10.04 s after the exit had judged it out of sight).
* **Running down** (after key release, not in the idle band): once the engine-cycle mean
  speed has stayed below the idle band's lower edge for the last :data:`RUN_DOWN_CYCLES`
  whole engine cycles after the release and has fallen (or held) over each of them, the run
  stops: without the starter an engine that has lost speed over two whole cycles below the
  band is stalling or holding below idle (the friction eats the air-limited start fuel's
  work), and the start fails at ``time_after_release`` anyway.

Neither can make a start that would idle fail: tests/solve/test_start_exits.py compares the
outcome (started, reason, first fire, time to idle) with and without them on starts from
-30 to +20 C, unaided and with glow plugs. The summary's ``early_exit`` names the exit taken
(None when the run went to its end).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "EXIT_NO_FIRE",
    "EXIT_RUN_DOWN",
    "GROWTH_SAFETY",
    "NO_FIRE_CYCLES",
    "RUN_DOWN_CYCLES",
    "SPEED_MARGIN",
    "no_fire_in_sight",
    "running_down",
]

NO_FIRE_CYCLES = 5  # engine cycles with injection and no fire over which the trend is judged
GROWTH_SAFETY = 2.0  # the log-growth per cycle is extrapolated at this multiple
SPEED_MARGIN = 1.25  # cranking at least this multiple of start.min_cranking_speed
RUN_DOWN_CYCLES = 2  # whole engine cycles below the idle band, not rising
FOUR_PI = 4.0 * math.pi
EXIT_NO_FIRE = "no ignition in sight"
EXIT_RUN_DOWN = "running down below idle"


def no_fire_in_sight(
    history: list[tuple[float, float, float]],
    time: float,
    time_limit: float,
    cycle_speed: float,
    min_speed: float,
    speed_then: float = math.nan,
) -> bool:
    """Whether the cranking engine will not fire before the cranking time limit.

    Parameters
    ----------
    history : list of (crank angle [rad], largest ignition integral [-], fuel injected [kg])
        One sample after each piece of the cranking, nothing fired, no ECU reset.
    time, time_limit : float
        Now and the time the key is released by the cranking time limit [s].
    cycle_speed : float
        The crank speed averaged over the last engine cycle [rad/s].
    min_speed : float
        ``start.min_cranking_speed`` [rad/s].
    speed_then : float, optional
        The engine-cycle mean speed :data:`NO_FIRE_CYCLES` cycles ago [rad/s]. A cranking
        speed that has risen since (the oil films heating by their own shear lower the
        friction over the first seconds) means the conditions are still improving: no
        judgement (NaN: not checked).

    Examples
    --------
    >>> h = [(k * FOUR_PI, 0.10, k * 1e-5) for k in range(7)]  # steady at 0.1: no fire
    >>> no_fire_in_sight(h, 1.0, 10.0, 25.0, 8.38)
    True
    >>> h = [(k * FOUR_PI, 0.10 * 1.5**k, k * 1e-5) for k in range(7)]  # growing
    >>> no_fire_in_sight(h, 1.0, 10.0, 25.0, 8.38)
    False
    """
    if not history or not math.isfinite(cycle_speed) or cycle_speed < SPEED_MARGIN * min_speed:
        return False
    if math.isfinite(speed_then) and cycle_speed > speed_then:
        return False  # still speeding up: the trend of the integral is not settled
    theta, i_now, fuel_now = history[-1]
    if i_now <= 0.0:
        return False
    back = theta - NO_FIRE_CYCLES * FOUR_PI
    earlier = [h for h in history if h[0] <= back]
    if not earlier:
        return False
    theta0, i0, fuel0 = earlier[-1]
    if i0 <= 0.0:
        return False
    # injected in every one of those cycles: the fuel grew over each whole cycle of them
    marks = [max((h for h in history if h[0] <= theta - j * FOUR_PI), default=None,
                 key=lambda h: h[0]) for j in range(NO_FIRE_CYCLES + 1)]  # fmt: skip
    fuels = [m[2] for m in marks if m is not None]
    if len(fuels) < NO_FIRE_CYCLES + 1 or any(np.diff(fuels) >= 0.0):
        return False  # (fuels runs from now back: each must exceed the one before it)
    growth = max(0.0, math.log(i_now / i0)) / ((theta - theta0) / FOUR_PI)
    cycles_left = max(0.0, time_limit - time) * cycle_speed / FOUR_PI
    return math.log(i_now) + GROWTH_SAFETY * growth * cycles_left < 0.0


def running_down(times: np.ndarray, speeds: np.ndarray, t_release: float, low: float) -> bool:
    """Whether the engine, key released, has run below the idle band for the last
    :data:`RUN_DOWN_CYCLES` whole engine cycles without gaining speed over any of them.

    Parameters
    ----------
    times : numpy.ndarray
        Times of the rows after the key release [s].
    speeds : numpy.ndarray
        The crank speed averaged over an engine cycle at those rows [rad/s].
    t_release : float
        Key release [s].
    low : float
        The idle band's lower edge ``idle_speed (1 - idle_tolerance)`` [rad/s].

    Examples
    --------
    >>> t = np.linspace(1.0, 3.0, 201)
    >>> bool(running_down(t, 60.0 - 2.0 * t, 0.9, 75.0))  # falling, below 75 rad/s
    True
    >>> bool(running_down(t, 60.0 + 2.0 * t, 0.9, 75.0))  # gaining speed
    False
    """
    if len(speeds) == 0 or not (math.isfinite(speeds[-1]) and 0.0 < speeds[-1] < low):
        return False
    marks = [float(times[-1])]
    values = [float(speeds[-1])]
    for _ in range(RUN_DOWN_CYCLES):
        t = marks[-1] - FOUR_PI / values[-1]  # the start of that whole cycle
        if t < max(t_release, float(times[0])):
            return False
        w = float(np.interp(t, times, speeds))
        if not (math.isfinite(w) and w > 0.0):
            return False
        marks.append(t)
        values.append(w)
    window = speeds[times >= marks[-1]]
    falling = bool(np.all(np.diff(values) >= 0.0))  # values run from now back
    return bool(np.all(window < low) and falling)
