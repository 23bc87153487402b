"""Units and descriptions of the columns cranksim writes into tables.

The writers in :mod:`cranksim.io.tables` take these as an argument (io knows no glossary and
no schema): :func:`column_info` of one column, :func:`describe_columns` of a table's columns.

- trace signals: the display names of :data:`~cranksim.results.glossary.GLOSSARY` (and their
  per-cylinder ``_cylK_Nm`` columns), with ``unit``, ``description``, ``si_name``, ``si_unit``
  and ``si_factor`` (display value = SI value x factor);
- parameter columns (``section.key``): their SI unit and description from the schema;
- metric columns of the study tables: the unit their name ends in, and a description of the
  standard ones.
"""

from __future__ import annotations

import re
from collections.abc import Iterable

from cranksim.results.glossary import DEG, GLOSSARY, RPM, Signal

__all__ = ["column_info", "describe_columns", "display_unit"]

#: display unit of the glossary's scaled signals: (SI unit, factor) -> display unit
_SCALED_UNITS = {
    ("rad/s", RPM): "rpm",
    ("rad", DEG): "deg",
    ("Pa", 1e-5): "bar",
    ("m^3", 1e6): "cm3",
    ("W", 1e-3): "kW",
    ("m", 1e3): "mm",
}
#: units of the metric columns of the study tables, from the end of their names
_NAME_UNITS = (
    ("_Pa_s", "Pa s"),
    ("_rpm", "rpm"),
    ("_Nm", "N m"),
    ("_deg", "deg"),
    ("_bar", "bar"),
    ("_cm3", "cm3"),
    ("_Pa", "Pa"),
    ("_A", "A"),
    ("_V", "V"),
    ("_K", "K"),
    ("_C", "degC"),
    ("_s", "s"),
    ("_fraction", "-"),
)
#: descriptions of the study tables' standard columns (sweep, Monte Carlo samples)
STUDY_COLUMNS = {
    "key": "Stable key of the case (sha1 of its inputs)",
    "sample": "Number of the Monte Carlo sample",
    "status": "ok, or failed (then see error)",
    "error": "Why the case failed (empty when it ran)",
    "temperature_C": "Ambient temperature",
    "oil_temperature_C": "Oil temperature",
    "mean_crank_speed_rpm": "Mean crankshaft speed in the settled window",
    "min_crank_speed_rpm": "Lowest crankshaft speed in the settled window",
    "max_crank_speed_rpm": "Highest crankshaft speed in the settled window",
    "peak_current_A": "Highest starter current (the inrush)",
    "peak_current_time_s": "Time of the highest starter current",
    "mean_current_A": "Mean starter current in the settled window",
    "min_battery_voltage_V": "Lowest battery terminal voltage",
    "mean_starter_voltage_V": "Mean starter terminal voltage in the settled window",
    "mean_drag_torque_Nm": "Mean engine loss torque in the settled window",
    "time_to_first_compression_tdc_s": "Time at which the first cylinder passes compression TDC",
    "oil_viscosity_Pa_s": "Dynamic oil viscosity at the oil temperature",
    "duration_s": "Simulated time",
    "started": "Whole start: the engine reached idle on its own (simulate_start)",
    "time_to_idle_s": "Whole start: time from key-on to idle (NaN: not started)",
    "time_to_first_fire_s": "Whole start: time from key-on to the first combustion (NaN: none)",
    "misfires": "Whole start: injected cycles (at least 1 mg of fuel) that did not ignite",
    "start_reason": "Whole start: why it did not start (empty when it started)",
}
_CYLINDER = re.compile(r"(?P<signal>torque_\w+)_cyl(?P<k>\d+)_Nm")
_BY_DISPLAY = {g.display: (name, g) for name, g in GLOSSARY.items()}


def display_unit(signal: Signal) -> str:
    """The unit of a glossary signal's display value (``rpm`` for ``crank_speed_rpm``).

    Examples
    --------
    >>> display_unit(GLOSSARY["crank_speed"])
    'rpm'
    """
    if signal.factor == 1.0:
        return signal.unit
    return _SCALED_UNITS[(signal.unit, signal.factor)]


def column_info(name: str) -> dict[str, str]:
    """Unit and description of a table column, as strings ({} when nothing is known).

    Examples
    --------
    >>> column_info("mean_current_A")["unit"], column_info("no_such_column")
    ('A', {})
    """
    if name in _BY_DISPLAY:
        si_name, g = _BY_DISPLAY[name]
        return _signal_info(si_name, g, g.description)
    m = _CYLINDER.fullmatch(name)
    if m is not None and m["signal"] in GLOSSARY:
        g = GLOSSARY[m["signal"]]
        return _signal_info(m["signal"], g, f"{g.description}; cylinder {m['k']}")
    if "." in name:
        return _parameter_info(name)
    out = {}
    for suffix, unit in _NAME_UNITS:
        if name.endswith(suffix):
            out["unit"] = unit
            break
    if name in STUDY_COLUMNS:
        out["description"] = STUDY_COLUMNS[name]
    return out


def describe_columns(names: Iterable[str]) -> dict[str, dict[str, str]]:
    """:func:`column_info` of each of ``names`` that has any (the ``columns`` argument of
    :func:`cranksim.io.tables.write_table`)."""
    out = {}
    for name in names:
        info = column_info(str(name))
        if info:
            out[str(name)] = info
    return out


def _signal_info(si_name: str, g: Signal, description: str) -> dict[str, str]:
    return {
        "unit": display_unit(g),
        "description": description,
        "si_name": si_name,
        "si_unit": g.unit,
        "si_factor": repr(float(g.factor)),
    }


def _parameter_info(path: str) -> dict[str, str]:
    from cranksim.params.schema import SECTIONS, field_unit

    section, _, key = path.partition(".")
    model = SECTIONS.get(section)
    if model is None or key not in model.model_fields:
        return {}
    out = {"unit": field_unit(section, key) or "-"}
    description = model.model_fields[key].description
    if description:
        out["description"] = description
    return out
