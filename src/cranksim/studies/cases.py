"""The cases of a study and how one case runs: the unit of work the runner distributes.

A :class:`Case` is a temperature, an optional oil temperature, parameter overrides and
whether the whole start is simulated too; :func:`run_batch` runs a batch of cases (in a Dask
task or in the calling process) and returns one record per case, with the summary flattened
into the table's metric columns (:data:`KNOWN_METRICS`). :mod:`cranksim.studies.runner`
distributes them; :mod:`cranksim.studies.cluster` and :mod:`cranksim.studies.run_table` use
these definitions without importing the runner.
"""

from __future__ import annotations

import difflib
import hashlib
import json
import math
import time
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

from cranksim.errors import CranksimError, ExtrapolationWarning, ParameterError
from cranksim.params.loader import LoadedParameters, all_paths, apply_overrides
from cranksim.solve.simulate import simulate
from cranksim.units import ZERO_CELSIUS_K

RESULTS_FILE = "results.jsonl"
TASK_SECONDS = 0.75  # target work per Dask task [s]
TASKS_PER_WORKER = 4  # at least this many tasks per worker, for load balancing
CONNECT_TIMEOUT = 5.0  # [s]
#: Metric columns of the table, in order (the flattened ``Result.summary``); metrics that
#: ``simulate`` adds later are appended after these.
KNOWN_METRICS = (
    "mean_crank_speed_rpm",
    "min_crank_speed_rpm",
    "max_crank_speed_rpm",
    "peak_current_A",
    "peak_current_time_s",
    "mean_current_A",
    "min_battery_voltage_V",
    "mean_starter_voltage_V",
    "mean_drag_torque_Nm",
    "time_to_first_compression_tdc_s",
    "oil_viscosity_Pa_s",
    "duration_s",
    "settled_window_start_s",
    "settled_window_end_s",
    "closure_error_fraction",
    "clutch_separations",
    "clutch_engagements",
    "time_step_s",
    "initial_crank_angle_deg",
)
_SKIPPED_SUMMARY_KEYS = {"temperature_C", "oil_temperature_C"}  # already the case's inputs
#: Columns of a case with ``start=True`` (:func:`cranksim.solve.start.simulate_start`), after
#: the metrics: the outcome, the times from key-on [s] (NaN when not reached), the misfired
#: cycles, and why it did not start ("" when it started).
START_COLUMNS = ("started", "time_to_idle_s", "time_to_first_fire_s", "misfires", "start_reason")


# ---- cases ----------------------------------------------------------------------------------
@dataclass(frozen=True)
class Case:
    """One simulation of a study: its inputs and a stable key.

    Attributes
    ----------
    key : str
        Unique and stable for the same inputs (sha1 of their canonical JSON).
    temperature_C : float
        Ambient temperature [degC].
    overrides : dict
        Parameter overrides ``{"section.key": value}`` applied to the study's base set.
    oil_temperature_C : float or None
        Oil temperature [degC]; None: the ambient one (a cold-soaked engine).
    start : bool
        Also simulate the whole start from key-on
        (:func:`~cranksim.solve.start.simulate_start`): the table gets
        :data:`START_COLUMNS`.
    """

    key: str
    temperature_C: float
    overrides: dict[str, Any] = field(default_factory=dict)
    oil_temperature_C: float | None = None
    start: bool = False

    def __hash__(self) -> int:  # the overrides dict is not hashable; the key identifies it
        return hash(self.key)


@lru_cache(maxsize=1)
def _valid_paths() -> frozenset[str]:
    return frozenset(all_paths())


def check_path(path: str) -> str:
    """Return ``path`` if it is a valid ``section.key``; else ParameterError with a hint."""
    if path in _valid_paths():
        return path
    hint = difflib.get_close_matches(path, sorted(_valid_paths()), n=1, cutoff=0.5)
    more = f"; did you mean '{hint[0]}'?" if hint else ""
    raise ParameterError(f"unknown parameter path '{path}'{more}")


def _plain(value: Any, what: str) -> Any:
    """``value`` as plain JSON-able Python (numpy scalars and arrays converted)."""
    if hasattr(value, "tolist") and not isinstance(value, str | bytes):
        value = value.tolist()  # numpy scalar or array
    if isinstance(value, bool | int | str) or value is None:
        return value
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ParameterError(f"{what} = {value!r}: must be finite")
        return value
    if isinstance(value, list | tuple):
        return [_plain(v, what) for v in value]
    raise ParameterError(f"{what} = {value!r}: not a number, string, boolean or list of them")


def _temperature(value: Any, what: str) -> float:
    try:
        t = float(value) + 0.0  # -0.0 -> 0.0: one key per temperature
    except (TypeError, ValueError):
        raise ParameterError(f"{what} {value!r}: not a number [degC]") from None
    if not math.isfinite(t):
        raise ParameterError(f"{what} {value!r}: must be finite [degC]")
    return t


def make_case(
    temperature_C: float,
    overrides: dict[str, Any] | None = None,
    oil_temperature_C: float | None = None,
    *,
    start: bool = False,
) -> Case:
    """Build a :class:`Case` with its stable key.

    Parameters
    ----------
    temperature_C : float
        Ambient temperature [degC].
    overrides : dict, optional
        ``{"section.key": value}``; every path is checked (ParameterError suggests the
        closest valid one); values must be JSON-able (numbers, strings, booleans, lists).
    oil_temperature_C : float, optional
        Oil temperature [degC] when it differs from the ambient one.
    start : bool
        Also simulate the whole start (:data:`START_COLUMNS` in the table). Part of the key
        only when true, so the keys of cranking-only cases are those of earlier versions.

    Examples
    --------
    >>> make_case(-30, {"battery.r_internal_ref": 0.004}).key == make_case(
    ...     -30.0, {"battery.r_internal_ref": 0.004}).key
    True
    """
    t = _temperature(temperature_C, "temperature")
    oil = None if oil_temperature_C is None else _temperature(oil_temperature_C, "oil temperature")
    ov = {}
    for path, value in (overrides or {}).items():
        ov[check_path(str(path))] = _plain(value, str(path))
    doc: dict[str, Any] = {"temperature_C": t, "oil_temperature_C": oil, "overrides": ov}
    if start:
        doc["start"] = True
    text = json.dumps(doc, sort_keys=True, separators=(",", ":"))
    key = hashlib.sha1(text.encode()).hexdigest()[:16]
    return Case(
        key=key,
        temperature_C=t,
        overrides=dict(sorted(ov.items())),
        oil_temperature_C=oil,
        start=bool(start),
    )


# ---- running one case (in-process or on a worker) ---------------------------------------------
def _number(value: Any) -> float | int | None:
    if isinstance(value, bool):
        return int(value)
    if isinstance(value, int):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if hasattr(value, "item"):  # numpy scalar
        return _number(value.item())
    return None


def flatten_summary(summary: dict[str, Any]) -> dict[str, float | int | None]:
    """The summary's metrics as flat numbers (non-finite and missing values as None)."""
    out: dict[str, float | int | None] = {}
    for name, value in summary.items():
        if name in _SKIPPED_SUMMARY_KEYS:
            continue
        if name == "energy_audit":
            out["closure_error_fraction"] = _number(value.get("closure_error_fraction"))
        elif name == "settled_window_s":
            out["settled_window_start_s"] = _number(value[0])
            out["settled_window_end_s"] = _number(value[1])
        elif name == "mean_torque_by_group_Nm":  # one column per engine torque group
            for group, torque in value.items():
                out[f"mean_torque_{group}_Nm"] = _number(torque)
        elif value is None or isinstance(value, bool | int | float) or hasattr(value, "item"):
            out[name] = _number(value)
    return out


def start_record(summary: dict[str, Any]) -> dict[str, Any]:
    """The :data:`START_COLUMNS` of a start's summary, JSON-able (None where not reached)."""
    return {
        "started": bool(summary["started"]),
        "time_to_idle_s": _number(summary.get("time_to_idle_s")),
        "time_to_first_fire_s": _number(summary.get("time_to_first_fire_s")),
        "misfires": _number(summary.get("misfires")),
        "start_reason": summary.get("reason") or "",
    }


def _run_one(
    base: LoadedParameters, case: Case, duration: float | None, cache: dict[str, LoadedParameters]
) -> dict[str, Any]:
    record: dict[str, Any] = {"key": case.key, "status": "ok", "error": "", "metrics": {}}
    what = "simulation"
    try:
        loaded = base
        if case.overrides:
            ck = json.dumps(case.overrides, sort_keys=True)
            if ck not in cache:
                if len(cache) >= 16:
                    cache.clear()
                cache[ck] = apply_overrides(base, case.overrides)
            loaded = cache[ck]
        oil = None if case.oil_temperature_C is None else case.oil_temperature_C + ZERO_CELSIUS_K
        with warnings.catch_warnings():  # kept in the record, issued once by run_cases
            warnings.simplefilter("ignore", ExtrapolationWarning)
            result = simulate(
                loaded, case.temperature_C + ZERO_CELSIUS_K, oil_temperature=oil, duration=duration
            )
        record["metrics"] = flatten_summary(result.summary)
        found = list(result.summary.get("warnings") or ())  # e.g. a fitted law extrapolated
        if found:
            record["warnings"] = found
        if case.start:
            from cranksim.solve.start import simulate_start

            what = "start"
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", ExtrapolationWarning)
                started = simulate_start(
                    loaded, case.temperature_C + ZERO_CELSIUS_K, oil_temperature=oil
                )
            record["start"] = start_record(started.summary)
            found += [w for w in started.summary.get("warnings") or () if w not in found]
            if found:
                record["warnings"] = found
    except CranksimError as exc:
        record["status"] = "failed"
        message = str(exc) or type(exc).__name__
        # the cranking run's metrics are kept when only the start failed
        record["error"] = message if what == "simulation" else f"start: {message}"
    return record


def run_batch(
    base: LoadedParameters, cases: Sequence[Case], duration: float | None
) -> list[dict[str, Any]]:
    """Run ``cases`` one after the other; one record per case (the Dask task)."""
    _warm_up(base, start=any(c.start for c in cases))
    cache: dict[str, LoadedParameters] = {}
    return [_run_one(base, c, duration, cache) for c in cases]


_WARM: set[str] = set()  # what this process has compiled: "simulate", "start"


def _warm_up(base: LoadedParameters, start: bool = False) -> None:
    """Load (or compile) the numba code with one tiny simulation, once per process (and of
    the whole start, with ``start``: a start at the set's temperature, a fraction of a
    second once compiled)."""
    with warnings.catch_warnings():  # a probe, not a case: its warnings are no output
        warnings.simplefilter("ignore", ExtrapolationWarning)
        if "simulate" not in _WARM:
            try:
                simulate(base, duration=0.05, time_step=1e-3)
            except CranksimError:
                pass
            _WARM.add("simulate")
        if start and "start" not in _WARM:
            from cranksim.solve.start import simulate_start

            try:
                simulate_start(base)
            except CranksimError:
                pass
            _WARM.add("start")


def _numba_cache_present() -> bool:
    """Whether compiled model code is cached on disk (cranksim.jit.numba_cache_dir)."""
    from cranksim.jit import numba_cache_dir

    return any(numba_cache_dir().rglob("*.nbi"))


def worker_calibrate(base: LoadedParameters, duration: float | None, start: bool = False) -> float:
    """Warm the process up, then time one simulation of the study's duration [s] (with
    ``start``, plus one whole start at the set's temperature)."""
    _warm_up(base, start=start)
    full = base.params.simulation.duration if duration is None else float(duration)
    probe = min(full, 2.0)
    t0 = time.perf_counter()
    try:
        with warnings.catch_warnings():  # a probe, not a case
            warnings.simplefilter("ignore", ExtrapolationWarning)
            simulate(base, duration=probe)
            t_sim = (time.perf_counter() - t0) * full / probe
            if start:
                from cranksim.solve.start import simulate_start

                t0 = time.perf_counter()
                simulate_start(base)
                t_sim += time.perf_counter() - t0
    except CranksimError:
        return 0.0
    return t_sim
