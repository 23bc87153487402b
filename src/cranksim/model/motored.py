"""The cylinder gas of the engine driven at a constant crank speed (a workshop compression
test at a given cranking speed), compiled.

:func:`motored_peak_pressures` advances the engine's own cylinder-gas submodel
(:func:`cranksim.model.cylinder_gas.gas_advance`, the kernels of every cranking run and
start) along the crank path ``theta = theta0 + w t`` and keeps each cylinder's highest
pressure after a settling time. No starter, battery or drivetrain: the speed is prescribed,
as a compression reading states it.
"""

from __future__ import annotations

from cranksim.jit import compiled
from cranksim.model.cylinder_gas import gas_advance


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
