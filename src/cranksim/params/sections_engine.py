"""Parameter sections of the engine: its geometry and losses (thesis chapter 4) and the oil."""

from __future__ import annotations

import math
from typing import Annotated

from pydantic import Field, model_validator

from cranksim.params.fields import (
    PressureFactor,
    RingTension,
    RingWidth,
    Section,
    ValveCoefficient,
    ValveEvent,
    q,
)

#: smallest rod length over (crank radius + |pin offset|) the model accepts
MIN_ROD_RATIO = 1.5


class Engine(Section):
    cylinders: int = Field(ge=1, le=16, description="Number of cylinders")
    firing_order: list[Annotated[int, Field(ge=1, le=16)]] = Field(
        description="Firing order, cylinder numbers from 1"
    )
    bore: float = q("m", 0.03, 0.3, "Piston bore d")
    stroke: float = q("m", 0.03, 0.3, "Stroke (2 r for zero pin offset)")
    rod_length: float = q("m", 0.05, 0.6, "Connecting-rod length L (centre to centre)")
    pin_offset: float = q(
        "m", 0.0, 0.005, "Piston pin offset delta (4.4), towards the thrust side", 0.0
    )
    compression_ratio: float = q("-", 1.0, 30.0, "Geometric compression ratio", strict_lo=True)
    ivc: float = q("rad", 0.0, 4 * math.pi, "Intake valve closing, from gas-exchange TDC")
    evo: float = q("rad", 0.0, 4 * math.pi, "Exhaust valve opening, from gas-exchange TDC")
    polytropic_index: float = q("-", 1.0, 1.67, "Polytropic index kappa (4.9)")
    # hard lower bound: 1e-3 kg m^2 is below any engine with a flywheel (a small single-cylinder
    # engine has 0.005-0.02, car engines 0.1-0.5 [L]); below it the engine's own inertia
    # vanishes beside the reciprocating masses' and the fixed step cannot resolve the crank
    inertia: float = q(
        "kg m^2",
        1e-3,
        10.0,
        "Rotating inertia at the crank (crank, flywheel, damper); at least 1e-3 kg m^2",
        typical=(0.05, 2.0),
        typical_source="car and truck engines with flywheel and damper [L]",
    )
    reciprocating_mass: float = q("kg", 0.0, 20.0, "Piston, rings, pin, rod small end (4.2)")
    ring_tensions: list[RingTension] = Field(description="Static tangential force of each ring [N]")
    ring_widths: list[RingWidth] = Field(description="Axial width (height) of each ring [m]")
    ring_pressure_factors: list[PressureFactor] = Field(
        description="Fraction a_i of the gas pressure acting behind each ring [-] (4.12)"
    )
    ring_boundary_coefficient: float = q("-", 0.0, 0.5, "Mixed-regime coefficient c1 (4.14)")
    ring_mixed_window: float = q("-", 0.0, 0.5, "Mixed window half width / pi about TDC/BDC")
    skirt_length: float = q("m", 0.0, 0.2, "Piston skirt length Ls (4.17)")
    skirt_clearance: float = q("m", 1e-6, 1e-3, "Skirt oil clearance Oc (4.17)")
    main_bearings: int = Field(ge=0, le=20, description="Number of main bearings")
    main_bearing_diameter: float = q("m", 0.01, 0.3, "Main journal diameter")
    main_bearing_length: float = q("m", 0.001, 0.2, "Main bearing width")
    main_bearing_clearance: float = q("m", 1e-6, 5e-4, "Main bearing radial clearance")
    big_end_diameter: float = q("m", 0.01, 0.3, "Big-end (crank pin) diameter")
    big_end_length: float = q("m", 0.001, 0.2, "Big-end bearing width")
    big_end_clearance: float = q("m", 1e-6, 5e-4, "Big-end radial clearance")
    cam_bearings: int = Field(ge=0, le=40, description="Number of camshaft bearings (all shafts)")
    cam_bearing_diameter: float = q("m", 0.01, 0.2, "Cam journal diameter")
    cam_bearing_length: float = q("m", 0.001, 0.1, "Cam bearing width")
    cam_bearing_clearance: float = q("m", 1e-6, 5e-4, "Cam bearing radial clearance")
    valve_events: list[ValveEvent] = Field(
        description="Opening crank angle of each valve event of one cylinder, from its "
        "gas-exchange TDC [rad] (one intake and one exhaust event)"
    )
    valves_per_event: int = Field(ge=0, le=4, description="Valves actuated by each event")
    valve_duration: float = q("rad", 0.1, math.pi, "Cam-angle duration of one valve event")
    valve_torque_coefficients: list[ValveCoefficient] = Field(
        description="5th-degree polynomial c0..c5 of the cam torque of one valve in the "
        "normalised event angle x in [0, 1] [N m]"
    )
    oil_pump_coefficient: float = q("N m/Pa^0.5", 0.0, 10.0, "Oil-pump coefficient (4.21)")
    oil_pump_torque_max: float = q("N m", 0.0, 50.0, "Oil-pump torque at relief pressure")
    scale_compression: float = q("-", 0.0, 10.0, "Scale factor on compression torque", 1.0)
    scale_reciprocating: float = q("-", 0.0, 10.0, "Scale factor on reciprocating mass", 1.0)
    scale_rings: float = q("-", 0.0, 10.0, "Scale factor on ring friction", 1.0)
    scale_skirt: float = q("-", 0.0, 10.0, "Scale factor on skirt friction", 1.0)
    scale_bearings: float = q("-", 0.0, 10.0, "Scale factor on bearing friction", 1.0)
    scale_valvetrain: float = q("-", 0.0, 10.0, "Scale factor on valve-train torque", 1.0)
    scale_oil_pump: float = q("-", 0.0, 10.0, "Scale factor on oil-pump torque", 1.0)
    constant_drag_torque: float = q(
        "N m", 0.0, 1000.0, "Extra constant friction torque at the crank (tests, studies)", 0.0
    )
    timing_drive_torque: float = q(
        "N m", 0.0, 100.0, "Constant (Coulomb) torque of the timing-drive accessories", 0.0
    )
    timing_drive_viscous: float = q(
        "m^3", 0.0, 1.0, "Viscous coefficient k_v of the timing-drive accessories (k_v mu w)", 0.0
    )
    # ---- friction, models.friction = "components" (docs/engine_friction_sources.md 8) ------
    # rings: ring by ring, Stribeck in the duty parameter (ring_boundary_coefficient is f_b)
    ring_hydro_coefficient: float = q(
        "-", 0.1, 20.0, "Coefficient c_h of the ring's full-film law f = c_h sqrt(mu U / W)", 1.0
    )
    film_transition_ratio: float = q(
        "-", 0.5, 5.0, "Film ratio Lambda_t = h/sigma where the boundary share of rings and skirt "
        "is 1/e", 2.0,
    )  # fmt: skip
    ring_roughness: float = q("m", 1e-8, 5e-6, "Composite rms roughness of ring face and liner",
                              0.22e-6)  # fmt: skip
    ring_wetted_lengths: list[RingWidth] | None = Field(
        None,
        description="Axial length of each ring's face that carries the film (the rails of an "
        "oil-control ring) [m]; default the ring widths",
    )
    # skirt: the side-force film on the thrust face, boundary share below Lambda_t
    skirt_roughness: float = q("m", 1e-8, 2e-5, "Composite rms roughness of skirt and liner",
                               1.0e-6)  # fmt: skip
    skirt_boundary_coefficient: float = q("-", 0.0, 0.5, "Boundary coefficient, skirt on liner",
                                          0.1)  # fmt: skip
    # bearings: short-bearing eccentricity under the rod load, Greenwood-Tripp asperities
    bearing_roughness: float = q("m", 1e-8, 5e-6, "Composite rms roughness of journal and shell",
                                 0.45e-6)  # fmt: skip
    bearing_boundary_coefficient: float = q("-", 0.0, 0.5, "Boundary coefficient of the bearing "
                                            "asperity contacts", 0.1)  # fmt: skip
    asperity_roughness_parameter: float = q(
        "-",
        0.0,
        0.2,
        "Greenwood-Tripp zeta kappa sigma (asperity density x tip radius x rms)",
        0.04,
    )
    asperity_slope_ratio: float = q("-", 1e-5, 0.1, "Greenwood-Tripp sigma / kappa", 1e-3)
    bearing_contact_modulus: float = q("Pa", 1e9, 3e11, "Reduced modulus E* of journal and shell "
                                       "lining", 5.87e10)  # fmt: skip
    # film temperature nodes (lumped: film + the metal layer that follows it)
    bearing_shell_thickness: float = q("m", 1e-4, 1e-2, "Bearing shell wall thickness", 1.8e-3)
    bearing_shell_conductivity: float = q("W/(m K)", 1.0, 400.0, "Thermal conductivity of the "
                                          "shell", 45.0)  # fmt: skip
    bearing_back_contact_conductance: float = q(
        "W/(m^2 K)", 10.0, 1e7, "Contact conductance of the shell back to the housing", 1.0e4
    )
    bearing_film_layer: float = q("m", 1e-4, 3e-2, "Metal thickness that follows a bearing film "
                                  "(shell + journal surface layer)", 3.8e-3)  # fmt: skip
    metal_volumetric_heat_capacity: float = q("J/(m^3 K)", 1e5, 1e7, "rho c of the bearing "
                                              "metal", 3.6e6)  # fmt: skip
    piston_heat_capacity: float = q("J/K", 1.0, 1e5, "Heat capacity of one piston (skirt film "
                                    "node)", 405.0)  # fmt: skip
    piston_conductance: float = q("W/K", 0.0, 1e4, "Conductance from a piston to the liner and "
                                  "the oil", 20.0)  # fmt: skip
    # valve train: cam on a flat (bucket) follower at the spring load
    cam_follower_coefficient: float = q("-", 0.0, 0.5, "Cam/follower friction coefficient "
                                        "(boundary/mixed)", 0.1)  # fmt: skip
    cam_base_load: float = q("N", 0.0, 2000.0, "Follower load on the base circle (a lash "
                             "adjuster's spring; 0 with mechanical clearance)", 0.0)  # fmt: skip
    valve_spring_preload: float = q("N", 1.0, 5000.0, "Installed valve-spring force", 200.0)
    valve_spring_rate: float = q("N/m", 0.0, 1e6, "Valve-spring rate", 25e3)
    valve_lift: float = q("m", 1e-3, 0.03, "Maximum valve lift at the cam", 8e-3)
    cam_base_radius: float = q("m", 0.005, 0.05, "Cam base-circle radius", 0.018)
    # oil pump: hydraulic power at the gallery pressure (relief-capped) + gerotor drag
    oil_pump_displacement: float = q("m^3", 0.0, 1e-4, "Oil-pump displacement per pump revolution",
                                     12e-6)  # fmt: skip
    oil_pump_drive_ratio: float = q("-", 0.1, 3.0, "Oil-pump speed over crank speed", 1.0)
    oil_pump_volumetric_efficiency: float = q("-", 0.1, 1.0, "Delivered over geometric flow", 0.9)
    oil_pump_mechanical_efficiency: float = q("-", 0.1, 1.0, "Hydraulic-mechanical efficiency",
                                              0.8)  # fmt: skip
    oil_circuit_resistance: float = q("1/m^3", 1e6, 1e14, "Laminar resistance of the oil circuit "
                                      "per unit viscosity (p = R mu Q)", 9e10)  # fmt: skip
    oil_pump_relief_pressure: float = q("Pa", 1e4, 2e6, "Relief-valve opening pressure", 0.48e6)
    gerotor_outer_radius: float = q("m", 0.005, 0.1, "Outer radius of the gerotor's outer rotor",
                                    0.0435)  # fmt: skip
    gerotor_face_inner_radius: float = q("m", 0.0, 0.1, "Inner radius of the rotor faces", 0.025)
    gerotor_width: float = q("m", 0.001, 0.1, "Gerotor rotor width", 0.0155)
    gerotor_radial_clearance: float = q("m", 1e-6, 1e-3, "Outer rotor to housing radial "
                                        "clearance", 0.165e-3)  # fmt: skip
    gerotor_axial_clearance: float = q("m", 1e-6, 1e-3, "Rotor face to cover clearance per side",
                                       0.0575e-3)  # fmt: skip
    gerotor_speed_ratio: float = q("-", 0.5, 1.0, "Outer over inner rotor speed z_i / z_o", 0.9)
    pump_rotor_heat_capacity: float = q("J/K", 1.0, 1e4, "Heat capacity of the pump rotors (pump "
                                        "film node)", 184.0)  # fmt: skip
    # ---- models.friction = "pnh" | "sandoval_heywood": the valve-train constants ----------
    valvetrain_flat_follower_constant: float = q(
        "-", 0.0, 1000.0, "c_ff of the PNH valve-train terms (Sandoval Table 4.2)", 133.0
    )
    valvetrain_roller_follower_constant: float = q("-", 0.0, 1.0, "c_rf (Sandoval Table 4.2)", 0.0)
    valvetrain_oscillating_hydro_constant: float = q("-", 0.0, 10.0, "c_oh (Sandoval Table 4.2)",
                                                     0.5)  # fmt: skip
    valvetrain_oscillating_mixed_constant: float = q("-", 0.0, 100.0, "c_om (Sandoval Table 4.2)",
                                                     10.7)  # fmt: skip
    # ---- models.friction = "map": a measured motoring FMEP table -----------------------------
    friction_map_file: str | None = Field(
        None,
        description="CSV of measured motoring FMEP: columns speed_rpm, oil_temperature_C, "
        "fmep_kPa on a full grid (relative paths from the parameter file)",
    )
    # cylinder gas (models.cylinder_gas = "first_law")
    blowby_area: float = q("m^2", 0.0, 1e-4, "Ring-pack leak area per cylinder", 0.0)
    blowby_area_factors: list[Annotated[float, Field(ge=0.0, le=1000.0)]] | None = Field(
        None,
        description="Factor on blowby_area per cylinder (cylinder 1 first; a worn cylinder > 1); "
        "default 1 for every cylinder",
    )
    blowby_discharge_coefficient: float = q(
        "-", 0.0, 1.0, "Discharge coefficient of the ring-pack leak", 0.7
    )
    crevice_volume: float = q("m^3", 0.0, 1e-4, "Crevice volume per cylinder (ring pack)", 0.0)
    piston_area_factor: float = q(
        "-", 1.0, 3.0, "Piston crown area over the bore area (DI bowl 1.3-1.5)", 1.0
    )
    head_area_factor: float = q("-", 0.5, 3.0, "Head area over the bore area", 1.0)
    squish_clearance: float = q("m", 0.0, 5e-3, "Piston-to-head clearance at TDC", 0.0)
    heat_transfer_multiplier: float = q(
        "-", 0.0, 10.0, "Factor on the wall heat-transfer coefficient", 1.0
    )
    woschni_c1: float = q("-", 0.0, 10.0, "Woschni velocity coefficient, valves closed", 2.28)
    woschni_swirl_velocity: float = q("m/s", 0.0, 100.0, "Woschni swirl velocity c_u", 0.0)
    woschni_swirl_coefficient: float = q("-", 0.0, 1.0, "Woschni swirl coefficient", 0.308)
    annand_a: float = q("-", 0.1, 1.5, "Annand Nusselt constant a (0.35-0.8)", 0.49)
    annand_b: float = q("-", 0.5, 1.0, "Annand Reynolds exponent b", 0.7)
    # ignition of the motored charge (the Livengood-Wu integral; a start criterion)
    injection_advance: float = q(
        "rad", 0.0, 1.0, "Start of injection before compression TDC (cranking)", 0.0873
    )
    ignition_window: float = q(
        "rad", 0.0, 2.0, "End of the ignition window after compression TDC", 0.349
    )
    cetane_number: float = q("-", 30.0, 80.0, "Cetane number of the fuel (Hardenberg-Hase)", 51.0)
    start_equivalence_ratio: float = q(
        "-", 0.05, 2.0, "Fuel-air equivalence ratio at start (Assanis)", 0.5
    )

    @model_validator(mode="after")
    def _physical(self) -> Engine:
        problems = []
        r = self.stroke / 2.0
        # rod-to-crank ratios of engines are 2.8-4.5 [L]; below 1.5 the piston lever G grows
        # without bound near the dead centres and no fixed step resolves the crank train
        shortest = MIN_ROD_RATIO * (r + abs(self.pin_offset))
        if self.rod_length < shortest:
            problems.append(
                f"rod_length = {self.rod_length} m must be at least {MIN_ROD_RATIO} x (the crank "
                f"radius stroke/2 + |pin_offset|) = {shortest:.6g} m (engines have "
                "rod-to-crank ratios of 2.8-4.5)"
            )
        if self.ivc >= self.evo:
            problems.append(
                f"ivc = {self.ivc} rad must come before evo = {self.evo} rad "
                "(intake closes before exhaust opens)"
            )
        if sorted(self.firing_order) != list(range(1, self.cylinders + 1)):
            problems.append(
                f"firing_order = {self.firing_order} must list each cylinder "
                f"1..{self.cylinders} once"
            )
        if self.blowby_area_factors is not None and len(self.blowby_area_factors) != self.cylinders:
            problems.append(
                f"blowby_area_factors has {len(self.blowby_area_factors)} values: give one per "
                f"cylinder ({self.cylinders})"
            )
        n = len(self.ring_tensions)
        if not (len(self.ring_widths) == n == len(self.ring_pressure_factors)) or n == 0:
            problems.append(
                "ring_tensions, ring_widths and ring_pressure_factors must be non-empty lists "
                f"of the same length (got {n}, {len(self.ring_widths)}, "
                f"{len(self.ring_pressure_factors)})"
            )
        wet = self.ring_wetted_lengths
        if wet is not None and len(wet) != n:
            problems.append(f"ring_wetted_lengths has {len(wet)} values: give one per ring ({n})")
        if wet is not None and any(v <= 0 for v in wet):
            problems.append("ring_wetted_lengths must be > 0")
        if any(v < 0 for v in self.ring_tensions + self.ring_widths):
            problems.append("ring_tensions and ring_widths must be >= 0")
        if any(not 0.0 <= v <= 1.0 for v in self.ring_pressure_factors):
            problems.append("ring_pressure_factors must lie in [0, 1]")
        if len(self.valve_torque_coefficients) != 6:
            problems.append(
                f"valve_torque_coefficients must have 6 values c0..c5 "
                f"(got {len(self.valve_torque_coefficients)})"
            )
        if problems:
            raise ValueError("; ".join(problems))
        return self


class Oil(Section):
    vogel_a: float = q(
        "Pa s", 0.0, 1.0, "Vogel law mu = a exp(b / (T - t_inf)), eq (4.22)", strict_lo=True
    )
    vogel_b: float = q("K", 100.0, 5000.0, "Vogel constant b")
    vogel_t_inf: float = q("K", 0.0, 220.0, "Vogel constant t_inf (= 273.15 K - C of the thesis)")
    # shear thinning of a multigrade oil (Cross law from the grade's HTHS), models.friction =
    # "components" (docs/engine_friction_sources.md 8.2)
    hths: float = q("Pa s", 1e-3, 1e-2, "High-temperature high-shear viscosity at 150 C and "
                    "1e6 1/s (SAE J300: >= 2.9 mPa s for xW-30)", 2.9e-3)  # fmt: skip
    cross_ratio: float = q("-", 0.1, 1.0, "Cross law mu_inf / mu_0 (the base-oil plateau)", 0.7)
    cross_exponent: float = q("-", 0.2, 2.0, "Cross law exponent m", 1.0)
    volumetric_heat_capacity: float = q("J/(m^3 K)", 5e5, 3e6, "rho c of the oil", 1.7e6)
