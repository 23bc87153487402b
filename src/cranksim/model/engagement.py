"""Key-on, solenoid pull-in and pinion engagement: the model of the phase of a start before
cranking (its parameters, circuit, plunger and pinion relations and the RK4 step); the
integration loop and its result are :mod:`cranksim.solve.engagement`.

From key-on (terminal 50 energised, plunger at rest, engine at rest) until the main contacts
are closed *and* the pinion is in mesh. Every relation is a call to the tested functions of
:mod:`cranksim.physics.solenoid`, :mod:`cranksim.physics.pinion` and
:mod:`cranksim.physics.starter`; the sources of the design values are in
``docs/start_physics_sources.md`` sections 1 and 2.

Contacts open (key-on until the plunger reaches ``x = travel``)
----------------------------------------------------------------
Battery source ``u0`` behind ``r_b``; terminal 50 fed through the control resistance ``r_c``
(start relay, control wire), which carries both winding currents; the pull-in winding in
series with the motor (thesis 3.5.2; Volvo XC70 service text [S]); one flux ``phi`` links
both windings (no leakage)::

    u50       = u0 - (r_b + r_c) (i_p + i_h)                         [V]
    u50       = R_h i_h + N_h dphi/dt                  (hold-in)      [V]
    u50 - u45 = R_p i_p + N_p dphi/dt                  (pull-in)      [V]
    u45       = R_m i_p + e,    e = K_t0 wm            (motor)        [V]
    N_p i_p + N_h i_h = R(x) phi                       (Hopkinson)    [A]

``R(x)`` is :func:`~cranksim.physics.solenoid.circuit_reluctance`, ``R_m`` the armature +
brush + stray resistance, ``K_t0`` the no-load torque constant (the motor runs free). The
motor inductance (4.31 uH) is neglected against the windings' (1.5 mH at rest, about 38 mH at
the stop): in the 0.31 Ohm pull-in circuit its time constant is 14 us, the flux's 6 ms and
more (its energy at the closure, ``L i_p^2 / 2``, is about 10 uJ). The three equations are
linear in ``(i_p, i_h, dphi/dt)`` and are solved in closed form at each evaluation
(:func:`open_currents`); with ``r_b = r_c = 0`` they are
:func:`~cranksim.physics.solenoid.winding_currents` with ``R_m`` added to ``R_p``.

Plunger (Newton, with the stops as events)::

    m_ref x'' = F_mag - k (x + x0) - F_load                                      [N]
    F_mag  = (N_p i_p + N_h i_h)^2 / (2 mu0 A R^2)      (magnetic_force)
    F_load = i_lever F_es  while the pinion abuts, else 0
    F_es   = F0 + k_es (x_d - x_p)                      (engagement_spring_force)

with ``m_ref = m_plunger + i_lever^2 m_drive``. It rests on the back stop (``x = 0``) until
the pull exceeds the preload, and stops inelastically at ``x = travel``, where the main
contacts close (:func:`~cranksim.physics.solenoid.main_contacts_closed`).

Motor (free, through the planetary gear to the driver of the pinion)::

    J_m wm' = K_t0 i_p - d wm - Sft tanh(wm / w_s)                             [N m]
    phi_driver = phi_driver0 + theta_m / K_a                                     [rad]

Pinion. The lever pushes the driver to ``x_d = i_lever x``. Before the ring-gear face the
pinion follows it (``x_p = x_d``) and turns on the helical spline:
``phi_p = phi_driver + x_p tan(beta) / r_s`` (:func:`~cranksim.physics.pinion.pinion_angle`).
The ring gear is the flywheel's, at rest at the crank angle ``theta0``. ``phi_driver0`` is
chosen so that a pinion arriving at the face (``x_p = x_face``) with the motor not having
turned has :func:`~cranksim.physics.pinion.tooth_offset` equal to ``pinion.tooth_phase``.
When ``x_d`` reaches the face and the lands overlap
(:func:`~cranksim.physics.pinion.abutting`), the pinion stops at the face and the engagement
spring compresses by ``x_d - x_face``; the turning motor turns the pinion until the offset
leaves the lands, and the pinion then snaps to ``x_p = x_d`` (the spring's stored energy is
lost in the snap). Meshed: :func:`~cranksim.physics.pinion.meshed` (full ``mesh_depth``
beyond the face, teeth in gaps). Once meshed with the contacts still open, the engine at
rest holds the motor (``wm = 0``; its kinetic energy is lost in the "mesh impact"). When
full depth and the stop are reached at the same step end (the default geometry: the lever's
1.3 x 10 mm equals the 3 mm to the face plus the 10 mm mesh depth), the mesh is taken first,
so the phase ends engaged with the motor held: cranking starts from ``wm = 0`` and the
armature current of that instant.

Choice made here (the spline hand): once its teeth are past the face, the pinion is held in
angle by the ring gear, so its tooth offset stays at the value with which it entered; the
further twist of the spline (``beta < 0``, the usual hand: advancing turns the clutch race
backwards) is the overrunning clutch's free direction. The literal ``phi_p = phi_driver +
x_p tan(beta) / r_s`` beyond the face would turn the pinion through 0.58 pitch of ring teeth
over the 10 mm mesh depth. The pinion's inertia and the spline's axial reaction to the motor
torque are left out (the helix is kinematic).

Contacts closed, not yet meshed (the plunger completed its stroke against the compressed
engagement spring while the pinion abutted)
--------------------------------------------------------------------------------------------
The main circuit feeds the armature; the pull-in winding has both ends at battery potential
and is shorted (``a = 0`` in :func:`~cranksim.physics.solenoid.winding_currents`; the cable
drop ``r_cable i`` and the control drop ``r_c i_h`` between its ends are neglected); the
hold-in winding stays at ``u50``; the plunger is held at the stop::

    L di/dt = u_m - R_m i - e,   u_m = u0 - r_b (i + i_h) - r_cable i              [V]
    u50     = u0 - r_b (i + i_h) - r_c i_h = R_h i_h + N_h dphi/dt                  [V]
    0       = R_p i_p + N_p dphi/dt                                                 [V]
    J_m wm' = K_t0 i - d wm - Sft tanh(wm / w_s)                                   [N m]

So the windings see ``u0 - r_b i`` behind ``r_b + r_c`` in the hold-in branch, which is
:func:`~cranksim.physics.solenoid.winding_currents` with ``R_h + r_b + r_c``. The motor
accelerates freely until the pinion turns into a gap and meshes.

End: contacts closed and pinion meshed (``ENGAGED``), or ``t_max`` (``NOT_PULLED_IN`` if the
contacts never closed, else ``NOT_MESHED``).

Integration: classical RK4 on a fixed step ``h`` (``start.engagement_time_step``, 2 us),
states ``(phi, x, v, i, wm, theta_m)``; the audit powers are integrated as further components
of the same RK4 step, so the balance closes to the integration error. The discrete events
(face arrival, snap-in, mesh, stop and contact closure, back stop) are detected at step ends,
so their times are late by less than one step. Their energies are booked so that the balance
stays exact: at the stop the loss is the drop of the stored energy (magnetic at constant flux,
kinetic, springs) when the plunger is put at the stop at rest, i.e. its kinetic energy plus
the work of the net force over the overshoot (O(h)); the engagement spring's energy gained
over the overshoot past the face is taken from the plunger's kinetic energy (the work the
spring would have done on it).

Not modelled: iron saturation, leakage flux, eddy currents (see the doc); plunger friction and
the contact spring; the battery's polarisation branch (``thevenin_rc``: its ohmic ``R0``
only), a diode-like brush drop (``R_m`` is the linear resistance), the motor's core-loss
split; the hold margin at the stop (the plunger is held there).
"""

from __future__ import annotations

import math

import numpy as np

from cranksim.jit import compiled
from cranksim.model.engagement_layout import (
    ENGAGEMENT_AUDIT_NAMES,
    Engagement,
    EngagementPowers,
    EngagementState,
    EngagementTraceRow,
    PinionPart,
    SolenoidPart,
    _Circuit,
)
from cranksim.model.operating import OperatingPoint
from cranksim.model.submodel import pick
from cranksim.physics.pinion import (
    engagement_spring_force,
    helix_rotation,
    pinion_angle,
    tooth_offset,
)
from cranksim.physics.solenoid import (
    circuit_reluctance,
    flux_rate,
    magnetic_energy,
    magnetic_force,
    magnetomotive_force,
    plunger_acceleration,
    referred_moving_mass,
    return_spring_force,
    winding_currents,
)
from cranksim.physics.starter import static_friction_torque, viscous_loss_torque

jit = compiled


# ------------------------------------------------------------------------------------------
@jit
def open_currents(flux, reluctance, u0, r_source, back_emf, r_pull_motor, n_pull, r_hold, n_hold):
    """Winding currents with the contacts open, the source resistance shared by both windings.

    Parameters
    ----------
    flux : float
        Solenoid flux ``phi`` [Wb].
    reluctance : float
        Circuit reluctance ``R(x)`` [1/H].
    u0 : float
        Source voltage [V].
    r_source : float
        Resistance common to both windings, ``r_s = r_b + r_c`` [Ohm].
    back_emf : float
        Motor back-EMF ``e`` [V].
    r_pull_motor : float
        Pull-in winding plus motor resistance ``R_pm = R_p + R_m`` [Ohm].
    n_pull, n_hold : float
        Turns of the pull-in and hold-in windings [-].
    r_hold : float
        Hold-in winding resistance ``R_h`` [Ohm].

    Returns
    -------
    i_pull, i_hold : float
        Pull-in and hold-in currents [A].

    Notes
    -----
    Equations of the module docstring with ``S = i_p + i_h`` and ``M = R phi``:
    ``u0 - r_s S = R_h i_h + N_h phi'``, ``u0 - r_s S - e = R_pm i_p + N_p phi'`` and
    ``N_p i_p + N_h i_h = M``. ``N_p`` times the first minus ``N_h`` times the second
    eliminates ``phi'``::

        a11 i_p + a12 i_h = b1,    N_p i_p + N_h i_h = M
        a11 = (N_p - N_h) r_s - N_h R_pm,  a12 = (N_p - N_h) r_s + N_p R_h,
        b1  = (N_p - N_h) u0 + N_h e

    solved by Cramer's rule. With ``r_s = 0`` this is
    :func:`~cranksim.physics.solenoid.winding_currents` (``u_supply = u0``,
    ``u_motor = e``, ``r_pull = R_pm``).

    Examples
    --------
    >>> # steady state at rest, 12 V, stalled motor, no source resistance (as in
    >>> # winding_currents): i_p = 12/0.30 = 40 A, i_h = 12/1.17 = 10.2564 A
    >>> phi = (200.0 * 40.0 + 200.0 * 12.0 / 1.17) / 2.6394e7
    >>> ip, ih = open_currents(phi, 2.6394e7, 12.0, 0.0, 0.0, 0.30, 200.0, 1.17, 200.0)
    >>> round(ip, 4), round(ih, 4)
    (40.0, 10.2564)
    """
    mmf = reluctance * flux
    dn = n_pull - n_hold
    a11 = dn * r_source - n_hold * r_pull_motor
    a12 = dn * r_source + n_pull * r_hold
    b1 = dn * u0 + n_hold * back_emf
    det = a11 * n_hold - a12 * n_pull
    i_pull = (b1 * n_hold - a12 * mmf) / det
    i_hold = (a11 * mmf - n_pull * b1) / det
    return i_pull, i_hold


@jit
def engagement_spring_energy(x_drive, x_pinion, stiffness, preload_force):
    """Energy stored in the pre-compressed engagement spring beyond its assembly state.

    Returns ``F0 c + k c^2 / 2`` [J] for the compression ``c = x_drive - x_pinion > 0`` [m],
    else 0: the integral over ``c`` of
    :func:`~cranksim.physics.pinion.engagement_spring_force` [N] (the preload below which the
    spring is rigid is not released while the pinion moves freely).
    """
    c = x_drive - x_pinion
    if c <= 0.0:
        return 0.0
    return preload_force * c + 0.5 * stiffness * c * c


@jit
def circuit(eng, y, closed):
    """Currents and rates of the electrical side at state ``y`` (:data:`_Circuit`, SI).

    Contacts open: :func:`open_currents` and ``dphi/dt = (u50 - R_h i_h) / N_h``
    (:func:`~cranksim.physics.solenoid.flux_rate`). Contacts closed: the windings behind
    ``u0 - r_b i`` and ``r_b + r_c`` with the pull-in winding shorted
    (:func:`~cranksim.physics.solenoid.winding_currents` with ``a = 0``), and
    ``L di/dt = u0 - r_b (i + i_h) - r_cable i - R_m i - K_t0 wm`` [V].
    """
    r = circuit_reluctance(
        y.x,
        eng.solenoid.plunger_travel,
        eng.solenoid.residual_gap,
        eng.solenoid.pole_area,
        eng.solenoid.iron_reluctance,
    )
    e = eng.kt_no_load * y.motor_speed
    if closed:
        i = y.current
        u_s = eng.u0 - eng.r_internal * i
        r_h = eng.solenoid.hold_in_resistance + eng.r_internal + eng.solenoid.control_resistance
        i_p, i_h = winding_currents(
            y.flux,
            r,
            u_s,
            u_s,
            eng.solenoid.pull_in_resistance,
            eng.solenoid.pull_in_turns,
            r_h,
            eng.solenoid.hold_in_turns,
        )
        dphi = flux_rate(u_s, r_h, i_h, eng.solenoid.hold_in_turns)
        i_b = i + i_h
        u50 = eng.u0 - eng.r_internal * i_b - eng.solenoid.control_resistance * i_h
        u_m = eng.u0 - eng.r_internal * i_b - eng.r_cable * i
        di = (u_m - eng.r_motor * i - e) / eng.motor.inductance
        return _Circuit(r, i_p, i_h, dphi, u50, i, i_b, di)
    r_s = eng.r_internal + eng.solenoid.control_resistance
    i_p, i_h = open_currents(
        y.flux,
        r,
        eng.u0,
        r_s,
        e,
        eng.solenoid.pull_in_resistance + eng.r_motor,
        eng.solenoid.pull_in_turns,
        eng.solenoid.hold_in_resistance,
        eng.solenoid.hold_in_turns,
    )
    i_b = i_p + i_h
    u50 = eng.u0 - r_s * i_b
    dphi = flux_rate(u50, eng.solenoid.hold_in_resistance, i_h, eng.solenoid.hold_in_turns)
    return _Circuit(r, i_p, i_h, dphi, u50, i_p, i_b, 0.0)


@jit
def drive_travel(eng, x):
    """Driver travel ``x_d = i_lever x`` [m] of the plunger travel ``x`` [m]."""
    return eng.solenoid.lever_ratio * x


@jit
def plunger_load(eng, x, abut):
    """Engagement-spring reaction at the plunger ``i_lever F_es`` [N] while the pinion abuts
    (the pinion at the face, :func:`~cranksim.physics.pinion.engagement_spring_force`), else 0."""
    if not abut:
        return 0.0
    f = engagement_spring_force(
        drive_travel(eng, x),
        eng.pinion.face_travel,
        eng.pinion.spring_stiffness,
        eng.pinion.spring_preload,
    )
    return eng.solenoid.lever_ratio * f


@jit
def motor_loss_torque(eng, wm):
    """Viscous plus regularised static friction torque at the motor shaft [N m]:
    ``d wm + Sft tanh(wm / w_s)`` (thesis 3.7.7.1-2, :mod:`cranksim.physics.starter`)."""
    return viscous_loss_torque(eng.motor.damping, wm) + static_friction_torque(
        eng.motor.static_friction, wm, eng.motor.friction_smooth_speed
    )


@jit
def rates(eng, y, closed, abut, held):
    """State derivatives (:data:`EngagementState` of rates, SI/s) and audit powers [W].

    ``closed``: main contacts closed (plunger held at the stop, armature current a state);
    ``abut``: the pinion abuts at the face (the engagement spring loads the plunger);
    ``held``: the engine holds the meshed motor (``wm = 0``).
    """
    c = circuit(eng, y, closed)
    mmf = magnetomotive_force(
        eng.solenoid.pull_in_turns, c.i_pull, eng.solenoid.hold_in_turns, c.i_hold
    )
    f_mag = magnetic_force(mmf, c.reluctance, eng.solenoid.pole_area)
    if closed:
        dx, dv = 0.0, 0.0
    else:
        f_s = return_spring_force(
            y.x, eng.solenoid.return_spring_stiffness, eng.solenoid.return_spring_preload
        )
        a = plunger_acceleration(f_mag, f_s, plunger_load(eng, y.x, abut), eng.solenoid.moving_mass)
        if y.x <= 0.0 and y.v <= 0.0 and a < 0.0:
            a = 0.0  # resting on the back stop
        dx, dv = y.v, a
    wm = y.motor_speed
    loss = motor_loss_torque(eng, wm)
    if held:
        dwm = 0.0
    else:
        dwm = (eng.kt_no_load * c.i_motor - loss) / eng.motor.inertia
    dy = EngagementState(c.flux_rate, dx, dv, c.current_rate, dwm, wm)
    i_b = c.i_battery
    i_ctrl = c.i_hold if closed else i_b
    p = EngagementPowers(
        battery_chemical_J=eng.u0 * i_b,
        battery_resistance_J=eng.r_internal * i_b * i_b,
        control_circuit_J=eng.solenoid.control_resistance * i_ctrl * i_ctrl,
        cable_J=eng.r_cable * c.i_motor * c.i_motor if closed else 0.0,
        pull_in_winding_J=eng.solenoid.pull_in_resistance * c.i_pull * c.i_pull,
        hold_in_winding_J=eng.solenoid.hold_in_resistance * c.i_hold * c.i_hold,
        motor_resistance_J=eng.r_motor * c.i_motor * c.i_motor,
        motor_losses_J=loss * wm,
    )
    return dy, p


@jit
def _along(y, dt, k):
    """``y + dt k`` field by field (one RK4 stage)."""
    return EngagementState(
        y.flux + dt * k.flux,
        y.x + dt * k.x,
        y.v + dt * k.v,
        y.current + dt * k.current,
        y.motor_speed + dt * k.motor_speed,
        y.motor_angle + dt * k.motor_angle,
    )


@jit
def _rk4_mean(a, b, c, d):
    """``(a + 2 b + 2 c + d) / 6`` field by field (the RK4 weights)."""
    return EngagementState(
        (a.flux + 2.0 * (b.flux + c.flux) + d.flux) / 6.0,
        (a.x + 2.0 * (b.x + c.x) + d.x) / 6.0,
        (a.v + 2.0 * (b.v + c.v) + d.v) / 6.0,
        (a.current + 2.0 * (b.current + c.current) + d.current) / 6.0,
        (a.motor_speed + 2.0 * (b.motor_speed + c.motor_speed) + d.motor_speed) / 6.0,
        (a.motor_angle + 2.0 * (b.motor_angle + c.motor_angle) + d.motor_angle) / 6.0,
    )


@jit
def rk4_step(eng, y, h, closed, abut, held, audit):
    """One classical RK4 step of length ``h`` [s]; the audit powers [W] are integrated with the
    same weights and added to ``audit`` [J] (rows :data:`ENGAGEMENT_POWER_FIELDS`)."""
    k1, p1 = rates(eng, y, closed, abut, held)
    k2, p2 = rates(eng, _along(y, 0.5 * h, k1), closed, abut, held)
    k3, p3 = rates(eng, _along(y, 0.5 * h, k2), closed, abut, held)
    k4, p4 = rates(eng, _along(y, h, k3), closed, abut, held)
    for k in range(len(p1)):
        audit[k] += h * (p1[k] + 2.0 * (p2[k] + p3[k]) + p4[k]) / 6.0
    return _along(y, h, _rk4_mean(k1, k2, k3, k4))


@jit
def driver_angle(eng, motor_angle):
    """Driver (planetary output) angle ``phi_driver0 + theta_m / K_a`` [rad]."""
    return eng.driver_angle0 + motor_angle / eng.planetary_ratio


@jit
def face_offset(eng, motor_angle, x_pinion):
    """Tooth offset [pitch] of the pinion at travel ``x_pinion`` <= face (helix included)
    against the ring gear at rest (:func:`~cranksim.physics.pinion.tooth_offset`)."""
    phi_p = pinion_angle(
        driver_angle(eng, motor_angle),
        min(x_pinion, eng.pinion.face_travel),
        eng.pinion.helix_angle,
        eng.pinion.spline_radius,
    )
    return tooth_offset(phi_p, eng.ring_angle, eng.pinion.teeth, eng.pinion.ring_teeth)


@jit
def stored_mechanical(eng, y, abut, x_pinion):
    """Magnetic + plunger kinetic + return-spring + engagement-spring energy [J] (the part of
    the stored energy a plunger stop changes)."""
    r = circuit_reluctance(
        y.x,
        eng.solenoid.plunger_travel,
        eng.solenoid.residual_gap,
        eng.solenoid.pole_area,
        eng.solenoid.iron_reluctance,
    )
    x0 = eng.solenoid.return_spring_preload
    w = magnetic_energy(y.flux, r) + 0.5 * eng.solenoid.moving_mass * y.v * y.v
    w += 0.5 * eng.solenoid.return_spring_stiffness * ((y.x + x0) ** 2 - x0 * x0)
    if abut:
        w += engagement_spring_energy(
            drive_travel(eng, y.x), x_pinion, eng.pinion.spring_stiffness, eng.pinion.spring_preload
        )
    return w


@jit
def trace_row(eng, t, y, closed, abut, held, x_pinion, offset):
    """The trace row (:data:`EngagementTraceRow`) of state ``y`` at time ``t`` [s]."""
    c = circuit(eng, y, closed)
    mmf = magnetomotive_force(
        eng.solenoid.pull_in_turns, c.i_pull, eng.solenoid.hold_in_turns, c.i_hold
    )
    return EngagementTraceRow(
        time=t,
        plunger_travel=y.x,
        plunger_speed=y.v,
        solenoid_flux=y.flux,
        pull_in_current=c.i_pull,
        hold_in_current=c.i_hold,
        motor_current=c.i_motor,
        battery_current=c.i_battery,
        motor_speed=y.motor_speed,
        pinion_travel=x_pinion,
        tooth_offset=offset,
        battery_voltage=eng.u0 - eng.r_internal * c.i_battery,
        terminal_50_voltage=c.u50,
        magnetic_force=magnetic_force(mmf, c.reluctance, eng.solenoid.pole_area),
    )


# ------------------------------------------------------------------------------------------
def engagement_of(op: OperatingPoint, theta0: float, aid_conductance: float = 0.0) -> Engagement:
    """The :data:`Engagement` parameters of an operating point, the engine at rest at the
    crank angle ``theta0`` [rad]; a start aid of conductance ``aid_conductance`` [S] across the
    battery terminals makes the battery its Thevenin equivalent there, ``u0 / (1 + r_b g)``
    behind ``r_b / (1 + r_b g)`` (its ``battery_voltage`` is then the terminal voltage, its
    ``battery_chemical_J`` that of the equivalent source).

    Every value is the operating point's (the winding resistances at the ambient temperature,
    the motor's values at it); the ring gear has ``round(pinion_ratio x pinion teeth)``
    teeth; the moving mass is :func:`~cranksim.physics.solenoid.referred_moving_mass`; the
    driver angle at key-on puts a pinion arriving at the face with the motor not having
    turned at the offset ``pinion.tooth_phase``: ``z_p (phi_d0 + x_face tan(beta)/r_s) - z_r
    theta0 = 2 pi tooth_phase``.
    """
    from cranksim.model.electrical import battery_rest

    sol, pin = op.values["solenoid"], op.values["pinion"]
    motor = op.parts["motor"]
    gear = op.parts["gear"]
    z_p = float(pin["teeth"])
    z_r = float(round(gear.pinion_ratio * pin["teeth"]))
    turn_face = float(helix_rotation(pin["face_travel"], pin["helix_angle"], pin["spline_radius"]))
    theta0 = float(theta0)
    phi_d0 = (2.0 * math.pi * pin["tooth_phase"] + z_r * theta0) / z_p - turn_face
    mass = referred_moving_mass(sol["plunger_mass"], sol["drive_mass"], sol["lever_ratio"])
    u0, r_internal, _, _ = battery_rest(op.parts["battery"])
    if aid_conductance > 0.0:
        scale = 1.0 / (1.0 + float(r_internal) * aid_conductance)
        u0, r_internal = u0 * scale, r_internal * scale
    return Engagement(
        u0=float(u0),
        r_internal=float(r_internal),
        r_cable=float(op.values["cable"]["resistance"]),
        r_motor=motor.ra + motor.r_brush + motor.r_stray,
        kt_no_load=float(op.values["starter"]["kt_no_load"]),
        planetary_ratio=gear.planetary_ratio,
        ring_angle=theta0,
        driver_angle0=phi_d0,
        motor=motor,
        solenoid=pick(SolenoidPart, sol, {"moving_mass": float(mass)}),
        pinion=pick(PinionPart, pin, {"teeth": z_p, "ring_teeth": z_r}),
    )


def engagement_energy_audit(audit: np.ndarray) -> dict[str, float]:
    """Named energies [J] of the phase and the closure error of its balance.

    ``battery_chemical_J`` must equal the sum of every other row (losses, event losses and the
    energies stored at the end); ``closure_error_J`` is the difference and
    ``closure_error_fraction`` its size relative to ``battery_chemical_J``, as in
    :func:`cranksim.model.audit.energy_audit`.
    """
    doc = dict(zip(ENGAGEMENT_AUDIT_NAMES, (float(x) for x in audit), strict=True))
    chem = doc["battery_chemical_J"]
    spent = sum(v for k, v in doc.items() if k != "battery_chemical_J")
    doc["closure_error_J"] = float(chem - spent)
    doc["closure_error_fraction"] = float(abs(chem - spent) / abs(chem)) if chem else 0.0
    return doc
