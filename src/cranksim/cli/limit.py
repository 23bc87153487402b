"""``cranksim limit``: the starting-limit temperature (thesis 5.1.1;
:func:`cranksim.limit_temperature`), or with ``--criterion start --uncertainty`` the band of
the start limit over an uncertainty file and with ``--drivers`` what drives it
(:mod:`cranksim.cli.bands`)."""

from __future__ import annotations

import argparse
import contextlib
import json
from pathlib import Path

from cranksim.cli import bands
from cranksim.cli.common import (
    AIDS,
    PER_CASE,
    add_duration_argument,
    add_json_argument,
    add_out_argument,
    add_params_arguments,
    add_plot_argument,
    check_duration,
    check_min_speed,
    load_from_args,
    print_json,
)
from cranksim.errors import CranksimError

T_LOW, T_HIGH, T_HIGH_BAND = -30.0, 90.0, 34.0


def add_min_speed_arguments(p: argparse.ArgumentParser) -> None:
    """``--min-speed RPM`` or ``--min-speed-curve FILE`` (of ``limit`` and ``sweep``)."""
    g = p.add_mutually_exclusive_group()
    g.add_argument(
        "--min-speed",
        type=float,
        default=None,
        metavar="RPM",
        help="minimum starting speed of the engine [rpm] (default 100)",
    )
    g.add_argument(
        "--min-speed-curve",
        default=None,
        metavar="FILE",
        help="CSV with columns temperature_C,min_speed_rpm (a temperature-"
        "dependent minimum starting speed)",
    )


def min_speed_of(args: argparse.Namespace):
    """The minimum starting speed [rpm] or curve of ``--min-speed``/``--min-speed-curve``."""
    if args.min_speed_curve is not None:
        from cranksim.studies.limit import load_min_speed_curve

        return load_min_speed_curve(args.min_speed_curve)
    return check_min_speed(100.0 if args.min_speed is None else args.min_speed)


def add(subparsers) -> None:
    p = subparsers.add_parser(
        "limit",
        help="the starting-limit temperature (thesis 5.1.1; or its band: --uncertainty)",
        description="Find the lowest temperature at which the mean cranking speed still "
        "reaches the engine's minimum starting speed (bracketing and root finding on the "
        "model); report the speed margin at +20 C and the starter power needed at the limit. "
        "With --criterion ignition: the lowest temperature at which the motored charge "
        "self-ignites; with --criterion start: the lowest at which a whole start from "
        "key-on reaches idle (bisection on the start's outcome to a 0.25 K bracket), and "
        "with --uncertainty the P10/P50/P90 of that limit over the samples of an "
        "uncertainty file (1 K resolution).",
    )
    add_min_speed_arguments(p)
    add_params_arguments(p)
    add_duration_argument(p)
    add_json_argument(p)
    p.add_argument(
        "--t-low",
        type=float,
        default=None,
        metavar="C",
        help=f"low end of the search range [degC] (default {T_LOW:g})",
    )
    p.add_argument(
        "--t-high",
        type=float,
        default=None,
        metavar="C",
        help=f"high end of the search range [degC] (default {T_HIGH:g}; "
        f"{T_HIGH_BAND:+g} with --uncertainty)",
    )
    p.add_argument(
        "--criterion",
        choices=("speed", "ignition", "start"),
        default="speed",
        help="speed: the mean cranking speed reaches the minimum starting speed "
        "(default); ignition: the motored charge ignites the fuel unaided "
        "(Livengood-Wu integral of models.ignition_delay over the compression, "
        "first-law gas); start: a whole start (pull-in, engagement, cranking, "
        "firing, run-up) reaches idle (cranksim start)",
    )
    p.add_argument(
        "--aid",
        choices=AIDS,
        default=None,
        help="start aid for --criterion start (default: the set's start.aid)",
    )
    add_out_argument(
        p, "DIR", "also write DIR/limit.json (with --uncertainty: limit_band.csv, summary.json)"
    )
    add_plot_argument(p, "limit_band.png (and drivers.png) of --uncertainty")
    bands.add_band_arguments(p, samples=64, sobol=16, drivers="the start limit")


def _check(args: argparse.Namespace) -> None:
    if args.aid is not None and args.criterion != "start":
        raise CranksimError(
            f"--aid belongs to --criterion start; the {args.criterion} "
            "criterion simulates no start (give --criterion start, or leave "
            "out --aid)"
        )
    if args.criterion != "speed" and (args.min_speed_curve or args.min_speed is not None):
        raise CranksimError(
            f"--min-speed/--min-speed-curve belong to --criterion speed; the "
            f"{args.criterion} criterion has no speed threshold"
        )
    if args.criterion == "start" and args.duration is not None:
        raise CranksimError(
            "--duration belongs to --criterion speed or ignition; a start runs "
            "to idle or to its failure (start.max_cranking_time, "
            "start.time_after_release)"
        )


def run(args: argparse.Namespace) -> int:
    from cranksim import limit_temperature
    from cranksim.studies.limit import check_range

    band = bands.wanted(args)
    t_low = T_LOW if args.t_low is None else args.t_low
    t_high = (T_HIGH_BAND if band else T_HIGH) if args.t_high is None else args.t_high
    check_range(t_low, t_high)
    check_duration(args.duration)
    _check(args)
    if band and args.criterion != "start":
        raise CranksimError("--uncertainty belongs to --criterion start (the start-limit band)")
    if args.plot and not band:
        raise CranksimError("--plot belongs to --uncertainty (the limit band's figures)")
    options = {"conditions.temperature": ("the limit search", PER_CASE)}
    if args.aid is not None:
        options["start.aid"] = ("--aid", args.aid)
    base = load_from_args(args, options=options)
    if band:
        return bands.run_limit_band(args, base, t_low, t_high)
    ignition = args.criterion == "ignition"
    min_speed = min_speed_of(args) if args.criterion == "speed" else None
    out = None if args.out is None else Path(args.out)
    # the folder is checked (and locked) before the search, written after it
    with contextlib.nullcontext() if out is None else _study_folder(out):
        duration = 4.0 if ignition and args.duration is None else args.duration
        res = limit_temperature(
            base,
            min_speed,
            t_low,
            t_high,
            criterion=args.criterion,
            duration=duration,
            aid=args.aid,
        )
        doc = {
            "command": "limit",
            "criterion": args.criterion,
            "parameters": base.origin,
            **res.to_json(),
        }
        if out is not None:
            from cranksim.io.atomic import ensure_study_folder, write_file_atomically

            ensure_study_folder(out, "limit")
            write_file_atomically(out / "limit.json", json.dumps(doc, indent=1))
    if args.json:
        print_json(doc, clean=False)
        return 0
    _print(res, args.criterion)
    return 0


def _study_folder(out: Path):
    from cranksim.io.atomic import study_folder

    return study_folder(out)


def _print(res, criterion: str) -> None:
    print(res.message)
    for q in res.points if criterion != "speed" else []:
        if criterion == "ignition":
            print(
                f"  {q['temperature_C']:+7.2f} C  ignition integral "
                f"{q['ignition_integral']:.3f}  TDC {q['compression_tdc_temperature_K']:.0f} K"
            )
        elif q["started"]:
            print(
                f"  {q['temperature_C']:+7.2f} C  started   idle after {q['time_to_idle_s']:.3f} s"
            )
        else:
            print(f"  {q['temperature_C']:+7.2f} C  no start  {q['reason']}")
    if criterion != "speed":
        return
    if res.status == "found":
        print(f"  limit temperature        {res.temperature_C:+.2f} C")
        print(f"  required starter power   {res.required_power_kW:.2f} kW")
    print(f"  speed margin at +20 C    {res.margin_at_20C_rpm:+.1f} rpm")
    print(f"  simulations              {res.evaluations}")
