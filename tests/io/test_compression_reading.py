"""Reading a workshop compression reading (:mod:`cranksim.io.compression_reading`): SI out of
display units, one readable error per problem naming the file and the key."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from cranksim.errors import MeasurementError
from cranksim.io.compression_reading import is_compression_file, read_compression_reading

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "compression_peugeot_307_dw.toml"


def test_the_example_reads_in_si():
    r = read_compression_reading(EXAMPLE)
    assert is_compression_file(EXAMPLE)
    assert r.peak_pressure == (21e5,) * 5 and r.gauge is True
    assert r.crank_speed == pytest.approx(250.0 * math.pi / 30.0, rel=1e-12)
    assert r.temperature == pytest.approx(293.15) and r.oil_temperature is None
    assert r.dead_volume == pytest.approx(1e-6, rel=1e-12)
    assert r.absolute(101325.0)[0] == pytest.approx(21e5 + 101325.0)
    assert "250 rpm" in r.describe() and "peugeotbook.ru" in r.source


def _write(tmp_path: Path, body: str) -> Path:
    path = tmp_path / "reading.toml"
    path.write_text("[compression]\n" + body, encoding="utf-8")
    return path


@pytest.mark.parametrize(
    "body, message",
    [
        ("peak_pressure_bar = [21]\ncrank_speed_rpm = 250\n", "needs temperature_C"),
        ("peak_pressure_bar = [0.1]\ncrank_speed_rpm = 250\ntemperature_C = 20\n",
         "peak_pressure_bar"),
        ("peak_pressure_bar = 21\ncrank_speed_rpm = 5\ntemperature_C = 20\n", "crank_speed_rpm"),
        ("peak_pressure_bar = 21\ncrank_speed_rpm = 250\ntemperature_C = 20\ngauge = 1\n",
         "gauge"),
        ("peak_pressure_bar = 21\ncrank_speed_rpm = 250\ntemperature_C = 20\nspeed = 1\n",
         "speed: unknown"),
    ],
)  # fmt: skip
def test_bad_readings_are_one_message_naming_the_key(tmp_path, body, message):
    with pytest.raises(MeasurementError, match=message) as info:
        read_compression_reading(_write(tmp_path, body))
    assert "reading.toml" in str(info.value)


def test_a_single_value_and_absolute_pressure(tmp_path):
    r = read_compression_reading(_write(tmp_path, "peak_pressure_bar = 30\ngauge = false\n"
                                        "crank_speed_rpm = 200\ntemperature_C = -5\n"
                                        "oil_temperature_C = 80\n"))  # fmt: skip
    assert r.peak_pressure == (30e5,) and r.absolute(1e5) == (30e5,)
    assert r.oil_temperature == pytest.approx(353.15)


def test_other_files_are_not_readings(tmp_path):
    assert not is_compression_file(tmp_path / "missing.toml")
    other = tmp_path / "set.toml"
    other.write_text("[meta]\nname = 'x'\n", encoding="utf-8")
    assert not is_compression_file(other)
