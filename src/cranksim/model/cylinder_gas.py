"""The trapped gas of each cylinder from IVC to EVO, compiled kernels (``models.cylinder_gas``).

* ``polytrope`` -- thesis 4.4.1.3, eqs 4.9-4.11: one reversible polytrope ``p V^kappa``
  from the gas trapped at IVC (no heat transfer, no leakage);
* ``first_law`` -- per cylinder, trapped mass ``m`` and bulk temperature ``T`` integrated
  from IVC to EVO by the first law (:func:`cranksim.physics.gas.cylinder_gas_rates`, cv(T) of
  air from Burcat's NASA polynomials), with wall heat transfer chosen by name
  (``models.heat_transfer``: Hohenberg 1979, Woschni 1967 without its combustion term, Annand
  1963, or none), blow-by through the ring pack to the crankcase as compressible orifice flow,
  and a crevice at wall temperature (Gatowski et al. 1984).

Coupling to the mechanics. The gas state of a cylinder is advanced once per accepted
integrator (sub)step by Heun's method along the crank-angle path of that step
(:func:`gas_advance`). Inside a step the pressure the torques see is the state at its start
carried along the isentrope of the volume change, ``p = p0 (V0/V)^gamma0``, times the
non-isentropic change (heat loss, leakage) of the previous step per radian,
``exp(-k (theta - theta0))``: the volume effect is exact, the slow part second-order.
"""

from __future__ import annotations

import math
import typing
from typing import Any

import numpy as np

from cranksim.jit import compiled
from cranksim.model.fuel import (
    NoFuel,
    combustion_heat_rate,
    counts_for_ignition,
    delay_state,
    ignition_temperature,
    injected_fuel,
    smallest_ignition,
    spray_energy,
    spray_evaporation,
    spray_start,
    tracks_dry_charge,
)
from cranksim.model.gas_closures import heat_coefficient, ignition_delay
from cranksim.model.layouts import Field
from cranksim.model.submodel import Family, compiled_tuple, schema_fields
from cranksim.model.wall import ConstantWall, wall_advance, wall_surface
from cranksim.physics.compression import cylinder_pressure_at_volume
from cranksim.physics.gas import (
    closed_zone_rates,
    crevice_mass,
    orifice_mass_flow,
    residual_gas_temperature,
    residual_mixture_temperature,
)
from cranksim.physics.heat_transfer import mean_piston_speed, wall_area, wall_heat_flow
from cranksim.physics.kinematics import angle_mod
from cranksim.physics.kinematics import slider_crank_state as _slider_crank_state
from cranksim.physics.thermo import R_AIR, cv_air, gamma_air, h_air, u_air
from cranksim.physics.volumes import cylinder_volume_from_displacement

jit = compiled
FOUR_PI = 4.0 * math.pi
TWO_PI = 2.0 * math.pi

# ---- cylinder-gas submodels ---------------------------------------------------------------
GAS = Family(
    "cylinder_gas",
    "the trapped gas of each cylinder from IVC to EVO",
    resolver_arguments="op, the packed engine, theta0 [rad]",
)


@GAS.function
def cylinder_pressure(gas, eng, k, th, theta, volume, v_ref):
    """Pressure [Pa] of cylinder ``k`` at cycle angle ``th`` and cylinder-1 angle ``theta``."""


@GAS.function
def gas_advance(gas, eng, theta_a, w_a, theta_b, w_b, dt):
    """Advance the cylinder gas over an accepted step from ``theta_a`` to ``theta_b`` [rad]."""


@GAS.function
def gas_outputs(gas):
    """(mean compression-TDC temperature [K], mean blow-by fraction [-], smallest ignition
    integral of the cylinders' last cycles [-], combustion heat release rate of all
    cylinders [W]) (zeros for the polytrope, which has no temperature or leakage)."""


@GAS.function
def gas_temperature(gas, eng, k, th, pressure, volume):
    """Bulk gas temperature [K] of cylinder ``k`` at ``pressure`` [Pa] and ``volume`` [m^3]
    (``T = p V / (m R)`` while closed, the intake temperature while open; 0 for the
    polytrope, which has no temperature)."""


Polytrope = compiled_tuple("Polytrope", __name__, schema_fields("engine", ("polytropic_index",)))
GAS_STATE_FIELDS = (
    Field("mass", "kg", "trapped mass of the cylinder zone (crevice excluded)"),
    Field("temperature", "K", "bulk gas temperature"),
    Field("closed", "-", "1 while the valves are closed and the state is tracked"),
    Field("p0", "Pa", "pressure at the start of the step"),
    Field("v0", "m^3", "volume at the start of the step"),
    Field("theta0", "rad", "cylinder-1 crank angle at the start of the step"),
    Field("gamma0", "-", "cp/cv at the start of the step"),
    Field("k_theta", "1/rad", "non-isentropic pressure change of the last step per radian"),
    Field("trapped", "kg", "mass trapped at IVC this cycle (zone + crevice)"),
    Field("lost", "kg", "blow-by mass lost this cycle"),
    Field("blowby_fraction", "-", "lost / trapped of the last completed cycle"),
    Field("tdc_temperature", "K", "temperature at the last compression TDC"),
    Field("ignition_integral", "-", "Livengood-Wu integral of this cycle since injection"),
    Field("ignition_last", "-", "Livengood-Wu integral of the last completed cycle"),
    Field("wall_heat", "J", "heat from the gas into the walls, cumulative"),
    Field("blowby_enthalpy", "J", "enthalpy carried to the crankcase, cumulative"),
    Field("fuel", "kg", "fuel injected this cycle (a start)"),
    Field("ignition_angle", "rad", "cycle angle of ignition this cycle (-1: none yet)"),
    Field("heat_rate", "W", "combustion heat release rate at the end of the last step"),
    Field("fuel_heat", "J", "heat released by combustion, cumulative"),
    Field("fuel_injected", "kg", "fuel injected, cumulative"),
    Field("fires", "-", "cycles that ignited, cumulative"),
    Field("misfires", "-", "cycles with at least MISFIRE_MIN_FUEL (1 mg) of fuel that did not "
          "ignite in the window, cumulative"),
    Field("residual_temperature", "K", "residual gas left by a fired cycle (0: none, cold)"),
    Field("air", "kg", "fresh air trapped this cycle (the residual gas excluded)"),
    Field("first_ignition_theta", "rad", "cylinder-1 crank angle of this cylinder's first fire"),
    Field("droplet", "-", "(d / d0)^2 of the spray's droplets left this cycle (d^2 law)"),
    Field("droplet_d0sq", "m^2", "initial droplet diameter squared (Sauter mean) this cycle"),
    Field("vapour", "kg", "fuel evaporated this cycle"),
    Field("evaporation_heat", "J", "heat the charge gave the evaporating fuel, cumulative"),
    Field("dry_temperature", "K", "the charge without the spray, from the start of "
          "injection to ignition (0: not tracked)"),
    Field("wall_temperature", "K", "chamber wall temperature the gas sees"),
)  # fmt: skip
GAS_STATE_DTYPE = np.dtype([(f.name, np.float64) for f in GAS_STATE_FIELDS])


class FirstLawGas(typing.NamedTuple):
    """First-law gas: the ``[engine]`` fields of the same names (stroke [m], discharge
    coefficient [-], crevice volume [m^3], wall-area factors [-], squish clearance [m]), the
    leak area of each cylinder ``blowby_areas`` [m^2] (``blowby_area`` x its factor), the
    wall and intake temperatures at the operating point [K], the enthalpy of air at the wall
    temperature [J/kg], the cycle angles of the start of injection and of the end of the
    ignition window [rad], the heat-transfer and ignition-delay submodels, the per-cylinder
    state record array (GAS_STATE_FIELDS) and the fuel submodel (``NoFuel``: motored;
    ``WiebeFuel``: injection, ignition, heat release)."""

    stroke: float
    blowby_areas: np.ndarray  # per cylinder [m^2]
    blowby_discharge_coefficient: float
    crevice_volume: float
    wall_temperature: float
    intake_temperature: float
    piston_area_factor: float
    head_area_factor: float
    squish_clearance: float
    wall_enthalpy: float  # enthalpy of air at the wall temperature [J/kg]
    injection_start: float  # cycle angle of the start of injection [rad]
    ignition_end: float  # cycle angle where the ignition window closes [rad]
    heat: typing.Any
    delay: typing.Any  # the ignition-delay correlation
    state: np.ndarray
    fuel: typing.Any = NoFuel()  # NoFuel (motored) or WiebeFuel (a start)
    wall: typing.Any = ConstantWall()  # ConstantWall (soak) or LumpedWall (a start)


@jit
def _polytrope_pressure(gas, eng, k, th, theta, volume, v_ref):
    return cylinder_pressure_at_volume(
        th, volume, eng.ivc, eng.evo, gas.polytropic_index, eng.ambient_pressure, v_ref
    )


@jit
def _first_law_pressure(gas, eng, k, th, theta, volume, v_ref):
    c = angle_mod(th, FOUR_PI)
    if not (eng.ivc < c < eng.evo):
        return eng.ambient_pressure
    s = gas.state[k]
    if s.closed > 0.5:
        return s.p0 * (s.v0 / volume) ** s.gamma0 * math.exp(-s.k_theta * (theta - s.theta0))
    # closed during this step: isentropic from the charge trapped at IVC
    return eng.ambient_pressure * (eng.ivc_volume / volume) ** gamma_air(gas.intake_temperature)


@jit
def _volume(eng, th):
    """(volume [m^3], dV/dtheta [m^3/rad], piston-to-head distance [m]) at cycle angle th."""
    g, _, _, y = _slider_crank_state(
        angle_mod(th, FOUR_PI),
        eng.crank_radius,
        eng.rod_length,
        eng.pin_offset,
        eng.pin_offset_angle,
    )
    area = 0.25 * math.pi * eng.bore * eng.bore
    return (
        cylinder_volume_from_displacement(y, eng.bore, eng.clearance_volume),
        area * eng.crank_radius * g,
        y,
    )


@jit
def _exchange(gas, eng, k, m, t_gas, th, w):
    """(wall heat-transfer coefficient [W/(m^2 K)], blow-by flow [kg/s]) of cylinder ``k``
    at the state (``m`` [kg], ``t_gas`` [K], cycle angle ``th`` [rad], crank speed ``w``
    [rad/s]) of one stage of the gas's Heun step (each stage has its own: both change by
    tens of per cent within a step while combustion raises the pressure)."""
    volume, _, _ = _volume(eng, th)
    p = m * R_AIR * t_gas / volume
    sp = mean_piston_speed(gas.stroke, abs(w))
    h = heat_coefficient(gas.heat, eng.bore, volume, p, t_gas, sp)
    g = 1.0 + R_AIR / cv_air(t_gas)
    mdot = orifice_mass_flow(
        gas.blowby_discharge_coefficient,
        gas.blowby_areas[k],
        p,
        t_gas,
        eng.ambient_pressure,
        gas.wall_temperature,
        g,
        R_AIR,
    )
    return h, mdot


@jit
def _rates(gas, eng, m, t_gas, th, w, h, mdot, q_fuel, cv_extra, t_wall, h_wall):
    """(dm/dt, dT/dt, wall heat into the gas [W], u(T) [J/kg], cv [J/(kg K)]) of one cylinder
    (:func:`cranksim.physics.gas.closed_zone_rates` with the air properties of Burcat's NASA
    polynomials; the crevice and the crankcase gas come back at the wall temperature
    ``t_wall`` [K], enthalpy ``h_wall`` [J/kg]); ``q_fuel`` [W] is the heat the fuel adds to
    the gas: the combustion heat release less what the evaporating spray takes; ``cv_extra``
    [J/(kg K)] the vapour's heat capacity per kilogram of gas (the fuel's own mass and the
    change of composition are neglected otherwise: the start quantity is about 8 % of the
    trapped mass)."""
    volume, dv_dth, y = _volume(eng, th)
    area = wall_area(
        y + gas.squish_clearance, eng.bore, gas.piston_area_factor, gas.head_area_factor
    )
    q = wall_heat_flow(h, area, t_gas, t_wall)
    u = u_air(t_gas)
    cv = cv_air(t_gas) + cv_extra
    dm, dt, _ = closed_zone_rates(
        m, t_gas, volume, dv_dth * w, q + q_fuel, mdot, gas.crevice_volume, t_wall,
        R_AIR, cv, h_wall - u,
    )  # fmt: skip
    return dm, dt, q, u, cv


@jit
def _polytrope_advance(gas, eng, theta_a, w_a, theta_b, w_b, dt):
    return None


@jit
def _trap(gas, eng, s, theta_b, th_b):
    """A charge trapped at IVC: ambient pressure and intake temperature in the cylinder (mixed
    with the hot residual gas of a fired previous cycle, :func:`residual_mixture_temperature`),
    ambient pressure and wall temperature in the crevice; then the isentrope from the IVC
    volume to the volume at the end of this step (no heat in that part-step), with the
    crevice at the zone's pressure (the mass balance every later step keeps)."""
    t_in = gas.intake_temperature
    t_w, _ = wall_surface(gas.wall, gas, s)
    m_fresh = eng.ambient_pressure * eng.ivc_volume / (R_AIR * t_in)
    if s.residual_temperature > t_in:  # the hot residual of a fired cycle mixes in
        m_fresh = eng.ambient_pressure * (eng.ivc_volume - eng.clearance_volume) / (R_AIR * t_in)
        t_in = residual_mixture_temperature(
            t_in, s.residual_temperature, eng.ivc_volume, eng.clearance_volume
        )
    s.air = m_fresh
    m = eng.ambient_pressure * eng.ivc_volume / (R_AIR * t_in)
    g = gamma_air(t_in)
    v_b, _, _ = _volume(eng, th_b)
    s.temperature = t_in * (eng.ivc_volume / v_b) ** (g - 1.0)
    s.closed = 1.0
    s.trapped = m + crevice_mass(eng.ambient_pressure, gas.crevice_volume, t_w)
    # the crevice at the zone's pressure from the start, as every later step projects it
    s.mass = s.trapped / (1.0 + gas.crevice_volume * s.temperature / (v_b * t_w))
    s.lost = 0.0
    s.ignition_integral = 0.0
    s.fuel = 0.0
    s.ignition_angle = -1.0
    s.heat_rate = 0.0
    s.droplet = 0.0
    s.vapour = 0.0
    s.dry_temperature = 0.0
    s.p0 = s.mass * R_AIR * s.temperature / v_b
    s.v0 = v_b
    s.theta0 = theta_b
    s.gamma0 = gamma_air(s.temperature)
    s.k_theta = 0.0


@jit
def _dry_step(gas, eng, k, s, m, m_p, th_a, th_b, w_a, w_b, t_w, h_w, dt):
    """Heun's step of the charge without the spray (its temperature ``s.dry_temperature``;
    the real charge's mass, its own heat-transfer coefficient and leak, no evaporation's
    sink, no vapour): what the ignition delay of a correlation measured with sprays sees."""
    t_d = s.dry_temperature
    h1, mdot1 = _exchange(gas, eng, k, m, t_d, th_a, w_a)
    _, d1, _, _, _ = _rates(gas, eng, m, t_d, th_a, w_a, h1, mdot1, 0.0, 0.0, t_w, h_w)
    t_dp = t_d + dt * d1
    h2, mdot2 = _exchange(gas, eng, k, m_p, t_dp, th_b, w_b)
    _, d2, _, _, _ = _rates(gas, eng, m_p, t_dp, th_b, w_b, h2, mdot2, 0.0, 0.0, t_w, h_w)
    s.dry_temperature = t_d + 0.5 * dt * (d1 + d2)


#: [rad] the smallest crank-angle change of a step over which the pressure's non-isentropic
#: change is taken as a slope in the angle (``k_theta``, the stage's extrapolation). An engine
#: at rest rocks on its compression by 1e-5 rad a step while its charge leaks in time: that
#: change over so small an angle is no slope (hundreds per radian, either sign), and
#: extrapolated it turned the run unstable in a pause between attempts (issue 20). Below this
#: angle (0.006 deg) the slow part is held over the next step: over such a step the leak and
#: the heat change the pressure by about 1e-5.
SLOPE_MIN_ANGLE = 1.0e-4

#: [kg] the smallest injection counted as a misfire when it does not ignite: 1 mg (about
#: 1.2 mm^3 of diesel, a pilot-injection-sized quantity and 2 % of the default start
#: quantity). The governor trims the injection towards zero near its cut speed; an unignited
#: cycle of a fraction of a milligram is not a failed combustion, and counting it made the
#: misfire count move by one or two with the time step (issue 23). A stated reporting
#: threshold: the fuel is injected and its spray modelled as before.
MISFIRE_MIN_FUEL = 1.0e-6


@jit
def _evo(gas, eng, s):
    """EVO ends the closed period: the cycle's leakage and ignition integral (of a start: of
    an injected cycle only), and the residual gas a fired cycle leaves."""
    s.blowby_fraction = s.lost / s.trapped
    if counts_for_ignition(gas.fuel, s):
        s.ignition_last = s.ignition_integral
    s.residual_temperature = 0.0
    if s.ignition_angle >= 0.0:  # a fired cycle leaves hot residual gas
        s.residual_temperature = residual_gas_temperature(
            s.temperature, s.p0, eng.ambient_pressure, s.gamma0
        )


@jit
def _ignition(gas, s, c_a, c_b, w_a, w_b, dt, delay_a, theta_b, p_b):
    """The Livengood-Wu integral (trapezoid) over the part of the step in the ignition window,
    until the cycle ignites; ``delay_a`` is the (pressure, temperature) the delay sees at the
    start of the step (:func:`cranksim.model.fuel.delay_state`)."""
    lo, hi = max(c_a, gas.injection_start), min(c_b, gas.ignition_end)
    if hi > lo and c_b > c_a and s.ignition_angle < 0.0:
        p_db, t_db = delay_state(gas.fuel, s, p_b, s.temperature)
        t_ia = ignition_temperature(gas.fuel, delay_a[1])
        t_ib = ignition_temperature(gas.fuel, t_db)
        tau_a = ignition_delay(gas.delay, delay_a[0], t_ia,
                               mean_piston_speed(gas.stroke, abs(w_a)), abs(w_a))  # fmt: skip
        tau_b = ignition_delay(gas.delay, p_db, t_ib,
                               mean_piston_speed(gas.stroke, abs(w_b)), abs(w_b))  # fmt: skip
        before = s.ignition_integral
        s.ignition_integral += 0.5 * dt * (1.0 / tau_a + 1.0 / tau_b) * (hi - lo) / (c_b - c_a)
        if s.fuel > 0.0 and s.ignition_integral >= 1.0:
            # ignition where the integral reached 1 (linear inside the step's window part)
            s.ignition_angle = lo + (hi - lo) * (1.0 - before) / (s.ignition_integral - before)
            if s.fires == 0.0:  # as a cylinder-1 crank angle: theta_b - c_b is its offset
                s.first_ignition_theta = s.ignition_angle + theta_b - c_b
            s.fires += 1.0
    if c_a < gas.ignition_end <= c_b and s.fuel >= MISFIRE_MIN_FUEL and s.ignition_angle < 0.0:
        s.misfires += 1.0  # the window closed without ignition: the fuel is lost


@jit
def _first_law_advance(gas, eng, theta_a, w_a, theta_b, w_b, dt):
    for k in range(eng.phases.shape[0]):
        s = gas.state[k]
        th_a = theta_a - eng.phases[k]
        th_b = theta_b - eng.phases[k]
        c_b = angle_mod(th_b, FOUR_PI)
        if not (eng.ivc < c_b < eng.evo):
            if s.closed > 0.5 and s.trapped > 0.0:  # EVO: the cycle's leakage is complete
                _evo(gas, eng, s)
            s.closed = 0.0
            s.heat_rate = 0.0
            wall_advance(gas.wall, gas, s, 0.0, dt)  # valves open: no gas heat modelled
            continue
        if s.closed < 0.5:
            _trap(gas, eng, s, theta_b, th_b)
            continue
        m, t_gas = s.mass, s.temperature
        c_a = angle_mod(th_a, FOUR_PI)
        dt_spray = dt
        if c_a < gas.injection_start <= c_b:  # start of injection: the governor's quantity
            dt_spray = dt * (c_b - gas.injection_start) / (c_b - c_a)
            s.fuel = injected_fuel(gas.fuel, abs(w_b), theta_b)
            s.fuel_injected += s.fuel
            s.ignition_integral = 0.0
            s.vapour = 0.0
            s.dry_temperature = t_gas if s.fuel > 0.0 else 0.0
            spray_start(gas.fuel, s, m, s.v0)
        t_w, h_w = wall_surface(gas.wall, gas, s)
        delay_a = delay_state(gas.fuel, s, s.p0, t_gas)
        h1, mdot1 = _exchange(gas, eng, k, m, t_gas, th_a, w_a)
        qf1 = combustion_heat_rate(gas.fuel, s, c_a, w_a)
        qf2 = combustion_heat_rate(gas.fuel, s, c_b, w_b)
        # the spray's evaporation over the step (d^2 law) and the energy it takes
        mv_a, mv_b = spray_evaporation(gas.fuel, s, t_gas, dt_spray)
        mdot_v = (mv_b - mv_a) / dt if dt > 0.0 else 0.0
        e1, cv_v = spray_energy(gas.fuel, t_gas)
        qe1 = mdot_v * e1
        dm1, dt1, q1, u1, _ = _rates(gas, eng, m, t_gas, th_a, w_a, h1, mdot1, qf1 - qe1,
                                       mv_a * cv_v / m, t_w, h_w)  # fmt: skip
        m_p, t_p = m + dt * dm1, t_gas + dt * dt1
        e2, _ = spray_energy(gas.fuel, t_p)
        qe2 = mdot_v * e2
        # the coefficient and the leak at the predicted state too (Heun's second stage): held
        # at the step's start they made the scheme first order while combustion raises p, T
        h2, mdot2 = _exchange(gas, eng, k, m_p, t_p, th_b, w_b)
        dm2, dt2, q2, u2, _ = _rates(gas, eng, m_p, t_p, th_b, w_b, h2, mdot2, qf2 - qe2,
                                       mv_b * cv_v / m_p, t_w, h_w)  # fmt: skip
        s.mass = m + 0.5 * dt * (dm1 + dm2)
        s.temperature = t_gas + 0.5 * dt * (dt1 + dt2)
        s.lost += 0.5 * dt * (mdot1 + mdot2)
        s.wall_heat -= 0.5 * dt * (q1 + q2)
        s.fuel_heat += 0.5 * dt * (qf1 + qf2)
        s.evaporation_heat += 0.5 * dt * (qe1 + qe2)
        if (tracks_dry_charge(gas.fuel) and s.dry_temperature > 0.0 and s.ignition_angle < 0.0
                and c_a < gas.ignition_end):  # fmt: skip
            _dry_step(gas, eng, k, s, m, m_p, th_a, th_b, w_a, w_b, t_w, h_w, dt)
        s.heat_rate = qf2
        # enthalpy carried out (h = u + R T), or in from the crankcase at wall temperature
        e_out1 = u1 + R_AIR * t_gas if mdot1 >= 0.0 else h_w
        e_out2 = u2 + R_AIR * t_p if mdot2 >= 0.0 else h_w
        s.blowby_enthalpy += 0.5 * dt * (e_out1 * mdot1 + e_out2 * mdot2)
        wall_advance(gas.wall, gas, s, -0.5 * dt * (q1 + q2), dt)
        t_w, _ = wall_surface(gas.wall, gas, s)
        v_b, _, _ = _volume(eng, th_b)
        # mass exactly conserved: zone + crevice (at p, T_w) + lost = trapped, with
        # m_cr = V_cr p / (R T_w) = m V_cr T / (V T_w) (a projection of the Heun mass)
        s.mass = (s.trapped - s.lost) / (1.0 + gas.crevice_volume * s.temperature / (v_b * t_w))
        p_b = s.mass * R_AIR * s.temperature / v_b
        dth = theta_b - s.theta0
        s.k_theta = 0.0  # an engine (nearly) at rest: the slow part held over the next step
        if abs(dth) >= SLOPE_MIN_ANGLE:
            s.k_theta = -(math.log(p_b / s.p0) - s.gamma0 * math.log(s.v0 / v_b)) / dth
        _ignition(gas, s, c_a, c_b, w_a, w_b, dt, delay_a, theta_b, p_b)
        if c_a < TWO_PI <= c_b:  # compression TDC passed in this step: interpolated to it
            s.tdc_temperature = t_gas + (s.temperature - t_gas) * (TWO_PI - c_a) / (c_b - c_a)
        s.p0, s.v0, s.theta0 = p_b, v_b, theta_b
        s.gamma0 = 1.0 + R_AIR / cv_air(s.temperature)
    return None


@jit
def _polytrope_outputs(gas):
    return 0.0, 0.0, 0.0, 0.0


@jit
def _first_law_outputs(gas):
    n = gas.state.shape[0]
    t_sum = 0.0
    f_sum = 0.0
    i_min = smallest_ignition(gas.fuel, gas.state)
    counted = 0
    q = 0.0
    for k in range(n):
        q += gas.state[k].heat_rate
        if gas.state[k].tdc_temperature > 0.0:  # cylinders that have passed a TDC
            t_sum += gas.state[k].tdc_temperature
            f_sum += gas.state[k].blowby_fraction
            counted += 1
    if counted == 0:
        return 0.0, 0.0, i_min, q
    return t_sum / counted, f_sum / counted, i_min, q


def initial_gas_state(
    eng, theta0: float, wall_temperature: float, crevice_volume: float
) -> np.ndarray:
    """The per-cylinder state of an engine at rest after a soak: a cylinder whose valves are
    closed holds gas at ambient pressure and wall temperature at its current volume (leakage
    has equalised it); the others are open."""
    n = len(eng.phases)
    state = np.zeros(n, dtype=GAS_STATE_DTYPE)
    state["ignition_angle"] = -1.0  # no cylinder has ignited
    state["wall_temperature"] = wall_temperature  # the soak
    for k in range(n):
        if np.isfinite(eng.first_until[k]):  # closed at rest (pack_engine found it so)
            v = float(eng.v_first[k])
            m = eng.ambient_pressure * v / (R_AIR * wall_temperature)
            s = state[k]
            s["mass"], s["temperature"], s["closed"] = m, wall_temperature, 1.0
            s["air"] = m
            s["p0"], s["v0"], s["gamma0"] = (
                eng.ambient_pressure,
                v,
                float(gamma_air(wall_temperature)),
            )
            s["theta0"] = theta0
            s["trapped"] = m + eng.ambient_pressure * crevice_volume / (R_AIR * wall_temperature)
    return state


@jit
def _polytrope_temperature(gas, eng, k, th, pressure, volume):
    return 0.0


@jit
def _first_law_temperature(gas, eng, k, th, pressure, volume):
    s = gas.state[k]
    c = angle_mod(th, FOUR_PI)
    if eng.ivc < c < eng.evo and s.closed > 0.5:
        return pressure * volume / (s.mass * R_AIR)
    return gas.intake_temperature


# ---- the variants ---------------------------------------------------------------------------
def _polytrope(op: Any, packed: Any, theta0: float) -> Any:
    return Polytrope(polytropic_index=op.params.engine.polytropic_index)


def _first_law(op: Any, packed: Any, theta0: float) -> Any:
    from cranksim.model.gas_closures import HEAT_TRANSFER, IGNITION_DELAY

    p = op.params
    e = p.engine
    c = op.values["conditions"]
    wall, intake = float(c["wall_temperature"]), float(c["intake_temperature"])
    factors = np.asarray(e.blowby_area_factors or [1.0] * e.cylinders, dtype=float)
    return FirstLawGas(
        stroke=e.stroke,
        blowby_areas=e.blowby_area * factors,
        blowby_discharge_coefficient=e.blowby_discharge_coefficient,
        crevice_volume=e.crevice_volume,
        wall_temperature=wall,
        intake_temperature=intake,
        piston_area_factor=e.piston_area_factor,
        head_area_factor=e.head_area_factor,
        squish_clearance=e.squish_clearance,
        wall_enthalpy=float(h_air(wall)),
        injection_start=2.0 * np.pi - e.injection_advance,
        ignition_end=2.0 * np.pi + e.ignition_window,
        heat=HEAT_TRANSFER.resolve(p.models.heat_transfer, e),
        delay=IGNITION_DELAY.resolve(p.models.ignition_delay, e),
        state=initial_gas_state(packed, theta0, wall, e.crevice_volume),
    )


GAS.variant(
    "polytrope", Polytrope,
    {cylinder_pressure: _polytrope_pressure, gas_advance: _polytrope_advance,
     gas_outputs: _polytrope_outputs, gas_temperature: _polytrope_temperature},
    _polytrope, "one reversible polytrope IVC..EVO (thesis 4.9-4.11)",
    traits={"gas_state": False},
)  # fmt: skip
GAS.variant(
    "first_law", FirstLawGas,
    {cylinder_pressure: _first_law_pressure, gas_advance: _first_law_advance,
     gas_outputs: _first_law_outputs, gas_temperature: _first_law_temperature},
    _first_law,
    "trapped mass and temperature per cylinder with wall heat transfer, blow-by and a crevice",
    traits={"gas_state": True},
)  # fmt: skip
GAS.check()
