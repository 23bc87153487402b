"""Calibration: fit chosen parameters to a starter characteristic and/or measured traces.

:func:`calibrate` fits the values named by :class:`FitSpec` (``section.key`` with bounds)
with ``scipy.optimize.least_squares`` (trust-region reflective, bounded) to
:class:`CharacteristicData`, a steady-state starter characteristic table in the format of
``cranksim/data/thesis_starter_characteristic.csv`` (read by :func:`read_characteristic`,
:mod:`cranksim.io.characteristic`), and/or :class:`TraceData`, measured cranking traces
(read by :func:`read_trace`, which uses :func:`cranksim.io.measurement.read_measurement`),
and/or :class:`CompressionReading`, a workshop compression reading (read by
:func:`read_compression_reading`: the heat transfer and the ring-pack leak from the gauge's
peak pressure, :mod:`~cranksim.studies.calibrate.compression`).

The package: :mod:`~cranksim.studies.calibrate.data` (what is fitted, and to what),
:mod:`~cranksim.studies.calibrate.residuals` (the residuals each data kind gives, and how
traces are compared: two stages, angle then time domain, and the samples left out next to
clutch events), :mod:`~cranksim.studies.calibrate.fit` (the fit, its identifiability check
and uncertainties), :mod:`~cranksim.studies.calibrate.result` (:class:`Calibration`) and
:mod:`~cranksim.studies.calibrate.output` (the calibrated TOML). The report's figure is
drawn by :mod:`cranksim.plotting.calibrate`.
"""

from cranksim.io.characteristic import (
    CHARACTERISTIC_COLUMNS,
    CharacteristicData,
    CharacteristicPoint,
    is_characteristic_file,
    read_characteristic,
)
from cranksim.io.compression_reading import (
    CompressionReading,
    is_compression_file,
    read_compression_reading,
)
from cranksim.studies.calibrate.data import (
    CHAR_QUANTITIES,
    NOT_FITTED,
    FitSpec,
    TraceData,
    read_trace,
)
from cranksim.studies.calibrate.fit import BOUND_TOLERANCE, RANK_TOLERANCE, ZERO_COLUMN, calibrate
from cranksim.studies.calibrate.output import (
    calibrated_toml,
    calibration_document,
    write_calibrated,
)
from cranksim.studies.calibrate.residuals import (
    ANGLE_MARGIN,
    CHANNEL_DISPLAY,
    CHANNEL_SCALES,
    CURRENT_SCALE,
    SPEED_SCALE,
    VOLTAGE_SCALE,
)
from cranksim.studies.calibrate.result import Calibration, FittedParameter

__all__ = [
    "ANGLE_MARGIN",
    "BOUND_TOLERANCE",
    "CHANNEL_DISPLAY",
    "CHANNEL_SCALES",
    "CHARACTERISTIC_COLUMNS",
    "CHAR_QUANTITIES",
    "CURRENT_SCALE",
    "NOT_FITTED",
    "RANK_TOLERANCE",
    "SPEED_SCALE",
    "VOLTAGE_SCALE",
    "ZERO_COLUMN",
    "Calibration",
    "CharacteristicData",
    "CharacteristicPoint",
    "CompressionReading",
    "FitSpec",
    "FittedParameter",
    "TraceData",
    "calibrate",
    "calibrated_toml",
    "calibration_document",
    "is_characteristic_file",
    "is_compression_file",
    "read_characteristic",
    "read_compression_reading",
    "read_trace",
    "write_calibrated",
]
