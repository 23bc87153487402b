"""A straightforward SciPy baseline of cranksim's cranking model (no numba in the loop).

The same equations as :mod:`cranksim.model.system` and :mod:`cranksim.model.engine`, written
as a plain NumPy right-hand side and integrated with :func:`scipy.integrate.solve_ivp`:

* states ``y = (i, wm, theta, w)``: armature current [A], motor speed [rad/s], crank angle of
  cylinder 1 [rad], crank speed [rad/s]; with the first-law gas (``models.cylinder_gas =
  "first_law"``, the default set) also ``m_1..m_5`` [kg] and ``T_1..T_5`` [K], the trapped
  mass (crevice excluded) and bulk temperature of each cylinder;
* circuit ``L di/dt = U_th - R i - Kt wm`` (R = R_th + Ra + Rbr + Rsll, Ke = Kt), Kt the
  loaded constant when engaged and the no-load one when overrunning (thesis switch);
* motor ``T_net = Kt i - d wm - Sft(wm)``;
* the optional starter refinements of the compiled model when a set enables them: Kt(I) of
  flux concentration, the diode part of the brush drop, core losses (all off by default; the
  one-RC battery is not modelled and is refused);
* engine ``(J + J_rec) theta_ddot + T_rec_v = T_crank - T_loss``, the five cylinders evaluated
  together as NumPy arrays;
* cylinder pressure ``p = m R T / V`` from the gas states while the valves are closed
  (``p_atm`` while open), integrated by the first law
  (``physics.gas.cylinder_gas_rates``: cv(T) of air, the crevice at wall temperature) with
  the chosen wall heat transfer (``heat_transfer.hohenberg_coefficient`` by default,
  ``wall_area``, ``wall_heat_flow``) and blow-by to the crankcase at ``p_atm`` and wall
  temperature (``gas.orifice_mass_flow``); the valve events are terminal ``solve_ivp``
  events on the crank angle: IVC traps the charge (``p_atm``, intake temperature,
  ``V_ivc``), EVO releases it. Cranksim advances the same equations once per accepted step
  (Heun, see ``model/cylinder_gas.py``); here they are ODE states of the adaptive RK45, so
  the comparison also checks cranksim's per-step coupling. The polytrope (thesis eqs
  4.9-4.11) is used when a set selects it;
* the overrunning clutch as a switched system: *engaged* (``wm = n w``) until the clutch torque
  ``T_c = T_net - Jm n a_w`` crosses zero downwards, *overrunning* (free shafts) until the slip
  ``wm - n w`` crosses zero upwards; each switch is a terminal ``solve_ivp`` event with a
  direction, after which ``solve_ivp`` is restarted in the other mode. On re-engagement the
  angular momentum is conserved (``physics.clutch.engaged_speed_after_impact``, with the motor
  inertia times the gear efficiency, as the compiled model does).

Switching details. A mode that is already on the firing side of its event when it starts
switches at once (a zero-length segment: ``solve_ivp`` only sees sign changes); after
``MAX_ZERO_LENGTH`` consecutive zero-length switches a short guard step (``guard_step``) is
taken in the current mode without events. The overrunning segment starts at zero slip, so
its event is ``slip - slip_hysteresis * |wm|`` (default ``slip_hysteresis = rtol``, a slip
below the integration tolerance): without it ``solve_ivp``'s bracketing returns the start of
the segment whenever the slip is positive after the first step. The hysteresis matters
because the model chatters: with the thesis Kt switch the back-emf drops by
``(Kt_load - Kt_no_load) wm`` (about 2.6 V) at every separation, so wherever the engaged
current is near zero the clutch separates and re-engages within fractions of a microsecond
(a sliding mode); with ``slip_hysteresis = 1e-9`` a 20 s run has about 29 000 separations,
with ``1e-6`` a few hundred, and the same mean speed (see benchmarks/README.md).

Every physical relation is the pure-Python original (``.py_func``) of the compiled
``cranksim.physics`` function. A ``.py_func`` still calls the *compiled* versions of the
physics functions it uses (``cylinder_pressure`` calls the dispatcher ``cylinder_volume``), so
:func:`pure` rebuilds each function with a namespace in which every compiled dispatcher is
replaced by its pure-Python twin: the baseline runs no numba code at all.

Parameters come from ``cranksim.model.system.build_system`` (the packed tuples, plain NumPy
values), the trapped-gas reference volumes of the polytrope from ``engine.v_first`` /
``first_until``, the first-law gas parameters and its state at rest (closed cylinders at
``p_atm`` and wall temperature, ``cylinder_gas.initial_gas_state``) from ``engine.gas``.
"""

from __future__ import annotations

import math
import types
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp

from cranksim.model import cylinder_gas as cg
from cranksim.model import electrical as el
from cranksim.model import engine as eng
from cranksim.model import gas_closures as gc
from cranksim.model.operating import operating_point
from cranksim.model.system import build_system
from cranksim.params.loader import LoadedParameters, load_params
from cranksim.physics import (
    accessories,
    brushes,
    clutch,
    compression,
    core_losses,
    friction,
    gas,
    heat_transfer,
    kinematics,
    reciprocating,
    starter,
    thermo,
    valvetrain,
    volumes,
)
from cranksim.solve.setup import battery_source
from cranksim.units import rad_s_to_rpm

# ---- pure-Python twins of the compiled physics functions ------------------------------------

_TWINS: dict[tuple[str, str], types.FunctionType] = {}
_NAMESPACES: dict[str, dict] = {}


def _is_compiled(obj) -> bool:
    return hasattr(obj, "py_func") and callable(obj)


def _namespace(py: types.FunctionType) -> dict:
    mod = py.__module__
    ns = _NAMESPACES.get(mod)
    if ns is None:
        ns = dict(py.__globals__)
        _NAMESPACES[mod] = ns  # registered before recursing: modules may refer to each other
        for name, val in py.__globals__.items():
            if _is_compiled(val):
                ns[name] = pure(val)
    return ns


def pure(func):
    """Pure-Python twin of a ``@physics`` function: its ``py_func`` with every compiled
    function it calls (transitively) replaced by the corresponding twin."""
    py = func.py_func if _is_compiled(func) else func
    key = (py.__module__, py.__qualname__)
    if key not in _TWINS:
        ns = _namespace(py)
        if key not in _TWINS:  # the namespace construction may have created it already
            _TWINS[key] = types.FunctionType(
                py.__code__, ns, py.__name__, py.__defaults__, py.__closure__
            )
    return _TWINS[key]


def compiled_globals(func) -> list[str]:
    """Names of compiled (numba) functions reachable from ``func`` (empty for a pure twin)."""
    seen: set[int] = set()
    bad: list[str] = []

    def walk(f):
        if id(f) in seen:
            return
        seen.add(id(f))
        for name in f.__code__.co_names:
            val = f.__globals__.get(name)
            if _is_compiled(val):
                bad.append(f"{f.__qualname__} -> {name}")
            elif isinstance(val, types.FunctionType):
                walk(val)

    walk(func)
    return bad


thesis_torque_constant = pure(starter.thesis_torque_constant)
static_friction_torque = pure(starter.static_friction_torque)
armature_current_derivative = pure(starter.armature_current_derivative)
flux_concentration_torque_constant = pure(starter.flux_concentration_torque_constant)
core_loss_torque = pure(core_losses.core_loss_torque)
brush_voltage_drop_diode = pure(brushes.brush_voltage_drop_diode)
slip_speed = pure(clutch.slip_speed)
engaged_speed_after_impact = pure(clutch.engaged_speed_after_impact)
cylinder_pressure = pure(compression.cylinder_pressure)
compression_torque = pure(compression.compression_torque)
ring_friction_torque = pure(friction.ring_friction_torque)
skirt_friction_torque = pure(friction.skirt_friction_torque)
bearing_friction_torque = pure(friction.bearing_friction_torque)
oil_pump_torque = pure(friction.oil_pump_torque)
reciprocating_inertia = pure(reciprocating.reciprocating_inertia)
reciprocating_velocity_torque = pure(reciprocating.reciprocating_velocity_torque)
valve_torque_at_crank = pure(valvetrain.valve_torque_at_crank)
timing_drive_torque = pure(accessories.timing_drive_torque)
# the first-law cylinder gas (model/cylinder_gas.py)
angle_mod = pure(kinematics.angle_mod)
slider_crank_state = pure(kinematics.slider_crank_state)
cylinder_volume_from_displacement = pure(volumes.cylinder_volume_from_displacement)
gas_pressure = pure(gas.gas_pressure)
orifice_mass_flow = pure(gas.orifice_mass_flow)
cylinder_gas_rates = pure(gas.cylinder_gas_rates)
mean_piston_speed = pure(heat_transfer.mean_piston_speed)
hohenberg_coefficient = pure(heat_transfer.hohenberg_coefficient)
woschni_velocity = pure(heat_transfer.woschni_velocity)
woschni_coefficient = pure(heat_transfer.woschni_coefficient)
annand_coefficient = pure(heat_transfer.annand_coefficient)
wall_area = pure(heat_transfer.wall_area)
wall_heat_flow = pure(heat_transfer.wall_heat_flow)
cv_air = pure(thermo.cv_air)
gamma_air = pure(thermo.gamma_air)
R_AIR = thermo.R_AIR

PHYSICS = (
    thesis_torque_constant,
    static_friction_torque,
    armature_current_derivative,
    flux_concentration_torque_constant,
    core_loss_torque,
    brush_voltage_drop_diode,
    slip_speed,
    engaged_speed_after_impact,
    cylinder_pressure,
    compression_torque,
    ring_friction_torque,
    skirt_friction_torque,
    bearing_friction_torque,
    oil_pump_torque,
    reciprocating_inertia,
    reciprocating_velocity_torque,
    valve_torque_at_crank,
    timing_drive_torque,
    angle_mod,
    slider_crank_state,
    cylinder_volume_from_displacement,
    gas_pressure,
    orifice_mass_flow,
    cylinder_gas_rates,
    mean_piston_speed,
    hohenberg_coefficient,
    woschni_velocity,
    woschni_coefficient,
    annand_coefficient,
    wall_area,
    wall_heat_flow,
    cv_air,
    gamma_air,
)
FOUR_PI = 4.0 * math.pi


# ---- the model ------------------------------------------------------------------------------


class _EngineAndFriction:
    """The engine tuple with its friction submodel's fields (``models.friction = thesis``:
    the laws written below) looked up first: the names the thesis's equations use."""

    def __init__(self, engine):
        self._engine, self._friction = engine, engine.friction

    def __getattr__(self, name):
        if name in self._friction._fields:
            return getattr(self._friction, name)
        return getattr(self._engine, name)


class BaselineModel:
    """Right-hand sides and event functions of the two clutch modes (plain NumPy)."""

    def __init__(self, sys_, src, slip_hysteresis: float = 1e-9, theta0: float = 0.0):
        self.sys_, self.src = sys_, src
        self.slip_hysteresis = float(slip_hysteresis)
        ep = self.ep = sys_.engine
        self.phases = np.asarray(ep.phases, dtype=float)
        self.v_first = np.asarray(ep.v_first, dtype=float)
        self.first_until = np.asarray(ep.first_until, dtype=float)
        if (
            isinstance(sys_.battery, el.RCBattery)
            or not isinstance(ep, eng.CrankEngine)
            or not isinstance(ep.gas, (cg.Polytrope, cg.FirstLawGas))
        ):
            raise NotImplementedError(
                "baseline: the RC battery and the starter without crank engine are not modelled"
            )
        self.flux_kt = isinstance(sys_.kt, el.FluxKt)
        self.core_loss = isinstance(sys_.core, el.HysteresisEddy)
        self.brush_diode = isinstance(sys_.brushes, el.DiodeBrushes)
        m = sys_.motor
        self.n = float(sys_.gear.planetary_ratio * sys_.gear.pinion_ratio)
        self.r_circ = float(src.r_th + m.ra + m.r_brush + m.r_stray)
        # Kt rule of the model: loaded constant when engaged, no-load when overrunning
        self.kt = {
            True: float(thesis_torque_constant(1.0, sys_.kt.kt_no_load, sys_.kt.kt_load)),
            False: float(thesis_torque_constant(0.0, sys_.kt.kt_no_load, sys_.kt.kt_load)),
        }
        self.valve_opens = [float(x) for x in ep.valve_events]
        self.n_cyl = len(ep.phases)
        self.first_law = isinstance(ep.gas, cg.FirstLawGas)
        self.n_states = 4 + (2 * self.n_cyl if self.first_law else 0)
        self.y0_gas = np.zeros(0)
        if self.first_law:
            self._init_first_law(float(theta0))
        self.nfev = 0
        self._cache_t = math.nan
        self._cache_y = np.full(self.n_states, math.nan)
        self._cache_coupled = None
        self._cache_stage = None
        self.rhs = {True: self._rhs_engaged, False: self._rhs_overrunning}

        def clutch_torque(t, y):
            return self._clutch_torque_event(t, y)

        def slip(t, y):
            return self._slip_event(t, y)

        clutch_torque.terminal, clutch_torque.direction = True, -1.0
        slip.terminal, slip.direction = True, 1.0
        self.events = {True: [clutch_torque], False: [slip]}
        if self.first_law:  # the next valve event ahead of and behind the crank (IVC, EVO)

            def valve_ahead(t, y):
                return y[2] - self.boundary(self.j)

            def valve_behind(t, y):
                return y[2] - self.boundary(self.j - 1)

            valve_ahead.terminal, valve_ahead.direction = True, 1.0
            valve_behind.terminal, valve_behind.direction = True, -1.0
            for mode in (True, False):
                self.events[mode] += [valve_ahead, valve_behind]

    # -- first-law gas: states, valve events, rates (model/cylinder_gas.py) -----------------
    def _init_first_law(self, theta0: float) -> None:
        """Gas parameters, the valve-event table and the initial gas states.

        The gas of cylinder ``k`` is a pair of ODE states, mass ``m_k`` [kg] (the zone, the
        crevice excluded) and temperature ``T_k`` [K], integrated while its valves are closed
        (``ivc < theta - phase_k < evo`` modulo 4 pi); while they are open the pair is
        frozen and the pressure is ``p_atm``. The valve events are terminal ``solve_ivp``
        events on the crank angle: crossing IVC upwards traps the charge (``p_atm``, intake
        temperature, ``V_ivc``), crossing EVO upwards releases it (and the reverse when the
        crank turns back, as ``cylinder_gas._first_law_advance`` does).
        """
        ep, gs = self.ep, self.ep.gas
        self.gas_params = gs
        rows = []
        for k, phase in enumerate(self.phases):
            rows.append((float(np.mod(phase + ep.ivc, FOUR_PI)), k, True))
            rows.append((float(np.mod(phase + ep.evo, FOUR_PI)), k, False))
        rows.sort()
        self._b_off = np.array([row[0] for row in rows])
        self._b_cyl = [row[1] for row in rows]
        self._b_closes = [row[2] for row in rows]
        base = math.floor(theta0 / FOUR_PI)
        idx = int(np.searchsorted(self._b_off, theta0 - FOUR_PI * base, side="right"))
        self.j = len(rows) * base + idx  # boundary(j - 1) <= theta0 < boundary(j)
        # the state at rest after a soak (cylinder_gas.initial_gas_state): closed cylinders
        # hold p_atm at the wall temperature
        st = gs.state
        self.closed = np.asarray(st["closed"] > 0.5)
        c = angle_mod(theta0 - self.phases, FOUR_PI)
        if not np.array_equal(self.closed, (ep.ivc < c) & (c < ep.evo)):
            raise RuntimeError("baseline: initial gas state and valve timing disagree")
        self.m_charge = ep.ambient_pressure * ep.ivc_volume / (R_AIR * gs.intake_temperature)
        self.gamma_in = float(gamma_air(gs.intake_temperature))
        m0 = np.where(self.closed, st["mass"], self.m_charge)
        t0 = np.where(self.closed, st["temperature"], gs.intake_temperature)
        self.y0_gas = np.concatenate([m0, t0]).astype(float)
        self.area = 0.25 * math.pi * ep.bore * ep.bore
        ht, bore = gs.heat, ep.bore
        if isinstance(ht, gc.Hohenberg):

            def coefficient(volume, p, t_gas, sp):
                return ht.heat_transfer_multiplier * hohenberg_coefficient(volume, p, t_gas, sp)

        elif isinstance(ht, gc.Woschni):  # motoring: no combustion term

            def coefficient(volume, p, t_gas, sp):
                w = woschni_velocity(
                    sp, ht.woschni_c1, ht.woschni_swirl_velocity, ht.woschni_swirl_coefficient
                )
                return ht.heat_transfer_multiplier * woschni_coefficient(bore, p, t_gas, w)

        elif isinstance(ht, gc.Annand):

            def coefficient(volume, p, t_gas, sp):
                return ht.heat_transfer_multiplier * annand_coefficient(
                    bore, p, t_gas, sp, ht.annand_a, ht.annand_b
                )

        elif isinstance(ht, gc.NoHeatTransfer):

            def coefficient(volume, p, t_gas, sp):
                return 0.0 * p

        else:
            raise NotImplementedError(f"baseline: heat transfer {type(ht).__name__}")
        self.heat_coefficient = coefficient

    def boundary(self, j: int) -> float:
        """Cylinder-1 crank angle [rad] of the ``j``-th valve event (IVC or EVO of a cylinder)."""
        n = len(self._b_off)
        return FOUR_PI * (j // n) + float(self._b_off[j % n])

    def volume(self, theta: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(volume [m^3], dV/dtheta [m^3/rad], piston-to-head distance [m]) per cylinder."""
        ep = self.ep
        c = angle_mod(theta - self.phases, FOUR_PI)
        g, _, _, y = slider_crank_state(
            c, ep.crank_radius, ep.rod_length, ep.pin_offset, ep.pin_offset_angle
        )
        return (
            cylinder_volume_from_displacement(y, ep.bore, ep.clearance_volume),
            self.area * ep.crank_radius * g,
            y,
        )

    def gas(self, theta: float, w: float, m: np.ndarray, t_gas: np.ndarray):
        """(pressure [Pa], dm/dt [kg/s], dT/dt [K/s]) of every cylinder: the first law of
        the closed cylinders (``physics.gas.cylinder_gas_rates``) with Hohenberg (or the
        chosen) wall heat transfer and blow-by orifice flow to the crankcase at ``p_atm``."""
        ep, gs = self.ep, self.gas_params
        volume, dv_dth, y = self.volume(theta)
        p = gas_pressure(m, t_gas, volume)
        sp = mean_piston_speed(gs.stroke, abs(w))
        h = self.heat_coefficient(volume, p, t_gas, sp)
        gamma = 1.0 + R_AIR / cv_air(t_gas)
        mdot = orifice_mass_flow(
            gs.blowby_discharge_coefficient,
            gs.blowby_areas,
            p,
            t_gas,
            ep.ambient_pressure,
            gs.wall_temperature,
            gamma,
            R_AIR,
        )
        area = wall_area(
            y + gs.squish_clearance, ep.bore, gs.piston_area_factor, gs.head_area_factor
        )
        q = wall_heat_flow(h, area, t_gas, gs.wall_temperature)
        dm, dt, _ = cylinder_gas_rates(
            m, t_gas, volume, dv_dth * w, q, mdot, gs.crevice_volume, gs.wall_temperature
        )
        closed = self.closed
        return (
            np.where(closed, p, ep.ambient_pressure),
            np.where(closed, dm, 0.0),
            np.where(closed, dt, 0.0),
        )

    def valve_event(self, y: np.ndarray, upwards: bool) -> np.ndarray:
        """The state after the crank crossed valve event ``j`` (upwards) or ``j - 1``."""
        jb = self.j if upwards else self.j - 1
        self.j += 1 if upwards else -1
        self._cache_t = math.nan  # the same (t, y) now has other open/closed cylinders
        n = len(self._b_off)
        k, closes = self._b_cyl[jb % n], self._b_closes[jb % n]
        y = y.copy()
        if closes == upwards:  # IVC passed forwards (or EVO backwards): trap the charge
            gs, ep = self.gas_params, self.ep
            v = float(self.volume(float(y[2]))[0][k])
            self.closed[k] = True
            y[4 + k] = self.m_charge  # p_atm, T_intake, V_ivc; isentropic to V (= V_ivc)
            y[4 + self.n_cyl + k] = gs.intake_temperature * (ep.ivc_volume / v) ** (
                self.gamma_in - 1
            )
        else:  # EVO passed (or IVC backwards): the gas is released
            self.closed[k] = False
        return y

    def sync_valves(self, y: np.ndarray) -> np.ndarray:
        """Apply the valve events a step without events (a guard step) has crossed."""
        while self.first_law and y[2] >= self.boundary(self.j):
            y = self.valve_event(y, True)
        while self.first_law and y[2] < self.boundary(self.j - 1):
            y = self.valve_event(y, False)
        return y

    # -- engine (engine_eval, all cylinders at once) ---------------------------------------
    def engine(self, theta: float, w: float, p=None) -> tuple[float, float, float]:
        """(loss torque [N m], reciprocating inertia [kg m^2], velocity torque [N m]); ``p``
        the cylinder pressures [Pa] of the first-law gas (None: the polytrope)."""
        ep = _EngineAndFriction(self.ep)
        r, rod, dl, bore = ep.crank_radius, ep.rod_length, ep.pin_offset, ep.bore
        mu, patm, mass = (
            ep.oil_viscosity,
            ep.ambient_pressure,
            (ep.reciprocating_mass * ep.scale_reciprocating),
        )
        th = theta - self.phases
        if p is None:
            v_ref = np.where(theta < self.first_until, self.v_first, ep.ivc_volume)
            p = cylinder_pressure(
                th, bore, r, rod, dl, ep.compression_ratio, ep.ivc, ep.evo,
                ep.gas.polytropic_index, patm, v_ref,
            )  # fmt: skip
        t_cp = ep.scale_compression * compression_torque(th, p, patm, bore, r, rod, dl)
        t_ring = ep.scale_rings * ring_friction_torque(
            th,
            w,
            mu,
            p,
            patm,
            r,
            rod,
            dl,
            ep.ring_tension_total,
            ep.ring_pressure_width_total,
            bore,
            ep.ring_boundary_coefficient,
            ep.ring_mixed_window,
            mass,
        )
        t_skirt = ep.scale_skirt * skirt_friction_torque(
            th, w, mu, bore, ep.skirt_length, ep.skirt_clearance, r, rod, dl
        )
        t_be = ep.scale_bearings * bearing_friction_torque(
            w, mu, (0.5 * ep.big_end_diameter), ep.big_end_length, ep.big_end_clearance
        )
        j_rec = float(np.sum(reciprocating_inertia(th, mass, r, rod, dl)))
        t_rec_v = float(np.sum(reciprocating_velocity_torque(th, w, mass, r, rod, dl)))
        t_vt = 0.0
        for opens in self.valve_opens:
            t_vt = t_vt + ep.valves_per_event * valve_torque_at_crank(
                th,
                opens,
                (2.0 * ep.valve_duration),
                ep.valve_torque_coefficients[0],
                ep.valve_torque_coefficients[1],
                ep.valve_torque_coefficients[2],
                ep.valve_torque_coefficients[3],
                ep.valve_torque_coefficients[4],
                ep.valve_torque_coefficients[5],
            )
        per_cyl = float(np.sum(t_cp + t_ring + t_skirt + ep.scale_valvetrain * t_vt))
        t_main = ep.main_bearings * bearing_friction_torque(
            w,
            mu,
            (0.5 * ep.main_bearing_diameter),
            ep.main_bearing_length,
            ep.main_bearing_clearance,
        )
        t_cam = (
            0.5
            * ep.cam_bearings
            * bearing_friction_torque(
                0.5 * w,
                mu,
                (0.5 * ep.cam_bearing_diameter),
                ep.cam_bearing_length,
                ep.cam_bearing_clearance,
            )
        )
        total = (
            per_cyl
            + self.n_cyl * t_be
            + ep.scale_bearings * (t_main + t_cam)
            + ep.scale_oil_pump
            * oil_pump_torque(w, mu, ep.oil_pump_coefficient, ep.oil_pump_torque_max)
            + ep.constant_drag_torque * np.tanh(w / ep.drag_smooth_speed)
            + timing_drive_torque(w, mu, ep.timing_drive_torque, ep.timing_drive_viscous,
                                  ep.drag_smooth_speed)
        )  # fmt: skip
        return float(total), j_rec, t_rec_v

    def j_engine(self, theta: float) -> float:
        """Engine inertia including the reciprocating masses [kg m^2] (``j_eng_at``)."""
        ep = self.ep
        th = theta - self.phases
        return float(
            ep.inertia
            + np.sum(
                reciprocating_inertia(
                    th,
                    (ep.reciprocating_mass * ep.scale_reciprocating),
                    ep.crank_radius,
                    ep.rod_length,
                    ep.pin_offset,
                )
            )
        )

    # -- one stage (system._stage) ---------------------------------------------------------
    def stage(self, y: np.ndarray, coupled: bool) -> tuple:
        """(di/dt, a_m, a_w, T_c, wm, gas rates) at state ``y`` in the given clutch mode (the
        gas rates: dm/dt and dT/dt of each cylinder, empty for the polytrope)."""
        sys_, src = self.sys_, self.src
        i, wm, theta, w = float(y[0]), float(y[1]), float(y[2]), float(y[3])
        n = self.n
        if coupled:
            wm = n * w
        if self.flux_kt:  # optional Kt(I) of flux concentration instead of the thesis switch
            kt = float(
                flux_concentration_torque_constant(
                    i, sys_.kt.kt_no_load, sys_.kt.kt_load, sys_.kt.flux_current
                )
            )
        else:
            kt = self.kt[coupled]
        t_net = (
            kt * i
            - sys_.motor.damping * wm
            - static_friction_torque(
                sys_.motor.static_friction, wm, sys_.motor.friction_smooth_speed
            )
        )
        if self.core_loss:
            t_net -= core_loss_torque(
                sys_.core.hysteresis_torque,
                sys_.core.eddy_damping,
                wm,
                sys_.motor.friction_smooth_speed,
            )
        if self.first_law:
            nc = self.n_cyl
            p, dm, dt = self.gas(theta, w, y[4 : 4 + nc], y[4 + nc : 4 + 2 * nc])
            gas_rates = np.concatenate([dm, dt])
        else:
            p, gas_rates = None, self.y0_gas
        t_loss, j_rec, t_rec_v = self.engine(theta, w, p)
        j_eng = self.ep.inertia + j_rec
        eta, jm = sys_.gear.planetary_efficiency, sys_.motor.inertia
        if coupled:
            a_w = (eta * n * t_net - t_loss - t_rec_v) / (j_eng + eta * n * n * jm)
            a_m = n * a_w
            t_c = t_net - jm * a_m
        else:
            a_m = t_net / jm
            a_w = (-t_loss - t_rec_v) / j_eng
            t_c = 0.0
        u = src.u_th
        if self.brush_diode:  # optional diode-like part of the brush drop
            u -= brush_voltage_drop_diode(
                sys_.brushes.brush_knee_voltage, sys_.brushes.brush_knee_current, 0.0, i
            )
        di = armature_current_derivative(u, i, wm, self.r_circ, sys_.motor.inductance, kt)
        return float(di), float(a_m), float(a_w), float(t_c), wm, gas_rates

    def _cached_stage(self, t: float, y: np.ndarray, coupled: bool):
        if (
            t == self._cache_t
            and coupled is self._cache_coupled
            and np.array_equal(y, self._cache_y)
        ):
            return self._cache_stage
        st = self.stage(y, coupled)
        self.nfev += 1
        self._cache_t, self._cache_coupled, self._cache_stage = t, coupled, st
        self._cache_y[:] = y
        return st

    def _rhs_engaged(self, t: float, y: np.ndarray) -> np.ndarray:
        di, a_m, a_w, _, _, gas_rates = self._cached_stage(t, y, True)
        return np.concatenate(([di, a_m, y[3], a_w], gas_rates))

    def _rhs_overrunning(self, t: float, y: np.ndarray) -> np.ndarray:
        di, a_m, a_w, _, _, gas_rates = self._cached_stage(t, y, False)
        return np.concatenate(([di, a_m, y[3], a_w], gas_rates))

    # -- events ----------------------------------------------------------------------------
    def _clutch_torque_event(self, t: float, y: np.ndarray) -> float:
        """Engaged: the torque the clutch carries (separates when it crosses 0 downwards)."""
        return self._cached_stage(t, y, True)[3]

    def _slip_event(self, t: float, y: np.ndarray) -> float:
        """Overrunning: the slip ``wm - n w`` (re-engages when it crosses 0 upwards).

        The segment starts at zero slip (``wm = n w`` at the separation); ``solve_ivp``'s root
        bracketing would return the start itself whenever the slip is positive at the end of
        the first step, even after a dip below zero. A hysteresis of ``slip_hysteresis``
        times the motor speed makes the function start strictly negative.
        """
        slip = float(slip_speed(y[1], self.n, y[3]))
        return slip - self.slip_hysteresis * (abs(y[1]) + 1.0)

    def event_value(self, y: np.ndarray, coupled: bool) -> float:
        """The event function of the mode at state ``y``."""
        return self.stage(y, True)[3] if coupled else self._slip_event(0.0, y)

    def switch(self, y: np.ndarray, coupled: bool) -> tuple[np.ndarray, bool]:
        """The state just after the clutch changes mode, and the new mode."""
        i, wm, theta, w = (float(v) for v in y[:4])
        out = np.array(y, dtype=float)
        if coupled:  # separation: the motor leaves at the pinion speed
            out[1] = self.n * w
            return out, False
        j_m = self.sys_.motor.inertia * self.sys_.gear.planetary_efficiency
        w_new = float(engaged_speed_after_impact(j_m, wm, self.n, self.j_engine(theta), w))
        out[1], out[3] = self.n * w_new, w_new
        return out, True


@dataclass
class BaselineResult:
    time: np.ndarray
    state: np.ndarray  # (4, n): i, wm, theta, w; first-law gas: then m_1..m_5, T_1..T_5
    on_grid: np.ndarray  # bool: sample lies on the fixed output grid (not an event point)
    mean_crank_speed_rpm: float
    peak_current_A: float  # on the output grid (as cranksim samples it)
    peak_current_dense_A: float  # max of the dense output over the first 20 ms
    separations: int
    engagements: int
    zero_length_switches: int
    segments: int
    nfev: int
    settled_window_s: tuple[float, float]
    extra: dict = field(default_factory=dict)


MAX_ZERO_LENGTH = 8  # consecutive zero-length switches before a guard step without events


def simulate_baseline(
    params: LoadedParameters | str = "ned-r78m45",
    temperature: float | None = None,
    *,
    duration: float | None = None,
    method: str = "RK45",
    rtol: float = 1e-6,
    atol=None,
    sample_step: float | None = None,
    guard_step: float = 1e-6,
    slip_hysteresis: float | None = None,
) -> BaselineResult:
    """Integrate the cranking model with ``solve_ivp`` and a switched clutch.

    ``sample_step`` defaults to the set's ``simulation.time_step`` (cranksim's output grid);
    the solution is sampled on that grid and at every event, and the mean crank speed is the
    trapezoidal time average over ``[duration * settled_start_fraction, duration]``.
    """
    loaded = load_params(params) if isinstance(params, str) else params
    p = loaded.params
    if p.models.friction != "thesis":
        raise ValueError(
            f"the baseline writes the thesis's friction laws; {loaded.origin} has "
            f"models.friction = {p.models.friction!r} (compare like for like: set it to "
            "'thesis' for both runs)"
        )
    op = operating_point(loaded, temperature)
    duration = p.simulation.duration if duration is None else float(duration)
    h = p.simulation.time_step if sample_step is None else float(sample_step)
    theta0 = float(p.conditions.initial_crank_angle)
    sys_ = build_system(op, theta0)
    if slip_hysteresis is None:
        slip_hysteresis = rtol
    model = BaselineModel(sys_, battery_source(op), slip_hysteresis, theta0)
    nc = model.n_cyl if model.first_law else 0
    if atol is None:  # rtol times a typical size of each state (gas: 1 g, 300 K)
        atol = rtol * np.concatenate([[100.0, 10.0, 1.0, 1.0], [1e-3] * nc, [300.0] * nc])
    ns = model.n_states
    grid = np.arange(int(round(duration / h)) + 1) * h

    t = 0.0
    y = np.concatenate([[0.0, 0.0, theta0, 0.0], model.y0_gas])
    coupled = True
    times, states, flags = [np.array([0.0])], [y[:, None].copy()], [np.array([True])]
    separations = engagements = zero_length = segments = valve_events = 0
    zero_run = 0
    dense_peak = 0.0
    peak_window = min(0.02, duration)

    switch_log: list[tuple[float, bool]] = []  # (time, engaged after the switch)

    def do_switch(y_now, mode):
        nonlocal separations, engagements
        y_new, new_mode = model.switch(y_now, mode)
        switch_log.append((t, new_mode))
        if mode:
            separations += 1
        else:
            engagements += 1
        return y_new, new_mode

    while t < duration * (1.0 - 1e-14):
        armed = zero_run < MAX_ZERO_LENGTH
        # a mode that is already on the firing side of its event at its start (scipy does not
        # see a sign change there) switches at once: a zero-length segment
        g0 = model.event_value(y, coupled)
        if armed and ((coupled and g0 < 0.0) or (not coupled and g0 > 0.0)):
            zero_run += 1
            zero_length += 1
            y, coupled = do_switch(y, coupled)
            times.append(np.array([t]))
            states.append(y[:, None].copy())
            flags.append(np.array([False]))
            continue
        if not armed:
            # chattering: a short guard step in the current mode, events disarmed
            t_end = min(duration, t + guard_step)
            sol = solve_ivp(model.rhs[coupled], (t, t_end), y, method=method, rtol=rtol, atol=atol)
            segments += 1
            if not sol.success:
                raise RuntimeError(f"baseline solve_ivp failed at t = {t:.6g} s: {sol.message}")
            zero_run = 0
            t, y = t_end, model.sync_valves(sol.y[:, -1].copy())
            times.append(np.array([t]))
            states.append(y[:, None].copy())
            flags.append(np.array([False]))
            continue
        sel = grid > t
        sol = solve_ivp(
            model.rhs[coupled],
            (t, duration),
            y,
            method=method,
            t_eval=grid[sel],
            events=model.events[coupled],
            rtol=rtol,
            atol=atol,
            dense_output=t < peak_window,
        )
        segments += 1
        if not sol.success:
            raise RuntimeError(f"baseline solve_ivp failed at t = {t:.6g} s: {sol.message}")
        times.append(sol.t)
        states.append(np.reshape(sol.y, (ns, len(sol.t))))
        flags.append(np.ones(len(sol.t), dtype=bool))
        fired = next((k for k, te in enumerate(sol.t_events) if len(te)), None)
        t_stop = float(sol.t_events[fired][0]) if sol.status == 1 else duration
        if t < peak_window and t_stop > t:
            t_hi = min(peak_window, t_stop)
            tt = np.linspace(t, t_hi, max(2, int((t_hi - t) / 1e-6)))
            dense_peak = max(dense_peak, float(sol.sol(tt)[0].max()))
        if sol.status != 1:
            break
        ye = sol.y_events[fired][0]
        if fired > 0:  # a valve event (1: ahead, 2: behind the crank): the gas, not the clutch
            times.append(np.array([t_stop]))
            states.append(ye[:, None].copy())
            flags.append(np.array([False]))
            t = t_stop
            y = model.valve_event(ye, fired == 1)
            valve_events += 1
            times.append(np.array([t]))
            states.append(y[:, None].copy())
            flags.append(np.array([False]))
            continue
        if t_stop <= t + 1e-12 * max(1.0, t):  # re-triggered at its own start
            zero_run += 1
            zero_length += 1
        else:
            zero_run = 0
        times.append(np.array([t_stop]))
        states.append(ye[:, None].copy())
        flags.append(np.array([False]))
        t = t_stop
        y, coupled = do_switch(ye, coupled)
        times.append(np.array([t]))
        states.append(y[:, None].copy())
        flags.append(np.array([False]))

    time = np.concatenate(times)
    state = np.concatenate(states, axis=1)
    on_grid = np.concatenate(flags)
    start = p.simulation.settled_start_fraction * duration
    mask = time >= start
    tw, ww = time[mask], state[3, mask]
    span = tw[-1] - tw[0]
    mean_w = float(np.trapezoid(ww, tw) / span) if span > 0 else float(ww.mean())
    i_grid = state[0, on_grid]
    return BaselineResult(
        time=time,
        state=state,
        on_grid=on_grid,
        mean_crank_speed_rpm=float(rad_s_to_rpm(mean_w)),
        peak_current_A=float(i_grid.max()),
        peak_current_dense_A=max(dense_peak, float(state[0].max())),
        separations=separations,
        engagements=engagements,
        zero_length_switches=zero_length,
        segments=segments,
        nfev=model.nfev,
        settled_window_s=(float(tw[0]), float(tw[-1])),
        extra={
            "method": method,
            "rtol": rtol,
            "sample_step": h,
            "switches": switch_log,
            "valve_events": valve_events,
            "cylinder_gas": "first_law" if model.first_law else "polytrope",
        },
    )


if __name__ == "__main__":
    import sys
    import time as _time

    dur = float(sys.argv[1]) if len(sys.argv) > 1 else None
    meth = sys.argv[2] if len(sys.argv) > 2 else "RK45"
    t0 = _time.perf_counter()
    res = simulate_baseline(duration=dur, method=meth)
    dt = _time.perf_counter() - t0
    print(
        f"{meth}: {dt:.2f} s, mean {res.mean_crank_speed_rpm:.4f} rpm, peak "
        f"{res.peak_current_A:.2f} A (dense {res.peak_current_dense_A:.2f} A), "
        f"{res.separations} separations, {res.engagements} engagements, "
        f"{res.zero_length_switches} zero-length, {res.segments} segments, "
        f"{res.nfev} rhs evaluations, {res.extra['valve_events']} valve events "
        f"({res.extra['cylinder_gas']} gas)"
    )
