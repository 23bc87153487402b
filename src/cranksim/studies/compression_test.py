"""A workshop compression test, simulated: peak pressure per cylinder while cranking.

In a workshop the engine is cranked by its own starter with the fuel cut off and a gauge in
each cylinder in turn; the gauge holds the highest pressure of the strokes it sees. Here the
whole system is simulated (the cranking speed is what the battery, cable and starter reach at
that temperature) and each cylinder's highest pressure in the settled window is reported. A
worn cylinder (a larger ring-pack leak: ``engine.blowby_area_factors``) reads low, as on a
real engine. Needs ``models.cylinder_gas = "first_law"`` for leakage and heat loss to show.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from cranksim.errors import ParameterError, SimulationError
from cranksim.params.loader import LoadedParameters, load_params

# A common workshop criterion for diesels: the lowest cylinder within 10 % of the highest
# [L: workshop practice; engine makers give their own limits]
SPREAD_LIMIT = 0.10


@dataclass(frozen=True)
class CompressionTest:
    """Peak pressures [Pa] per cylinder (cylinder 1 first) at the cranking speed reached."""

    temperature_C: float
    mean_crank_speed_rpm: float
    peak_pressure_Pa: list[float]
    blowby_fraction: float | None

    @property
    def spread(self) -> float:
        """(highest - lowest) / highest peak pressure [-]."""
        hi = max(self.peak_pressure_Pa)
        return (hi - min(self.peak_pressure_Pa)) / hi

    @property
    def low_cylinders(self) -> list[int]:
        """Cylinders (from 1) more than SPREAD_LIMIT below the highest."""
        hi = max(self.peak_pressure_Pa)
        return [k + 1 for k, p in enumerate(self.peak_pressure_Pa) if p < (1 - SPREAD_LIMIT) * hi]

    def to_json(self) -> dict[str, Any]:
        return {
            "temperature_C": self.temperature_C,
            "mean_crank_speed_rpm": self.mean_crank_speed_rpm,
            "peak_pressure_bar": [p / 1e5 for p in self.peak_pressure_Pa],
            "spread_fraction": self.spread,
            "low_cylinders": self.low_cylinders,
            "spread_limit_fraction": SPREAD_LIMIT,
            "blowby_fraction": self.blowby_fraction,
        }


def compression_test(
    params: LoadedParameters | str = "ned-r78m45",
    temperature: float | None = None,
    *,
    duration: float = 4.0,
) -> CompressionTest:
    """Simulate cranking and read each cylinder's highest pressure in the settled window.

    Parameters
    ----------
    params : LoadedParameters or str
        Parameter set (a worn cylinder: ``engine.blowby_area_factors``).
    temperature : float, optional
        Ambient and oil temperature [K].
    duration : float
        Cranking time [s]; the second half is the settled window.

    Returns
    -------
    CompressionTest

    Examples
    --------
    >>> t = compression_test("ned-r78m45", 293.15, duration=2.0)
    >>> 25e5 < min(t.peak_pressure_Pa) <= max(t.peak_pressure_Pa) < 60e5
    True
    """
    from cranksim.solve.simulate import simulate

    loaded = load_params(params) if isinstance(params, str) else params
    if loaded.params.models.engine != "crank_angle":
        raise ParameterError(
            f"a compression test needs cylinders: models.engine = "
            f"{loaded.params.models.engine!r}; allowed 'crank_angle'"
        )
    r = simulate(loaded, temperature, duration=duration, per_cylinder=True, record_every=1)
    t = r.signals["time"]
    lo, hi = r.summary["settled_window_s"]
    mask = (t >= lo) & (t <= hi)
    peaks = np.max(r.per_cylinder["cylinder_pressure"][mask], axis=0)
    ambient = loaded.params.conditions.ambient_pressure
    unread = [k + 1 for k, p in enumerate(peaks) if p < 1.5 * ambient]
    if unread:
        raise SimulationError(
            f"compression test: cylinder(s) {', '.join(map(str, unread))} passed no compression "
            f"stroke in the settled window {lo:.2f}..{hi:.2f} s (cranking at "
            f"{r.summary['mean_crank_speed_rpm']:.0f} rpm); give a longer --duration"
        )
    return CompressionTest(
        temperature_C=round(r.summary["temperature_C"], 10),
        mean_crank_speed_rpm=r.summary["mean_crank_speed_rpm"],
        peak_pressure_Pa=[float(p) for p in peaks],
        blowby_fraction=r.summary.get("blowby_fraction"),
    )


#: [s] step of the constant-speed drive (0.25 deg at 400 rpm)
MOTORED_TIME_STEP = 1.0e-4


def gauge_compression_ratio(engine: Any, dead_volume: float) -> float:
    """The compression ratio of a cylinder with a gauge's ``dead_volume`` [m^3] added to its
    clearance: ``(V_s + V_c + V_d) / (V_c + V_d)``."""
    from cranksim.physics.volumes import clearance_volume, displacement_volume

    r = 0.5 * engine.stroke
    geometry = (engine.bore, r, engine.rod_length, engine.pin_offset)
    v_s = float(displacement_volume(*geometry))
    v_c = float(clearance_volume(*geometry, engine.compression_ratio))
    return (v_s + v_c + dead_volume) / (v_c + dead_volume)


def motored_peak_pressures(
    params: LoadedParameters | str,
    temperature: float,
    crank_speed: float,
    *,
    dead_volume: float = 0.0,
    oil_temperature: float | None = None,
    cycles: int = 4,
    time_step: float = MOTORED_TIME_STEP,
    check_range: bool = True,
) -> list[float]:
    """Each cylinder's highest pressure [Pa] with the engine driven at ``crank_speed``
    [rad/s] at ``temperature`` [K] (oil and walls at ``oil_temperature``, default the same),
    a gauge's ``dead_volume`` [m^3] added to every cylinder's clearance, over the last of
    ``cycles`` engine cycles (the first ones settle the gas from rest).

    The cylinder gas is the set's (``models.cylinder_gas = "first_law"``: heat transfer,
    blow-by, crevice; :mod:`cranksim.model.motored`), with no starter or battery: the speed
    is the reading's.

    Examples
    --------
    >>> p = motored_peak_pressures("ned-r78m45", 293.15, 26.18, cycles=3)  # 250 rpm
    >>> 20e5 < min(p) <= max(p) < 45e5
    True
    """
    from cranksim.model.engine import ENGINE
    from cranksim.model.motored import motored_peak_pressures as drive
    from cranksim.model.operating import operating_point
    from cranksim.params.loader import apply_overrides

    loaded = load_params(params) if isinstance(params, str) else params
    p = loaded.params
    if p.engine is None or p.models.cylinder_gas != "first_law":
        raise ParameterError(
            "a compression reading needs models.cylinder_gas = 'first_law' (heat transfer and "
            f"blow-by); {loaded.origin} has {p.models.cylinder_gas!r}"
        )
    if not (crank_speed > 0.0 and cycles >= 2):
        raise SimulationError(f"crank speed {crank_speed!r} rad/s and {cycles!r} cycles: "
                              "a positive speed and at least 2 cycles")  # fmt: skip
    if dead_volume > 0.0:
        ratio = gauge_compression_ratio(p.engine, dead_volume)
        loaded = apply_overrides(loaded, {"engine.compression_ratio": ratio})
    op = operating_point(loaded, temperature, oil_temperature, check_range=check_range)
    eng = ENGINE.resolve("crank_angle", op, 0.0)
    cycle_steps = int(round(4.0 * np.pi / (crank_speed * time_step)))
    peaks = np.zeros(len(eng.phases))
    drive(eng, 0.0, float(crank_speed), float(time_step), cycles * cycle_steps,
          (cycles - 1) * cycle_steps, peaks)  # fmt: skip
    return [float(x) for x in peaks]
