"""A workshop compression reading: the gauge's peak pressure per cylinder at a cranking speed
and temperature, with the gauge's dead volume (what ``cranksim calibrate`` fits the heat
transfer to).

The file is TOML with one ``[compression]`` table; the units are in the key names (display
units at the edges), converted to SI here::

    [compression]
    label = "Peugeot 307 2.0 HDi (DW10): workshop manual, cold engine"
    source = "peugeotbook.ru, 307 diesel DW, compression check"
    peak_pressure_bar = [21.0, 21.0, 21.0, 21.0, 21.0]   # one value per cylinder read
    gauge = true                 # the gauge reads above the ambient pressure
    crank_speed_rpm = 250.0
    temperature_C = 20.0         # ambient, oil and walls (a cold engine)
    # oil_temperature_C = 80.0   # a warm engine: oil and walls
    dead_volume_cm3 = 1.0        # between the cylinder and the gauge's check valve
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from cranksim.errors import MeasurementError
from cranksim.io.files import load_toml

__all__ = ["CompressionReading", "is_compression_file", "read_compression_reading"]

_KEYS = {
    "label", "source", "peak_pressure_bar", "gauge", "crank_speed_rpm", "temperature_C",
    "oil_temperature_C", "dead_volume_cm3",
}  # fmt: skip
RPM = 60.0 / (2.0 * math.pi)


@dataclass(frozen=True)
class CompressionReading:
    """A compression reading in SI: ``peak_pressure`` [Pa] as the gauge read it (one value
    per cylinder read, cylinder 1 first), ``gauge`` (True: above ``ambient``), the
    ``crank_speed`` [rad/s], the ``temperature`` and ``oil_temperature`` [K] (walls at the
    oil's) and the gauge's ``dead_volume`` [m^3]."""

    peak_pressure: tuple[float, ...]
    crank_speed: float
    temperature: float
    dead_volume: float = 0.0
    gauge: bool = True
    oil_temperature: float | None = None
    label: str = "compression reading"
    source: str = ""

    def absolute(self, ambient: float) -> tuple[float, ...]:
        """The readings as absolute pressures [Pa] at the ambient pressure ``ambient`` [Pa]."""
        return tuple(p + ambient if self.gauge else p for p in self.peak_pressure)

    def describe(self) -> str:
        bars = ", ".join(f"{p / 1e5:g}" for p in self.peak_pressure)
        kind = "gauge" if self.gauge else "absolute"
        return (
            f"{self.label} ({bars} bar {kind} at {self.crank_speed * RPM:g} rpm, "
            f"{self.temperature - 273.15:+g} C, dead volume {self.dead_volume * 1e6:g} cm^3)"
        )


def is_compression_file(path: str | Path) -> bool:
    """True when ``path`` is a TOML file with a ``[compression]`` table."""
    path = Path(path)
    if path.suffix.lower() != ".toml" or not path.is_file():
        return False
    try:
        doc = load_toml(path, "compression reading", MeasurementError)
    except MeasurementError:
        return False
    return isinstance(doc.get("compression"), dict)


def _number(doc: dict, key: str, path: Path, lo: float, hi: float, default: Any = None) -> Any:
    value = doc.get(key, default)
    if value is None:
        if default is None and key in ("crank_speed_rpm", "temperature_C"):
            raise MeasurementError(f"{path}: [compression] needs {key}")
        return None
    if isinstance(value, bool) or not isinstance(value, int | float) or not lo <= value <= hi:
        raise MeasurementError(
            f"{path}: [compression] {key} = {value!r}: a number in {lo:g} .. {hi:g} is allowed"
        )
    return float(value)


def read_compression_reading(path: str | Path) -> CompressionReading:
    """Read a compression reading (the module's format); every problem is one
    :class:`~cranksim.errors.MeasurementError` naming the file and the key."""
    path = Path(path)
    doc = load_toml(path, "compression reading", MeasurementError).get("compression")
    if not isinstance(doc, dict):
        raise MeasurementError(f"{path}: no [compression] table")
    unknown = sorted(set(doc) - _KEYS)
    if unknown:
        raise MeasurementError(
            f"{path}: [compression] {', '.join(unknown)}: unknown; allowed "
            f"{', '.join(sorted(_KEYS))}"
        )
    peaks = doc.get("peak_pressure_bar")
    if isinstance(peaks, int | float) and not isinstance(peaks, bool):
        peaks = [peaks]
    ok = isinstance(peaks, list) and 1 <= len(peaks) <= 16
    if not ok or not all(
        isinstance(p, int | float) and not isinstance(p, bool) and 1.0 <= p <= 200.0 for p in peaks
    ):
        raise MeasurementError(
            f"{path}: [compression] peak_pressure_bar = {peaks!r}: one to 16 numbers in "
            "1 .. 200 bar (one per cylinder read)"
        )
    gauge = doc.get("gauge", True)
    if not isinstance(gauge, bool):
        raise MeasurementError(f"{path}: [compression] gauge = {gauge!r}: true or false")
    oil = _number(doc, "oil_temperature_C", path, -40.0, 150.0)
    return CompressionReading(
        peak_pressure=tuple(float(p) * 1e5 for p in peaks),
        crank_speed=_number(doc, "crank_speed_rpm", path, 20.0, 2000.0) / RPM,
        temperature=_number(doc, "temperature_C", path, -40.0, 150.0) + 273.15,
        dead_volume=_number(doc, "dead_volume_cm3", path, 0.0, 50.0, 0.0) * 1e-6,
        gauge=gauge,
        oil_temperature=None if oil is None else oil + 273.15,
        label=str(doc.get("label", path.stem)),
        source=str(doc.get("source", "")),
    )
