"""The ``friction`` sub-command: motored FMEP against speed and oil temperature, and its decay."""

from __future__ import annotations

import argparse
from pathlib import Path

from cranksim.cli.common import (
    add_json_argument,
    add_out_argument,
    add_params_arguments,
    finite,
    load_from_args,
    print_json,
    table,
)

GROUPS = ("rings", "skirt", "bearings", "valvetrain", "oil_pump", "timing_drive")


def add(subparsers) -> None:
    """Add ``friction`` to an argparse ``subparsers`` object."""
    p = subparsers.add_parser(
        "friction",
        help="motored friction: FMEP per group against speed and oil temperature",
        description="Motor the engine at constant speeds (a soaked engine, films at the oil "
        "temperature) and report the friction mean effective pressure per group, with the "
        "Patton-Nitschke-Heywood and Sandoval-Heywood correlations beside it, and the decay "
        "of the motored friction after a cold soak as the oil films heat.",
    )
    add_params_arguments(p.add_argument_group("parameters"), default="ned-r78m45")
    p.add_argument(
        "--temperatures",
        default="-20,20,90",
        metavar="SPEC",
        help="oil temperatures [degC]: a list or START:STOP:STEP (default -20,20,90)",
    )
    p.add_argument(
        "--speeds",
        default="200,500,1000,2000,3000",
        metavar="SPEC",
        help="crank speeds [rpm]: a list or START:STOP:STEP",
    )
    p.add_argument(
        "--decay-temperature",
        type=finite,
        default=-20.0,
        metavar="T",
        help="soak temperature of the decay [degC] (default -20)",
    )
    p.add_argument(
        "--decay-speed",
        type=finite,
        default=1000.0,
        metavar="RPM",
        help="speed of the decay (default 1000 rpm)",
    )
    p.add_argument(
        "--decay-duration",
        type=finite,
        default=10.0,
        metavar="S",
        help="motored time of the decay [s] (default 10)",
    )
    p.add_argument("--plot", action="store_true", help="write the figures into --out DIR")
    add_out_argument(p, "DIR", "the folder of the figures (with --plot)")
    add_json_argument(p)
    p.set_defaults(func=run)  # fmt: skip


def run(args: argparse.Namespace) -> int:
    from cranksim.errors import CranksimError
    from cranksim.io.atomic import ensure_study_folder, study_folder
    from cranksim.studies.friction import friction_curves, friction_decay
    from cranksim.studies.sweep import parse_range
    from cranksim.units import celsius_to_kelvin, rpm_to_rad_s

    if args.plot and args.out is None:
        raise CranksimError("--plot needs --out DIR (the folder of the figures)")
    loaded = load_from_args(args)
    temps = [celsius_to_kelvin(t) for t in parse_range(args.temperatures, "--temperatures")]
    speeds = [rpm_to_rad_s(s) for s in parse_range(args.speeds, "--speeds")]
    curves = friction_curves(loaded, temps, speeds)
    decay = friction_decay(loaded, celsius_to_kelvin(args.decay_temperature),
                           rpm_to_rad_s(args.decay_speed), args.decay_duration)  # fmt: skip
    if args.plot:
        from cranksim.plotting.friction import plot_friction_curves, plot_friction_decay

        out = Path(args.out)
        with study_folder(out):
            ensure_study_folder(out, "friction")
            plot_friction_curves(curves, out)
            plot_friction_decay(decay, out)
    c, d = curves.to_json(), decay.to_json()
    if args.json:
        print_json({"command": "friction", "parameters": loaded.origin, "curves": c,
                    "decay": d})  # fmt: skip
        return 0
    print(f"motored friction of {loaded.origin} (models.friction = {curves.friction}), FMEP "
          "[kPa], films at the oil temperature")  # fmt: skip
    head = ["oil [C]", "rpm", *GROUPS, "total", "PNH", "SH"]
    rows = []
    for j, t in enumerate(c["oil_temperatures_C"]):
        for i, rpm in enumerate(c["speeds_rpm"]):
            vals = [c["fmep_kPa"][g][j][i] for g in GROUPS] + [c["total_kPa"][j][i],
                    c["pnh_kPa"][j][i], c["sandoval_heywood_kPa"][j][i]]  # fmt: skip
            rows.append([f"{t:+.0f}", f"{rpm:.0f}", *(f"{v:.1f}" for v in vals)])
    print(table(head, rows))
    at = ", ".join(f"{v:.1f} N m at {k} s" for k, v in d["total_at_s_Nm"].items())
    print(f"decay at {d['speed_rpm']:.0f} rpm after a {d['oil_temperature_C']:+.0f} C soak: {at}")
    return 0
