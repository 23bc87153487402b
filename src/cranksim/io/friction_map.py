"""A measured motoring friction map: FMEP over crank speed and oil temperature (CSV).

What an engine department measures on a motoring rig: the friction mean effective pressure
at a grid of speeds and oil temperatures. The file is a CSV with a header and one row per
point, the units in the column names::

    speed_rpm,oil_temperature_C,fmep_kPa
    200,-20,310
    400,-20,280
    ...

every speed at every oil temperature (a full grid; rows in any order; ``#`` starts a comment
line). :func:`read_friction_map` returns it in SI, sorted: speeds [rad/s], oil temperatures
[K] and FMEP [Pa] (one row per temperature). ``models.friction = "map"`` reads the file named
by ``engine.friction_map_file``; every problem is one :class:`~cranksim.errors.ParameterError`
naming the file, the line and the value.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cranksim.errors import ParameterError
from cranksim.io.files import decode_text, read_bytes

COLUMNS = ("speed_rpm", "oil_temperature_C", "fmep_kPa")
MAX_MAP_BYTES = 4 * 1024**2  # a map of a few hundred points is a few kB
RPM_TO_RAD_S = math.pi / 30.0
ZERO_C_K = 273.15
#: the range a measured motoring FMEP can take [kPa]: a car engine is 50-600 kPa cold
FMEP_RANGE_KPA = (0.0, 10000.0)


@dataclass(frozen=True)
class FrictionMap:
    """A motoring FMEP map in SI: ``fmep[j, i]`` [Pa] at ``oil_temperatures[j]`` [K] and
    ``speeds[i]`` [rad/s], both increasing; ``source`` the file it came from."""

    speeds: np.ndarray
    oil_temperatures: np.ndarray
    fmep: np.ndarray
    source: str

    def at_temperature(self, temperature: float) -> np.ndarray:
        """FMEP at each map speed [Pa], linear in the oil temperature [K] between the rows.

        Raises :class:`ParameterError` outside the map's temperature range (a map is not
        extrapolated)."""
        t = self.oil_temperatures
        lo, hi = float(t[0]), float(t[-1])
        if not lo - 1e-9 <= temperature <= hi + 1e-9:
            raise ParameterError(
                f"{self.source}: the friction map covers oil temperatures "
                f"{lo - ZERO_C_K:+.4g}..{hi - ZERO_C_K:+.4g} C; the run is at "
                f"{temperature - ZERO_C_K:+.4g} C (a map is not extrapolated: measure there or "
                "choose models.friction = components)"
            )
        if len(t) == 1:
            return self.fmep[0].copy()
        j = int(np.clip(np.searchsorted(t, temperature) - 1, 0, len(t) - 2))
        x = (temperature - t[j]) / (t[j + 1] - t[j])
        return (1.0 - x) * self.fmep[j] + x * self.fmep[j + 1]


def _number(text: str, where: str, column: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise ParameterError(f"{where}: {column} = {text!r} is not a number") from None
    if not math.isfinite(value):
        raise ParameterError(f"{where}: {column} = {text!r} must be finite")
    return value


def read_friction_map(path: str | Path) -> FrictionMap:
    """Read a motoring FMEP map (see the module docstring) into SI.

    Raises
    ------
    ParameterError
        A missing or unreadable file, other columns, a value that is not a finite number, a
        speed <= 0, an FMEP outside 0..10000 kPa, a point given twice, or a grid with a
        point missing (each named with the file and line).
    """
    src = str(path)
    data = read_bytes(path, "friction map", MAX_MAP_BYTES, ParameterError)
    text = decode_text(bytes(data), src, ParameterError)
    lines = [(n, line) for n, line in enumerate(text.splitlines(), 1)
             if line.strip() and not line.lstrip().startswith("#")]  # fmt: skip
    if not lines:
        raise ParameterError(f"{src}: the friction map is empty")
    header_no, header = lines[0]
    names = [c.strip() for c in next(csv.reader(io.StringIO(header)))]
    if names != list(COLUMNS):
        raise ParameterError(
            f"{src}:{header_no}: the header is {','.join(names)!r}; a friction map has the "
            f"columns {','.join(COLUMNS)} (speed in rpm, oil temperature in degC, FMEP in kPa)"
        )
    points: dict[tuple[float, float], float] = {}
    for n, line in lines[1:]:
        row = [c.strip() for c in next(csv.reader(io.StringIO(line)))]
        where = f"{src}:{n}"
        if len(row) != len(COLUMNS):
            raise ParameterError(f"{where}: {len(row)} values; give {len(COLUMNS)} "
                                 f"({','.join(COLUMNS)})")  # fmt: skip
        rpm, t_c, fmep = (_number(v, where, c) for v, c in zip(row, COLUMNS, strict=True))
        if rpm <= 0.0:
            raise ParameterError(f"{where}: speed_rpm = {rpm:g} must be > 0")
        if t_c <= -ZERO_C_K:
            raise ParameterError(f"{where}: oil_temperature_C = {t_c:g} is below absolute zero")
        if not FMEP_RANGE_KPA[0] <= fmep <= FMEP_RANGE_KPA[1]:
            raise ParameterError(
                f"{where}: fmep_kPa = {fmep:g} must lie in {FMEP_RANGE_KPA[0]:g}.."
                f"{FMEP_RANGE_KPA[1]:g} kPa"
            )
        if (rpm, t_c) in points:
            raise ParameterError(f"{where}: the point {rpm:g} rpm, {t_c:g} C is given twice")
        points[(rpm, t_c)] = fmep
    speeds = sorted({k[0] for k in points})
    temps = sorted({k[1] for k in points})
    if len(speeds) < 2:
        raise ParameterError(f"{src}: the friction map needs at least two speeds")
    missing = [(s, t) for t in temps for s in speeds if (s, t) not in points]
    if missing:
        s, t = missing[0]
        raise ParameterError(
            f"{src}: the friction map is not a full grid: {len(missing)} point(s) missing, "
            f"e.g. {s:g} rpm at {t:g} C (give every speed at every oil temperature)"
        )
    fmep = np.array([[points[(s, t)] for s in speeds] for t in temps]) * 1e3
    return FrictionMap(
        speeds=np.array(speeds) * RPM_TO_RAD_S,
        oil_temperatures=np.array(temps) + ZERO_C_K,
        fmep=fmep,
        source=src,
    )
