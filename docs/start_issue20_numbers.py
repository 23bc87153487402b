"""Numbers of docs/start_physics_sources.md section 11 (issue 20, phase 2: the physics wired in).

Run from the worktree root:
``PYTHONPATH=src python docs/start_issue20_numbers.py [--limits | --laws]``
(a few seconds without an option; ``--laws`` adds the unaided limit with each heat-transfer
law, a few minutes; ``--limits`` also every start limit of the mechanism table, each a
bisection of whole starts to 0.25 K, about ten minutes).

(a) the starts of the acceptance: +20 C unaided, -25 C with glow plugs, a weak battery;
(b) what the glow plugs' current does to the -25 C cranking voltage (the same start with the
    plugs' load off the battery, and Ohm's law with the mean plug current);
(c) with ``--limits``: the start limits, unaided and with glow plugs, with each new mechanism
    switched back off in turn (the key released at 500 rpm as in 0.3.0, the walls at the
    soak, no evaporation, the delay seeing the cooled bulk, the plugs drawing nothing);
(d) with ``--limits`` or ``--laws``: the unaided limit with the other heat-transfer laws;
(e) the torques of the -25 C glow-plug start that fires but does not run up.
"""

from __future__ import annotations

import sys

import numpy as np

from cranksim.model.operating import operating_point
from cranksim.model.start_aids import GlowPlugs
from cranksim.params.loader import apply_overrides, load_params
from cranksim.solve.start import simulate_start
from cranksim.studies.start_limit import start_limit

C0 = 273.15
SET = "ned-r78m45"


def _line(label: str, s: dict) -> str:
    first = s["time_to_first_fire_s"]
    idle = s["time_to_idle_s"]
    return (
        f"  {label}: started {s['started']} ({s['reason'] or '-'}), first fire "
        f"{'-' if first is None else f'{first:.3f} s'}, key {s['key_release_s']:.3f} s, idle "
        f"{'-' if idle is None else f'{idle:.3f} s'}, fires {s['fires']} / misfires "
        f"{s['misfires']}, cranking {s['mean_cranking_speed_rpm']:.0f} rpm, end cycle-mean "
        f"{s['end_cycle_mean_speed_rpm']:.0f} rpm, min battery {s['min_battery_voltage_V']:.2f} V"
    )


def part_a() -> None:
    print("(a) starts")
    for label, t_c, aid, over in (
        ("+20 C unaided", 20.0, "none", {}),
        ("+5 C unaided", 5.0, "none", {}),
        ("-10 C unaided", -10.0, "none", {}),
        ("-10 C glow plugs", -10.0, "glow_plugs", {}),
        ("-25 C glow plugs", -25.0, "glow_plugs", {}),
        ("+20 C, battery 3x r_internal", 20.0, "none", {"battery.r_internal_ref": 0.009}),
    ):
        # the whole run (the early exits leave the outcome, not the counts after it)
        p = apply_overrides(load_params(SET), over)
        r = simulate_start(p, C0 + t_c, aid=aid, early_exit=False)
        s = r.summary
        print(_line(label, s))
        e, d = s["ecu"], s["aid_detail"]
        a = s["energy_audit"]
        plugs = (
            f"plug at key-on {s['plug_temperature_K'] - C0:.0f} C, at the end "
            f"{d['plug_temperature_end_K'] - C0:.0f} C"
            if aid == "glow_plugs"
            else "no plugs"
        )
        print(f"      ECU resets {e['resets']} (first {e['first_reset_s']}), not driven "
              f"{e['injections_not_driven']}; pre-glow {d['pre_glow_s']:.1f} s, {plugs}, aid at "
              f"key-on "
              f"{d['current_at_key_on_A']:.1f} A, while cranking {d['mean_cranking_current_A']:.1f}"
              f" A; walls +{np.mean(s['wall_temperature_end_K']) - (C0 + t_c):.1f} K; spray "
              f"{a['of_which_gas_evaporation_J']:.0f} J of {a['fuel_heat_released_J']:.0f} J "
              f"released; closure {a['closure_error_fraction']:.1e}")  # fmt: skip


def part_b() -> None:
    print("(b) the glow plugs' current at -25 C")
    loaded = simulate_start(SET, C0 - 25.0, aid="glow_plugs")
    cond = GlowPlugs.conductance
    GlowPlugs.conductance = lambda self, u: 0.0
    try:
        unloaded = simulate_start(SET, C0 - 25.0, aid="glow_plugs")
    finally:
        GlowPlugs.conductance = cond
    s = loaded.summary
    end = min(s["time_to_first_fire_s"], unloaded.summary["time_to_first_fire_s"])
    means = []
    for r in (loaded, unloaded):
        t = r.signals["time"]
        w = (t > s["time_to_mesh_s"] + 0.01) & (t < end)
        means.append((float(np.mean(r.signals["battery_voltage"][w])),
                      float(np.mean(r.signals["aid_current"][w]))))  # fmt: skip
    op = operating_point(load_params(SET), C0 - 25.0)
    m = op.parts["motor"]
    r_b = op.parts["battery"].r_internal
    r_m = op.values["cable"]["resistance"] + m.ra + m.r_brush + m.r_stray
    r_s = 1.0 / (1.0 / r_m + op.values["solenoid"]["hold_in_conductance"])
    i = means[0][1]
    print(f"  cranking before the first fire: battery {means[0][0]:.3f} V with the plugs "
          f"({i:.1f} A), {means[1][0]:.3f} V without: -{means[1][0] - means[0][0]:.3f} V; Ohm's "
          f"law {r_b * r_s / (r_b + r_s) * i:.3f} V (motor free) .. {r_b * i:.3f} V (current "
          f"held); min battery {s['min_battery_voltage_V']:.2f} V with, "
          f"{unloaded.summary['min_battery_voltage_V']:.2f} V without")  # fmt: skip


MECHANISMS = (
    ("issue 20 (all of it)", {}),
    ("key at 500 rpm (0.3.0)", {"start.key_release": "speed"}),
    ("walls at the soak", {"start.wall_model": "constant"}),
    ("no evaporation", {"start.evaporation": "none"}),
    ("delay sees the cooled bulk", {"start.delay_includes_evaporation": 0.0}),
)


def part_c() -> None:
    print("(c) start limits [C] (0.25 K bracket)")
    base = load_params(SET)
    for label, over in MECHANISMS:
        row = []
        for aid, lo, hi in (("none", -20.0, 12.0), ("glow_plugs", -30.0, -8.0)):
            r = start_limit(apply_overrides(base, over), lo, hi, aid=aid)
            t = getattr(r, "temperature_C", None)
            row.append(f"{aid} {r.status} {'' if t is None else f'{t:+.2f}'}")
        print(f"  {label}: " + "; ".join(row), flush=True)
    cond = GlowPlugs.conductance
    GlowPlugs.conductance = lambda self, u: 0.0
    try:
        r = start_limit(base, -30.0, -8.0, aid="glow_plugs")
    finally:
        GlowPlugs.conductance = cond
    print(f"  plugs drawing nothing: glow_plugs {r.status} {r.temperature_C:+.2f}")


HEAT_TRANSFER = (
    ("Hohenberg 1979 (the default)", {}),
    ("Woschni 1967", {"models.heat_transfer": "woschni"}),
    ("Annand 1963", {"models.heat_transfer": "annand"}),
    ("Hohenberg x 0.5", {"engine.heat_transfer_multiplier": 0.5}),
    ("Hohenberg x 5.66 (the compression example)", {"engine.heat_transfer_multiplier": 5.66}),
)


def part_d() -> None:
    print("(d) the unaided limit [C] with the other heat-transfer laws")
    base = load_params(SET)
    for label, over in HEAT_TRANSFER:
        r = start_limit(apply_overrides(base, over), -30.0, 20.0, aid="none")
        t = getattr(r, "temperature_C", None)
        print(f"  {label}: {r.status} {'' if t is None else f'{t:+.2f}'}", flush=True)


def part_e() -> None:
    print("(e) -25 C with glow plugs: the torques over the last engine cycle of the run-up")
    r = simulate_start(SET, C0 - 25.0, aid="glow_plugs")
    sig = r.signals
    t, theta = sig["time"], sig["crank_angle"]
    last = theta >= theta[-1] - 4.0 * np.pi
    groups = [k for k in sig if k.startswith("torque_") and k not in ("torque_starter",
                                                                      "torque_total")]  # fmt: skip
    means = {k[len("torque_"):]: float(np.trapezoid(sig[k][last], t[last]) /
                                       (t[last][-1] - t[last][0])) for k in groups}  # fmt: skip
    w = float(np.mean(sig["crank_speed"][last])) * 30.0 / np.pi
    friction = sum(v for k, v in means.items() if k not in ("compression", "reciprocating"))
    print(f"  cycle-mean speed {w:.0f} rpm; mean torques [N m]: "
          + ", ".join(f"{k} {v:+.1f}" for k, v in means.items())
          + f"; friction and accessories {friction:+.1f}")  # fmt: skip


def main() -> None:
    part_a()
    part_b()
    part_e()
    if "--limits" in sys.argv:
        part_c()
        part_d()
    elif "--laws" in sys.argv:
        part_d()


if __name__ == "__main__":
    main()
