"""Parameter sections of the electrical side and the starter: battery, cable, starter motor,
solenoid, pinion, gear (thesis chapters 2 and 3)."""

from __future__ import annotations

from pydantic import Field, model_validator

from cranksim.params.fields import (
    BATTERIES,
    CABLES,
    KT,
    STARTERS,
    Section,
    q,
)


class Battery(Section):
    u0_ref: float = q(
        "V",
        0.0,
        1000.0,
        "Steady-state (source) voltage U0 at t_ref, eq (2.2)",
        typical=(6.0, 30.0),
        typical_source=BATTERIES,
    )
    u0_temperature_coefficient: float = q("V/K", -0.1, 0.1, "dU0/dT", 0.0)
    t_ref: float = q("K", 223.15, 383.15, "Reference temperature of u0_ref and r_internal_ref")
    # hard 0.1 Ohm kept: studies (sweep) rely on it refusing 5 Ohm (tests/studies/test_sweep)
    r_internal_ref: float = q("Ohm", 0.0, 0.1, "Internal resistance Ri at t_ref, eq (2.1)")
    activation_energy: float = q(
        "J/mol", 0.0, 1e5, "Arrhenius activation energy of Ri(T) (model 'thesis')", 0.0
    )
    r_temperature_coefficient: float = q(
        "1/K", -0.1, 0.1, "Linear temperature coefficient of Ri (model 'bench')", 0.0
    )
    capacity: float = q("A h", 1.0, 1000.0, "Rated capacity (model 'thevenin_rc')", 80.0)
    state_of_charge: float = q("-", 0.05, 1.0, "Initial state of charge (thevenin_rc)", 1.0)
    ocv_empty: float = q("V", 0.0, 30.0, "Open-circuit voltage nearly empty (thevenin_rc)", 11.89)
    ocv_full: float = q("V", 0.0, 30.0, "Open-circuit voltage full (thevenin_rc)", 12.65)
    r_soc_coefficient: float = q(
        "-", 0.0, 10.0, "Rise of R0 and R1 towards low state of charge (thevenin_rc)", 0.5
    )
    r1_ref: float = q("Ohm", 0.0, 0.1, "Polarisation resistance R1 at t_ref (thevenin_rc)", 0.0)
    c1: float = q("F", 1e-3, 1e7, "Polarisation capacitance C1 (thevenin_rc)", 2000.0)
    # across attempts (issue 22): the plates and electrolyte as one thermal node
    lead_mass: float = q(
        "kg", 0.0, 100.0, "Grids and active material (thermal node)", 14.0, strict_lo=True
    )
    electrolyte_mass: float = q("kg", 0.0, 100.0, "Sulphuric-acid electrolyte", 5.0)
    lead_specific_heat: float = q(
        "J/(kg K)", 100.0, 400.0, "Mean specific heat of grids and active material", 185.0
    )
    electrolyte_specific_heat: float = q(
        "J/(kg K)", 1000.0, 4500.0, "Specific heat of the electrolyte", 3000.0
    )
    ambient_conductance: float = q(
        "W/K", 0.0, 100.0, "Plates and electrolyte to the ambient air, through the case", 1.7,
        strict_lo=True,
    )  # fmt: skip


class Cable(Section):
    r_nom: float = q(
        "Ohm",
        0.0,
        100.0,
        "Power cable resistance at t_nom, eq (2.4)",
        typical=(0.0, 0.1),
        typical_source=CABLES,
    )
    t_nom: float = q("K", 223.15, 383.15, "Reference temperature of r_nom (thesis: 27 C)")
    alpha: float = q("1/K", 0.0, 0.01, "Temperature coefficient (copper 0.0039), eq (2.4)")


class Starter(Section):
    kt_load_ref: float = q(
        "N m/A",
        0.0,
        100.0,
        "Kt = Ke under load at kt_t_ref",
        strict_lo=True,
        typical=KT,
        typical_source=STARTERS,
    )
    kt_no_load_ref: float = q(
        "N m/A",
        0.0,
        100.0,
        "Kt = Ke at no load at kt_t_ref (flux concentration)",
        strict_lo=True,
        typical=KT,
        typical_source=STARTERS,
    )
    kt_t_ref: float = q("K", 223.15, 383.15, "Reference temperature of the Kt values")
    kt_temperature_coefficient: float = q("1/K", 0.0, 0.01, "Kt(T) law (3.13): 0.002 /K")
    ra_ref: float = q(
        "Ohm",
        0.0,
        1000.0,
        "Armature resistance at ra_t_ref, eq (3.17)",
        strict_lo=True,
        typical=(1e-5, 0.1),
        typical_source=STARTERS,
    )
    ra_t_ref: float = q("K", 223.15, 383.15, "Reference temperature of ra_ref")
    ra_alpha: float = q("1/K", 0.0, 0.01, "Temperature coefficient of Ra (copper 0.0039)")
    r_brush: float = q(
        "Ohm",
        0.0,
        1000.0,
        "Brush + connector resistance (3.7.7.4)",
        typical=(0.0, 0.1),
        typical_source=STARTERS,
    )
    # hard 0.1 Ohm kept: calibration bounds rely on it (tests/studies/test_calibrate)
    r_stray_ref: float = q("Ohm", 0.0, 0.1, "Stray-load loss resistance Rsll at r_stray_t_ref")
    r_stray_t_ref: float = q("K", 223.15, 383.15, "Reference temperature of r_stray_ref")
    r_stray_temperature_coefficient: float = q(
        "1/K", -0.05, 0.05, "Linear temperature coefficient of Rsll (3.7.7.5)", 0.0
    )
    inductance: float = q(
        "H",
        0.0,
        10.0,
        "Armature inductance La",
        strict_lo=True,
        typical=(1e-6, 1e-3),
        typical_source=STARTERS,
    )
    inertia: float = q(
        "kg m^2",
        0.0,
        1000.0,
        "Motor rotor inertia J at the motor shaft",
        strict_lo=True,
        typical=(1e-5, 0.1),
        typical_source=STARTERS,
    )
    damping: float = q(
        "N m s/rad",
        0.0,
        100.0,
        "Viscous damping d at the motor shaft (3.12)",
        typical=(0.0, 0.1),
        typical_source=STARTERS,
    )
    static_friction: float = q(
        "N m",
        0.0,
        1000.0,
        "Static friction Sft at the motor shaft (3.12)",
        typical=(0.0, 10.0),
        typical_source=STARTERS,
    )
    friction_smooth_speed: float = q(
        "rad/s", 1e-3, 100.0, "Regularisation speed of the static friction sign law", 1.0
    )
    flux_current: float = q(
        "A", 1.0, 5000.0, "Half-change current of Kt(I) (starter 'flux_concentration')", 300.0
    )
    brush_knee_voltage: float = q("V", 0.0, 5.0, "Saturated brush drop (brushes 'diode')", 0.0)
    brush_knee_current: float = q("A", 0.1, 1000.0, "Knee current of the brush drop", 20.0)
    hysteresis_torque: float = q(
        "N m", 0.0, 5.0, "Hysteresis torque (core_losses 'hysteresis_eddy'), (3.15)", 0.0
    )
    eddy_damping: float = q(
        "N m s/rad",
        0.0,
        0.1,
        "Eddy-current damping (core_losses 'hysteresis_eddy'), (3.16)",
        0.0,
    )
    loss_t_ref: float = q("K", 223.15, 383.15, "Reference temperature of the loss torques", 293.15)
    loss_temperature_coefficient: float = q(
        "1/K",
        -0.05,
        0.05,
        "Linear law of the motor loss torques (d, Sft, hysteresis, eddy): x (1 - c (T - "
        "loss_t_ref)); positive: more loss in the cold",
        0.0,
    )
    fitted_t_min: float | None = q(
        "K",
        223.15,
        383.15,
        "Lowest temperature of the data the starter's temperature laws were fitted to "
        "(calibrated sets); outside fitted_t_min..fitted_t_max every output warns",
        None,
    )
    fitted_t_max: float | None = q(
        "K",
        223.15,
        383.15,
        "Highest temperature of the data the temperature laws were fitted to",
        None,
    )

    @model_validator(mode="after")
    def _fitted_range(self) -> Starter:
        lo, hi = self.fitted_t_min, self.fitted_t_max
        if (lo is None) != (hi is None) or (lo is not None and hi is not None and lo > hi):
            raise ValueError(
                f"fitted_t_min = {lo} K and fitted_t_max = {hi} K: give both, min <= max"
            )
        return self


SOLENOID_DESIGN = (
    "[L] car starter solenoid design estimate, docs/start_physics_sources.md section 1"
)


class Solenoid(Section):
    """The starter switch (thesis 3.5.2, 3.7.4): hold-in winding across the supply, pull-in
    winding in series with the motor, plunger on a reluctance-model magnetic circuit. Only
    ``hold_in_resistance`` enters a cranking run (``simulate``); the rest describes the
    pull-in of a whole start (``simulate_start``)."""

    enabled: bool = Field(True, description="Hold-in winding across the starter terminals")
    hold_in_resistance: float = q("Ohm", 0.01, 1000.0, "Hold-in winding resistance (3.7.4)")
    pull_in_resistance: float = q(
        "Ohm", 0.01, 100.0, "Pull-in winding resistance (in series with the motor)", 0.306
    )
    winding_t_ref: float = q(
        "K", 223.15, 383.15, "Temperature of the two winding resistances", 293.15
    )
    winding_alpha: float = q(
        "1/K", 0.0, 0.01, "Temperature coefficient of the (copper) windings", 0.00393
    )
    control_resistance: float = q(
        "Ohm",
        0.0,
        1.0,
        "Battery to terminal 50: start relay and control wire (carries the pull-in current)",
        0.02,
    )
    pull_in_turns: float = q("-", 1.0, 5000.0, "Pull-in winding turns", 200.0)
    hold_in_turns: float = q("-", 1.0, 5000.0, "Hold-in winding turns", 200.0)
    plunger_travel: float = q(
        "m", 0.001, 0.05, "Plunger travel from rest to the stop (= working air gap at rest)", 0.010
    )
    residual_gap: float = q("m", 0.0, 0.005, "Non-magnetic gap left at the stop", 3.0e-4)
    pole_area: float = q("m^2", 1e-5, 1e-2, "Pole face (plunger) area", 3.1416e-4)
    iron_reluctance: float = q("1/H", 0.0, 1e8, "Reluctance of the iron path", 3.04e5)
    return_spring_stiffness: float = q("N/m", 0.0, 1e5, "Plunger return spring rate", 2000.0)
    return_spring_preload: float = q(
        "m", 0.0, 0.05, "Pre-compression of the return spring at rest", 0.0075
    )
    plunger_mass: float = q("kg", 0.001, 1.0, "Plunger mass", 0.06, strict_lo=True)
    drive_mass: float = q(
        "kg", 0.0, 5.0, "Mass moved by the lever: pinion, clutch, driver, spring", 0.25
    )
    lever_ratio: float = q("-", 0.1, 5.0, "Pinion travel / plunger travel of the lever", 1.3)


class Pinion(Section):
    """Pinion engagement (thesis 3.5.2): helical spline, tooth-on-tooth abutment, meshing
    spring (:mod:`cranksim.physics.pinion`). Used by ``simulate_start`` only."""

    teeth: int = Field(10, ge=5, le=30, description="Pinion teeth (ring teeth = pinion_ratio x)")
    land_sum: float = q(
        "-", 0.0, 0.45, "Flat tooth-end lands of pinion and ring together [pitch]", 0.1
    )
    helix_angle: float = q(
        "rad",
        -0.8,
        0.8,
        "Helix angle of the spline (negative: advancing turns it backwards)",
        -0.349,
    )
    spline_radius: float = q("m", 0.002, 0.05, "Pitch radius of the helical spline", 0.010)
    spring_stiffness: float = q("N/m", 0.0, 1e5, "Engagement (meshing) spring rate", 3000.0)
    spring_preload: float = q("N", 0.0, 500.0, "Engagement spring preload", 10.0)
    face_travel: float = q("m", 0.0, 0.03, "Pinion travel from rest to the ring-gear face", 0.003)
    mesh_depth: float = q("m", 0.001, 0.03, "Axial depth of full mesh", 0.010)
    tooth_phase: float = q(
        "-",
        -0.5,
        0.5,
        "Offset of a pinion tooth from a ring-gear gap at key-on [pitch] (0: in a gap, "
        "+-0.5: tooth on tooth)",
        0.0,
    )


class Gear(Section):
    planetary_ratio: float = q("-", 1.0, 20.0, "Planetary (internal) gear ratio Ka (3.5.3)")
    planetary_efficiency: float = q("-", 0.5, 1.0, "Planetary gear efficiency (thesis: ideal)", 1.0)
    planetary_efficiency_temperature_coefficient: float = q(
        "1/K", -0.01, 0.01, "d(efficiency)/dT relative, about planetary_efficiency_t_ref", 0.0
    )
    planetary_efficiency_t_ref: float = q(
        "K", 223.15, 383.15, "Reference temperature of planetary_efficiency", 293.15
    )
    pinion_ratio: float = q("-", 1.0, 40.0, "Ring gear / pinion teeth ratio Ks (3.7.1)")
