"""The ``calibrate`` sub-command: fit parameters to a characteristic table or measured traces.

The handler takes the parsed arguments and returns the exit code: 0 when the fit converged
with no parameter on a bound, 1 when it did not converge or a parameter ended on a bound
(the file is written all the same, with the warning in its header), 2 for user errors
(raised as :class:`~cranksim.errors.CranksimError`; the main CLI prints them). With
``--json`` it prints one JSON object on stdout and nothing else. Temperatures are in degC.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

from cranksim.cli.common import (
    add_align_current_argument,
    add_json_argument,
    add_out_argument,
    add_params_arguments,
    check_parent_folder,
    check_writable,
    load_from_args,
    num,
    positive_int,
    print_json,
    table,
    temperature_spec,
    warn,
)
from cranksim.errors import CranksimError


def add(subparsers) -> None:
    """Add the ``calibrate`` sub-command to an argparse ``subparsers`` object."""
    p = subparsers.add_parser(
        "calibrate",
        help="fit parameters to a starter characteristic or measured traces",
        description="Fit the parameters named by --fit (bounded least squares, "
        "scipy.optimize.least_squares) to starter characteristic tables (CSV with the "
        "columns of the thesis characteristic: temperature_C, load_torque_Nm, source, "
        "current_A, input_voltage_V, output_power_kW, output_speed_rpm) and/or measured "
        "cranking traces (anything 'cranksim compare' reads), and write the parameter set "
        "with the fitted values marked 'calibrated', their standard uncertainty and the data "
        "they were fitted to.",
        epilog="Exit code 1: the fit did not converge or a parameter ended on a bound (the "
        "file is written anyway and says so). Example: cranksim calibrate --params "
        "r78m45-bench --fit starter.r_stray_ref --fit starter.kt_no_load_ref:0.004:0.009 "
        "--against table.csv --source supplier --temperatures 20 --out fitted.toml",
    )
    p.add_argument(
        "--fit",
        action="append",
        required=True,
        metavar="SECTION.KEY[:LO:HI]",
        help="parameter to fit, optionally with bounds [SI] (default the schema's "
        "bounds; an empty bound keeps the schema's); repeatable",
    )
    p.add_argument(
        "--against",
        action="append",
        required=True,
        metavar="FILE",
        help="characteristic table (a CSV with load_torque_Nm and source columns), "
        "measured trace (.csv, .xlsx) or compression reading (a TOML file with a "
        "[compression] table); repeatable",
    )
    p.add_argument(
        "--source",
        default="supplier",
        metavar="NAME",
        help="rows of a characteristic table to fit (its 'source' column; "
        "default supplier; 'all' for every row)",
    )
    p.add_argument(
        "--temperatures",
        type=temperature_spec,
        nargs="+",
        default=None,
        metavar="SPEC",
        help="rows of a characteristic table at these temperatures [degC]: values, comma "
        "lists or START:STOP:STEP (default all)",
    )
    add_params_arguments(
        p,
        params_help="built-in parameter set or TOML file; its values are "
        "the initial guesses (default {default})",
    )
    p.add_argument(
        "--force",
        action="store_true",
        help="accept data at temperatures outside the model's validity range "
        "-30..+90 C (the temperature laws are extrapolated)",
    )
    add_align_current_argument(
        p,
        "traces: align the instant the measured current first "
        "exceeds this [A] on the simulated one (default 50); 'none' "
        "keeps the recorded time",
    )
    p.add_argument(
        "--domain",
        choices=("auto", "angle", "time"),
        default="auto",
        help="traces: compare the settled part at equal crank angle, then at equal "
        "time (auto, default), or in one domain only",
    )
    p.add_argument(
        "--battery-voltage",
        action="store_true",
        help="traces: also fit the measured battery voltage",
    )
    p.add_argument(
        "--max-nfev",
        type=positive_int,
        default=None,
        metavar="N",
        help="most residual evaluations per stage (default 30 + 10 x parameters)",
    )
    add_out_argument(p, "NEW.toml", "the calibrated parameter file to write", required=True)
    p.add_argument(
        "--report",
        default=None,
        metavar="DIR",
        help="write calibration.json (per-point residuals) and calibration.png "
        "into DIR (replaced as a whole)",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress line on stderr")
    add_json_argument(p)


def _check_out_file(path: Path) -> None:
    if path.is_dir():
        raise CranksimError(
            f"--out {path}: is a folder; give the parameter file to write (e.g. fitted.toml)"
        )
    if path.suffix.lower() != ".toml":
        raise CranksimError(f"--out {path}: the parameter file must end in .toml")
    check_parent_folder(path)


def _read_data(args) -> list:
    """The characteristic tables and traces of ``--against``."""
    from cranksim.studies.calibrate import (
        is_characteristic_file,
        is_compression_file,
        read_characteristic,
        read_compression_reading,
        read_trace,
    )

    data = []
    source = None if args.source == "all" else args.source
    temps = None if args.temperatures is None else [t for ts in args.temperatures for t in ts]
    for path in args.against:
        if not Path(path).is_file():
            raise CranksimError(f"--against {path}: no such file")
        if is_characteristic_file(path):
            data.append(read_characteristic(path, source, temps))
        elif is_compression_file(path):
            data.append(read_compression_reading(path))
        else:
            data.append(
                read_trace(
                    path,
                    force=args.force,
                    align_current_A=args.align_current,
                    domain=args.domain,
                    battery_voltage=args.battery_voltage,
                )
            )
    return data


def run(args) -> int:
    """``cranksim calibrate``: read the data, fit, write the set (and the report), print."""
    from cranksim import calibrate
    from cranksim.plotting.calibrate import write_calibration_report
    from cranksim.studies.calibrate import write_calibrated

    out = Path(args.out)
    _check_out_file(out)
    report = None if args.report is None else Path(args.report)
    if report is not None:
        check_writable(report)
    base = load_from_args(args)
    data = _read_data(args)
    show = not args.json and not args.no_progress and sys.stderr.isatty()

    def progress(k: int, cost: float) -> None:
        if show:
            print(f"\rcalibrate: evaluation {k}, cost {cost:.6g}   ", end="", file=sys.stderr,
                  flush=True)  # fmt: skip

    try:
        cal = calibrate(
            base, args.fit, data, force=args.force, max_nfev=args.max_nfev, progress=progress
        )
    finally:
        if show:
            print(file=sys.stderr)
    write_calibrated(cal, out)
    if report is not None:
        write_calibration_report(cal, report)
    code = 0 if cal.converged and not cal.on_bound else 1
    doc = cal.to_json()
    summary = {k: v for k, v in doc.items() if k not in ("datasets", "covariance")}
    summary["datasets"] = [
        {k: v for k, v in ds.items() if k not in ("points", "curves", "measured")}
        for ds in doc["datasets"]
    ]
    if args.json:
        print_json({"command": "calibrate", **summary, "out": str(out), "report": args.report})
        return code
    _print(base, cal, doc)
    print(
        f"\nwritten: {out}"
        + (f"; report {report}/calibration.json, calibration.png" if report is not None else "")
    )
    return code


def _print(base, cal, doc) -> None:
    print(f"Calibration of {base.params.meta.name} ({base.origin})")
    print(f"fitted to: {cal.fitted_to}")
    print(
        f"{'converged' if cal.converged else 'NOT CONVERGED'}: {cal.message}; "
        f"{cal.evaluations} evaluations, {cal.residuals} residuals, residual std "
        f"{cal.residual_std:.4g}\n"
    )
    rows = []
    for p in cal.parameters:
        rel = p.sigma / abs(p.value) * 100 if p.value and math.isfinite(p.sigma) else None
        rows.append(
            [
                p.path,
                num(p.initial, ".6g"),
                num(p.value, ".6g"),
                num(p.sigma),
                num(rel, ".2f"),
                p.unit or "-",
                p.on_bound or "",
            ]
        )
    print(
        table(
            ["parameter", "initial", "fitted", "std. unc.", "unc. [%]", "unit", "on bound"],
            rows,
            right=False,
        )
    )
    if len(cal.parameters) > 1:
        names = [p.path.split(".")[-1] for p in cal.parameters]
        crow = [
            [names[i]] + [num(float(c), "+.3f") for c in cal.correlation[i]]
            for i in range(len(names))
        ]
        print("\ncorrelation")
        print(table(["", *names], crow))
    for ds in doc["datasets"]:
        if ds["kind"] == "characteristic":
            errs = ", ".join(
                f"{q} {100 * v:.2f} %" for q, v in ds["max_abs_relative_error"].items()
            )
            print(f"\n{ds['data']}: max |relative error| {errs}")
        elif ds["kind"] == "compression":
            bars = ", ".join(f"{p['model_bar']:.2f}" for p in ds["points"])
            print(f"\n{ds['data']}: model {bars} bar")
        else:
            errs = ", ".join(
                f"{q.rsplit('_', 1)[0]} {v:.4g} {q.rsplit('_', 1)[1]}"
                for q, v in ds["rms_error"].items()
            )
            print(f"\n{ds['data']}: RMS errors {errs}")
    for w in cal.warnings:
        warn(w)
