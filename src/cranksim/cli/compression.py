"""``cranksim compression-test``: peak pressure per cylinder while cranking
(:func:`cranksim.compression_test`)."""

from __future__ import annotations

import argparse

from cranksim.cli.common import (
    add_json_argument,
    add_params_arguments,
    add_temperature_argument,
    finite,
    load_from_args,
    print_json,
    table,
    temperature_K,
)


def add(subparsers) -> None:
    """Add ``compression-test`` to an argparse ``subparsers`` object."""
    p = subparsers.add_parser(
        "compression-test",
        help="peak pressure per cylinder while cranking (a workshop compression test)",
        description="Crank the engine with its own starter (no fuel) and report each "
        "cylinder's highest pressure in the settled window, as a workshop compression test "
        "does; a worn cylinder (--set engine.blowby_area_factors=[1,1,4,1,1]) reads low.",
    )
    add_params_arguments(p.add_argument_group("parameters"), default="ned-r78m45")
    add_temperature_argument(p, "ambient and oil temperature [degC] (default: the set's)")
    p.add_argument("--duration", type=finite, default=None, metavar="S",
                   help="cranking time [s] (default 4; the second half is read)")  # fmt: skip
    add_json_argument(p)


def run(args: argparse.Namespace) -> int:
    from cranksim import compression_test
    from cranksim.studies.compression_test import SPREAD_LIMIT

    temperature = temperature_K(args.temperature)
    duration = 4.0 if args.duration is None else args.duration
    options = {"simulation.duration": ("--duration", args.duration)}
    if temperature is not None:
        options["conditions.temperature"] = ("--temperature", temperature)
    loaded = load_from_args(args, options=options)
    res = compression_test(loaded, temperature, duration=duration)
    if args.json:
        print_json(res.to_json())
        return 0
    rows = [[str(k + 1), f"{p / 1e5:.1f}"] for k, p in enumerate(res.peak_pressure_Pa)]
    print(f"compression test at {res.temperature_C:+g} C, cranking at "
          f"{res.mean_crank_speed_rpm:.0f} rpm")  # fmt: skip
    print(table(["cylinder", "peak [bar]"], rows))
    low = res.low_cylinders
    verdict = f"cylinder(s) {', '.join(map(str, low))} more than" if low else "all within"
    limit = f"{100 * SPREAD_LIMIT:.0f} %"
    print(f"spread {100 * res.spread:.1f} % ({verdict} {limit} below the highest)")
    return 0
