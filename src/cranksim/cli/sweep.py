"""``cranksim sweep``: the cranking transient over a temperature range x varied parameters
(:func:`cranksim.sweep`), or with ``--uncertainty`` the P10/P50/P90 bands over the range
(:mod:`cranksim.cli.bands`)."""

from __future__ import annotations

import argparse
import contextlib
import sys
from pathlib import Path

from cranksim.cli import bands
from cranksim.cli.common import (
    EXIT_INTERRUPTED,
    PER_CASE,
    add_cluster_arguments,
    add_duration_argument,
    add_format_argument,
    add_json_argument,
    add_out_argument,
    add_params_arguments,
    add_plot_argument,
    add_progress_argument,
    add_resume_argument,
    add_temperature_argument,
    add_temperatures_argument,
    check_duration,
    check_plot,
    load_from_args,
    num,
    print_json,
    report_failures,
    runner_options,
    table,
    temperatures_of,
)
from cranksim.cli.limit import add_min_speed_arguments, min_speed_of
from cranksim.errors import CranksimError

DEFAULT_TEMPERATURES = "-30:90:10"
FIGURES = ("sweep_speed.png", "sweep_current.png", "sweep_voltage.png", "starter_vs_drag.png")


def add(subparsers) -> None:
    p = subparsers.add_parser(
        "sweep",
        help="run the transient over a temperature range (x varied parameters; or its bands)",
        description="Run the cranking transient at every point of a full-factorial grid of "
        "temperatures and varied parameters; write a table (CSV, JSON) and with --plot the "
        "figures of thesis 5.1 into --out. With --uncertainty: the P10/P50/P90 bands of the "
        "speed, current and voltage over the temperatures (a band around the sweep curves).",
    )
    add_temperatures_argument(
        p,
        default=None,
        help="ambient temperatures [degC]: "
        "START:STOP:STEP (end included), a comma list or one value "
        f"(default {DEFAULT_TEMPERATURES})",
    )
    add_temperature_argument(p, "one ambient temperature [degC] (a sweep of one point)")
    p.add_argument(
        "--vary",
        action="append",
        default=[],
        metavar="SECTION.KEY=V1,V2,...",
        help="also vary a parameter over these values (repeatable: full factorial)",
    )
    add_params_arguments(p)
    add_duration_argument(p)
    add_json_argument(p)
    add_min_speed_arguments(p)
    add_out_argument(
        p,
        "DIR",
        "output folder: results.jsonl (streamed), sweep.csv (or "
        ".parquet), sweep.json; with --plot the PNGs",
    )
    add_format_argument(p, "the table")
    add_plot_argument(p, "the figures (" + ", ".join(FIGURES) + ", sweep_start.png)")
    p.add_argument(
        "--start",
        action="store_true",
        help="also simulate the whole start (key-on to idle) at every point: adds "
        "the columns started, time_to_idle_s, time_to_first_fire_s, misfires, "
        "start_reason (and sweep_start.png); vary the aid with --vary "
        "start.aid=none,glow_plugs",
    )
    add_resume_argument(p, "sweep")
    add_cluster_arguments(p)
    add_progress_argument(p)
    bands.add_band_arguments(p, samples=100, sobol=0, drivers=None)


def _vary(args: argparse.Namespace) -> dict[str, list]:
    from cranksim.studies.sweep import parse_vary

    vary: dict[str, list] = {}
    for text in args.vary:
        path, values = parse_vary(text)
        if path in vary:
            raise CranksimError(f"--vary {path} given twice: list all its values in one")
        vary[path] = values
    return vary


def run(args: argparse.Namespace) -> int:
    from cranksim import sweep

    temps = temperatures_of(args, DEFAULT_TEMPERATURES)
    vary = _vary(args)
    check_duration(args.duration)
    check_plot(args)
    axis = "--temperature" if args.temperature is not None else "--temperatures"
    options = {
        "conditions.temperature": (axis, PER_CASE),
        **{path: (f"--vary {path}", PER_CASE) for path in vary},
    }
    if args.duration is not None:
        options["simulation.duration"] = ("--duration", args.duration)
    if bands.wanted(args):
        if vary:
            raise CranksimError(
                "--vary and --uncertainty exclude each other: the bands vary "
                "the uncertainty file's factors"
            )
        base = load_from_args(args, options=options)
        return bands.run_bands(args, base, temps, "sweep", start=args.start, duration=args.duration)
    min_speed = min_speed_of(args)
    runner = runner_options(args)
    base = load_from_args(args, options=options)
    try:  # the folder stays locked from the first point to the last figure
        with contextlib.nullcontext() if args.out is None else _study_folder(args.out):
            df = sweep(
                base,
                temps,
                vary,
                duration=args.duration,
                table_format=args.table_format,
                start=args.start,
                **runner,
            )
            if args.plot:
                from cranksim.plotting.sweep import plot_sweep
                from cranksim.studies.sweep import sweep_figure_data

                plot_sweep(sweep_figure_data(df, base, min_speed), args.out)
    except KeyboardInterrupt:
        where = (
            (
                f"finished points are saved in {Path(args.out) / 'results.jsonl'}; run the "
                "same command with --resume to continue"
            )
            if args.out
            else ("nothing was saved (no --out)")
        )
        print(f"cranksim sweep: interrupted; {where}", file=sys.stderr)
        return EXIT_INTERRUPTED
    return _report(args, base, df, list(vary))


def _study_folder(out):
    from cranksim.io.atomic import study_folder

    return study_folder(out)


def _report(args: argparse.Namespace, base, df, vary_cols: list[str]) -> int:
    from cranksim.io.tables import table_name
    from cranksim.studies.sweep import records

    failed = df[df["status"] == "failed"]
    table_file = table_name("sweep", args.table_format)
    out = None if args.out is None else Path(args.out)
    where = (
        f"the error column of {out / table_file} and in {out / 'results.jsonl'}" if out else None
    )
    rows = records(df)
    if args.json:
        doc = {
            "command": "sweep",
            "parameters": base.origin,
            "out": args.out,
            "points": len(df),
            "failed": len(failed),
            "rows": rows,
        }
        print_json(doc, clean=False)
        return report_failures("points", len(failed), len(df), where)
    print(
        table(
            _headers(vary_cols, args.start),
            [_cells(r, vary_cols, args.start) for r in rows],
            rule=False,
        )
    )
    if args.start:
        _print_start_reasons(rows, vary_cols)
    print(f"{len(df)} points, {len(failed)} failed")
    for _, row in failed.head(5).iterrows():
        print(f"  failed at {row['temperature_C']:g} C: {row['error']}")
    if len(failed) > 5:
        print(f"  ... and {len(failed) - 5} more (see the error column)")
    if out is not None:
        figures = [*FIGURES, *(["sweep_start.png"] if args.start else [])] if args.plot else []
        print(
            f"written: {out}/{table_file}, sweep.json, results.jsonl"
            + "".join(f", {f}" for f in figures)
            + ("" if args.plot else " (figures: add --plot)")
        )
    return report_failures("points", len(failed), len(df), where)


def _headers(vary_cols: list[str], start: bool) -> list[str]:
    return [
        "T [C]",
        *[c.split(".", 1)[1] for c in vary_cols],
        "speed [rpm]",
        "mean I [A]",
        "peak I [A]",
        "min U [V]",
        "drag [N m]",
        *(["started", "idle [s]", "fire [s]", "misfires"] if start else []),
        "status",
    ]


def _cells(row, vary_cols: list[str], start: bool) -> list[str]:
    cells = [
        num(row["temperature_C"], "g"),
        *[str(row[c]) for c in vary_cols],
        num(row["mean_crank_speed_rpm"], ".1f"),
        num(row["mean_current_A"], ".1f"),
        num(row["peak_current_A"], ".0f"),
        num(row["min_battery_voltage_V"], ".2f"),
        num(row["mean_drag_torque_Nm"], ".1f"),
    ]
    if start:
        started = row["started"]
        cells += [
            "-" if started is None else ("yes" if started else "no"),
            num(row["time_to_idle_s"], ".3f"),
            num(row["time_to_first_fire_s"], ".3f"),
            num(row["misfires"], ".0f"),
        ]
    return [*cells, row["status"]]


def _print_start_reasons(rows, vary_cols) -> None:
    """One line per reason a start failed, with the points it failed at."""
    by_reason: dict[str, list[str]] = {}
    for row in rows:
        if row["started"] is False:
            where = ", ".join(
                [
                    f"{row['temperature_C']:g} C",
                    *(f"{c.split('.', 1)[1]}={row[c]}" for c in vary_cols),
                ]
            )
            by_reason.setdefault(row["start_reason"], []).append(where)
    for reason, where in by_reason.items():
        print(f"no start ({reason}): {'; '.join(where)}")
