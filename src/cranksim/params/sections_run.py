"""Parameter sections of a run: the whole start (fuel, ignition, governor, key, aids) and the
simulation settings."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from cranksim.params.fields import (
    Section,
    q,
)

PreGlowTemperature = Annotated[float, Field(ge=200.0, le=400.0)]  # [K] coolant (soak)
PreGlowTime = Annotated[float, Field(ge=0.0, le=120.0)]  # [s]


class Start(Section):
    """The whole start (``simulate_start``): fuel, ignition, combustion, idle governor, key,
    start aid. Sources of the defaults: docs/start_physics_sources.md."""

    aid: Literal["none", "glow_plugs", "intake_heater"] = Field(
        "none",
        description="Start aid: none, glow_plugs (ignition at the plug film "
        "temperature), intake_heater (warmer intake air)",
    )
    fuel_per_stroke: float = q(
        "m^3", 0.0, 5e-7, "Start fuel quantity per cylinder and cycle (volume)", 6.0e-8
    )
    fuel_density: float = q("kg/m^3", 700.0, 900.0, "Fuel density (EN 590: 820-845)", 835.0)
    lower_heating_value: float = q("J/kg", 3e7, 5e7, "Lower heating value of the fuel", 4.27e7)
    combustion_efficiency: float = q(
        "-", 0.1, 1.0, "Fraction of the fuel's heat released (white smoke at cold start)", 0.9
    )
    wiebe_a: float = q("-", 0.1, 20.0, "Wiebe efficiency parameter (6.908: 99.9 % burned)", 6.908)
    wiebe_m: float = q("-", 0.0, 5.0, "Wiebe form factor", 1.0)
    burn_duration: float = q("rad", 0.05, 3.0, "Crank-angle duration of the burn", 1.047)
    sync_angle: float = q(
        "rad",
        0.0,
        25.0,
        "Crank rotation from rest before the ECU has synchronised on the crank and cam "
        "signals and injects",
        6.2832,
    )
    idle_speed: float = q("rad/s", 10.0, 300.0, "Idle speed the governor holds", 83.78)
    governor_band: float = q(
        "-", 0.01, 1.0, "Proportional band: fuel falls to zero at idle_speed x (1 + band)", 0.1
    )
    key_release: Literal["speed", "first_fire", "time"] = Field(
        "first_fire",
        description="When the driver releases the key: at key_release_speed ('speed'), "
        "key_release_delay after the first fire ('first_fire'), or key_release_time after "
        "key-on ('time'); after max_cranking_time of cranking in any case",
    )
    key_release_speed: float = q(
        "rad/s", 1.0, 300.0, "Crank speed at which the key is released (key_release = "
        "'speed')", 52.36
    )  # fmt: skip
    key_release_delay: float = q(
        "s", 0.0, 10.0, "Time from the first fire to the key release (key_release = "
        "'first_fire': the driver hears the engine run and lets go)", 0.4
    )  # fmt: skip
    key_release_time: float = q(
        "s", 0.05, 60.0, "Time from key-on to the key release (key_release = 'time')", 1.0
    )
    max_cranking_time: float = q(
        "s", 0.5, 60.0, "Cranking time after which the key is released in any case", 10.0
    )
    idle_tolerance: float = q(
        "-", 0.0, 0.5, "Started: crank speed stays above idle_speed x (1 - tolerance)", 0.1
    )
    idle_hold_time: float = q(
        "s", 0.05, 10.0, "Started: the speed holds the idle band this long on its own", 0.5
    )
    min_cranking_speed: float = q(
        "rad/s",
        0.0,
        100.0,
        "Below this mean cranking speed a failed start is 'cranking speed too low'",
        8.38,
    )
    time_after_release: float = q(
        "s", 0.1, 30.0, "Simulated time after the key is released when it does not start", 2.0
    )
    time_step: float = q("s", 1e-6, 1e-3, "Fixed integrator step of the start", 2.0e-4)
    engagement_time_step: float = q(
        "s", 1e-7, 1e-4, "Fixed step of the pull-in and engagement phase", 2.0e-6
    )
    # glow plugs: electrical loads on the battery with a thermal state (physics.glow_plug)
    glow_plug_count: int = Field(5, ge=0, le=16, description="Glow plugs (one per cylinder)")
    glow_plug_cold_resistance: float = q(
        "Ohm", 0.05, 5.0, "Glow-plug resistance at glow_plug_reference_temperature", 0.40
    )
    glow_plug_reference_temperature: float = q(
        "K", 200.0, 400.0, "Temperature of glow_plug_cold_resistance", 293.15
    )
    glow_plug_alpha: float = q(
        "1/K", 0.0, 0.01, "Mean temperature coefficient of the glow-plug resistance", 1.359e-3
    )
    glow_plug_heat_capacity: float = q(
        "J/K", 0.01, 20.0, "Heat capacity of the glow plug's heated tip", 0.6523
    )
    glow_plug_conductance: float = q(
        "W/K", 0.01, 2.0, "Heat loss of the glow-plug tip to the engine per kelvin", 0.1456
    )
    glow_control: Literal["relay", "pwm_voltage", "pwm_temperature"] = Field(
        "relay",
        description="How the glow control unit drives the plugs: relay (full battery "
        "voltage), pwm_voltage (holds glow_plug_rated_voltage RMS), pwm_temperature "
        "(regulates the tip at glow_plug_temperature)",
    )
    glow_plug_rated_voltage: float = q(
        "V", 2.0, 30.0, "Effective voltage a pwm_voltage glow control holds at the plugs", 11.0
    )
    glow_plug_temperature: float = q(
        "K", 300.0, 1800.0, "Tip temperature a pwm_temperature glow control holds", 1273.15
    )
    glow_feed_resistance: float = q(
        "Ohm", 0.0, 0.05, "Battery to glow plugs: wiring and the glow relay (all plugs)", 0.005
    )
    pre_glow_time: float | None = q(
        "s", 0.0, 120.0, "Glow time before key-on; default from pre_glow_times at the "
        "soak temperature", None
    )  # fmt: skip
    pre_glow_temperatures: list[PreGlowTemperature] = Field(
        [243.15, 253.15, 263.15, 278.15],
        description="Coolant (soak) temperatures of the pre-glow table [K], increasing",
    )
    pre_glow_times: list[PreGlowTime] = Field(
        [15.0, 10.0, 5.0, 0.0],
        description="Pre-glow time at each of pre_glow_temperatures [s] (linear between, "
        "held beyond the ends)",
    )
    glow_off_speed: float = q(
        "rad/s", 0.0, 300.0, "Crank speed above which the glow during cranking is off", 41.89
    )
    after_glow_speed: float = q(
        "rad/s",
        0.0,
        500.0,
        "Crank speed from which the after-glow runs (engine running)",
        78.54,
    )
    after_glow_time: float = q("s", 0.0, 600.0, "After-glow time once the engine runs", 180.0)
    intake_heater_power: float = q("W", 0.0, 2e4, "Electric intake-air heater power", 1000.0)
    intake_heater_rated_voltage: float = q(
        "V", 6.0, 30.0, "Voltage at which the intake heater takes intake_heater_power", 12.0
    )
    intake_heater_efficiency: float = q("-", 0.0, 1.0, "Heater power that reaches the air", 0.8)
    intake_heater_element_temperature: float = q(
        "K", 300.0, 1500.0, "Heater element temperature (outlet cap)", 573.15
    )
    intake_heater_air_speed: float = q(
        "rad/s", 1.0, 100.0, "Crank speed whose air flow the heater warms (cranking)", 15.71
    )
    volumetric_efficiency: float = q(
        "-", 0.3, 1.1, "Volumetric efficiency while cranking (heater air flow)", 0.9
    )
    # the engine control unit's supply (physics.ecu_supply)
    ecu_reset_threshold: float = q(
        "V", 2.0, 8.0, "Regulator output at which the ECU's undervoltage reset asserts", 4.65
    )
    ecu_regulator_drop: float = q("V", 0.0, 2.0, "Drop voltage of the ECU's regulator", 0.5)
    ecu_feed_drop: float = q(
        "V", 0.0, 2.0, "Battery to ECU: main relay, harness, reverse-polarity diode", 0.1
    )
    ecu_reset_hysteresis: float = q(
        "V", 0.0, 2.0, "A reset ECU boots above the reset level plus this", 0.2
    )
    ecu_reboot_time: float = q(
        "s", 0.0, 2.0, "Time above the release level the ECU needs to run again (reset "
        "delay and microcontroller start-up)", 0.1
    )  # fmt: skip
    injector_min_voltage: float = q(
        "V", 0.0, 12.0, "Lowest battery voltage at which the injectors are driven", 6.0
    )
    # the spray's evaporation cooling the charge (physics.evaporation)
    evaporation: Literal["d2_law", "none"] = Field(
        "d2_law",
        description="Evaporation of the injected fuel: d2_law (the Sauter-mean droplet of "
        "the d^2 law takes the liquid's and the latent heat from the charge), none",
    )
    fuel_temperature_offset: float = q(
        "K", 0.0, 50.0, "Fuel at the nozzle above the ambient temperature", 0.0
    )
    fuel_evaporation_temperature: float = q(
        "K", 400.0, 650.0, "Droplet surface temperature at which the fuel evaporates", 500.0
    )
    fuel_vapour_cv: float = q("J/(kg K)", 1000.0, 4000.0, "Fuel vapour cv", 2400.0)
    fuel_vapour_gas_constant: float = q(
        "J/(kg K)", 30.0, 80.0, "Gas constant of the fuel vapour R/M", 43.8
    )
    fuel_liquid_density: float = q(
        "kg/m^3", 500.0, 900.0, "Liquid fuel density at the evaporation temperature", 700.0
    )
    injection_pressure_drop: float = q(
        "Pa", 5e6, 2e8, "Rail pressure less cylinder pressure while cranking (spray size)", 3e7
    )
    spray_nozzle_constant: float = q(
        "-", 20.0, 30.0, "Hiroyasu-Kadota Sauter-mean-diameter constant A", 25.1
    )
    delay_includes_evaporation: float = q(
        "-", 0.0, 1.0, "Share of the spray's evaporative cooling the ignition-delay "
        "correlation already contains (1: the delay sees the charge without it; 0: the "
        "cooled bulk)", 1.0
    )  # fmt: skip
    # the chamber walls warmed by the fired cycles (physics.chamber_wall)
    wall_model: Literal["lumped", "constant"] = Field(
        "lumped",
        description="Chamber wall during a start: lumped (a surface node per cylinder "
        "warmed by the wall heat), constant (at the soak temperature)",
    )
    wall_effusivity: float = q(
        "W s^0.5/(m^2 K)", 1e3, 4e4, "Effusivity sqrt(k rho c) of the chamber surface", 19092.0
    )
    wall_horizon: float = q(
        "s", 0.05, 30.0, "Time over which the wall node follows a semi-infinite wall", 1.0
    )

    @model_validator(mode="after")
    def _pre_glow_table(self) -> Start:
        t, d = self.pre_glow_temperatures, self.pre_glow_times
        if len(t) != len(d) or not t:
            raise ValueError(
                f"pre_glow_temperatures ({len(t)} values) and pre_glow_times ({len(d)} values) "
                "must have the same length, at least 1"
            )
        if any(b <= a for a, b in zip(t, t[1:], strict=False)):
            raise ValueError(f"pre_glow_temperatures must increase: {t}")
        return self


class Simulation(Section):
    duration: float = q("s", 0.01, 120.0, "Simulated time", 20.0)
    time_step: float = q("s", 1e-6, 5e-3, "Fixed integrator step", 1e-3)
    settled_start_fraction: float = q(
        "-", 0.0, 0.95, "Settled window starts at this fraction of the duration", 0.5
    )
