"""The engagement phase's tables (:mod:`cranksim.model.engagement`): its status codes, the
solenoid's and pinion's parameters at the operating temperature, and the named fields of its
trace, energy audit, result record and integrated state (the field tables of
:mod:`cranksim.model.layouts`, kept apart from the phase's kernels)."""

from __future__ import annotations

from cranksim.model.layouts import Field, field_names, named_tuple, record_dtype
from cranksim.model.submodel import schema_fields

ENGAGED = 0
NOT_PULLED_IN = 1
NOT_MESHED = 2
STATUS_NAMES = {ENGAGED: "engaged", NOT_PULLED_IN: "not pulled in", NOT_MESHED: "not meshed"}

# ---- the parameters of the phase, SI, at the operating point's temperature ----------------
SOLENOID_KEYS = (
    "control_resistance", "pull_in_resistance", "hold_in_resistance", "pull_in_turns",
    "hold_in_turns", "plunger_travel", "residual_gap", "pole_area", "iron_reluctance",
    "return_spring_stiffness", "return_spring_preload", "lever_ratio",
)  # fmt: skip
PINION_KEYS = (
    "land_sum", "helix_angle", "spline_radius", "spring_stiffness", "spring_preload",
    "face_travel", "mesh_depth",
)  # fmt: skip
SolenoidPart = named_tuple(
    "SolenoidPart",
    (
        *schema_fields("solenoid", SOLENOID_KEYS),
        Field("moving_mass", "kg", "moving mass referred to the plunger"),
    ),
    __name__,
)
PinionPart = named_tuple(
    "PinionPart",
    (
        *schema_fields("pinion", PINION_KEYS),
        Field("teeth", "-", "pinion teeth"),
        Field("ring_teeth", "-", "ring-gear teeth, round(pinion_ratio x pinion teeth)"),
    ),
    __name__,
)
Engagement = named_tuple(
    "Engagement",
    (
        Field("u0", "V", "battery source voltage at rest"),
        Field("r_internal", "Ohm", "battery ohmic resistance at rest"),
        Field("r_cable", "Ohm", "main (power) cable resistance"),
        Field("r_motor", "Ohm", "armature + brush + stray-load resistance"),
        Field("kt_no_load", "N m/A", "torque and back-EMF constant of the free-running motor"),
        Field("planetary_ratio", "-", "motor to driver (planetary) ratio K_a"),
        Field("ring_angle", "rad", "ring-gear (crank) angle, at rest during the phase"),
        Field("driver_angle0", "rad", "driver angle at key-on (sets the arrival tooth phase)"),
    ),
    __name__,
    parts=(
        Field("motor", "-", "the motor (cranksim.model.drivetrain.Motor)"),
        Field("solenoid", "-", "the solenoid at the operating temperature (SolenoidPart)"),
        Field("pinion", "-", "the pinion and ring gear (PinionPart)"),
    ),
)

# ---- trace columns ------------------------------------------------------------------------
ENGAGEMENT_TRACE_FIELDS = (
    Field("time", "s", "time since key-on"),
    Field("plunger_travel", "m", "plunger travel from rest"),
    Field("plunger_speed", "m/s", "plunger speed"),
    Field("solenoid_flux", "Wb", "magnetic flux linking both windings"),
    Field("pull_in_current", "A", "pull-in winding current, terminal 50 to 45"),
    Field("hold_in_current", "A", "hold-in winding current, terminal 50 to ground"),
    Field("motor_current", "A", "armature current (= pull-in current, contacts open)"),
    Field("battery_current", "A", "battery current"),
    Field("motor_speed", "rad/s", "armature speed"),
    Field("pinion_travel", "m", "axial pinion travel from rest"),
    Field("tooth_offset", "pitch", "pinion tooth offset from a ring-gear gap centre"),
    Field("battery_voltage", "V", "battery terminal voltage u0 - r_b i_b"),
    Field("terminal_50_voltage", "V", "voltage at terminal 50"),
    Field("magnetic_force", "N", "magnetic pull on the plunger"),
)
ENGAGEMENT_TRACE_NAMES = field_names(ENGAGEMENT_TRACE_FIELDS)
EngagementTraceRow = named_tuple("EngagementTraceRow", ENGAGEMENT_TRACE_FIELDS, __name__)

# ---- energy audit: integrated powers, event losses, stored at the end ----------------------
ENGAGEMENT_POWER_FIELDS = (
    Field("battery_chemical_J", "J", "u0 times the battery current (energy delivered)"),
    Field("battery_resistance_J", "J", "battery internal resistance"),
    Field("control_circuit_J", "J", "control resistance (start relay, control wire)"),
    Field("cable_J", "J", "main cable (contacts closed)"),
    Field("pull_in_winding_J", "J", "pull-in winding resistance"),
    Field("hold_in_winding_J", "J", "hold-in winding resistance"),
    Field("motor_resistance_J", "J", "armature, brush and stray-load resistance"),
    Field("motor_losses_J", "J", "motor viscous damping and static friction"),
)
ENGAGEMENT_END_FIELDS = (
    Field("plunger_stop_J", "J", "inelastic stops of the plunger (at the end and at rest)"),
    Field("snap_in_J", "J", "engagement-spring energy released when the pinion snaps in"),
    Field("mesh_impact_J", "J", "motor kinetic energy lost when the engine holds the motor"),
    Field("magnetic_end_J", "J", "solenoid magnetic energy R phi^2 / 2 at the end"),
    Field("plunger_kinetic_end_J", "J", "plunger (and drive) kinetic energy at the end"),
    Field("return_spring_end_J", "J", "return-spring energy at the end minus at rest"),
    Field("engagement_spring_end_J", "J", "engagement-spring energy at the end"),
    Field("motor_kinetic_end_J", "J", "motor kinetic energy at the end"),
    Field(
        "armature_magnetic_end_J",
        "J",
        "L i^2 / 2 at the end minus at contact closure (the open phase neglects L)",
    ),
)
ENGAGEMENT_AUDIT_FIELDS = (*ENGAGEMENT_POWER_FIELDS, *ENGAGEMENT_END_FIELDS)
ENGAGEMENT_AUDIT_NAMES = field_names(ENGAGEMENT_AUDIT_FIELDS)
EngagementPowers = named_tuple("EngagementPowers", ENGAGEMENT_POWER_FIELDS, __name__)
EngagementEnd = named_tuple("EngagementEnd", ENGAGEMENT_END_FIELDS, __name__)
N_POWERS = len(ENGAGEMENT_POWER_FIELDS)

# ---- the result record of the kernel ------------------------------------------------------
ENGAGEMENT_OUT_FIELDS = (
    Field("status", "-", "0 engaged, 1 not pulled in, 2 not meshed"),
    Field("time_contacts_s", "s", "main contacts closed (NaN: never)"),
    Field("time_mesh_s", "s", "pinion meshed (NaN: never)"),
    Field("time_engaged_s", "s", "contacts closed and pinion meshed (NaN: never)"),
    Field("time_end_s", "s", "end of the phase"),
    Field("abutted", "-", "1 if the pinion abutted at the face (tooth on tooth)"),
    Field("offset_at_arrival", "pitch", "tooth offset when the driver reached the face"),
    Field("abutment_rotation", "rad", "pinion rotation while it abutted"),
    Field("peak_pull_in_current_A", "A", "largest pull-in current"),
    Field("pull_in_current_at_contacts_A", "A", "pull-in current just before the contacts close"),
    Field("hold_in_current_at_contacts_A", "A", "hold-in current just before the contacts close"),
    Field("current_end_A", "A", "armature current at the end"),
    Field("motor_speed_end", "rad/s", "motor speed at the end"),
    Field("motor_angle_end", "rad", "motor angle turned since key-on at the end"),
    Field("flux_end", "Wb", "solenoid flux at the end"),
    Field("plunger_travel_end", "m", "plunger travel at the end"),
    Field("pinion_travel_end", "m", "pinion travel at the end"),
    Field("steps", "-", "steps taken"),
    Field("rows", "-", "trace rows written"),
)
ENGAGEMENT_OUT_DTYPE = record_dtype(ENGAGEMENT_OUT_FIELDS)

# ---- the integrated state and its rates ---------------------------------------------------
STATE_FIELDS = (
    Field("flux", "Wb", "solenoid flux"),
    Field("x", "m", "plunger travel"),
    Field("v", "m/s", "plunger speed"),
    Field("current", "A", "armature current (a state only with the contacts closed)"),
    Field("motor_speed", "rad/s", "armature speed"),
    Field("motor_angle", "rad", "armature angle since key-on"),
)
EngagementState = named_tuple("EngagementState", STATE_FIELDS, __name__)
_Circuit = named_tuple(
    "_Circuit",
    (
        Field("reluctance", "1/H", "circuit reluctance R(x)"),
        Field("i_pull", "A", "pull-in current"),
        Field("i_hold", "A", "hold-in current"),
        Field("flux_rate", "Wb/s", "dphi/dt"),
        Field("u50", "V", "terminal-50 voltage"),
        Field("i_motor", "A", "armature current"),
        Field("i_battery", "A", "battery current"),
        Field("current_rate", "A/s", "di/dt of the armature (contacts closed; else 0)"),
    ),
    __name__,
)
