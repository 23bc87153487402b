"""io.friction_map: the motoring FMEP map (CSV) in SI, and its readable errors.

References: the synthetic map of ``tests/reference/friction_map_ned_sh.csv`` (its rows read
back, the unit conversions rpm -> rad/s, degC -> K, kPa -> Pa exact); linear interpolation
between two temperature rows by hand; every refusal names the file, the line and the value.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from cranksim.errors import ParameterError
from cranksim.io.friction_map import read_friction_map

MAP = Path(__file__).resolve().parents[1] / "reference" / "friction_map_ned_sh.csv"
HEADER = "speed_rpm,oil_temperature_C,fmep_kPa\n"


def _write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "map.csv"
    p.write_text(text)
    return p


def test_reference_map_reads_back_in_si():
    m = read_friction_map(MAP)
    assert m.speeds[0] == pytest.approx(100 * math.pi / 30, rel=1e-15)
    assert m.oil_temperatures[0] == pytest.approx(273.15 - 30, rel=1e-15)
    # the file's rows 100 rpm / -30 C: 408 kPa, 200 rpm / -30 C: 400 kPa, 200 rpm / -10 C: 243
    assert m.fmep[0, 0] == 408e3 and m.fmep[0, 1] == 400e3
    j = int(np.argmin(abs(m.oil_temperatures - (273.15 - 10))))
    assert m.fmep[j, 1] == 243e3
    assert np.all(np.diff(m.speeds) > 0) and np.all(np.diff(m.oil_temperatures) > 0)


def test_interpolation_between_rows_and_no_extrapolation(tmp_path):
    p = _write(tmp_path, HEADER + "# a comment\n200,0,300\n400,0,200\n200,20,100\n400,20,80\n")
    m = read_friction_map(p)
    # 5 C is a quarter of the way from 0 to 20 C: 300 + (100 - 300)/4 = 250 kPa,
    # 200 + (80 - 200)/4 = 170 kPa
    np.testing.assert_allclose(m.at_temperature(278.15), [250e3, 170e3], rtol=1e-12)
    with pytest.raises(ParameterError, match=r"not extrapolated"):
        m.at_temperature(273.15 + 30.0)


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ("speed,oil_temperature_C,fmep_kPa\n200,0,1\n400,0,1\n", r"map\.csv:1: the header"),
        (HEADER + "200,0,x\n400,0,1\n", r"map\.csv:2: fmep_kPa = 'x' is not a number"),
        (HEADER + "0,0,1\n400,0,1\n", r"speed_rpm = 0 must be > 0"),
        (HEADER + "200,0,20000\n400,0,1\n", r"fmep_kPa = 20000 must lie in 0..10000"),
        (HEADER + "200,0,1\n200,0,2\n", r"given twice"),
        (HEADER + "200,0,1\n400,0,1\n200,20,1\n", r"not a full grid: 1 point"),
        (HEADER + "200,0,1\n", r"at least two speeds"),
        (HEADER + "200,0\n", r"2 values; give 3"),
        ("# only a comment\n", r"empty"),
    ],
)
def test_bad_maps_are_refused_with_file_and_line(tmp_path, body, message):
    with pytest.raises(ParameterError, match=message):
        read_friction_map(_write(tmp_path, body))


def test_missing_file_is_a_parameter_error(tmp_path):
    with pytest.raises(ParameterError):
        read_friction_map(tmp_path / "none.csv")
