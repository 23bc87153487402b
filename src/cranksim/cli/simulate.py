"""``cranksim simulate``: a cranking run of the complete system (:func:`cranksim.simulate`),
or with ``--uncertainty`` its P10/P50/P90 bands (:mod:`cranksim.cli.bands`)."""

from __future__ import annotations

import argparse
import contextlib
import math
from pathlib import Path

from cranksim.cli import bands
from cranksim.cli.common import (
    DEFAULT_PARAMS,
    PARAMS_HELP_COLON,
    Option,
    add_format_argument,
    add_json_argument,
    add_out_argument,
    add_params_arguments,
    add_plot_argument,
    add_temperature_argument,
    check_plot,
    check_writable,
    finite,
    load_from_args,
    positive_int,
    print_json,
    temperature_K,
)
from cranksim.cli.output import print_run_summary


def add(subparsers) -> None:
    p = subparsers.add_parser(
        "simulate",
        help="simulate a cranking run of the complete system (or its bands: --uncertainty)",
        description="Simulate a cranking run of the complete system: battery, cable, starter, "
        "drive and the crank-angle resolved engine. With --uncertainty: P10/P50/P90 bands of "
        "the mean crank speed, mean current and minimum battery voltage over the samples of "
        "an uncertainty file (and with --drivers what drives the speed).",
    )
    add_params_arguments(
        p.add_argument_group("parameters"), DEFAULT_PARAMS, params_help=PARAMS_HELP_COLON
    )
    add_json_argument(p)
    add_temperature_argument(p, "ambient and oil temperature [degC] (default: the set's, +20 C)")
    for option, metavar, text in (
        ("--duration", "S", "simulated time [s] (default: simulation.duration, 20 s)"),
        ("--time-step", "S", "integrator step [s] (default: simulation.time_step)"),
        (
            "--initial-angle",
            "DEG",
            "crank angle of cylinder 1 from its gas-exchange TDC at rest [deg]",
        ),
    ):
        p.add_argument(option, type=finite, metavar=metavar, default=None, help=text)
    p.add_argument(
        "--stiff-source",
        action="store_true",
        help="ideal voltage source (same as --set models.battery=stiff)",
    )
    p.add_argument(
        "--no-solenoid",
        action="store_true",
        help="no hold-in winding (same as --set solenoid.enabled=false)",
    )
    p.add_argument(
        "--per-cylinder", action="store_true", help="also record the torques of each cylinder"
    )
    p.add_argument(
        "--record-every",
        type=positive_int,
        default=1,
        metavar="N",
        help="record every N-th integrator step in the trace (default 1: every step)",
    )
    add_out_argument(
        p, "DIR", "write trace.csv (or .parquet) and summary.json into DIR (replaced as a whole)"
    )
    add_format_argument(p, "the trace")
    add_plot_argument(p)
    bands.add_band_arguments(p, samples=100, sobol=64, drivers="the mean crank speed")


def _options(args: argparse.Namespace) -> dict[str, Option]:
    """The options that set a parameter, written into the set (summary.json records the
    values used)."""
    angle = None if args.initial_angle is None else math.radians(args.initial_angle)
    given = {
        "models.battery": ("--stiff-source", "stiff" if args.stiff_source else None),
        "solenoid.enabled": ("--no-solenoid", False if args.no_solenoid else None),
        "simulation.duration": ("--duration", args.duration),
        "simulation.time_step": ("--time-step", args.time_step),
        "conditions.initial_crank_angle": ("--initial-angle", angle),
        "conditions.temperature": ("--temperature", temperature_K(args.temperature)),
    }
    return {path: Option(option, v, apply=True) for path, (option, v) in given.items()}


def run(args: argparse.Namespace) -> int:
    check_plot(args)
    loaded = load_from_args(args, options=_options(args))
    if bands.wanted(args):
        return bands.run_bands(args, loaded, [bands.temperature_C(args, loaded)], "simulate")
    from cranksim import simulate

    out = None if args.out is None else Path(args.out)
    if out is not None:
        check_writable(out)
    # --out is locked from here to the written folder: a second run into it is refused
    from cranksim.io.atomic import locked_folder

    with contextlib.nullcontext() if out is None else locked_folder(out):
        result = simulate(
            loaded,
            temperature_K(args.temperature),
            per_cylinder=args.per_cylinder,
            record_every=args.record_every,
        )
        if out is not None:
            from cranksim.io.result_folder import write_result

            extra = None
            if args.plot:
                from cranksim.plotting.run import plot_result

                def extra(tmp):  # into the temporary folder, in any format
                    plot_result(result, tmp)

            write_result(result, out, extra=extra, format=args.table_format)
    if args.json:
        print_json(result.summary, indent=2)
        return 0
    print_run_summary(loaded, result.summary)
    if out is not None:
        print(f"\nresults written to {out}/")
    return 0
