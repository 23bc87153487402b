"""The engine motored at a constant crank speed: its own kernels, without the starting system.

What a motoring rig measures (an electric machine holds the speed; friction and gas torques
are read off its shaft): the engine family's torques (:func:`cranksim.model.engine.
engine_torques`) evaluated along ``theta = theta0 + w t`` and its states (cylinder gas,
friction films) advanced after each step (:func:`cranksim.model.engine.engine_advance`), as
the integrator does after each accepted step. The groups' torques are integrated by the
trapezoidal rule, so a run of one 4-stroke cycle gives the cycle means.

:func:`motored_peak_pressures` drives the cylinder gas alone the same way (a workshop
compression test at a given cranking speed): it advances the engine's own cylinder-gas
submodel (:func:`cranksim.model.cylinder_gas.gas_advance`, the kernels of every cranking run
and start) and keeps each cylinder's highest pressure after a settling time. No starter,
battery or drivetrain: the speed is prescribed, as a compression reading states it.
"""

from __future__ import annotations

import math

import numpy as np

from cranksim.jit import compiled
from cranksim.model.cylinder_gas import gas_advance
from cranksim.model.engine import engine_advance, engine_torques
from cranksim.model.layouts import GROUP_NAMES

FOUR_PI = 4.0 * math.pi


@compiled
def motored_steps(eng, w, theta0, h, n_steps, sums, percyl):
    """Motor ``eng`` at ``w`` [rad/s] for ``n_steps`` steps of ``h`` [s] from the crank angle
    ``theta0`` [rad]; add the time integral of each torque group [N m s] to ``sums`` (group
    order of :data:`~cranksim.model.layouts.GROUP_FIELDS`); return the final crank angle.

    The engine's states (gas, films) advance after each step with the torques at its end
    already evaluated, the order of the integrator (so a film's power is the step's)."""
    theta = theta0
    g0, _, _, _ = engine_torques(eng, theta, w, percyl, False)
    for _ in range(n_steps):
        theta1 = theta + w * h
        g1, _, _, _ = engine_torques(eng, theta1, w, percyl, False)
        engine_advance(eng, theta, w, theta1, w, h)
        for k in range(len(g0)):
            sums[k] += 0.5 * h * (g0[k] + g1[k])
        g0 = g1
        theta = theta1
    return theta


def cycle_steps(w: float, angle_step: float) -> tuple[int, float]:
    """(steps, step [s]) of one 4-stroke cycle at ``w`` [rad/s] with about ``angle_step``
    [rad] of crank angle per step."""
    n = max(1, int(round(FOUR_PI / angle_step)))
    return n, FOUR_PI / (n * abs(w))


def motored_cycle_means(
    eng, w: float, theta0: float, angle_step: float, percyl: np.ndarray
) -> tuple[np.ndarray, float]:
    """(cycle mean of each torque group [N m], final crank angle [rad]) of one cycle."""
    n, h = cycle_steps(w, angle_step)
    sums = np.zeros(len(GROUP_NAMES))
    theta = motored_steps(eng, float(w), float(theta0), h, n, sums, percyl)
    return sums / (n * h), float(theta)


@compiled
def motored_peak_pressures(eng, theta0, w, h, n_steps, settle_steps, peaks):
    """Drive the :data:`~cranksim.model.engine.CrankEngine` ``eng`` (its first-law gas state
    advanced in place) from cylinder-1 angle ``theta0`` [rad] at ``w`` [rad/s] for
    ``n_steps`` steps of ``h`` [s]; write each cylinder's highest pressure [Pa] after the
    first ``settle_steps`` steps into ``peaks``."""
    theta = theta0
    for step in range(n_steps):
        theta_b = theta0 + (step + 1) * w * h
        gas_advance(eng.gas, eng, theta, w, theta_b, w, h)
        if step >= settle_steps:
            for k in range(peaks.shape[0]):
                s = eng.gas.state[k]
                if s.closed > 0.5 and s.p0 > peaks[k]:
                    peaks[k] = s.p0
        theta = theta_b
    return None
