"""Fuel and combustion of the first-law gas: a family the run chooses (a cranking run is
motored, ``NoFuel``; a whole start injects, ``WiebeFuel``, or ``WiebeDryFuel`` with the
spray's evaporation left out), declared here with its kernels.

``WiebeFuel``: governed injection at each cylinder's start of injection once the engine
control unit runs, has synchronised and can drive the injectors (its state record, shared
with :mod:`cranksim.model.ecu`); the spray's evaporation by the d^2 law of the Sauter-mean
droplet, which takes the liquid's sensible heat, the latent heat and the vapour's heating
from the charge (:mod:`cranksim.physics.evaporation`); Livengood-Wu ignition at the bulk (or
glow-plug film) temperature moved the share ``delay_includes_evaporation`` of the way to the
charge without the spray (the correlations were measured with sprays, docs/start.md);
Wiebe heat release limited by the trapped air.
"""

from __future__ import annotations

import math

from cranksim.jit import compiled
from cranksim.model.layouts import Field
from cranksim.model.submodel import Family, compiled_tuple, schema_fields
from cranksim.physics.combustion import (
    STOICHIOMETRIC_AIR_FUEL_RATIO,
    burnable_fuel,
    glow_plug_film_temperature,
    wiebe_burn_rate,
)
from cranksim.physics.evaporation import (
    droplet_evaporation_constant,
    evaporation_energy,
    sauter_mean_diameter,
)
from cranksim.physics.heat_transfer import air_conductivity
from cranksim.physics.thermo import cp_air

FUEL = Family(
    "fuel",
    "injection, evaporation, ignition temperature and heat release of the cylinder gas",
    chosen_by_models=False,
    resolver_arguments="op, gas, theta0 [rad] (a start: model.start_aids.start_gas)",
)


@FUEL.function
def injected_fuel(fuel, w, theta):
    """Fuel mass [kg] injected into a cylinder at its start of injection at crank speed
    ``w`` [rad/s] and cylinder-1 crank angle ``theta`` [rad]: nothing before the engine
    control unit has synchronised on the crank and cam signals (its ``enable_angle``) or
    while its injector drivers are not supplied, then the idle governor's proportional
    law."""


@FUEL.function
def ignition_temperature(fuel, temperature):
    """Gas temperature [K] the ignition-delay correlation sees: the bulk temperature, or with
    glow plugs the film temperature at the plug
    (:func:`cranksim.physics.combustion.glow_plug_film_temperature`) when that is hotter."""


@FUEL.function
def combustion_heat_rate(fuel, s, c, w):
    """Heat release rate [W] of a cylinder (state record ``s``) at cycle angle ``c`` [rad] and
    crank speed ``w`` [rad/s]: the Wiebe rate times the heat of the fuel its fresh air can
    burn (Wiebe 1970; Heywood 1988 eq. 9.23; :func:`burnable_fuel`), zero before
    ignition."""


@FUEL.function
def spray_start(fuel, s, mass, volume):
    """At the start of injection into a cylinder (state ``s``, zone mass ``mass`` [kg] in
    ``volume`` [m^3]): the spray's droplets at their Sauter mean diameter."""


@FUEL.function
def spray_evaporation(fuel, s, temperature, dt):
    """Fuel vapour [kg] in the cylinder at the start and at the end of a step of ``dt`` [s]
    in gas at ``temperature`` [K] (the d^2 law; advances the droplets of ``s``)."""


@FUEL.function
def spray_energy(fuel, temperature):
    """(energy the charge gives up per kg of fuel evaporated into it at ``temperature`` [K]
    [J/kg], the vapour's specific heat at constant volume [J/(kg K)])."""


@FUEL.function
def delay_state(fuel, s, pressure, temperature):
    """(pressure [Pa], temperature [K]) at which the ignition delay is evaluated: the bulk
    state moved the share ``delay_includes_evaporation`` of the way to the same charge
    without the spray (``s.dry_temperature``, the cylinder's charge from the start of
    injection integrated without the evaporation's sink; the same mass and volume, so the
    pressure in proportion)."""


@FUEL.function
def tracks_dry_charge(fuel):
    """Whether the gas integrates the charge without the spray beside the real one (the
    spray evaporates and the delay may see the charge without it)."""


@FUEL.function
def smallest_ignition(fuel, state):
    """The smallest recorded ignition integral of the cylinders (record array ``state``): of
    every cylinder in a motored run (0 until each has ended a cycle), of the cylinders that
    have ended an injected cycle in a start (0 until one has)."""


@FUEL.function
def counts_for_ignition(fuel, s):
    """Whether the cycle just ended (state ``s``) sets the recorded ignition integral: every
    cycle of a motored run; only injected cycles of a start."""


NoFuel = compiled_tuple("NoFuel", __name__)  # motored: the thesis's engine without combustion
_WIEBE_FIELDS = (
    Field("fuel_mass", "kg", "start fuel per cylinder and cycle below idle speed "
          "(start.fuel_per_stroke x start.fuel_density)"),
    Field("heat_per_kg", "J/kg", "lower heating value x combustion efficiency"),
    *schema_fields("start", ("wiebe_a", "wiebe_m", "burn_duration", "idle_speed")),
    Field("cut_speed", "rad/s", "governor: no fuel above this crank speed "
          "(idle_speed x (1 + governor_band))"),
    Field("plug_temperature", "K", "glow-plug tip temperature (0: no glow plugs)"),
    Field("fuel_temperature", "K", "liquid fuel at the nozzle (ambient + "
          "start.fuel_temperature_offset)"),
    Field("specific_gravity", "-", "fuel density / 999 kg/m^3 (Cragoe's correlations)"),
    Field("latent_heat", "J/kg", "latent heat at the evaporation temperature (Cragoe)"),
    *schema_fields("start", (
        "fuel_density", "fuel_evaporation_temperature", "fuel_vapour_cv",
        "fuel_vapour_gas_constant", "fuel_liquid_density", "injection_pressure_drop",
        "spray_nozzle_constant", "delay_includes_evaporation",
    )),
)  # fmt: skip
_ECU_ARRAY = (Field("ecu", "-", "the ECU's state record (cranksim.model.ecu)"),)
WiebeFuel = compiled_tuple("WiebeFuel", __name__, _WIEBE_FIELDS, arrays=_ECU_ARRAY)
WiebeDryFuel = compiled_tuple("WiebeDryFuel", __name__, _WIEBE_FIELDS, arrays=_ECU_ARRAY)


@compiled
def _no_fuel(fuel, w, theta):
    return 0.0


@compiled
def _governed_fuel(fuel, w, theta):
    e = fuel.ecu[0]
    if theta < e.enable_angle:  # not (yet, or again after a reset) synchronised
        return 0.0
    # proportional (droop) governor: full start quantity up to idle speed, none at cut speed
    x = (fuel.cut_speed - w) / (fuel.cut_speed - fuel.idle_speed)
    m = fuel.fuel_mass * min(1.0, max(0.0, x))
    if m > 0.0 and e.driven < 0.5:  # the drivers cannot open the injectors
        e.not_driven += 1.0
        return 0.0
    return m


@compiled
def _bulk_temperature(fuel, temperature):
    return temperature


@compiled
def _plug_temperature(fuel, temperature):
    if fuel.plug_temperature > temperature:
        return glow_plug_film_temperature(temperature, fuel.plug_temperature)
    return temperature


@compiled
def _no_heat_rate(fuel, s, c, w):
    return 0.0


@compiled
def _wiebe_heat_rate(fuel, s, c, w):
    if s.ignition_angle < 0.0 or s.fuel <= 0.0:
        return 0.0
    rate = wiebe_burn_rate(c, s.ignition_angle, fuel.burn_duration, fuel.wiebe_a, fuel.wiebe_m)
    burned = burnable_fuel(s.fuel, s.air, STOICHIOMETRIC_AIR_FUEL_RATIO)  # air-limited
    return burned * fuel.heat_per_kg * rate * abs(w)


@compiled
def _no_spray_start(fuel, s, mass, volume):
    return None


@compiled
def _sauter_spray(fuel, s, mass, volume):
    # Hiroyasu-Kadota SMD at the gas density of the start of injection
    smd = sauter_mean_diameter(
        fuel.injection_pressure_drop, mass / volume, s.fuel / fuel.fuel_density,
        fuel.spray_nozzle_constant,
    )  # fmt: skip
    s.droplet = 1.0 if s.fuel > 0.0 else 0.0
    s.droplet_d0sq = smd * smd


@compiled
def _no_evaporation(fuel, s, temperature, dt):
    return 0.0, 0.0


@compiled
def _d2_evaporation(fuel, s, temperature, dt):
    y = s.droplet  # (d / d0)^2 of the droplets left
    if y <= 0.0 or s.fuel <= 0.0:
        return s.vapour, s.vapour
    ts = fuel.fuel_evaporation_temperature
    film = 0.5 * (temperature + ts)  # the film between droplet and gas (1/2 rule)
    k = droplet_evaporation_constant(temperature, ts, fuel.latent_heat, cp_air(film),
                                     air_conductivity(film), fuel.fuel_liquid_density)  # fmt: skip
    y_next = max(0.0, y - k * dt / s.droplet_d0sq)
    before = s.vapour  # = s.fuel (1 - y^1.5): m / m0 = (d / d0)^3 (the d^2 law)
    after = s.fuel * (1.0 - y_next**1.5)
    s.droplet = y_next
    s.vapour = after
    return before, after


@compiled
def _no_spray_energy(fuel, temperature):
    return 0.0, 0.0


@compiled
def _spray_energy(fuel, temperature):
    e = evaporation_energy(
        temperature, fuel.fuel_temperature, fuel.fuel_evaporation_temperature,
        fuel.specific_gravity, fuel.fuel_vapour_cv, fuel.fuel_vapour_gas_constant,
    )  # fmt: skip
    return e, fuel.fuel_vapour_cv


@compiled
def _bulk_delay_state(fuel, s, pressure, temperature):
    return pressure, temperature


@compiled
def _spray_delay_state(fuel, s, pressure, temperature):
    if s.dry_temperature <= 0.0:  # before the start of injection: no spray yet
        return pressure, temperature
    t = temperature + fuel.delay_includes_evaporation * (s.dry_temperature - temperature)
    return pressure * t / temperature, t  # the same mass and volume at t


@compiled
def _no_dry_charge(fuel):
    return False


@compiled
def _dry_charge(fuel):
    return True


@compiled
def _smallest_of_all(fuel, state):
    i_min = math.inf
    for k in range(state.shape[0]):
        i_min = min(i_min, state[k].ignition_last)
    return i_min


@compiled
def _smallest_of_injected(fuel, state):
    i_min = math.inf
    for k in range(state.shape[0]):
        if state[k].ignition_last > 0.0:
            i_min = min(i_min, state[k].ignition_last)
    return i_min if i_min < math.inf else 0.0


@compiled
def _every_cycle(fuel, s):
    return True


@compiled
def _injected_cycle(fuel, s):
    return s.fuel > 0.0


FUEL.variant(
    "none", NoFuel,
    {injected_fuel: _no_fuel, ignition_temperature: _bulk_temperature,
     combustion_heat_rate: _no_heat_rate, spray_start: _no_spray_start,
     spray_evaporation: _no_evaporation, spray_energy: _no_spray_energy,
     delay_state: _bulk_delay_state, counts_for_ignition: _every_cycle,
     smallest_ignition: _smallest_of_all, tracks_dry_charge: _no_dry_charge},
    description="motored: no injection",
)  # fmt: skip
_WIEBE = {
    injected_fuel: _governed_fuel, ignition_temperature: _plug_temperature,
    combustion_heat_rate: _wiebe_heat_rate, spray_start: _sauter_spray,
    spray_evaporation: _d2_evaporation, spray_energy: _spray_energy,
    delay_state: _spray_delay_state, counts_for_ignition: _injected_cycle,
    smallest_ignition: _smallest_of_injected, tracks_dry_charge: _dry_charge,
}  # fmt: skip
FUEL.variant(
    "wiebe", WiebeFuel, _WIEBE,
    description="governed injection, d^2-law evaporation cooling the charge, Livengood-Wu "
    "ignition, Wiebe heat release",
)  # fmt: skip
FUEL.variant(
    "wiebe_dry", WiebeDryFuel,
    {**_WIEBE, spray_start: _no_spray_start, spray_evaporation: _no_evaporation,
     spray_energy: _no_spray_energy, delay_state: _bulk_delay_state,
     tracks_dry_charge: _no_dry_charge},
    description="as wiebe, without the spray's evaporation (start.evaporation = 'none')",
)  # fmt: skip
FUEL.check()
