"""The gas and the start aid of a whole start: what turns the motored first-law gas of a
cranking run into the gas of a start, and the aid as a load on the battery.

A start aid (``start.aid``) is an electrical load across the battery terminals with a slow
thermal state of its own, advanced by the start between the 10 ms pieces of the run
(:meth:`GlowPlugs.advance`); its conductance is held over a piece (``Source.g_aux``), so the
battery voltage, the starter and the aid see each other at every step:

* :class:`GlowPlugs`: the plugs' resistance rises with their tip temperature, whose lumped
  energy balance is stepped exactly (:mod:`cranksim.physics.glow_plug`); the glow control
  unit drives them by relay or PWM through the phases of a glow duration control: pre-glow
  before key-on (``pre_glow_times`` over the soak temperature), starter heating while the
  key is on below ``glow_off_speed``, after-glow once the engine runs above
  ``after_glow_speed``. The ignition sees the film temperature at the plug's tip.
* :class:`IntakeHeater`: a resistance ``U_rated^2 / P_rated`` while the key is on and after,
  whose power at the battery voltage warms the intake air
  (:func:`intake_heater_outlet_temperature`).

Why between pieces and not per step: the plug's thermal time constant is
``C / (G + P alpha R_cold / R) = 2.5-4.5 s`` and the heater's outlet follows its power, so a
10 ms piece changes the plug resistance by at most 0.3 %; the PWM period of a glow control
unit (32 Hz, 31 ms) is longer than a piece; the electrical coupling, which is fast, is exact
within the piece (a conductance in the source). Tested: docs/start.md, "Glow plugs".
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from cranksim.errors import SimulationError
from cranksim.model.cylinder_gas import FirstLawGas
from cranksim.model.ecu import ecu_state
from cranksim.model.fuel import WiebeDryFuel, WiebeFuel
from cranksim.model.wall import WALL
from cranksim.physics.combustion import cranking_air_mass_flow, intake_heater_outlet_temperature
from cranksim.physics.evaporation import WATER_DENSITY_60F, latent_heat_cragoe
from cranksim.physics.glow_plug import (
    glow_plug_duty,
    glow_plug_regulating_duty,
    glow_plug_resistance,
    glow_plug_temperature_step,
    resistive_heater_current,
)
from cranksim.physics.thermo import R_AIR, cp_air
from cranksim.physics.volumes import displacement_volume

PRE_GLOW_STEP = 0.01  # [s] steps of the pre-glow before key-on (as the pieces of the run)


def pre_glow_time(st: Any, soak_temperature: float) -> float:
    """The pre-glow time [s]: ``start.pre_glow_time`` if given, else the glow control's table
    ``pre_glow_times`` over ``pre_glow_temperatures`` at ``soak_temperature`` [K] (linear,
    held beyond its ends)."""
    if st.pre_glow_time is not None:
        return float(st.pre_glow_time)
    return float(np.interp(soak_temperature, st.pre_glow_temperatures, st.pre_glow_times))


@dataclass
class NoAid:
    """No start aid: nothing on the battery, the intake at the ambient temperature."""

    intake_temperature: float
    plug_temperature: float = 0.0
    pre_glow_s: float = 0.0
    pre_glow_energy_J: float = 0.0
    key_on_voltage_V: float | None = None
    g: float = 0.0

    def pre_glow(self, u_src: float, r_battery: float) -> float:
        """Before key-on; returns the battery terminal voltage at key-on [V]."""
        return u_src

    def conductance(self, u_battery: float) -> float:
        return 0.0

    def advance(self, u_battery: float, speed: float, dt: float, t: float, key_on: bool) -> None:
        return None


@dataclass
class GlowPlugs(NoAid):
    """The glow plugs of ``[start]`` as one bank (:mod:`cranksim.physics.glow_plug`)."""

    st: Any = None
    environment: float = 293.15  # [K] the engine around the plugs (the soak)
    after_glow_from: float | None = None  # [s] when the engine first ran above after_glow_speed
    starter_heating: bool = True  # until the engine first ran above glow_off_speed
    on: bool = True

    def __post_init__(self) -> None:
        self.plug_temperature = self.environment

    def _law(self) -> tuple[float, float, float]:
        st = self.st
        return st.glow_plug_cold_resistance, st.glow_plug_reference_temperature, st.glow_plug_alpha

    def _bank(self) -> tuple[float, float]:
        """(resistance of one plug [Ohm], of the bank with its feed [Ohm])."""
        r = float(glow_plug_resistance(self.plug_temperature, *self._law()))
        n = max(self.st.glow_plug_count, 1)
        return r, r / n + self.st.glow_feed_resistance

    def _plug_voltage(self, u_battery: float) -> float:
        r, bank = self._bank()
        return u_battery * (r / max(self.st.glow_plug_count, 1)) / bank

    def duty(self, u_battery: float) -> float:
        """Duty cycle of the glow control at the battery voltage ``u_battery`` [V]."""
        st = self.st
        if not self.on or st.glow_plug_count == 0:
            return 0.0
        u = max(self._plug_voltage(u_battery), 1e-9)
        if st.glow_control == "pwm_voltage":
            return float(glow_plug_duty(u, st.glow_plug_rated_voltage))
        if st.glow_control == "pwm_temperature":
            return float(glow_plug_regulating_duty(
                self.plug_temperature, st.glow_plug_temperature, u, *self._law(),
                st.glow_plug_conductance, self.environment,
            ))  # fmt: skip
        return 1.0

    def conductance(self, u_battery: float) -> float:
        """Mean conductance [S] of the bank on the battery: ``D / (R/n + R_feed)``."""
        if self.st.glow_plug_count == 0:
            return 0.0
        return self.duty(u_battery) / self._bank()[1]

    def _step(self, u_battery: float, dt: float) -> None:
        st = self.st
        d = self.duty(u_battery)
        self.plug_temperature = float(glow_plug_temperature_step(
            self.plug_temperature, self._plug_voltage(u_battery), d, dt, *self._law(),
            st.glow_plug_heat_capacity, st.glow_plug_conductance, self.environment,
        ))  # fmt: skip

    def pre_glow(self, u_src: float, r_battery: float) -> float:
        """Pre-glow for the table's time on the battery (``u_src`` [V] behind ``r_battery``
        [Ohm]: the voltage divider with the bank, solved step by step); returns the battery
        terminal voltage at key-on [V]."""
        self.pre_glow_s = pre_glow_time(self.st, self.environment)
        n = int(math.ceil(self.pre_glow_s / PRE_GLOW_STEP - 1e-9))
        u = u_src / (1.0 + r_battery * self.conductance(u_src))
        for k in range(n):
            dt = min(PRE_GLOW_STEP, self.pre_glow_s - k * PRE_GLOW_STEP)
            g = self.conductance(u)
            u = u_src / (1.0 + r_battery * g)
            self.pre_glow_energy_J += g * u * u * dt
            self._step(u, dt)
        self.key_on_voltage_V = u_src / (1.0 + r_battery * self.conductance(u))
        return self.key_on_voltage_V

    def advance(self, u_battery: float, speed: float, dt: float, t: float, key_on: bool) -> None:
        """Over a piece of ``dt`` [s] ending at ``t`` [s] at the RMS battery voltage and mean
        crank speed [V, rad/s]: the tip temperature, then the glow control's phase for the next
        piece (starter heating while the key is on until the engine first runs above
        ``glow_off_speed``, after-glow for ``after_glow_time`` once it has run above
        ``after_glow_speed``)."""
        if dt > 0.0:
            self._step(u_battery, dt)
        st = self.st
        if speed >= st.glow_off_speed:
            self.starter_heating = False
        if self.after_glow_from is None and speed >= st.after_glow_speed:
            self.after_glow_from = t
        after = self.after_glow_from is not None and t - self.after_glow_from < st.after_glow_time
        self.on = (key_on and self.starter_heating) or after


@dataclass
class IntakeHeater(NoAid):
    """An intake-air flange heater: a constant resistance warming the engine's air flow."""

    st: Any = None
    inlet: float = 293.15  # [K] the air before the heater
    air_flow: float = 0.0  # [kg/s] the cranking air flow it warms

    def __post_init__(self) -> None:
        self.intake_temperature = self.inlet

    def conductance(self, u_battery: float) -> float:
        st = self.st
        return float(resistive_heater_current(1.0, st.intake_heater_power,
                                              st.intake_heater_rated_voltage))  # fmt: skip

    def pre_glow(self, u_src: float, r_battery: float) -> float:
        u = u_src / (1.0 + r_battery * self.conductance(u_src))
        self.key_on_voltage_V = u
        self._outlet(u)
        return u

    def _outlet(self, u_battery: float) -> None:
        st = self.st
        power = self.conductance(u_battery) * u_battery * u_battery
        self.intake_temperature = float(intake_heater_outlet_temperature(
            self.inlet, power, self.air_flow, float(cp_air(self.inlet)),
            st.intake_heater_efficiency, st.intake_heater_element_temperature,
        ))  # fmt: skip

    def advance(self, u_battery: float, speed: float, dt: float, t: float, key_on: bool) -> None:
        self._outlet(u_battery)


def make_aid(op: Any) -> NoAid:
    """The start aid of ``start.aid`` at the operating point, before its pre-glow."""
    st = op.params.start
    intake = float(op.values["conditions"]["intake_temperature"])
    if st.aid == "none":
        return NoAid(intake_temperature=intake)
    if st.aid == "glow_plugs":
        soak = float(op.values["conditions"]["wall_temperature"])
        return GlowPlugs(intake_temperature=intake, st=st, environment=soak)
    if st.aid == "intake_heater":
        e = op.params.engine
        displacement = e.cylinders * float(
            displacement_volume(e.bore, 0.5 * e.stroke, e.rod_length, e.pin_offset)
        )
        rho = op.params.conditions.ambient_pressure / (R_AIR * intake)
        flow = float(cranking_air_mass_flow(displacement, st.intake_heater_air_speed, rho,
                                            st.volumetric_efficiency))  # fmt: skip
        return IntakeHeater(intake_temperature=intake, st=st, inlet=intake, air_flow=flow)
    raise SimulationError(f"start.aid = {st.aid!r} has no model: allowed none, glow_plugs, "
                          "intake_heater")  # fmt: skip


def start_gas(
    op: Any, gas: Any, theta0: float, aid: NoAid | None = None, u_battery: float | None = None
) -> Any:
    """The first-law gas of a whole start: ``gas`` with the fuel of ``[start]`` (governed
    injection by an ECU running since key-on, the spray's evaporation by ``start.evaporation``,
    Livengood-Wu ignition, Wiebe heat release), the chamber wall of ``start.wall_model`` and
    the aid's plug and intake temperatures at key-on (``aid``: default the set's, pre-glowed
    on the battery at rest); the engine is at rest at ``theta0`` [rad] and the ECU injects
    after ``start.sync_angle`` of rotation. The ECU's state record is ``fuel.ecu``."""
    if not isinstance(gas, FirstLawGas):
        raise SimulationError(
            f"models.cylinder_gas = {op.params.models.cylinder_gas!r}: a start needs "
            "'first_law' (a polytrope has no temperature to ignite)"
        )
    st = op.params.start
    if aid is None:
        from cranksim.model.electrical import battery_rest

        aid = make_aid(op)
        u0, r_b, _, _ = battery_rest(op.parts["battery"])
        u_battery = aid.pre_glow(float(u0), float(r_b))
    if u_battery is None:
        u_battery = float(aid.key_on_voltage_V or 0.0)
    kind = WiebeFuel if st.evaporation == "d2_law" else WiebeDryFuel
    fuel = kind(
        fuel_mass=st.fuel_per_stroke * st.fuel_density,
        heat_per_kg=st.lower_heating_value * st.combustion_efficiency,
        wiebe_a=st.wiebe_a,
        wiebe_m=st.wiebe_m,
        burn_duration=st.burn_duration,
        idle_speed=st.idle_speed,
        cut_speed=st.idle_speed * (1.0 + st.governor_band),
        plug_temperature=float(aid.plug_temperature),
        fuel_temperature=op.temperature + st.fuel_temperature_offset,
        specific_gravity=st.fuel_density / WATER_DENSITY_60F,
        latent_heat=float(latent_heat_cragoe(st.fuel_evaporation_temperature,
                                             st.fuel_density / WATER_DENSITY_60F)),
        fuel_density=st.fuel_density,
        fuel_evaporation_temperature=st.fuel_evaporation_temperature,
        fuel_vapour_cv=st.fuel_vapour_cv,
        fuel_vapour_gas_constant=st.fuel_vapour_gas_constant,
        fuel_liquid_density=st.fuel_liquid_density,
        injection_pressure_drop=st.injection_pressure_drop,
        spray_nozzle_constant=st.spray_nozzle_constant,
        delay_includes_evaporation=st.delay_includes_evaporation,
        ecu=ecu_state(True, theta0 + st.sync_angle, float(u_battery)),
    )  # fmt: skip
    wall = WALL.resolve(st.wall_model, op)
    return gas._replace(fuel=fuel, intake_temperature=float(aid.intake_temperature), wall=wall)
