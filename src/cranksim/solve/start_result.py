"""The result of a whole start (:func:`cranksim.solve.start.simulate_start`): its signals from
key-on, the summary, the energy audits and the reasons a start fails.

The energy audit of the cranking phases is that of :func:`cranksim.model.audit.energy_audit`
with the fuel's released heat added as a source (``fuel_heat_released_J``) beside the battery
and the start aid's energy (``aid_J``) among the battery's loads; the pull-in phase has its
own closed audit (``engagement_energy_audit``); the pre-glow before key-on is reported beside
them (``aid.pre_glow_energy_J``).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from cranksim.model.audit import energy_audit
from cranksim.model.operating import OperatingPoint
from cranksim.params.loader import LoadedParameters
from cranksim.physics.ecu_supply import ecu_reset_supply_voltage, ecu_supply_history
from cranksim.results.result import Result
from cranksim.results.summary import cycle_mean_speed
from cranksim.solve.chain import trace_signals
from cranksim.solve.engagement import EngagementResult
from cranksim.solve.setup import signals_of
from cranksim.units import ZERO_CELSIUS_K, rad_s_to_rpm

REASON_NO_PULL_IN = "solenoid did not pull in: battery voltage collapsed"
REASON_NO_MESH = "pinion did not mesh"
REASON_SPEED = "cranking speed too low"
REASON_COMPRESSION = "compression temperature too low"
REASON_RUN_UP = "fires but does not run up to idle"
REASON_NO_FUEL = "no fuel injected"
REASON_NOT_DRIVEN = "injectors not driven"
REASON_WEAK_SOLENOID = "solenoid did not pull in: magnetic pull below the return spring"
EXTRA = 3  # columns the start appends to the trace: key, aid current, plug temperature


def ecu_reset_reason(reset_voltage: float, time: float) -> str:
    """``"ECU reset: battery below X V at t s"`` (the reset level [V], the first reset [s])."""
    return f"ECU reset: battery below {reset_voltage:.2f} V at {time:.3f} s"


# minimum voltage of a good 12 V battery after 15 s at half its cold-cranking current, by
# temperature (Kia/Hyundai service load test, e.g. lemon-manuals.org.ua Kia Amanti 2004 and
# 2007 "Load Test"; the common 9.6 V at 21 C of the BCI test): ([degC], [V])
LOAD_TEST_12V = ((-18.0, 8.5), (-12.0, 8.7), (-7.0, 8.9), (-1.0, 9.1), (4.0, 9.3),
                 (10.0, 9.4), (16.0, 9.5), (20.0, 9.6))  # fmt: skip


def load_test_voltage(temperature: float, u0_rated: float) -> float:
    """The load-test minimum [V] of a good battery at ``temperature`` [K]
    (:data:`LOAD_TEST_12V`, held beyond its ends), for a 12 V battery or, when the rated
    open-circuit voltage ``u0_rated`` [V] is above 18 V, a 24 V one (twice the value)."""
    t_c, u = zip(*LOAD_TEST_12V, strict=True)
    scale = 2.0 if u0_rated > 18.0 else 1.0
    return scale * float(np.interp(temperature - ZERO_CELSIUS_K, t_c, u))


def engagement_rows(eng: EngagementResult, op: OperatingPoint, theta0: float, aid: Any) -> dict:
    """The pull-in phase as start signals (engine at rest, starter voltage at the motor, the
    aid at its key-on conductance)."""
    s = eng.signals
    m = op.parts["motor"]
    kt0 = op.values["starter"]["kt_no_load"]
    n = len(s["time"])
    zero = np.zeros(n)
    return {
        "time": s["time"],
        "crank_angle": np.full(n, theta0),
        "crank_speed": zero,
        "motor_speed": s["motor_speed"],
        "current": s["motor_current"],
        "battery_voltage": s["battery_voltage"],
        # the motor terminal (45): its resistance and back-emf (the pull-in phase's model)
        "starter_voltage": (m.ra + m.r_brush + m.r_stray) * s["motor_current"]
        + kt0 * s["motor_speed"],
        "plunger_travel": s["plunger_travel"],
        "pull_in_current": s["pull_in_current"],
        "hold_in_current": s["hold_in_current"],
        "pinion_travel": s["pinion_travel"],
        "key": np.ones(n),
        "aid_current": aid.g * s["battery_voltage"],
        "glow_plug_temperature": np.full(n, float(aid.plug_temperature)),
    }


def _signals(pre: dict, crank: np.ndarray | None, op: OperatingPoint) -> dict[str, np.ndarray]:
    """Pull-in rows, then the cranking rows (the pull-in's own columns continued), and the
    ECU's state reconstructed from the recorded battery voltage."""
    if crank is None:
        sig = dict(pre)
    else:
        sig = trace_signals(crank[:, :-EXTRA], with_load=False, with_gas=True, with_fuel=True)
        key = crank[:, -EXTRA]
        sol = op.params.solenoid
        sig.update(
            plunger_travel=key * sol.plunger_travel,
            pull_in_current=np.zeros(len(key)),  # shorted by the closed contacts
            hold_in_current=key * op.values["solenoid"]["hold_in_conductance"]
            * sig["starter_voltage"],
            pinion_travel=key * sol.lever_ratio * sol.plunger_travel,
            key=key,
            aid_current=crank[:, -EXTRA + 1],
            glow_plug_temperature=crank[:, -EXTRA + 2],
        )  # fmt: skip
        n = len(pre["time"])  # the engine is at rest during the pull-in: its columns are 0
        sig = {k: np.concatenate([pre.get(k, np.zeros(n)), v]) for k, v in sig.items()}
    reset, release, reboot = ecu_levels(op)
    states, _ = ecu_supply_history(sig["time"], sig["battery_voltage"], reset, release, reboot)
    sig["ecu_running"] = states
    return sig


def ecu_levels(op: OperatingPoint) -> tuple[float, float, float]:
    """(reset voltage [V], release voltage [V], reboot time [s]) of the ECU at the battery."""
    st = op.params.start
    reset = float(
        ecu_reset_supply_voltage(st.ecu_reset_threshold, st.ecu_regulator_drop, st.ecu_feed_drop)
    )
    return reset, reset + st.ecu_reset_hysteresis, st.ecu_reboot_time


def _ecu_summary(op: OperatingPoint, run: Any, signals: dict[str, np.ndarray]) -> dict:
    """The ECU during the start: its levels, resets, injections not driven."""
    reset, release, reboot = ecu_levels(op)
    doc: dict[str, Any] = {
        "reset_voltage_V": reset,
        "release_voltage_V": release,
        "reboot_time_s": reboot,
        "injector_min_voltage_V": op.params.start.injector_min_voltage,
    }
    if run is None:  # the pull-in failed: the ECU as the recorded voltage gives it
        states, resets = ecu_supply_history(signals["time"], signals["battery_voltage"], reset,
                                            release, reboot)  # fmt: skip
        doc.update(resets=int(resets), first_reset_s=None, injections_not_driven=0,
                   running_at_end=bool(states[-1] > 0.5))  # fmt: skip
        return doc
    e = run.system.ecu.state[0]
    doc.update(
        resets=int(e["resets"]),
        first_reset_s=float(e["first_reset_time"]) if e["resets"] > 0 else None,
        last_boot_s=float(e["last_boot_time"]) if e["last_boot_time"] >= 0.0 else None,
        injections_not_driven=int(e["not_driven"]),
        min_voltage_V=float(e["min_voltage"]),
        running_at_end=bool(e["running"] > 0.5),
    )
    return doc


def _aid_summary(aid: Any, signals: dict[str, np.ndarray], key: np.ndarray) -> dict:
    """The start aid: pre-glow, currents and the plug temperature."""
    i = signals["aid_current"]
    cranking = (key > 0.5) & (signals["crank_speed"] > 0.0)
    return {
        "pre_glow_s": float(aid.pre_glow_s),
        "pre_glow_energy_J": float(aid.pre_glow_energy_J),
        "battery_voltage_at_key_on_V": aid.key_on_voltage_V,
        "current_at_key_on_A": float(i[0]) if len(i) else 0.0,
        "peak_current_A": float(np.max(i)) if len(i) else 0.0,
        "mean_cranking_current_A": float(np.mean(i[cranking])) if cranking.any() else 0.0,
        "plug_temperature_end_K": float(aid.plug_temperature),
        "intake_temperature_end_K": float(aid.intake_temperature),
    }


def start_result(
    loaded: LoadedParameters,
    op: OperatingPoint,
    pre: dict,
    crank: np.ndarray | None,
    engaged: EngagementResult,
    run: Any,
    prog: Any,
    reason: str | None,
    h: float,
    theta0: float,
    aid: Any,
    arc: float = 0.0,
) -> Result:
    """The :class:`Result` of a start: signals from key-on, summary, audits, parameters."""
    signals = _signals(pre, crank, op)
    st = op.params.start
    started = prog.t_idle is not None
    summary: dict[str, Any] = {
        "temperature_C": op.temperature - ZERO_CELSIUS_K,
        "oil_temperature_C": op.oil_temperature - ZERO_CELSIUS_K,
        "aid": st.aid,
        "started": started,
        "reason": reason,
        "key_release_rule": st.key_release,
        "time_to_mesh_s": engaged.time if engaged.status == "engaged" else None,
        "time_to_first_fire_s": prog.t_first_fire,
        "time_to_idle_s": prog.t_idle,
        "key_release_s": prog.t_release,
        "early_exit": getattr(prog, "early_exit", None),
        "peak_current_A": float(np.max(signals["current"])),
        "min_battery_voltage_V": float(np.min(signals["battery_voltage"])),
        "idle_speed_rpm": rad_s_to_rpm(st.idle_speed),
        "end_time_s": float(signals["time"][-1]),
        "end_crank_speed_rpm": rad_s_to_rpm(float(signals["crank_speed"][-1])),
        "end_cycle_mean_speed_rpm": _end_cycle_speed_rpm(signals),
        "time_step_s": h,
        "initial_crank_angle_deg": math.degrees(theta0),
        "plug_temperature_K": float(pre["glow_plug_temperature"][0]),
        "aid_detail": _aid_summary(aid, signals, signals["key"]),
        "ecu": _ecu_summary(op, run, signals),
        # an event that did not happen is None (JSON null), never NaN
        "engagement": {
            k: None if isinstance(v, float) and not math.isfinite(v) else v
            for k, v in engaged.summary.items()
            if k != "energy_audit"
        },
        "engagement_energy_audit": engaged.summary.get("energy_audit", {}),
    }
    t_pre = pre["time"]
    summary["engagement"]["aid_J"] = (
        float(np.trapezoid(aid.g * pre["battery_voltage"] ** 2, t_pre)) if len(t_pre) > 1 else 0.0
    )
    if crank is not None and run is not None:
        _cranking_summary(summary, crank, run, engaged, arc, prog.t_first_fire)
    else:
        summary.update(fires=0, misfires=0, fuel_injected_g=0.0, mean_cranking_speed_rpm=0.0,
                       intake_temperature_K=float(aid.intake_temperature))  # fmt: skip
    if op.warnings:
        summary["warnings"] = list(op.warnings)
    used = loaded.to_dict()
    used["conditions"]["temperature"] = op.temperature
    used["conditions"]["oil_temperature"] = op.oil_temperature
    used["conditions"]["initial_crank_angle"] = theta0
    used["start"]["time_step"] = h
    return Result(signals=signals, summary=summary, parameters=used)


def _cranking_summary(
    summary: dict, crank: np.ndarray, run: Any, engaged: Any, arc: float, t_fire: float | None
) -> None:
    """The cranking phases' part of the summary: the mean cranking speed (key on, before the
    first fire: the starter's own), counts, the walls, the energy audit."""
    sig = signals_of(crank[:, :-EXTRA])
    key = crank[:, -EXTRA] > 0.5
    if t_fire is not None:
        key &= sig["time"] <= t_fire
    w = sig["crank_speed"][key]
    summary["mean_cranking_speed_rpm"] = rad_s_to_rpm(float(np.mean(w))) if len(w) else 0.0
    gas = run.system.engine.gas
    g = gas.state
    summary["fires"] = int(g["fires"].sum())
    summary["misfires"] = int(g["misfires"].sum())
    summary["fuel_injected_g"] = float(g["fuel_injected"].sum()) * 1e3
    summary["intake_temperature_K"] = float(gas.intake_temperature)
    summary["wall_temperature_end_K"] = [float(x) for x in g["wall_temperature"]]
    info = run.info[0]
    audit = energy_audit(
        run.audit,
        info["clutch_engagement_J"],
        *run.stored_energies(),
        gas_breakdown={
            "wall_heat_J": float(g["wall_heat"].sum()),
            "blowby_enthalpy_J": float(g["blowby_enthalpy"].sum()),
            "evaporation_J": float(g["evaporation_heat"].sum()),
        },
    )
    m = run.system.motor
    handed = (
        0.5 * float(m.inductance) * engaged.current**2
        + 0.5 * float(m.inertia) * engaged.motor_speed**2
    )
    summary["energy_audit"] = _with_fuel(audit, float(g["fuel_heat"].sum()), arc, handed)
    summary["clutch_engagements"] = int(info["engagements"])


def _end_cycle_speed_rpm(signals: dict[str, np.ndarray]) -> float:
    """The crank speed averaged over the last engine cycle of the run [rpm] (0 before one
    cycle was turned)."""
    t, theta = signals["time"], signals["crank_angle"]
    w = cycle_mean_speed(t, theta, len(t) - 1)
    return rad_s_to_rpm(float(w[-1])) if np.isfinite(w[-1]) else 0.0


def _with_fuel(
    audit: dict[str, Any], fuel_heat: float, arc: float, handed: float
) -> dict[str, Any]:
    """The cranking audit with the fuel's released heat as a second source.

    The mechanical balance (battery chemical energy = losses + work on the gas + stored)
    is the one :func:`energy_audit` closed; burning fuel makes the work on the gas
    (``engine_compression_J``) negative by the indicated work the gas did on the pistons.
    Here the fuel heat enters as a source and the gas's side is split into what the first-law
    gas model accounted (wall heat, blow-by enthalpy, the heat the charge gave the evaporating
    spray, which leaves with the exhaust as the vapour's energy) and the rest, the energy that
    left with the exhaust at EVO plus the change of the gas's own energy (a remainder by
    definition, so the closure error is that of the mechanical balance). ``arc`` [J] is the
    armature's magnetic energy when the key opened the main contacts, spent in the contact
    arc; ``handed`` [J] the armature's magnetic and the motor's kinetic energy at the start of
    cranking (from the engagement phase: large after a tooth-on-tooth abutment, when the
    motor spins free before it meshes), a further source.
    """
    out = dict(audit)
    out["engagement_handover_J"] = handed
    out["main_contacts_arc_J"] = arc
    out["closure_error_J"] = audit["closure_error_J"] + handed - arc
    chem = audit["battery_chemical_J"]
    out["closure_error_fraction"] = abs(out["closure_error_J"]) / abs(chem) if chem else 0.0
    work_on_gas = audit["engine_compression_J"]
    wall = audit.get("of_which_gas_wall_heat_J", 0.0)
    blowby = audit.get("of_which_gas_blowby_enthalpy_J", 0.0)
    evaporation = audit.get("of_which_gas_evaporation_J", 0.0)
    out["fuel_heat_released_J"] = fuel_heat
    out["indicated_work_of_gas_J"] = -work_on_gas
    out["gas_exhaust_and_stored_J"] = fuel_heat + work_on_gas - wall - blowby - evaporation
    out["sources_J"] = audit["battery_chemical_J"] + fuel_heat + handed
    return out
