"""The stop-start duty (issue 22): many warm restarts an hour with driving in between.

:func:`duty` runs ``restarts_per_hour`` warm restarts (engine and oil warm, the starter in
equilibrium on the warm engine at the start) for ``hours``; between them the car drives and
the alternator recharges the battery with a constant current
(:meth:`cranksim.solve.thermal.ThermalCoupling.charge`) while the starter cools at rest. Each
restart is an attempt of :func:`cranksim.studies.attempts.run_attempt`. Reports the
temperatures reached and the charge balance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from cranksim.errors import SimulationError
from cranksim.params.loader import LoadedParameters, apply_overrides, load_params
from cranksim.physics.starter_thermal import NODE_NAMES
from cranksim.solve.thermal_run import DEFAULT_CHUNK, thermal_coupling
from cranksim.studies.attempts import (
    celsius,
    check_attempt,
    history_columns,
    history_table,
    run_attempt,
)
from cranksim.units import ZERO_CELSIUS_K

#: [A] net current into the battery while driving: about C/8 of the 80 A h battery. [L] a
#: lead-acid battery is charged at ~10 % of its A h rating (lithium-battery-manufacturer.com,
#: "safe amp current for charging with an alternator"); an SLI battery's dynamic charge
#: acceptance falls to 30-50 % of new within months (discoverbattery.com); estimated
RECHARGE_CURRENT = 10.0
#: [K] a warm engine: coolant and oil at the thermostat's ~90 C [L]
WARM_ENGINE = 363.15


@dataclass
class DutyResult:
    """A stop-start duty: every restart, the temperatures reached and the charge balance."""

    temperature_C: float
    restarts_per_hour: float
    hours: float
    recharge_current_A: float
    engine_temperature_C: float
    restarts: list[dict[str, Any]]
    peak_C: dict[str, float]
    end_C: dict[str, float]
    charge_drawn_Ah: float
    charge_recharged_Ah: float
    recharge_available_Ah: float  # the alternator's current times the driving time
    initial_state_of_charge: float
    final_state_of_charge: float
    history: dict[str, np.ndarray]
    windows: list[tuple[float, float]]
    warnings: list[str]
    balance: dict[str, float]
    parameters: dict[str, Any] = field(default_factory=dict)

    @property
    def charge_balance_Ah(self) -> float:
        """What the alternator could return minus what the restarts drew [A h] (negative:
        the duty drains the battery; positive: the battery stays full, the rest unused)."""
        return self.recharge_available_Ah - self.charge_drawn_Ah

    def display_table(self) -> dict[str, np.ndarray]:
        """The history in display units: the trace of the folder."""
        return history_table(self.history)

    def table_columns(self) -> dict[str, dict[str, str]]:
        return history_columns()

    @property
    def summary(self) -> dict[str, Any]:
        """Everything but the history and the parameters, JSON-ready."""
        skip = ("history", "windows", "parameters")
        out = {k: v for k, v in self.__dict__.items() if k not in skip}
        out["charge_balance_Ah"] = self.charge_balance_Ah
        return out


def _check_duty(restarts_per_hour: float, hours: float, recharge_current: float) -> None:
    """Refuse a duty the study cannot run, naming the value."""
    ok = math.isfinite(restarts_per_hour) and 0.1 <= restarts_per_hour <= 600.0
    if not ok or not (math.isfinite(hours) and 0.0 < hours <= 24.0):
        raise SimulationError(
            f"restarts_per_hour {restarts_per_hour!r} (allowed 0.1 .. 600) and hours "
            f"{hours!r} (allowed 0 < hours <= 24)"
        )
    if not (math.isfinite(recharge_current) and 0.0 <= recharge_current <= 500.0):
        raise SimulationError(f"recharge current {recharge_current!r} A: allowed 0 .. 500 A")


def duty(
    params: LoadedParameters | str = "ned-r78m45",
    temperature: float | None = None,
    restarts_per_hour: float = 30.0,
    *,
    hours: float = 1.0,
    start: bool = True,
    crank: float = 1.0,
    engine_temperature: float = WARM_ENGINE,
    oil_temperature: float | None = None,
    recharge_current: float = RECHARGE_CURRENT,
    feedback: bool = True,
    chunk: float = DEFAULT_CHUNK,
    check_range: bool = True,
) -> DutyResult:
    """``restarts_per_hour`` warm restarts for ``hours`` at ``temperature`` [K].

    Each cycle of ``3600 / restarts_per_hour`` seconds is a restart (a whole start of the
    warm engine, or with ``start=False`` a cranking run of ``crank`` seconds) and then
    driving for the rest of the cycle: the alternator charges the battery with
    ``recharge_current`` [A] until it is full, the starter cools at rest on the engine at
    ``engine_temperature`` [K] (the oil too, unless ``oil_temperature`` is given). The
    starter begins in equilibrium on the warm engine. Restarts that fail to start are
    counted and the duty goes on.

    Examples
    --------
    >>> r = duty("ned-r78m45", 293.15, 30.0, hours=0.1)
    >>> len(r.restarts), r.charge_balance_Ah > 0.0, r.final_state_of_charge
    (3, True, 1.0)
    """
    loaded = load_params(params) if isinstance(params, str) else params
    _check_duty(restarts_per_hour, hours, recharge_current)
    check_attempt(crank, 0.0, 1, start)
    oil = engine_temperature if oil_temperature is None else oil_temperature
    kw = {"oil_temperature": oil, "check_range": check_range}
    coupling = thermal_coupling(loaded, temperature, engine_temperature=engine_temperature,
                                feedback=feedback, **kw)  # fmt: skip
    model = coupling.model
    coupling.reset(model.initial_state(model.steady_state()))
    base = apply_overrides(loaded, {"start.max_cranking_time": max(float(crank), 0.5)})
    period = 3600.0 / restarts_per_hour
    n = max(1, int(math.floor(hours * restarts_per_hour + 1e-9)))
    capacity = loaded.params.battery.capacity
    rows, windows, warnings = [], [], []
    peaks = coupling.state.nodes.copy()
    drawn = recharged = available = 0.0
    soc_start = coupling.state.state_of_charge
    kw["chunk"] = chunk
    for k in range(1, n + 1):
        t0, soc0 = coupling.time, coupling.state.state_of_charge
        row, _ = run_attempt(coupling, base if start else loaded, k, crank, start, **kw)
        warnings += row.warnings + ([row.failure] if row.failure else [])
        windows.append((t0, coupling.time))
        np.maximum(peaks, coupling.peaks, out=peaks)
        soc1 = coupling.state.state_of_charge
        driving = max(0.0, t0 + period - coupling.time)
        coupling.charge(recharge_current, driving)
        available += recharge_current * driving / 3600.0
        soc2 = coupling.state.state_of_charge
        drawn += (soc0 - soc1) * capacity
        recharged += (soc2 - soc1) * capacity
        rows.append({"restart": k, "time_s": t0, "started": row.started, "reason": row.reason,
                     "duration_s": row.duration_s, "charge_Ah": row.charge_Ah,
                     "state_of_charge_after_restart": soc1,
                     "state_of_charge_after_driving": soc2, "peak_C": row.peak_C})  # fmt: skip
    return DutyResult(
        temperature_C=model.op.temperature - ZERO_CELSIUS_K,
        restarts_per_hour=float(restarts_per_hour),
        hours=float(hours),
        recharge_current_A=float(recharge_current),
        engine_temperature_C=float(engine_temperature) - ZERO_CELSIUS_K,
        restarts=rows,
        peak_C={
            f"{nm}_C": float(t - ZERO_CELSIUS_K) for nm, t in zip(NODE_NAMES, peaks, strict=True)
        },  # fmt: skip
        end_C=celsius(coupling),
        charge_drawn_Ah=drawn,
        charge_recharged_Ah=recharged,
        recharge_available_Ah=available,
        initial_state_of_charge=soc_start,
        final_state_of_charge=coupling.state.state_of_charge,
        history=coupling.history(),
        windows=windows,
        warnings=warnings,
        balance=coupling.balance(),
        parameters=loaded.to_dict(),
    )
