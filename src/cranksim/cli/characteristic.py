"""``cranksim characteristic``: the steady-state starter characteristic (thesis 3.8;
:func:`cranksim.characteristic`), with ``--plot`` the full curve (thesis Figure 3.2)."""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

from cranksim.cli.common import (
    BENCH_PARAMS,
    PARAMS_HELP_COLON,
    add_json_argument,
    add_out_argument,
    add_params_arguments,
    add_plot_argument,
    add_temperature_argument,
    check_parent_folder,
    check_plot,
    check_writable,
    finite,
    load_from_args,
    print_json,
    table,
    temperature_K,
)
from cranksim.errors import CranksimError

COLUMNS = (
    ("load_torque_Nm", "{:.1f}"),
    ("current_A", "{:.1f}"),
    ("input_voltage_V", "{:.2f}"),
    ("output_power_kW", "{:.3f}"),
    ("output_speed_rpm", "{:.0f}"),
    ("efficiency", "{:.3f}"),
)
FIGURE = "characteristic.png"


def add(subparsers) -> None:
    p = subparsers.add_parser(
        "characteristic", help="steady-state starter characteristic (thesis 3.8)"
    )
    add_params_arguments(
        p.add_argument_group("parameters"), BENCH_PARAMS, params_help=PARAMS_HELP_COLON
    )
    add_json_argument(p)
    add_temperature_argument(p, "ambient temperature [degC] (default: the set's, +20 C)")
    p.add_argument(
        "--load",
        type=finite,
        nargs="+",
        metavar="NM",
        default=[0.0, 5.0, 10.0, 15.0, 20.0],
        help="load torques at the starter output shaft [N m] (default: 0 5 10 15 20)",
    )
    add_out_argument(p, "DIR", "write characteristic.json (the table) into DIR")
    add_plot_argument(p, f"{FIGURE}, the full curve from no load to stall (thesis Figure 3.2),")


def check_plot_file(value: str, option: str = "--plot") -> Path:
    """The PNG path of the deprecated ``--plot FILE.png``: a .png in a writable folder."""
    path = Path(value)
    if path.is_dir() or value.endswith(("/", "\\")):
        raise CranksimError(
            f"{option} {value}: is a folder; give the name of the PNG file to write "
            f"(e.g. {option} {path / FIGURE}), or --plot --out DIR"
        )
    if path.suffix.lower() != ".png":
        raise CranksimError(f"{option} {value}: the figure is a PNG file; give a name ending .png")
    probe = check_parent_folder(path)
    if not os.access(probe, os.W_OK | os.X_OK):
        raise CranksimError(f"{option} {value}: cannot write there, {probe} is not writable")
    return path


def run(args: argparse.Namespace) -> int:
    from cranksim import characteristic

    legacy = getattr(args, "plot_file", None)  # the deprecated --plot FILE.png
    if legacy is not None:
        check_plot_file(legacy)
    else:
        check_plot(args)
    if args.out is not None:
        check_writable(Path(args.out))
    t = temperature_K(args.temperature)
    loaded = load_from_args(
        args, options={} if t is None else {"conditions.temperature": ("--temperature", t)}
    )
    char = characteristic(loaded, t, args.load)
    doc = char.to_json()
    _write(args, loaded, t, doc, legacy)
    if args.json:
        print_json(doc, indent=2)
        return 0
    print(
        f"Starter characteristic of {loaded.params.meta.name} at {doc['temperature_C']:+g} C "
        "(steady state; torque, speed and power at the starter output shaft)\n"
    )
    rows = [[f.format(r[name]) for name, f in COLUMNS] for r in doc["rows"]]
    print(table([name for name, _ in COLUMNS], rows))
    if legacy is not None:
        print(f"\nfigure written to {legacy}")
    if args.out is not None:
        print(f"\nwritten: {args.out}/characteristic.json" + (f", {FIGURE}" if args.plot else ""))
    return 0


def _write(args, loaded, t, doc, legacy: str | None) -> None:
    if legacy is None and args.out is None:
        return
    from cranksim.plotting.run import plot_characteristic
    from cranksim.studies.characteristic import full_curve

    if legacy is not None:
        plot_characteristic(full_curve(loaded, t), legacy)
    if args.out is not None:
        from cranksim.io.atomic import write_folder_atomically

        def fill(tmp: Path) -> None:
            (tmp / "characteristic.json").write_text(json.dumps(doc, indent=2) + "\n")
            if args.plot and legacy is None:
                plot_characteristic(full_curve(loaded, t), tmp / FIGURE)

        write_folder_atomically(args.out, fill, kind="characteristic")
