"""The engagement phase of a start integrated: key-on to contacts closed and pinion meshed.

The model (parameters, circuit, plunger, pinion, the RK4 step, the audit rows) is
:mod:`cranksim.model.engagement`; here is the compiled loop with its events (face arrival,
abutment and snap-in, mesh, the plunger's stops and the contact closure) and the Python
entry point :func:`run_engagement` with its result type.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from cranksim.jit import compiled
from cranksim.model.engagement import (
    circuit,
    drive_travel,
    driver_angle,
    engagement_energy_audit,
    engagement_of,
    engagement_spring_energy,
    face_offset,
    rk4_step,
    stored_mechanical,
    trace_row,
)
from cranksim.model.engagement_layout import (
    ENGAGED,
    ENGAGEMENT_AUDIT_FIELDS,
    ENGAGEMENT_OUT_DTYPE,
    ENGAGEMENT_TRACE_FIELDS,
    ENGAGEMENT_TRACE_NAMES,
    N_POWERS,
    NOT_MESHED,
    NOT_PULLED_IN,
    STATUS_NAMES,
    EngagementEnd,
    EngagementState,
)
from cranksim.model.operating import OperatingPoint
from cranksim.physics.pinion import abutting, meshed, pinion_axial_position
from cranksim.physics.solenoid import circuit_reluctance, magnetic_energy, main_contacts_closed

jit = compiled


@jit
def _write_row(trace, r, row):
    for k in range(len(row)):
        trace[r, k] = row[k]


@jit
def engage(eng, h, n_max, stride, trace, audit, out):
    """Integrate the engagement phase from key-on; the compiled kernel.

    Parameters
    ----------
    eng : Engagement
        Parameters of the phase [SI] (:func:`engagement_of`).
    h : float
        Fixed step [s].
    n_max : int
        Steps at most (``t_max / h``).
    stride : int
        Every ``stride``-th step is written to ``trace`` (and the first and the last).
    trace : ndarray, shape (n_max // stride + 2, len(ENGAGEMENT_TRACE_FIELDS))
        Filled with rows of :data:`ENGAGEMENT_TRACE_FIELDS` [SI].
    audit : ndarray, shape (len(ENGAGEMENT_AUDIT_FIELDS),)
        Zeroed by the caller; receives the energies of :data:`ENGAGEMENT_AUDIT_FIELDS` [J].
    out : ndarray of ENGAGEMENT_OUT_DTYPE, length 1
        Receives the result record (:data:`ENGAGEMENT_OUT_FIELDS`).
    """
    o = out[0]
    nan = np.nan
    y = EngagementState(0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    closed = False
    abut = False
    held = False
    arrived = False
    entered = False  # teeth past the face, not abutting: tooth offset locked
    is_meshed = False
    offset_locked = 0.0
    angle_arrival = 0.0
    armature_at_contacts = 0.0
    o.time_contacts_s = nan
    o.time_mesh_s = nan
    o.time_engaged_s = nan
    o.abutted = 0.0
    o.offset_at_arrival = nan
    o.abutment_rotation = 0.0
    o.pull_in_current_at_contacts_A = nan
    o.hold_in_current_at_contacts_A = nan
    o.peak_pull_in_current_A = 0.0
    stop_loss = 0.0
    snap_loss = 0.0
    mesh_loss = 0.0
    status = NOT_PULLED_IN
    rows = 0
    n = 0
    t = 0.0
    x_p = 0.0
    while True:
        # ---- events at the end of the step (and at key-on) ----
        x_d = drive_travel(eng, y.x)
        if not closed and not arrived and x_d >= eng.pinion.face_travel:
            arrived = True
            offset = face_offset(eng, y.motor_angle, eng.pinion.face_travel)
            o.offset_at_arrival = offset
            if abutting(offset, eng.pinion.land_sum):
                abut = True
                o.abutted = 1.0
                angle_arrival = driver_angle(eng, y.motor_angle)
                # the spring energy gained over the overshoot is the work it would have done
                w_es = engagement_spring_energy(
                    x_d,
                    eng.pinion.face_travel,
                    eng.pinion.spring_stiffness,
                    eng.pinion.spring_preload,
                )
                ke = 0.5 * eng.solenoid.moving_mass * y.v * y.v
                v_new = (
                    math.sqrt(max(ke - w_es, 0.0) / (0.5 * eng.solenoid.moving_mass))
                    if ke > 0.0
                    else 0.0
                )
                y = EngagementState(y.flux, y.x, v_new, y.current, y.motor_speed, y.motor_angle)
            else:
                entered = True
                offset_locked = offset
        if abut:
            offset = face_offset(eng, y.motor_angle, eng.pinion.face_travel)
            if not abutting(offset, eng.pinion.land_sum):  # turned into the entry window: snap in
                snap_loss += engagement_spring_energy(
                    x_d,
                    eng.pinion.face_travel,
                    eng.pinion.spring_stiffness,
                    eng.pinion.spring_preload,
                )
                o.abutment_rotation = driver_angle(eng, y.motor_angle) - angle_arrival
                abut = False
                entered = True
                offset_locked = offset
        x_p = pinion_axial_position(x_d, eng.pinion.face_travel, abut)
        if entered and not is_meshed:
            if meshed(
                x_p,
                eng.pinion.face_travel,
                eng.pinion.mesh_depth,
                offset_locked,
                eng.pinion.land_sum,
            ):
                is_meshed = True
                o.time_mesh_s = t
                if not closed:  # the engine at rest holds the motor
                    mesh_loss += 0.5 * eng.motor.inertia * y.motor_speed * y.motor_speed
                    held = True
                    y = EngagementState(y.flux, y.x, y.v, y.current, 0.0, y.motor_angle)
        if not closed and main_contacts_closed(y.x, eng.solenoid.plunger_travel):
            w0 = stored_mechanical(eng, y, abut, eng.pinion.face_travel)
            y = EngagementState(
                y.flux, eng.solenoid.plunger_travel, 0.0, y.current, y.motor_speed, y.motor_angle
            )
            stop_loss += w0 - stored_mechanical(eng, y, abut, eng.pinion.face_travel)
            c = circuit(eng, y, False)
            o.pull_in_current_at_contacts_A = c.i_pull
            o.hold_in_current_at_contacts_A = c.i_hold
            # the armature current is continuous through its inductance
            y = EngagementState(y.flux, y.x, 0.0, c.i_motor, y.motor_speed, y.motor_angle)
            armature_at_contacts = 0.5 * eng.motor.inductance * c.i_motor * c.i_motor
            closed = True
            o.time_contacts_s = t
            x_d = drive_travel(eng, y.x)
            x_p = pinion_axial_position(x_d, eng.pinion.face_travel, abut)
        elif not closed and y.x < 0.0:  # back on the rest stop
            w0 = stored_mechanical(eng, y, abut, eng.pinion.face_travel)
            y = EngagementState(y.flux, 0.0, 0.0, y.current, y.motor_speed, y.motor_angle)
            stop_loss += w0 - stored_mechanical(eng, y, abut, eng.pinion.face_travel)
            x_d = 0.0
            x_p = pinion_axial_position(x_d, eng.pinion.face_travel, abut)
        c = circuit(eng, y, closed)
        o.peak_pull_in_current_A = max(o.peak_pull_in_current_A, c.i_pull)
        if closed and is_meshed:
            status = ENGAGED
            o.time_engaged_s = t
        done = status == ENGAGED or n >= n_max
        if done and status != ENGAGED:
            status = NOT_MESHED if closed else NOT_PULLED_IN
        # ---- trace ----
        if n % stride == 0 or done:
            if entered:
                offset = offset_locked
            else:
                offset = face_offset(eng, y.motor_angle, x_p)
            _write_row(trace, rows, trace_row(eng, t, y, closed, abut, held, x_p, offset))
            rows += 1
        if done:
            break
        # ---- one step ----
        y = rk4_step(eng, y, h, closed, abut, held, audit)
        n += 1
        t = n * h
    # ---- the end: event losses and stored energies, then the record ----
    r = circuit_reluctance(
        y.x,
        eng.solenoid.plunger_travel,
        eng.solenoid.residual_gap,
        eng.solenoid.pole_area,
        eng.solenoid.iron_reluctance,
    )
    x0 = eng.solenoid.return_spring_preload
    w_es = 0.0
    if abut:
        w_es = engagement_spring_energy(
            drive_travel(eng, y.x),
            eng.pinion.face_travel,
            eng.pinion.spring_stiffness,
            eng.pinion.spring_preload,
        )
    w_arm = 0.0
    if closed:
        w_arm = 0.5 * eng.motor.inductance * y.current * y.current - armature_at_contacts
    tail = EngagementEnd(
        plunger_stop_J=stop_loss,
        snap_in_J=snap_loss,
        mesh_impact_J=mesh_loss,
        magnetic_end_J=magnetic_energy(y.flux, r),
        plunger_kinetic_end_J=0.5 * eng.solenoid.moving_mass * y.v * y.v,
        return_spring_end_J=0.5
        * eng.solenoid.return_spring_stiffness
        * ((y.x + x0) ** 2 - x0 * x0),
        engagement_spring_end_J=w_es,
        motor_kinetic_end_J=0.5 * eng.motor.inertia * y.motor_speed * y.motor_speed,
        armature_magnetic_end_J=w_arm,
    )
    for k in range(len(tail)):
        audit[N_POWERS + k] = tail[k]
    c = circuit(eng, y, closed)
    o.status = status
    o.time_end_s = t
    o.current_end_A = c.i_motor
    o.motor_speed_end = y.motor_speed
    o.motor_angle_end = y.motor_angle
    o.flux_end = y.flux
    o.plunger_travel_end = y.x
    o.pinion_travel_end = x_p
    o.steps = n
    o.rows = rows
    return rows


@dataclass
class EngagementResult:
    """The engagement phase of a start.

    Attributes
    ----------
    status : str
        ``"engaged"``, ``"not pulled in"`` or ``"not meshed"``.
    signals : dict of str to ndarray
        Trace columns named by :data:`ENGAGEMENT_TRACE_FIELDS` [SI].
    summary : dict
        Event times [s] (NaN: did not happen), ``abutted``, ``offset_at_arrival`` [pitch],
        ``abutment_rotation_rad``, peak and contact-closure currents [A], the step [s] and
        ``energy_audit`` (:func:`engagement_energy_audit`) [J].
    time : float
        Time at the end of the phase, from key-on [s].
    current : float
        Armature current at the end [A]: the initial current of cranking.
    motor_speed : float
        Motor speed at the end [rad/s] (0 when the pinion meshed with the contacts open).
    """

    status: str
    signals: dict[str, np.ndarray]
    summary: dict[str, Any]
    time: float
    current: float
    motor_speed: float


def run_engagement(
    op: OperatingPoint,
    theta0: float,
    *,
    time_step: float | None = None,
    t_max: float = 0.5,
    record_every: int = 10,
    aid_conductance: float = 0.0,
) -> EngagementResult:
    """Simulate key-on, pull-in and pinion engagement with the engine at rest at ``theta0``.

    Parameters
    ----------
    op : OperatingPoint
        The system at its temperature (:func:`cranksim.model.operating.operating_point`).
    theta0 : float
        Crank (ring-gear) angle [rad].
    time_step : float, optional
        Fixed step [s]; default ``start.engagement_time_step`` (2 us).
    t_max : float
        Longest phase [s]; the status says what had not happened by then.
    record_every : int
        Every ``record_every``-th step is recorded (and the first and last).
    aid_conductance : float
        A start aid across the battery terminals [S] (glow plugs, an intake heater).

    Returns
    -------
    EngagementResult

    Examples
    --------
    >>> from cranksim.params.loader import load_params
    >>> from cranksim.model.operating import operating_point
    >>> r = run_engagement(operating_point(load_params("ned-r78m45"), 293.15), 1.0)
    >>> r.status, round(r.summary["time_contacts_s"] * 1e3, 2), r.summary["abutted"]
    ('engaged', 15.05, False)
    """
    h = float(op.params.start.engagement_time_step if time_step is None else time_step)
    if not (math.isfinite(h) and h > 0.0):
        raise ValueError(f"time_step must be a positive number of seconds, not {h!r}")
    if not (math.isfinite(t_max) and t_max > 0.0):
        raise ValueError(f"t_max must be a positive number of seconds, not {t_max!r}")
    stride = int(record_every)
    if stride < 1:
        raise ValueError(f"record_every must be at least 1, not {record_every!r}")
    eng = engagement_of(op, theta0, aid_conductance)
    n_max = max(1, int(math.ceil(t_max / h - 1e-9)))
    trace = np.zeros((n_max // stride + 2, len(ENGAGEMENT_TRACE_FIELDS)))
    audit = np.zeros(len(ENGAGEMENT_AUDIT_FIELDS))
    out = np.zeros(1, dtype=ENGAGEMENT_OUT_DTYPE)
    rows = engage(eng, h, n_max, stride, trace, audit, out)
    rec = out[0]
    signals = {name: trace[:rows, k].copy() for k, name in enumerate(ENGAGEMENT_TRACE_NAMES)}
    status = STATUS_NAMES[int(rec["status"])]
    summary: dict[str, Any] = {
        "status": status,
        "temperature_K": float(op.temperature),
        "time_step_s": h,
        "steps": int(rec["steps"]),
        "time_contacts_s": float(rec["time_contacts_s"]),
        "time_mesh_s": float(rec["time_mesh_s"]),
        "time_engaged_s": float(rec["time_engaged_s"]),
        "time_end_s": float(rec["time_end_s"]),
        "abutted": bool(rec["abutted"]),
        "offset_at_arrival": float(rec["offset_at_arrival"]),
        "abutment_rotation_rad": float(rec["abutment_rotation"]),
        "peak_pull_in_current_A": float(rec["peak_pull_in_current_A"]),
        "pull_in_current_at_contacts_A": float(rec["pull_in_current_at_contacts_A"]),
        "hold_in_current_at_contacts_A": float(rec["hold_in_current_at_contacts_A"]),
        "current_end_A": float(rec["current_end_A"]),
        "motor_speed_end_rad_s": float(rec["motor_speed_end"]),
        "flux_end_Wb": float(rec["flux_end"]),
        "energy_audit": engagement_energy_audit(audit),
    }
    return EngagementResult(
        status=status,
        signals=signals,
        summary=summary,
        time=float(rec["time_end_s"]),
        current=float(rec["current_end_A"]),
        motor_speed=float(rec["motor_speed_end"]),
    )
