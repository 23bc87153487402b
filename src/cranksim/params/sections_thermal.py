"""Parameter section of the starter's lumped thermal network (issue 22): masses, specific
heats, conductances, the geometry of the convective surfaces and the insulation limits.

Optional in a parameter file: its defaults are the estimates for the Bosch R78-M45 class
~2 kW permanent-magnet reduction starter of ``ned-r78m45`` (every one ``estimated``, derived
in ``docs/starter_thermal_sources.md`` sections 2-4 and 7), so a set without the section
loads and runs the attempts study with them. The network is assembled by
:func:`cranksim.physics.starter_thermal.starter_network` from
:class:`~cranksim.physics.starter_thermal.StarterThermalDesign`, whose fields these are (same
names, same SI units).
"""

from __future__ import annotations

from pydantic import model_validator

from cranksim.params.fields import Section, q


class StarterThermal(Section):
    """The starter's six-node thermal network (winding, core, commutator and brushes, field,
    housing, solenoid; air and engine flange as boundaries) and the insulation limits."""

    armature_copper_mass: float = q("kg", 0.0, 5.0, "Armature winding copper", 0.33, strict_lo=True)
    armature_iron_mass: float = q(
        "kg", 0.0, 10.0, "Armature laminations and shaft", 0.65, strict_lo=True
    )
    commutator_copper_mass: float = q(
        "kg", 0.0, 2.0, "Commutator segments (copper)", 0.09, strict_lo=True
    )
    brush_mass: float = q("kg", 0.0, 1.0, "Brushes (copper-graphite)", 0.03)
    magnet_mass: float = q("kg", 0.0, 5.0, "Field magnets (ferrite)", 0.31)
    pole_housing_mass: float = q("kg", 0.0, 10.0, "Steel pole housing (yoke)", 0.73, strict_lo=True)
    housing_aluminium_mass: float = q("kg", 0.0, 10.0, "Aluminium drive-end bracket", 0.45)
    housing_steel_mass: float = q(
        "kg", 0.0, 10.0, "Steel end cap, planetary gear, pinion drive, solenoid case", 1.0
    )
    solenoid_copper_mass: float = q(
        "kg", 0.0, 2.0, "Pull-in and hold-in winding copper", 0.256, strict_lo=True
    )
    copper_specific_heat: float = q(
        "J/(kg K)", 300.0, 500.0, "Copper (Incropera Table A.1: 385)", 385.0
    )
    steel_specific_heat: float = q(
        "J/(kg K)", 400.0, 600.0, "Carbon and silicon steels (Incropera Table A.1)", 460.0
    )
    aluminium_specific_heat: float = q(
        "J/(kg K)", 800.0, 1000.0, "Cast aluminium alloy (Incropera Table A.1: 883)", 883.0
    )
    ferrite_specific_heat: float = q(
        "J/(kg K)", 500.0, 900.0, "Strontium ferrite (from Fe2O3's molar heat capacity)", 650.0
    )
    brush_specific_heat: float = q("J/(kg K)", 300.0, 1000.0, "Copper-graphite brushes", 700.0)
    winding_core_conductance: float = q(
        "W/K", 0.0, 1000.0, "Winding to core through the slot insulation", 17.6, strict_lo=True
    )
    winding_commutator_conductance: float = q(
        "W/K", 0.0, 1000.0, "Coil leads to the commutator risers", 6.1
    )
    winding_housing_conductance: float = q(
        "W/K", 0.0, 100.0, "End turns to the caps through the end-space air", 0.2
    )
    core_commutator_conductance: float = q(
        "W/K", 0.0, 100.0, "Commutator moulding on the shaft", 0.13
    )
    core_housing_conductance: float = q("W/K", 0.0, 100.0, "Shaft and bearings", 0.3)
    commutator_housing_conductance: float = q(
        "W/K", 0.0, 100.0, "Brushes sliding in their holders, pigtails", 0.5
    )
    field_housing_conductance: float = q(
        "W/K", 0.0, 1000.0, "Yoke ends clamped in bracket and cap", 6.3
    )
    solenoid_housing_conductance: float = q(
        "W/K", 0.0, 100.0, "Solenoid coil to its case", 2.6, strict_lo=True
    )
    rotor_radius: float = q(
        "m", 0.0, 0.2, "Armature outer radius (air gap)", 0.0245, strict_lo=True
    )
    air_gap: float = q("m", 0.0, 0.01, "Radial air gap", 7.0e-4, strict_lo=True)
    stack_length: float = q("m", 0.0, 0.5, "Armature stack length", 0.055, strict_lo=True)
    pole_housing_diameter: float = q(
        "m", 0.0, 0.5, "Pole housing outer diameter (free convection)", 0.078, strict_lo=True
    )
    pole_housing_length: float = q(
        "m", 0.0, 0.5, "Exposed pole housing length", 0.090, strict_lo=True
    )
    housing_area: float = q("m^2", 0.0, 1.0, "Outer area of bracket, end cap and solenoid", 0.040)
    emissivity: float = q("-", 0.0, 1.0, "Emissivity of the outer surfaces", 0.8)
    convection_reference_rise: float = q(
        "K",
        0.0,
        200.0,
        "Surface rise above the air at which h is evaluated",
        20.0,
        strict_lo=True,
    )
    flange_contact_coefficient: float = q(
        "W/(m^2 K)", 0.0, 1.0e5, "Contact conductance of the drive-end flange joint", 3000.0
    )
    flange_contact_area: float = q("m^2", 0.0, 0.05, "Drive-end flange contact face", 2.4e-3)
    stray_winding_share: float = q(
        "-", 0.0, 1.0, "Part of the stray-load loss heating the winding (the rest: core)", 0.5
    )
    winding_insulation_limit: float = q(
        "K",
        373.15,
        523.15,
        "Armature winding: a warning above (IEC 60085 class F, 155 C)",
        428.15,
    )
    winding_insulation_failure: float = q(
        "K",
        373.15,
        523.15,
        "Armature winding: a failure above (IEC 60085 class H, 180 C)",
        453.15,
    )
    solenoid_insulation_limit: float = q(
        "K", 373.15, 523.15, "Solenoid windings: a warning above (class F, 155 C)", 428.15
    )
    solenoid_insulation_failure: float = q(
        "K", 373.15, 523.15, "Solenoid windings: a failure above (class H, 180 C)", 453.15
    )

    @model_validator(mode="after")
    def _limits(self) -> StarterThermal:
        for part in ("winding", "solenoid"):
            warn = getattr(self, f"{part}_insulation_limit")
            fail = getattr(self, f"{part}_insulation_failure")
            if warn > fail:
                raise ValueError(
                    f"{part}_insulation_limit = {warn} K must not exceed "
                    f"{part}_insulation_failure = {fail} K (the warning comes first)"
                )
        return self
