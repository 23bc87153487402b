"""``cranksim start``: a whole start from key-on to idle (:func:`cranksim.simulate_start`),
or with ``--uncertainty`` the started fraction and the time-to-idle band
(:mod:`cranksim.cli.bands`)."""

from __future__ import annotations

import argparse
import contextlib
from pathlib import Path

from cranksim.cli import bands
from cranksim.cli.common import (
    AIDS,
    add_format_argument,
    add_json_argument,
    add_out_argument,
    add_params_arguments,
    add_temperature_argument,
    check_plot,
    check_writable,
    finite,
    load_from_args,
    print_json,
    table,
    temperature_K,
)


def add(subparsers) -> None:
    """Add ``start`` to an argparse ``subparsers`` object."""
    p = subparsers.add_parser(
        "start",
        help="a whole start: key-on, pull-in, engagement, cranking, firing, run-up to idle",
        description="Simulate a start from key-on: solenoid pull-in and pinion engagement, "
        "cranking, ignition (Livengood-Wu integral of the ignition-delay correlation) and "
        "Wiebe combustion per cylinder, key release, run-up and idle under the governor. "
        "Says whether the engine started, why not, and how long each phase took.",
    )
    add_params_arguments(p.add_argument_group("parameters"), default="ned-r78m45")
    add_temperature_argument(p, "ambient and oil temperature [degC] (default: the set's)")
    p.add_argument("--oil-temperature", type=finite, default=None, metavar="C",
                   help="oil (and wall) temperature [degC] when it differs: a warm "
                   "restart")  # fmt: skip
    p.add_argument("--aid", choices=AIDS, default=None,
                   help="start aid (default: the set's start.aid)")  # fmt: skip
    add_json_argument(p)
    add_out_argument(p, "DIR", "write trace.csv (or .parquet) and summary.json into DIR")
    add_format_argument(p, "the trace")
    p.add_argument("--plot", action="store_true",
                   help="also write start.png and engagement.png into --out DIR")  # fmt: skip
    bands.add_band_arguments(p, samples=100, sobol=0, drivers=None)


def _seconds(value: float | None) -> str:
    return "-" if value is None else f"{value:.3f}"


def _options(args: argparse.Namespace) -> dict[str, tuple[str, object]]:
    """The options that set a parameter: path -> (option, SI value); simulate_start gets
    them as arguments."""
    given = {
        "conditions.temperature": ("--temperature", temperature_K(args.temperature)),
        "conditions.oil_temperature": (
            "--oil-temperature",
            temperature_K(args.oil_temperature, "oil temperature"),
        ),
        "start.aid": ("--aid", args.aid),
    }
    return given


def run(args: argparse.Namespace) -> int:
    from cranksim.io.atomic import locked_folder

    check_plot(args)
    loaded = load_from_args(args, options=_options(args))  # the walls follow the oil
    if bands.wanted(args):
        t = bands.temperature_C(args, loaded)
        return bands.run_bands(args, loaded, [t], "start", start=True)
    from cranksim import simulate_start

    out = None if args.out is None else Path(args.out)
    if out is not None:
        check_writable(out)
    with contextlib.nullcontext() if out is None else locked_folder(out):
        result = simulate_start(
            loaded,
            temperature_K(args.temperature),
            oil_temperature=temperature_K(args.oil_temperature, "oil temperature"),
            aid=args.aid,
        )
        if out is not None:
            extra_files = None
            if args.plot:
                from cranksim.plotting.start import plot_start

                def extra_files(tmp):
                    plot_start(result, tmp)

            from cranksim.io.result_folder import write_result

            write_result(result, out, extra=extra_files, format=args.table_format)
    s = result.summary
    if args.json:
        print_json(s, indent=2)
        return 0
    verdict = "started" if s["started"] else f"did not start: {s['reason']}"
    print(f"start at {s['temperature_C']:+g} C (oil {s['oil_temperature_C']:+g} C), "
          f"aid {s['aid']}: {verdict}")  # fmt: skip
    rows = [
        ["mesh (pull-in and engagement)", _seconds(s["time_to_mesh_s"]), "s"],
        ["first fire", _seconds(s["time_to_first_fire_s"]), "s"],
        ["key released", _seconds(s["key_release_s"]), "s"],
        ["idle", _seconds(s["time_to_idle_s"]), "s"],
        ["fires / misfires", f"{s['fires']} / {s['misfires']}", "-"],
        ["mean cranking speed", f"{s['mean_cranking_speed_rpm']:.0f}", "rpm"],
        ["peak current", f"{s['peak_current_A']:.0f}", "A"],
        ["lowest battery voltage", f"{s['min_battery_voltage_V']:.2f}", "V"],
    ]
    print(table(["from key-on", "value", "unit"], rows))
    if out is not None:
        print(f"\nresults written to {out}/")
    return 0
