"""Validated parameter models: every field has an SI unit, bounds, a description.

The models are data only. Temperature laws are applied later, once, by
:func:`cranksim.model.operating.operating_point`. Each field's unit lives in
``json_schema_extra["unit"]`` and is shown by ``cranksim params show``.
"""

from __future__ import annotations

import functools
import math
from typing import Literal

from pydantic import Field, model_validator

from cranksim.params.fields import Section, q
from cranksim.params.sections_electrical import Battery, Cable, Gear, Pinion, Solenoid, Starter
from cranksim.params.sections_engine import Engine, Oil
from cranksim.params.sections_run import Simulation, Start
from cranksim.params.sections_thermal import StarterThermal

__all__ = [
    "SECTIONS",
    "Battery",
    "Cable",
    "Conditions",
    "Engine",
    "Gear",
    "Meta",
    "Models",
    "Oil",
    "ParameterSet",
    "Pinion",
    "Section",
    "Simulation",
    "Solenoid",
    "Start",
    "Starter",
    "StarterThermal",
    "element_bounds",
    "field_bounds",
    "field_typical",
    "field_unit",
    "q",
]


class Meta(Section):
    name: str = Field(description="Name of the parameter set (its source)")
    description: str = Field("", description="What this set describes")


class Models(Section):
    """Submodels chosen by name (never guessed from which parameters are present)."""

    battery: Literal["thesis", "bench", "stiff", "thevenin_rc"] = Field(
        "thesis",
        description="thesis: U0 behind Ri(T) (Arrhenius), thesis 2.3.1; bench: U0 behind a "
        "linear-in-T resistance (supplier test bench); stiff: ideal source, no Ri (the thesis "
        "drove its model with the measured battery voltage, 5.3.1); thevenin_rc: OCV(SoC) "
        "behind R0(T, SoC) and one R1-C1 branch (3.9 future work)",
    )
    starter: Literal["thesis", "flux_concentration"] = Field(
        "thesis",
        description="thesis: PMDC whose Kt = Ke takes its no-load value running free and its "
        "load value when loaded (3.7.3); flux_concentration: Kt = Ke rises smoothly with the "
        "armature current from the no-load to the load value (3.4.3, 3.9)",
    )
    brushes: Literal["resistance", "diode"] = Field(
        "resistance",
        description="resistance: a constant brush resistance (3.7.7.4); diode: a diode-like "
        "drop u_knee tanh(I/i_knee) plus the resistance (3.9)",
    )
    core_losses: Literal["damping", "hysteresis_eddy"] = Field(
        "damping",
        description="damping: one viscous term d w for core and mechanical losses (3.7.7.2); "
        "hysteresis_eddy: core losses split by (3.15)/(3.16) into a constant hysteresis "
        "torque and an eddy damping, d then being the mechanical part only",
    )
    engine: Literal["crank_angle", "inertia"] = Field(
        "crank_angle",
        description="crank_angle: cylinder-by-cylinder, crank-angle resolved (4.4); inertia: "
        "the engine's rotating inertia alone, loaded only by an external load torque "
        "(bench and machine checks)",
    )
    friction: Literal["components", "thesis", "pnh", "sandoval_heywood", "map"] = Field(
        "components",
        description="components: cylinder by cylinder, ring-by-ring Stribeck rings, mixed "
        "skirt, loaded bearings with film temperatures and a shear-thinning oil, cam/follower "
        "boundary friction, gerotor pump (docs/engine_friction_sources.md 8); thesis: the "
        "thesis's laws (4.12-4.22, bulk viscosity); pnh, sandoval_heywood: the published global "
        "FMEP (SAE 890836, 2003-01-0725) spread over the crank angle with the components' "
        "shape; map: a measured motoring FMEP table (engine.friction_map_file), spread the same "
        "way",
    )
    cylinder_gas: Literal["polytrope", "first_law"] = Field(
        "polytrope",
        description="polytrope: one reversible polytrope IVC..EVO (4.9-4.11); first_law: "
        "trapped mass and temperature per cylinder with wall heat transfer, blow-by and a "
        "crevice (beyond the thesis: Heywood ch. 12, Gatowski et al. 1984)",
    )
    ignition_delay: Literal["wolfer", "assanis", "hardenberg_hase"] = Field(
        "wolfer",
        description="ignition-delay correlation of the Livengood-Wu integral of the first_law "
        "gas: Wolfer 1938 (the only one fitted at cold-start states, 590-782 K), Assanis et "
        "al. 2003, Hardenberg-Hase 1979 (Heywood eq 10.37)",
    )
    heat_transfer: Literal["none", "hohenberg", "woschni", "annand"] = Field(
        "hohenberg",
        description="wall heat transfer of the first_law gas: Hohenberg 1979 (SAE 790825), "
        "Woschni 1967 (SAE 670931) without its combustion term, Annand 1963, or none",
    )


class Conditions(Section):
    temperature: float = q("K", 223.15, 383.15, "Ambient temperature of battery, cable, starter")
    oil_temperature: float | None = q(
        "K", 223.15, 383.15, "Oil temperature; defaults to the ambient temperature", None
    )
    ambient_pressure: float = q("Pa", 5e4, 1.2e5, "Atmospheric pressure", 101325.0)
    initial_crank_angle: float = q(
        "rad", 0.0, 4 * math.pi, "Crank angle of cylinder 1 from its gas-exchange TDC at rest", 0.0
    )
    wall_temperature: float | None = q(
        "K", 223.15, 383.15, "Cylinder wall temperature; defaults to the oil temperature", None
    )
    intake_temperature: float | None = q(
        "K", 223.15, 423.15, "Intake air temperature at IVC; defaults to the ambient", None
    )
    engine_temperature: float | None = q(
        "K",
        223.15,
        383.15,
        "Engine block at the starter's flange (the thermal network's boundary); defaults to "
        "the ambient (a cold-soaked engine)",
        None,
    )


class ParameterSet(Section):
    meta: Meta
    models: Models = Field(default_factory=Models)
    conditions: Conditions
    battery: Battery
    cable: Cable
    starter: Starter
    solenoid: Solenoid
    pinion: Pinion = Field(default_factory=Pinion)
    start: Start = Field(default_factory=Start)
    gear: Gear
    engine: Engine | None = None
    oil: Oil | None = None
    simulation: Simulation = Field(default_factory=Simulation)
    starter_thermal: StarterThermal = Field(default_factory=StarterThermal)

    @model_validator(mode="after")
    def _combined(self) -> ParameterSet:
        if (self.engine is None) != (self.oil is None):
            raise ValueError("engine and oil sections go together: give both or neither")
        if self.simulation.time_step > self.simulation.duration / 10:
            raise ValueError(
                f"simulation.time_step = {self.simulation.time_step} s must be at most "
                f"duration/10 = {self.simulation.duration / 10} s"
            )
        travel = self.solenoid.lever_ratio * self.solenoid.plunger_travel
        needed = self.pinion.face_travel + self.pinion.mesh_depth
        if travel < needed:
            raise ValueError(
                f"solenoid.lever_ratio x solenoid.plunger_travel = {travel:.6g} m of pinion "
                f"travel must reach pinion.face_travel + pinion.mesh_depth = {needed:.6g} m "
                "(else the pinion never meshes)"
            )
        return self


SECTIONS: dict[str, type[Section]] = {
    "meta": Meta,
    "models": Models,
    "conditions": Conditions,
    "battery": Battery,
    "cable": Cable,
    "starter": Starter,
    "solenoid": Solenoid,
    "pinion": Pinion,
    "start": Start,
    "gear": Gear,
    "engine": Engine,
    "oil": Oil,
    "simulation": Simulation,
    "starter_thermal": StarterThermal,
}


def field_unit(section: str, key: str) -> str:
    """The SI unit of ``section.key`` ('' when the field has none)."""
    f = SECTIONS[section].model_fields[key]
    extra = f.json_schema_extra if isinstance(f.json_schema_extra, dict) else {}
    unit = extra.get("unit", "")
    if not unit and f.description and f.description.endswith("]"):
        unit = f.description.rsplit("[", 1)[-1].rstrip("]")
    return str(unit)


def field_bounds(section: str, key: str) -> tuple[float | None, float | None, bool]:
    """(lower, upper, lower_is_strict) bounds of ``section.key``."""
    f = SECTIONS[section].model_fields[key]
    lo = hi = None
    strict = False
    for m in f.metadata:
        if getattr(m, "ge", None) is not None:
            lo = m.ge
        if getattr(m, "gt", None) is not None:
            lo, strict = m.gt, True
        if getattr(m, "le", None) is not None:
            hi = m.le
    return lo, hi, strict


@functools.cache
def field_typical(section: str, key: str) -> tuple[tuple[float, float], str] | None:
    """((lower, upper), source) of the typical range of ``section.key``, None if it has none
    (the schema does not change in a process: cached)."""
    f = SECTIONS[section].model_fields[key]
    extra = f.json_schema_extra if isinstance(f.json_schema_extra, dict) else {}
    typical = extra.get("typical")
    if typical is None:
        return None
    return (float(typical[0]), float(typical[1])), str(extra.get("typical_source", ""))


def element_bounds(section: str, key: str) -> tuple[float | None, float | None]:
    """(lower, upper) bounds of each element of the list field ``section.key``."""
    f = SECTIONS[section].model_fields[key]
    args = getattr(f.annotation, "__args__", ())
    lo = hi = None
    for m in getattr(args[0], "__metadata__", ()) if args else ():
        for c in getattr(m, "metadata", [m]):
            if getattr(c, "ge", None) is not None:
                lo = c.ge
            if getattr(c, "le", None) is not None:
                hi = c.le
    return lo, hi
