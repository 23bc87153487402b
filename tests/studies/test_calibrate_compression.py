"""Calibrating the heat transfer to a compression reading
(:mod:`cranksim.studies.calibrate.compression`): a synthetic reading made with a known
multiplier is recovered; what one reading cannot separate is refused; the CLI writes the
labelled set."""

from __future__ import annotations

import math

import pytest

from cranksim.errors import ParameterError
from cranksim.io.compression_reading import CompressionReading
from cranksim.params.loader import apply_overrides, load_params
from cranksim.studies.calibrate import calibrate
from cranksim.studies.compression_test import motored_peak_pressures

W250 = 250.0 * math.pi / 30.0


def _synthetic(multiplier: float, speed: float = W250) -> CompressionReading:
    truth = apply_overrides(load_params("ned-r78m45"),
                            {"engine.heat_transfer_multiplier": multiplier})  # fmt: skip
    peaks = motored_peak_pressures(truth, 293.15, speed, dead_volume=1e-6)
    ambient = truth.params.conditions.ambient_pressure
    return CompressionReading(peak_pressure=tuple(p - ambient for p in peaks), crank_speed=speed,
                              temperature=293.15, dead_volume=1e-6, label="synthetic")  # fmt: skip


def test_a_known_multiplier_is_recovered_from_a_synthetic_reading():
    # the reading is the model's own at multiplier 2.5 (five cylinders, gauge pressure with a
    # 1 cm^3 dead volume); the fit from 1.0 recovers it to 1e-4 (the optimiser's tolerance)
    cal = calibrate(load_params("ned-r78m45"), ["engine.heat_transfer_multiplier:0.2:10"],
                    [_synthetic(2.5)])  # fmt: skip
    assert cal.converged and not cal.on_bound
    assert cal.values["engine.heat_transfer_multiplier"] == pytest.approx(2.5, rel=1e-4)
    doc = cal.datasets[0]
    assert doc["kind"] == "compression" and len(doc["points"]) == 5
    assert abs(doc["points"][0]["measured_bar"] - doc["points"][0]["model_bar"]) < 1e-3
    fitted = cal.fitted()
    assert fitted.provenance["engine.heat_transfer_multiplier"]["status"] == "calibrated"
    assert "synthetic" in fitted.provenance["engine.heat_transfer_multiplier"]["fitted_to"]


def test_one_reading_cannot_separate_the_heat_transfer_from_the_leak():
    # both lower the peak; one speed gives five equal rows: rank 1, refused by name
    with pytest.raises(ParameterError, match="not identifiable together"):
        calibrate(load_params("ned-r78m45"),
                  ["engine.heat_transfer_multiplier:0.2:10", "engine.blowby_area:1e-8:5e-6"],
                  [_synthetic(2.0)])  # fmt: skip


def test_two_speeds_separate_them():
    # the leak has more time per cycle at 100 rpm than at 300 rpm; the heat transfer's
    # share changes less: readings at both speeds determine both (truth 2.0, 4e-7 m^2)
    truth = {"engine.heat_transfer_multiplier": 2.0, "engine.blowby_area": 4e-7}
    base = load_params("ned-r78m45")
    readings = []
    for rpm in (100.0, 300.0):
        w = rpm * math.pi / 30.0
        peaks = motored_peak_pressures(apply_overrides(base, truth), 293.15, w, dead_volume=1e-6)
        readings.append(CompressionReading(peak_pressure=tuple(p - 101325.0 for p in peaks),
                                           crank_speed=w, temperature=293.15,
                                           dead_volume=1e-6, label=f"{rpm:g} rpm"))  # fmt: skip
    cal = calibrate(base, ["engine.heat_transfer_multiplier:0.2:10",
                           "engine.blowby_area:1e-8:5e-6"], readings)  # fmt: skip
    assert cal.values["engine.heat_transfer_multiplier"] == pytest.approx(2.0, rel=1e-3)
    assert cal.values["engine.blowby_area"] == pytest.approx(4e-7, rel=1e-3)
