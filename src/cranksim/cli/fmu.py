"""``cranksim fmu``: export the cranking system as an FMI 2.0 co-simulation FMU
(:func:`cranksim.export_fmu`)."""

from __future__ import annotations

import argparse
from pathlib import Path

from cranksim.cli.common import PARAMS_HELP_COLON, add_out_argument, add_params_arguments


def add(subparsers) -> None:
    """Add the ``fmu`` sub-command to an argparse ``subparsers`` object."""
    p = subparsers.add_parser(
        "fmu",
        help="export the cranking system as an FMI 2.0 co-simulation FMU",
        description="Export the cranking system as an FMI 2.0 co-simulation FMU (built "
        "with pythonfmu). The parameter set is embedded in the FMU; the host sets "
        "temperature, battery, cable and initial-angle parameters, drives the inputs "
        "(external supply voltage, solenoid signal) and reads crank speed, motor speed, "
        "current, starter voltage and drag torque. The FMU runs cranksim's Python code: "
        "cranksim must be importable in the Python interpreter that runs it (for a "
        "Python host such as FMPy: the host's environment).",
    )
    add_params_arguments(
        p,
        params_help=PARAMS_HELP_COLON,
        set_help="override one parameter before embedding it (SI value, TOML syntax); repeatable",
        dest="set",
    )
    add_out_argument(p, "FILE.fmu", "the FMU file to write (replaced atomically)", required=True)


def run(args: argparse.Namespace) -> int:
    """Build the FMU; print where it was written."""
    from cranksim import export_fmu

    out = export_fmu(args.params, Path(args.out), args.set)
    print(f"FMU written to {out}")
    return 0
