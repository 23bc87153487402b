"""Print the README's validation tables (run: python docs/readme_tables.py)."""

from __future__ import annotations

from cranksim.params.loader import apply_overrides, load_params
from cranksim.solve.simulate import simulate
from cranksim.studies.validation import (
    TEMPERATURE_LAW_START,
    markdown_characteristic_table,
    markdown_supplier_table,
)


def simulation_table() -> str:
    base = load_params("ned-r78m45")
    stiff = apply_overrides(base, {"models.battery": "stiff", "solenoid.enabled": False})
    improved = load_params("ned-r78m45-improved")
    # before issue 13: the +20 C-only starter fit with the thesis's physical temperature laws
    before = apply_overrides(improved, TEMPERATURE_LAW_START)
    cases = [
        ("ned-r78m45, battery model", base),
        ("ned-r78m45, stiff 12.5 V source, no solenoid", stiff),
        ("ned-r78m45-improved before issue 13 (+20 C fit, ferrite/copper laws)", before),
        ("ned-r78m45-improved (fitted temperature law, -30..+20 C)", improved),
    ]
    lines = [
        "| T [C] | run | mean speed [rpm] | min-max [rpm] | peak current [A] | "
        "mean current [A] | min battery voltage [V] | mean drag [N m] |",
        "|---:|---|---:|---:|---:|---:|---:|---:|",
    ]
    thesis = {
        22: ("about 200", "about 1600", "about 100"),
        -19: ("about 130", "about 1700", "about 450"),
    }
    measured = {22: "about 240", -19: "about 156"}
    for t in (22, -19):
        sim, peak, mean_i = thesis[t]
        lines.append(
            f"| {t:+d} | thesis simulation (measured battery voltage, no solenoid) | "
            f"{sim} | | {peak} | {mean_i} | | |"
        )
        lines.append(
            f"| {t:+d} | thesis measurement (20 % above its simulation, ch. 7) | "
            f"{measured[t]} | | | | | |"
        )
        for name, p in cases:
            s = simulate(p, 273.15 + t).summary
            lines.append(
                f"| {t:+d} | cranksim {name} | {s['mean_crank_speed_rpm']:.0f} | "
                f"{s['min_crank_speed_rpm']:.0f}-{s['max_crank_speed_rpm']:.0f} | "
                f"{s['peak_current_A']:.0f} | {s['mean_current_A']:.0f} | "
                f"{s['min_battery_voltage_V']:.2f} | {s['mean_drag_torque_Nm']:.1f} |"
            )
    return "\n".join(lines)


def _physics_0_1() -> dict:
    """What issue 10 changed in the engine sets (restoring it gives the cranksim 0.1 engine),
    from the regression reference's recorder: one definition."""
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "tests" / "regression" / "make_reference.py"
    spec = importlib.util.spec_from_file_location("make_reference", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.PHYSICS_0_1


GROUPS = ("compression", "rings", "skirt", "bearings", "valvetrain", "oil_pump", "timing_drive")


def engine_table() -> str:
    """Mean crank speed and mean drag per group: thesis, cranksim 0.1, the 0.3 friction laws,
    cranksim now."""
    base = load_params("ned-r78m45")
    old = apply_overrides(base, _physics_0_1())
    thesis_friction = apply_overrides(base, {"models.friction": "thesis"})
    head = " | ".join(g.replace("_", " ") for g in GROUPS)
    lines = [
        f"| T [C] | run | mean speed [rpm] | mean drag [N m] | {head} |",
        "|---:|---|---:|---:|" + "---:|" * len(GROUPS),
    ]
    thesis = {22: ("about 200", "about 240"), -19: ("about 130", "about 156")}
    blank = " |" * len(GROUPS)
    for t in (22, -19):
        sim, meas = thesis[t]
        lines.append(f"| {t:+d} | thesis simulation | {sim} | |{blank}")
        lines.append(f"| {t:+d} | thesis measurement | {meas} | |{blank}")
        runs = (
            ("cranksim 0.1 (polytrope, 5W-30)", old),
            ("cranksim 0.3 friction (models.friction = thesis)", thesis_friction),
            ("cranksim now (components friction)", base),
        )
        for name, p in runs:
            s = simulate(p, 273.15 + t).summary
            g = s["mean_torque_by_group_Nm"]
            cells = " | ".join(f"{g.get(k, 0.0):.1f}" for k in GROUPS)
            lines.append(
                f"| {t:+d} | {name} | {s['mean_crank_speed_rpm']:.0f} | "
                f"{s['mean_drag_torque_Nm']:.1f} | {cells} |"
            )
    return "\n".join(lines)


if __name__ == "__main__":
    import warnings

    warnings.simplefilter("ignore")  # +22 C is 2 K outside the improved set's fitted range
    print(markdown_characteristic_table())
    print()
    print(markdown_supplier_table())
    print()
    print(simulation_table())
    print()
    print(engine_table())
