"""Residuals of a workshop compression reading (:class:`CompressionReading`).

Each cylinder read gives one residual, the relative error of the model's highest pressure
in that cylinder against the gauge's, with the engine driven at the reading's cranking speed
and temperature and the gauge's dead volume added to the clearance
(:func:`cranksim.studies.compression_test.motored_peak_pressures`; a reading of one cylinder
is compared with cylinder 1, the others in order). What it determines: the wall heat
transfer (``engine.heat_transfer_multiplier``) and the ring-pack leak
(``engine.blowby_area``) both lower the peak, the leak more at a low cranking speed (it has
more time per cycle), the heat transfer about evenly; one reading determines one of them,
readings at two cranking speeds or temperatures both (the fit refuses a combination the
data cannot separate).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from cranksim.io.compression_reading import CompressionReading
from cranksim.params.loader import LoadedParameters
from cranksim.units import RPM_PER_RAD_S, ZERO_CELSIUS_K, check_temperature

__all__ = ["CompressionBlock"]


class CompressionBlock:
    """Residuals of one compression reading."""

    kind = "compression"

    def __init__(self, data: CompressionReading, force: bool):
        from cranksim.errors import MeasurementError

        self.data = data
        self.force = force
        check_temperature(data.temperature, f"{data.label}: temperature", allow_outside=force,
                          error=MeasurementError)  # fmt: skip

    @property
    def size(self) -> int:
        return len(self.data.peak_pressure)

    def prepare(self, loaded: LoadedParameters) -> None:
        n = loaded.params.engine.cylinders if loaded.params.engine is not None else 0
        if self.size > n:
            from cranksim.errors import MeasurementError

            raise MeasurementError(
                f"{self.data.label}: {self.size} cylinders read, the engine has {n}"
            )

    def model(self, loaded: LoadedParameters) -> np.ndarray:
        """The model's highest pressure of each cylinder read [Pa], absolute."""
        from cranksim.studies.compression_test import motored_peak_pressures

        d = self.data
        peaks = motored_peak_pressures(
            loaded, d.temperature, d.crank_speed, dead_volume=d.dead_volume,
            oil_temperature=d.oil_temperature, check_range=not self.force,
        )  # fmt: skip
        return np.asarray(peaks[: self.size])

    def evaluate(self, loaded: LoadedParameters) -> tuple[np.ndarray, dict]:
        measured = np.asarray(self.data.absolute(loaded.params.conditions.ambient_pressure))
        model = self.model(loaded)
        return (model - measured) / measured, {"model": model, "measured": measured}

    def report(self, loaded: LoadedParameters, res: np.ndarray, extra: dict) -> dict[str, Any]:
        d = self.data
        ambient = loaded.params.conditions.ambient_pressure
        offset = ambient if d.gauge else 0.0
        points = [
            {
                "cylinder": k + 1,
                "measured_bar": float(extra["measured"][k] - offset) / 1e5,
                "model_bar": float(extra["model"][k] - offset) / 1e5,
                "relative_error": float(res[k]),
            }
            for k in range(self.size)
        ]
        return {
            "kind": self.kind,
            "data": d.describe(),
            "source": d.source,
            "gauge": d.gauge,
            "crank_speed_rpm": d.crank_speed * RPM_PER_RAD_S,
            "temperature_C": d.temperature - ZERO_CELSIUS_K,
            "dead_volume_cm3": d.dead_volume * 1e6,
            "points": points,
            "max_abs_relative_error": {"peak_pressure": float(np.max(np.abs(res)))},
        }
