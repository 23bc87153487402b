"""The one glossary of signal names: SI unit, display name and description.

CSV headers, plots, the API and the compiled trace layout (``cranksim.model.layouts``) all
use these names; display units only appear in the display names (``crank_speed_rpm``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

RPM = 60.0 / (2.0 * math.pi)
DEG = 180.0 / math.pi


@dataclass(frozen=True)
class Signal:
    """A glossary entry: SI unit, display name and the factor from SI to display."""

    unit: str
    display: str
    factor: float
    description: str


TORQUE_GROUPS = (
    "compression",
    "reciprocating",
    "rings",
    "skirt",
    "bearings",
    "valvetrain",
    "oil_pump",
    "constant",
    "timing_drive",
)

GLOSSARY: dict[str, Signal] = {
    "time": Signal("s", "time_s", 1.0, "Time since the main contacts closed"),
    "crank_angle": Signal(
        "rad",
        "crank_angle_deg",
        DEG,
        "Crank angle of cylinder 1 from its gas-exchange TDC (cumulative)",
    ),
    "crank_speed": Signal("rad/s", "crank_speed_rpm", RPM, "Crankshaft speed"),
    "motor_speed": Signal("rad/s", "motor_speed_rpm", RPM, "Starter armature speed"),
    "output_speed": Signal("rad/s", "output_speed_rpm", RPM, "Starter output shaft speed"),
    "current": Signal("A", "current_A", 1.0, "Starter (armature) current"),
    "battery_voltage": Signal("V", "battery_voltage_V", 1.0, "Battery terminal voltage"),
    "starter_voltage": Signal("V", "starter_voltage_V", 1.0, "Starter terminal voltage"),
    "clutch_engaged": Signal(
        "-",
        "clutch_engaged",
        1.0,
        "1 while the overrunning clutch "
        "transmits torque, 0 while the ring gear overruns the pinion",
    ),
    "torque_starter": Signal("N m", "torque_starter_Nm", 1.0, "Starter torque at the crank"),
    "torque_total": Signal("N m", "torque_total_Nm", 1.0, "Sum of the engine loss torques"),
    "load_torque": Signal(
        "N m", "load_torque_Nm", 1.0, "External load: at the crank, or the brake on a bench"
    ),
    "polarisation_voltage": Signal(
        "V", "polarisation_voltage_V", 1.0, "Voltage of the battery's RC branch"
    ),
    "state_of_charge": Signal("-", "state_of_charge", 1.0, "Battery state of charge"),
    "peak_cylinder_pressure": Signal(
        "Pa", "peak_cylinder_pressure_bar", 1e-5, "Highest cylinder pressure of all cylinders"
    ),
    "cylinder_pressure": Signal("Pa", "cylinder_pressure_bar", 1e-5, "Cylinder pressure"),
    "cylinder_volume": Signal("m^3", "cylinder_volume_cm3", 1e6, "Cylinder volume"),
    "cylinder_temperature": Signal("K", "cylinder_temperature_K", 1.0, "Bulk gas temperature"),
    "compression_tdc_temperature": Signal(
        "K",
        "compression_tdc_temperature_K",
        1.0,
        "Gas temperature at compression TDC, mean of the cylinders' last TDCs",
    ),
    "ignition_integral": Signal(
        "-",
        "ignition_integral",
        1.0,
        "Livengood-Wu integral of the charge from injection to the end of the ignition "
        "window, smallest of the cylinders' last cycles (>= 1: the injected fuel would ignite; "
        "a start: of its injected cycles, frozen at ignition)",
    ),
    "blowby_fraction": Signal(
        "-", "blowby_fraction", 1.0, "Mass lost per cycle over trapped mass (last cycles)"
    ),
    "heat_release_rate": Signal(
        "W", "heat_release_rate_kW", 1e-3, "Combustion heat release rate of all cylinders"
    ),
    "film_temperature_max": Signal(
        "K",
        "film_temperature_max_K",
        1.0,
        "Hottest film temperature of the friction's film nodes (bearings, pistons, oil pump)",
    ),
    # the whole start (simulate_start)
    "plunger_travel": Signal("m", "plunger_travel_mm", 1e3, "Solenoid plunger travel"),
    "pinion_travel": Signal("m", "pinion_travel_mm", 1e3, "Pinion travel towards the ring"),
    "pull_in_current": Signal("A", "pull_in_current_A", 1.0, "Solenoid pull-in current"),
    "hold_in_current": Signal("A", "hold_in_current_A", 1.0, "Solenoid hold-in current"),
    "key": Signal("-", "key", 1.0, "Key (start relay) on: 1, released: 0"),
    "aid_current": Signal(
        "A", "aid_current_A", 1.0, "Battery current of the start aid (glow plugs, heater)"
    ),
    "glow_plug_temperature": Signal(
        "K", "glow_plug_temperature_K", 1.0, "Glow-plug tip temperature (0: no glow plugs)"
    ),
    "ecu_running": Signal(
        "-", "ecu_running", 1.0, "ECU running: 1, in reset or booting: 0 (from the battery voltage)"
    ),
}
for _g in TORQUE_GROUPS:
    GLOSSARY[f"torque_{_g}"] = Signal(
        "N m",
        f"torque_{_g}_Nm",
        1.0,
        f"Engine loss torque: {_g.replace('_', ' ')} (positive resists forward rotation)",
    )

CSV_ORDER = [
    "time",
    "crank_angle",
    "crank_speed",
    "motor_speed",
    "current",
    "battery_voltage",
    "starter_voltage",
    "clutch_engaged",
    "torque_starter",
    *[f"torque_{g}" for g in TORQUE_GROUPS],
    "torque_total",
    "output_speed",
    "load_torque",
    "polarisation_voltage",
    "state_of_charge",
    "peak_cylinder_pressure",
    "compression_tdc_temperature",
    "blowby_fraction",
    "ignition_integral",
    "heat_release_rate",
    "film_temperature_max",
    "key",
    "plunger_travel",
    "pinion_travel",
    "pull_in_current",
    "hold_in_current",
    "aid_current",
    "glow_plug_temperature",
    "ecu_running",
]
