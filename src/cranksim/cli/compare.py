"""``cranksim compare``: a measured cranking run against the simulation
(:func:`cranksim.studies.measurements.compare_file`; the figure
:func:`cranksim.plotting.compare.write_comparison`)."""

from __future__ import annotations

from pathlib import Path

from cranksim.cli.common import (
    PER_CASE,
    add_align_current_argument,
    add_duration_argument,
    add_json_argument,
    add_out_argument,
    add_params_arguments,
    add_temperature_argument,
    check_duration,
    check_writable,
    finite,
    load_from_args,
    num,
    print_json,
    table,
)
from cranksim.errors import CranksimError


def add(subparsers) -> None:
    """Add the ``compare`` sub-command to an argparse ``subparsers`` object."""
    p = subparsers.add_parser(
        "compare",
        help="compare a measured cranking run (CSV, Excel) with the simulation",
        description="Read a measured cranking trace, simulate the same run and report the "
        "errors of the model (mean speed, RMS of speed, current and voltage, peak current, "
        "speed oscillation, minimum battery voltage); error = simulated - measured. The "
        "measured time is shifted so that t = 0 is where the measured current first exceeds "
        "--align-current (the simulation's t = 0).",
        epilog="Default column names: time_s|time_ms, crank_speed_rpm|crank_speed_rad_s, "
        "current_A|current_kA, starter_voltage_V, battery_voltage_V, temperature_C; a unit in "
        "brackets ('time [ms]') works too.",
    )
    p.add_argument(
        "--measurement",
        required=True,
        metavar="FILE",
        help="measured trace: .csv, .xlsx (or .xls with xlrd)",
    )
    add_temperature_argument(
        p,
        "ambient temperature of the run [degC] (default: the file's "
        "temperature column mean or its 'temperature_C = ...' line)",
    )
    add_params_arguments(p)
    p.add_argument(
        "--columns",
        action="extend",
        nargs="+",
        default=[],
        metavar="QUANTITY=COLUMN",
        help="column of a quantity (time, crank_speed, current, starter_voltage, "
        "battery_voltage, temperature), e.g. crank_speed='n [1/min]'; "
        "QUANTITY= leaves an optional column out",
    )
    p.add_argument(
        "--units",
        action="extend",
        nargs="+",
        default=[],
        metavar="QUANTITY=UNIT",
        help="unit of a column whose name does not say it: time s|ms|us, "
        "crank_speed rpm|rad/s, current A|kA, voltages V|mV, temperature C|K",
    )
    p.add_argument(
        "--sheet",
        default=None,
        metavar="NAME",
        help="sheet of a workbook (name or 1-based number; default the first)",
    )
    p.add_argument(
        "--measured-voltage",
        action="store_true",
        help="drive cable and starter with the measured battery voltage instead "
        "of the battery model (thesis 5.3.1)",
    )
    add_align_current_argument(
        p,
        "t = 0 where the measured current first exceeds this [A] "
        "(default 50); 'none' keeps the recorded time",
    )
    add_duration_argument(
        p, "compare only the first S seconds after t = 0 (default the record)", type=finite
    )
    p.add_argument(
        "--force",
        action="store_true",
        help="read a measurement whose temperature is outside -30..+90 C",
    )
    add_out_argument(
        p,
        "DIR",
        "write comparison.json, comparison.csv and comparison.png into DIR (replaced as a whole)",
    )
    add_json_argument(p)


def _pairs(items: list[str], option: str, allow_empty: bool) -> dict[str, str | None]:
    out: dict[str, str | None] = {}
    for text in items:
        key, sep, value = text.partition("=")
        key, value = key.strip(), value.strip()
        if not sep or not key or (not value and not allow_empty):
            raise CranksimError(
                f"{option} {text!r}: expected QUANTITY=VALUE, e.g. "
                + ("crank_speed='n [1/min]'" if option == "--columns" else "time=ms")
            )
        if key in out:
            raise CranksimError(f"{option}: {key} given twice")
        out[key] = value or None
    return out


def run(args) -> int:
    """``cranksim compare``: read, simulate, compare, write, print."""
    from cranksim.plotting.compare import write_comparison
    from cranksim.studies.measurements import compare_file

    columns = _pairs(args.columns, "--columns", allow_empty=True)
    units = _pairs(args.units, "--units", allow_empty=False)
    check_duration(args.duration)
    out = None if args.out is None else Path(args.out)
    if out is not None:
        check_writable(out)
    options = {"conditions.temperature": ("the measurement's temperature", PER_CASE)}
    if args.duration is not None:
        options["simulation.duration"] = ("--duration", args.duration)
    loaded = load_from_args(args, options=options)
    cmp = compare_file(
        args.measurement,
        loaded,
        columns=columns,
        units=units,
        sheet=args.sheet,
        temperature_C=args.temperature,
        force=args.force,
        drive_with_measured_voltage=args.measured_voltage,
        duration=args.duration,
        align_current_A=args.align_current,
    )
    m = cmp.measurement
    if out is not None:
        write_comparison(cmp, out)
    doc = {"command": "compare", **cmp.to_json(), "out": args.out}
    if args.json:
        print_json(doc)
        return 0
    mt = cmp.metrics
    meas = doc["measurement"]
    print(
        f"Comparison of {m.source} ({meas['temperature_C']:+.1f} C, "
        f"{m.temperature_source}) with {loaded.origin}"
        + (", driven by the measured battery voltage" if args.measured_voltage else "")
    )
    a = cmp.alignment
    if "shift_s" in a:
        print(
            f"time aligned: t = 0 where the measured current first exceeds "
            f"{a['threshold_A']:g} A (recorded time {a['measured_crossing_s']:.4g} s)"
        )
    else:
        print("time as recorded (no alignment)")
    w = cmp.settled_window_s
    print(
        f"compared {cmp.samples} samples over {doc['compared_window_s'][0]:.3g}.."
        f"{doc['compared_window_s'][1]:.4g} s; "
        f"settled window {w[0]:.3g}..{w[1]:.4g} s; error = simulated - measured\n"
    )
    rows = []
    for label, key, unit in (
        ("mean crank speed (settled)", "mean_crank_speed", "rpm"),
        ("speed oscillation p-p (settled)", "speed_oscillation", "rpm"),
        ("peak current", "peak_current", "A"),
        ("mean current (settled)", "mean_current", "A"),
        ("min battery voltage", "min_battery_voltage", "V"),
    ):
        pct = mt.get(f"{key}_error_percent")
        rows.append(
            [
                f"{label} [{unit}]",
                num(mt.get(f"{key}_measured_{unit}")),
                num(mt.get(f"{key}_simulated_{unit}")),
                num(mt.get(f"{key}_error_{unit}"), "+.4g"),
                num(pct, "+.2f") if pct is not None else "-",
            ]
        )
    print(table(["metric", "measured", "simulated", "error", "error [%]"], rows, right=False))
    print(
        "\nRMS errors: "
        + ", ".join(
            f"{name} {num(mt.get(key))} {unit}"
            for name, key, unit in (
                ("crank speed", "rms_crank_speed_error_rpm", "rpm"),
                ("current", "rms_current_error_A", "A"),
                ("starter voltage", "rms_starter_voltage_error_V", "V"),
                ("battery voltage", "rms_battery_voltage_error_V", "V"),
            )
        )
    )
    if out is not None:
        print(f"\nwritten: {out}/comparison.json, comparison.csv, comparison.png")
    return 0
