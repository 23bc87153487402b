"""``cranksim report``: one self-contained HTML file for a run or a sweep.

Only parses, calls :func:`cranksim.studies.report.report_data` (the studies) and
:func:`cranksim.report.html.build_report` (the page) and prints.
"""

from __future__ import annotations

import sys
from pathlib import Path

from cranksim.cli.common import (
    FORCE_DEST,
    PER_CASE,
    add_duration_argument,
    add_out_argument,
    add_params_arguments,
    add_temperature_argument,
    add_temperatures_argument,
    check_duration,
    check_min_speed,
    load_from_args,
    temperatures_of,
)
from cranksim.errors import CranksimError


def add(subparsers) -> None:
    """Add the ``report`` sub-command to an argparse ``subparsers`` object."""
    p = subparsers.add_parser(
        "report",
        help="write a self-contained HTML report of a run or a temperature sweep",
        description="Simulate and write one self-contained HTML file (figures embedded, "
        "opens offline): the system and every parameter with its status and source, the "
        "summary metrics, the energy audit, the thesis-style diagrams and the validation "
        "table. Several temperatures make a sweep report with the sweep table and figures and "
        "the starting-limit temperature. A Start section runs whole starts from key-on on a "
        "small temperature grid, unaided and with glow plugs. A simulation that fails is "
        "reported in the page; the command then exits with 2.",
    )
    add_params_arguments(p, set_help="override one parameter (SI, TOML syntax); repeatable")
    add_temperature_argument(
        p, "ambient temperature [degC] of a run report (default: the set's conditions.temperature)"
    )
    add_temperatures_argument(
        p,
        "ambient temperatures [degC] of a sweep report: START:STOP:STEP such as -30:90:20 or a "
        "comma list",
    )
    add_duration_argument(p)
    p.add_argument(
        "--min-speed",
        type=float,
        default=100.0,
        metavar="RPM",
        help="minimum starting speed of the engine for the limit temperature [rpm] (default 100)",
    )
    p.add_argument(
        "--start-temperatures",
        default="-30:20:10",
        metavar="START:STOP:STEP",
        help="temperature grid [degC] of the Start section (whole starts, unaided and with "
        "glow plugs): START:STOP:STEP, a comma list or one value (default -30:20:10); "
        "'none': no Start section",
    )
    add_out_argument(p, "FILE.html", "the HTML file to write", required=True)
    p.add_argument(
        "--force",
        action="store_true",
        dest=FORCE_DEST,
        help="replace FILE.html even if cranksim did not write it (default: refuse an existing "
        "file without cranksim's marker, e.g. one of cranksim 0.3, which wrote none)",
    )


def _temperatures(args, loaded) -> list[float]:
    temps = temperatures_of(args, None)
    if temps is None:  # the set's own
        return [round(float(loaded.params.conditions.temperature) - 273.15, 10)]
    return temps


def _start_temperatures(text: str) -> list[float]:
    from cranksim.report.html import check_temperatures
    from cranksim.studies.sweep import parse_range

    if text.strip().lower() == "none":
        return []
    return check_temperatures(parse_range(text, "--start-temperatures"))


def run(args) -> int:
    """``cranksim report``: build the report, write it, say where (and what failed)."""
    from cranksim.report.html import (
        build_report,
        check_report_path,
        check_temperatures,
        report_data,
    )

    out = Path(args.out)
    check_report_path(out)  # before anything runs
    check_duration(args.duration)
    check_min_speed(args.min_speed)
    options = {"simulation.duration": ("--duration", args.duration)}
    if args.temperature is not None or args.temperatures is not None:
        axis = "--temperature" if args.temperature is not None else "--temperatures"
        options["conditions.temperature"] = (axis, PER_CASE)
    loaded = load_from_args(args, options=options)
    temps = check_temperatures(_temperatures(args, loaded))
    start_temps = _start_temperatures(args.start_temperatures)
    if len(temps) > 1:
        print(
            f"cranksim report: {len(temps)} temperatures, a sweep and a limit search; this "
            "takes a while",
            file=sys.stderr,
        )
    data = report_data(
        loaded,
        temps,
        duration=args.duration,
        min_speed_rpm=args.min_speed,
        start_temperatures_C=start_temps,
    )
    report = build_report(data)
    report.write(out)
    if report.failures:
        what = "; ".join(f"{f.where}: {f.message}" for f in report.failures[:3])
        more = f" (and {len(report.failures) - 3} more)" if len(report.failures) > 3 else ""
        raise CranksimError(
            f"report written to {out}, but {len(report.failures)} part(s) failed: {what}{more}"
        )
    print(f"report written to {out}")
    return 0
