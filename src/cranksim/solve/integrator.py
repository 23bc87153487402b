"""The compiled integrator of the switched starting system, with located clutch events.

States: armature current ``i`` [A], motor speed ``wm`` [rad/s], crank angle ``theta`` [rad],
crank speed ``w`` [rad/s], the clutch mode, and the battery's slow states. Equations: the
circuit (2.2, 2.4, 3.11) ``L di/dt = U_th - R i - Ke wm`` with the source, cable and hold-in
winding reduced to their Thevenin equivalent; the drivetrain of
:mod:`cranksim.model.drivetrain`.

The overrunning clutch (3.5.4) is switched exactly: it separates when the torque it carries
crosses zero downwards, and re-engages when the slip ``wm - n w`` crosses zero upwards (angular
momentum conserved in the engagement). Event times are located inside the step.

Integrator: second-order exponential Runge-Kutta (ETD2, Cox & Matthews 2002) on a fixed step:
the stiff linear circuit (R/L ~ 2000-3000 1/s) is integrated exactly, the mechanics by Heun's
method. Energy powers are integrated with the trapezoidal rule on the same steps for the audit.
"""

from __future__ import annotations

import math

from cranksim.jit import compiled
from cranksim.model.audit import accumulate, powers
from cranksim.model.drivetrain import Stage, stage
from cranksim.model.ecu import ecu_advance
from cranksim.model.electrical import (
    battery_advance,
    battery_source,
    brush_nonlinear_drop,
    load_at,
    source_current,
    supply_source,
    torque_constant,
    torque_constant_slope,
)
from cranksim.model.engine import (
    clutch_can_release,
    engine_advance,
    engine_friction_outputs,
    engine_gas_outputs,
    engine_inertia,
    starter_loaded,
)
from cranksim.model.layouts import Groups, TraceRow
from cranksim.physics.clutch import engaged_speed_after_impact, engagement_energy_loss

jit = compiled
inline = compiled(inline=True)

OK = 0
DIVERGED = 1
SPEED_LIMIT = 2.0e4  # [rad/s] at the motor shaft: beyond any starter
CURRENT_LIMIT = 1.0e5  # [A]
EVENT_SUBSTEPS = 8  # located events per step at most (then the step is taken whole)
EVENT_TIME_TOLERANCE = 1e-9  # [-] of the step: shorter event substeps are not taken


@jit
def _phi(z):
    """phi1 = (e^z - 1)/z, phi2 = (e^z - 1 - z)/z^2, phi3 = (e^z - 1 - z - z^2/2)/z^3."""
    if abs(z) < 1e-3:
        return (
            1.0 + z / 2.0 + z * z / 6.0,
            0.5 + z / 6.0 + z * z / 24.0,
            1.0 / 6.0 + z / 24.0 + z * z / 120.0,
        )
    ez = math.exp(z)
    return (ez - 1.0) / z, (ez - 1.0 - z) / (z * z), (ez - 1.0 - z - 0.5 * z * z) / (z * z * z)


@inline
def _nonlinear_voltage(sys, i, wm, t, coupled):
    """Back-emf plus the nonlinear part of the brush drop, and its slope d/dI [V, Ohm]."""
    w = wm / (sys.gear.planetary_ratio * sys.gear.pinion_ratio)  # the brake's speed on a bench
    kt = torque_constant(sys.kt, i, starter_loaded(sys.engine, coupled, load_at(sys.load, t, w)))
    drop, slope = brush_nonlinear_drop(sys.brushes, i)
    return kt * wm + drop, slope + torque_constant_slope(sys.kt, i) * wm


@inline
def _stage(sys, i, wm, theta, w, t, coupled, percyl, want_percyl):
    return stage(
        sys.motor, sys.kt, sys.core, sys.gear, sys.engine, sys.load, i, wm, theta, w, t,
        coupled, percyl, want_percyl,
    )  # fmt: skip


@inline
def _step(sys, src, i, wm, theta, w, t, coupled, h, st0, percyl):
    """One ETD2/Heun step of length ``h`` from a state whose stage values ``st0`` are given.

    The current's part of the accelerations uses the exact step average of the exponential
    current, i_mean = i0 phi1 + h (g0 phi2 + (g1 - g0) phi3), instead of the trapezoid of its
    end values: the inrush (L/R ~ 0.4 ms) is far shorter than the step.
    """
    m, gear = sys.motor, sys.gear
    # linear part of the circuit exact; back-emf and brush diode linearised about the start
    v0, dv = _nonlinear_voltage(sys, i, wm, t, coupled)
    r_circ = src.r_th + m.ra + m.r_brush + m.r_stray + dv
    lam = r_circ / m.inductance
    z = -lam * h
    p1, p2, p3 = _phi(z)
    ez = math.exp(z)
    g0 = (src.u_th - v0 + dv * i) / m.inductance
    # torque K(I) I: its slope in I for the mean-current corrections
    kt0 = st0.kt + torque_constant_slope(sys.kt, i) * i
    j0 = st0.j_eng
    # predictor (Euler for the mechanics, with the step-mean current of a constant emf)
    i_p = ez * i + h * p1 * g0
    di_p = i * (p1 - 1.0) + h * g0 * p2
    th_p = theta + h * w
    n = gear.planetary_ratio * gear.pinion_ratio
    eta = gear.planetary_efficiency
    if coupled:
        w_p = w + h * st0.a_w + h * eta * n * kt0 * di_p / (j0 + eta * n * n * m.inertia)
        wm_p = n * w_p
    else:
        w_p = w + h * st0.a_w
        wm_p = wm + h * st0.a_m + h * kt0 * di_p / m.inertia
    st1, _ = _stage(sys, i_p, wm_p, th_p, w_p, t + h, coupled, percyl, False)
    v1_, _ = _nonlinear_voltage(sys, i_p, wm_p, t + h, coupled)
    g1 = (src.u_th - v1_ + dv * i_p) / m.inductance
    # corrector
    i_n = i_p + h * p2 * (g1 - g0)
    i_mean = i * p1 + h * (g0 * p2 + (g1 - g0) * p3)
    di = i_mean - 0.5 * (i + i_p)  # exact minus trapezoidal mean current over the step
    th_n = theta + 0.5 * h * (w + w_p)
    j1 = st1.j_eng
    if coupled:
        w_n = (
            w
            + 0.5 * h * (st0.a_w + st1.a_w)
            + h * eta * n * kt0 * di / (j1 + eta * n * n * m.inertia)
        )
        wm_n = n * w_n
    else:
        w_n = w + 0.5 * h * (st0.a_w + st1.a_w)
        wm_n = wm + 0.5 * h * (st0.a_m + st1.a_m) + h * kt0 * di / m.inertia
    return i_n, wm_n, th_n, w_n


@inline
def _trial(sys, src, i, wm, theta, w, t, coupled, h, st0, percyl):
    """A step of ``h`` and the stage values (and engine groups) at its end."""
    i1, wm1, th1, w1 = _step(sys, src, i, wm, theta, w, t, coupled, h, st0, percyl)
    st1, groups1 = _stage(sys, i1, wm1, th1, w1, t + h, coupled, percyl, False)
    return i1, wm1, th1, w1, st1, groups1


@jit
def _row(sys, src, t, i, wm, theta, w, coupled, st, groups):
    """The trace row (:data:`~cranksim.model.layouts.TraceRow`) of one state."""
    gear = sys.gear
    u_in = src.u_th - src.r_th * i
    i_s = source_current(src, i)
    j_rec = st.j_eng - sys.engine.inertia
    engaged = 1.0 if coupled else 0.0
    t_start = 0.0
    if coupled:
        t_start = gear.planetary_efficiency * gear.planetary_ratio * gear.pinion_ratio * st.t_c
    u_b = src.u0 - src.v1 - src.r_battery * i_s
    t_rec = j_rec * st.a_w + st.t_rec_v
    t_tdc, blowby, ignition, heat_rate = engine_gas_outputs(sys.engine)
    return TraceRow(
        time=t,
        crank_angle=theta,
        crank_speed=w,
        motor_speed=wm,
        current=i,
        battery_voltage=u_b,
        starter_voltage=u_in,
        clutch_engaged=engaged,
        torque_starter=t_start,
        torque_reciprocating=t_rec,
        torque_compression=groups.compression,
        torque_rings=groups.rings,
        torque_skirt=groups.skirt,
        torque_bearings=groups.bearings,
        torque_valvetrain=groups.valvetrain,
        torque_oil_pump=groups.oil_pump,
        torque_constant=groups.constant,
        torque_timing_drive=groups.timing_drive,
        load_torque=st.t_load,
        peak_cylinder_pressure=st.p_max,
        compression_tdc_temperature=t_tdc,
        blowby_fraction=blowby,
        ignition_integral=ignition,
        heat_release_rate=heat_rate,
        film_temperature_max=engine_friction_outputs(sys.engine),
    )


@jit
def _record(trace, r, row):
    for k in range(len(row)):
        trace[r, k] = row[k]


#: the ``stage0`` argument of :func:`integrate` when it works out its own start stage
#: (``fresh``): of the types a stage has, so that it adds no compiled specialisation
NO_STAGE = (Stage(*(0.0,) * len(Stage._fields)), Groups(*(0.0,) * len(Groups._fields)))


@jit
def integrate(sys, src0, state, h, n_steps, stride, pinion_in, want_percyl, trace,
              percyl_trace, percyl, audit, info, stage0, fresh):  # fmt: skip
    """Integrate ``n_steps`` steps of ``h`` [s] from ``state``; record every ``stride``-th.

    ``sys`` is the :class:`~cranksim.model.system.System`, ``src0`` the
    :data:`~cranksim.model.electrical.Source` at the start (the battery submodel and a supply
    table update it as the run goes). ``state[0]`` (a record of
    :data:`~cranksim.model.layouts.STATE_DTYPE`) is read at the start and overwritten with
    the final state, so a run can be continued in pieces (co-simulation steps). With
    ``pinion_in`` False the pinion is out of mesh and the clutch cannot engage. Row 0 of
    ``trace[rows, len(TRACE_FIELDS)]`` is the start state; ``percyl_trace[rows, n_cyl]`` (a
    record array of :data:`~cranksim.model.layouts.PER_CYLINDER_DTYPE`) is filled when
    ``want_percyl``; ``percyl`` is its scratch row. Energies are added to ``audit`` [J] in
    :data:`~cranksim.model.layouts.AUDIT_NAMES` order, counts to ``info[0]``. The run
    starts from the stage ``stage0`` (the last one of the previous piece, so that pieces
    continue the run exactly), or with ``fresh`` from the stage at ``state[0]`` (per-cylinder
    records filled when ``want_percyl``). Returns (the status, OK or DIVERGED; the stage at
    the end).
    """
    s = state[0]
    inf = info[0]
    i, wm, theta, w = s.current, s.motor_speed, s.crank_angle, s.crank_speed
    coupled = s.engaged > 0.5 and pinion_in
    t0 = s.time
    v1, soc = s.polarisation_voltage, s.state_of_charge
    gear = sys.gear
    n = gear.planetary_ratio * gear.pinion_ratio
    src = supply_source(sys.supply, battery_source(sys.battery, src0, v1, soc), t0 + 0.5 * h)
    separations = 0
    engagements = 0
    clutch_loss = 0.0
    t = t0
    st, groups = stage0
    if fresh:
        st, groups = _stage(sys, i, wm, theta, w, t0, coupled, percyl, want_percyl)
    p_a = powers(sys.motor, sys.brushes, sys.core, gear, src, i, wm, w, st.t_c, st.t_load,
                 coupled, groups)  # fmt: skip
    src_rec = supply_source(sys.supply, battery_source(sys.battery, src0, v1, soc), t0)
    _record(trace, 0, _row(sys, src_rec, t0, i, wm, theta, w, coupled, st, groups))
    if want_percyl:
        for k in range(percyl.shape[0]):
            percyl_trace[0, k] = percyl[k]
    row = 1
    status = OK
    for step in range(n_steps):
        t = t0 + step * h
        if step > 0:  # the source of this step (battery states, supply table at mid-step)
            src = battery_source(sys.battery, src0, v1, soc)
            src = supply_source(sys.supply, src, t0 + (step + 0.5) * h)
            p_a = powers(sys.motor, sys.brushes, sys.core, gear, src, i, wm, w, st.t_c,
                         st.t_load, coupled, groups)  # fmt: skip
        i_s0 = source_current(src, i)
        remaining = h
        sub = 0
        while remaining > 1e-12 * h:
            sub += 1
            i1, wm1, th1, w1, st1, groups1 = _trial(
                sys, src, i, wm, theta, w, t, coupled, remaining, st, percyl
            )
            # event functions: clutch torque when engaged, slip when overrunning
            if coupled:
                e0, e1 = st.t_c, st1.t_c
                fire = e1 < 0.0 and clutch_can_release(sys.engine)
            else:
                e0, e1 = wm - n * w, wm1 - n * w1
                # the slip crosses zero upwards; or it is already >= 0 with the pinion (back)
                # in mesh and the motor faster than the ring gear: engage at once (e0 >= 0)
                fire = e1 > 0.0 and pinion_in
            if fire and sub < EVENT_SUBSTEPS:
                frac = 0.0
                if (e0 > 0.0 and coupled) or (e0 < 0.0 and not coupled):
                    frac = e0 / (e0 - e1)
                if frac * remaining > EVENT_TIME_TOLERANCE * h:
                    hs = frac * remaining
                    # the step to the interpolated event time, then one secant refinement
                    for refine in range(2):
                        i1, wm1, th1, w1, st1, groups1 = _trial(
                            sys, src, i, wm, theta, w, t, coupled, hs, st, percyl
                        )
                        em = st1.t_c if coupled else wm1 - n * w1
                        if refine == 1 or em == e0 or (em - e0) * (e1 - e0) <= 0.0:
                            break
                        hs2 = hs * e0 / (e0 - em)
                        if not (EVENT_TIME_TOLERANCE * h < hs2 < remaining):
                            break
                        hs = hs2
                    p_b = powers(sys.motor, sys.brushes, sys.core, gear, src, i1, wm1, w1,
                                 st1.t_c, st1.t_load, coupled, groups1)  # fmt: skip
                    accumulate(audit, hs, p_a, p_b)
                    engine_advance(sys.engine, theta, w, th1, w1, hs)
                    i, wm, theta, w = i1, wm1, th1, w1
                    t += hs
                    remaining -= hs
                if coupled:
                    coupled = False
                    separations += 1
                else:
                    j_m = sys.motor.inertia * gear.planetary_efficiency
                    j_e = engine_inertia(sys.engine, theta)
                    w_new = engaged_speed_after_impact(j_m, wm, n, j_e, w)
                    clutch_loss += engagement_energy_loss(j_m, wm, n, j_e, w)
                    w = w_new
                    wm = n * w_new
                    coupled = True
                    engagements += 1
                st, groups = _stage(sys, i, wm, theta, w, t, coupled, percyl, False)
                p_a = powers(sys.motor, sys.brushes, sys.core, gear, src, i, wm, w, st.t_c,
                             st.t_load, coupled, groups)  # fmt: skip
                continue
            p_b = powers(sys.motor, sys.brushes, sys.core, gear, src, i1, wm1, w1, st1.t_c,
                         st1.t_load, coupled, groups1)  # fmt: skip
            accumulate(audit, remaining, p_a, p_b)
            engine_advance(sys.engine, theta, w, th1, w1, remaining)
            p_a = p_b
            groups = groups1
            i, wm, theta, w = i1, wm1, th1, w1
            st = st1
            t += remaining
            remaining = 0.0
        t = t0 + (step + 1) * h
        # slow battery states: exact response to the step-mean source current
        i_s1 = source_current(src, i)
        i_s = 0.5 * (i_s0 + i_s1)
        v1, soc = battery_advance(sys.battery, src, v1, soc, i_s, h)
        # the ECU on the battery terminals (a start; nothing for a cranking run)
        ecu_advance(sys.ecu, src.u0 - src.v1 - src.r_battery * i_s1, theta, t, h)
        if (
            not (
                math.isfinite(i) and math.isfinite(wm) and math.isfinite(w) and math.isfinite(theta)
            )
            or abs(wm) > SPEED_LIMIT
            or abs(i) > CURRENT_LIMIT
        ):
            status = DIVERGED
            break
        if (step + 1) % stride == 0:
            st_rec, groups_rec = st, groups
            if want_percyl:  # a stage for the record only: recording must not change the run
                st_rec, groups_rec = _stage(sys, i, wm, theta, w, t, coupled, percyl, True)
                for k in range(percyl.shape[0]):
                    percyl_trace[row, k] = percyl[k]
            # the source at the row's own time (the step used its mid-step value): a supply
            # table and the battery's slow states as they are at t
            src_rec = supply_source(sys.supply, battery_source(sys.battery, src0, v1, soc), t)
            _record(trace, row, _row(sys, src_rec, t, i, wm, theta, w, coupled, st_rec, groups_rec))
            row += 1
    inf.status = status
    inf.separations += separations
    inf.engagements += engagements
    inf.clutch_engagement_J += clutch_loss
    s.current, s.motor_speed, s.crank_angle, s.crank_speed = i, wm, theta, w
    s.engaged = 1.0 if coupled else 0.0
    s.time = t
    s.polarisation_voltage, s.state_of_charge = v1, soc
    return status, (st, groups)
