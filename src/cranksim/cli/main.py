"""The ``cranksim`` command line: one sub-command per public function, thin.

Each command parses its arguments, calls the public API and prints. Commands that produce
numbers accept ``--json`` and then print exactly one JSON object on stdout. Temperatures
are given in degC and angles in degrees on the command line; the API gets SI.

Exit codes: 0 success, 1 a validation case failed, 2 a usage or user error (one message on
stderr, prefixed ``cranksim: error:``), 130 interrupted.
"""

from __future__ import annotations

import argparse
import contextlib
import math
import os
import shutil
import sys
import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from cranksim.cli.common import (
    BENCH_PARAMS,
    DEFAULT_PARAMS,
    EXIT_INTERRUPTED,
    FORCE_DEST,
    PARAMS_HELP_COLON,
    PROG,
    SET_HELP_SI,
    add_format_argument,
    add_json_argument,
    add_out_argument,
    add_params_arguments,
    add_temperature_argument,
    allow_negative_values,
    check_parent_folder,
    check_writable,
    error,
    finite,
    load_from_args,
    positive_int,
    print_json,
    table,
    warn,
    warn_conflicts,
)
from cranksim.errors import CranksimError, CranksimWarning
from cranksim.io.atomic import locked_folder


# ---------------------------------------------------------------- output helpers
def _fmt(value: Any, exact: bool = False) -> str:
    """A value for a text table: 5 significant digits, or ``exact`` (shortest round trip)."""
    if isinstance(value, bool) or value is None:
        return str(value).lower() if isinstance(value, bool) else "-"
    if isinstance(value, float):
        return repr(value) if exact else f"{value:.5g}"
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_fmt(v, exact) for v in value) + "]"
    return str(value)


def _celsius_to_kelvin(value: float | None) -> float | None:
    from cranksim.units import celsius_to_kelvin

    # rounded so that -30 C is recorded as 243.15 K, not 243.14999999999998
    return None if value is None else round(float(celsius_to_kelvin(value)), 10)


def _load(args: argparse.Namespace, extra: Sequence[str] = ()):
    return load_from_args(args, extra, dest="set")  # the main commands keep --set in args.set


# ---------------------------------------------------------------- params
def cmd_params_list(args: argparse.Namespace) -> int:
    from cranksim.params.loader import available_sets, load_params

    rows = []
    for name in available_sets():
        rows.append([name, load_params(name).params.meta.description])
    print(table(["name", "description"], rows, right=False))
    return 0


def _parameter_doc(loaded) -> dict[str, dict[str, dict[str, Any]]]:
    from cranksim.params.derive import value_source
    from cranksim.params.schema import field_unit

    doc: dict[str, dict[str, dict[str, Any]]] = {}
    values = loaded.params.model_dump(mode="json")  # not to_dict(): no meta.base_chain here
    for section, entries in values.items():
        if entries is None:
            continue
        doc[section] = {}
        for key, value in entries.items():
            info = value_source(loaded, section, key)
            doc[section][key] = {
                "value": value,
                "unit": field_unit(section, key),
                "status": info["status"],
                "source": info["source"],
            }
            if loaded.is_derived:  # which file of the chain gave it (None: a default)
                doc[section][key]["defined_in"] = info["defined_in"]
    return doc


def _source_text(entry: dict[str, Any]) -> str:
    """The source column of a table: the source, else the file of a chain that gave it."""
    if entry.get("source"):
        return entry["source"]
    return f"(in {entry['defined_in']})" if entry.get("defined_in") else ""


def _fit_terminal(text: str) -> str:
    if sys.stdout.isatty():  # cut long sources at the terminal edge; --json has them whole
        width = shutil.get_terminal_size().columns
        text = "\n".join(
            ln if len(ln) <= width else ln[: width - 1] + "…" for ln in text.splitlines()
        )
    return text


def cmd_params_show(args: argparse.Namespace) -> int:
    if args.name is not None:
        args.params = args.name
    if args.toml and args.json:
        raise CranksimError("params show: --toml and --json exclude each other; give one")
    loaded = _load(args)
    if args.toml:
        from cranksim.params.loader import to_toml

        where = " -> ".join(loaded.chain) if loaded.is_derived else loaded.origin
        print(
            f"# {loaded.params.meta.name}: the complete parameter set of {where}\n"
            f"# (printed by {PROG} params show --toml: no base needed; every value is SI\n"
            "# with its status and source; it loads back to the same values).\n"
        )
        print(to_toml(loaded), end="")
        return 0
    doc = _parameter_doc(loaded)
    if args.json:
        out: dict[str, Any] = {"name": loaded.params.meta.name, "parameters": doc}
        if loaded.is_derived:
            out["base_chain"] = loaded.chain
        print_json(out, indent=2)
        return 0
    rows = [  # meta (name, description) is in the heading line
        [
            f"{s}.{k}",
            _fmt(e["value"], exact=True),
            e["unit"] or "-",
            e["status"] or "-",
            _source_text(e),
        ]
        for s, entries in doc.items()
        if s != "meta"
        for k, e in entries.items()
    ]
    text = table(["parameter", "value", "unit [SI]", "status", "source"], rows, right=False)
    print(f"{loaded.params.meta.name}: {loaded.params.meta.description} ({loaded.origin})")
    if loaded.is_derived:
        print(f"base chain: {' -> '.join(loaded.chain)}")
    print()
    print(_fit_terminal(text))
    return 0


def cmd_params_new(args: argparse.Namespace) -> int:
    from cranksim.io.atomic import write_file_atomically
    from cranksim.params.derive import derived_template
    from cranksim.params.loader import available_sets, load_params

    path = Path(args.file)
    if path.suffix != ".toml":
        raise CranksimError(f"params new {args.file}: a parameter file's name ends in .toml")
    if path.is_dir():
        raise CranksimError(f"params new {args.file}: is a folder; give the file to write")
    if (path.exists() or path.is_symlink()) and not args.force:
        raise CranksimError(
            f"params new {args.file}: the file exists; --force replaces it (or choose another name)"
        )
    base = load_params(args.base)  # a base that does not load is refused before writing
    if args.base in available_sets():
        ref = args.base
    else:  # the base = line is relative to the new file's folder
        target = Path(os.path.abspath(args.base))
        try:
            ref = Path(os.path.relpath(target, Path(os.path.abspath(path)).parent)).as_posix()
        except ValueError:  # another drive (Windows)
            ref = target.as_posix()
    name = args.name if args.name is not None else path.stem
    write_file_atomically(path, derived_template(base, ref, name))
    print(f"{path}: written, derived from {base.origin} (base = {ref!r})")
    print(f"edit it, then: {PROG} params check {path}; {PROG} params diff {args.base} {path}")
    return 0


def cmd_params_diff(args: argparse.Namespace) -> int:
    from cranksim.params.derive import diff_params
    from cranksim.params.loader import load_params

    a, b = load_params(args.a), load_params(args.b)
    for message in [*a.warnings, *b.warnings]:  # on stderr, as every command's
        warn(message)
    rows = diff_params(a, b)
    if args.json:
        print_json(
            {
                "a": {"origin": a.origin, "name": a.params.meta.name, "base_chain": a.chain},
                "b": {"origin": b.origin, "name": b.params.meta.name, "base_chain": b.chain},
                "count": len(rows),
                "differences": rows,
            },
            indent=2,
        )
        return 0
    print(f"A: {a.params.meta.name} ({' -> '.join(a.chain)})")
    print(f"B: {b.params.meta.name} ({' -> '.join(b.chain)})\n")
    if not rows:
        print("no parameter differs")
        return 0

    def side(entry: dict[str, Any]) -> str:
        parts = [entry["status"] or "", _source_text(entry)]
        return ": ".join(p for p in parts if p) or "-"

    body = [
        [
            r["parameter"],
            _fmt(r["a"]["value"], exact=True),
            _fmt(r["b"]["value"], exact=True),
            r["unit"] or "-",
            "" if r["relative_change"] is None else f"{100 * r['relative_change']:+.3g} %",
            side(r["a"]),
            side(r["b"]),
        ]
        for r in rows
    ]
    headers = ["parameter", "A", "B", "unit [SI]", "change", "source A", "source B"]
    print(_fit_terminal(table(headers, body, right=False)))
    print(f"\n{len(rows)} parameter{'s' if len(rows) != 1 else ''} differ")
    return 0


def cmd_params_check(args: argparse.Namespace) -> int:
    from cranksim.model.operating import operating_point
    from cranksim.params.loader import load_params

    loaded = load_params(args.file, args.set)
    operating_point(loaded)  # the temperature laws at the set's own conditions
    if loaded.warnings and args.strict:
        n = len(loaded.warnings)
        raise CranksimError(
            f"{args.file}: {n} value{'s' if n > 1 else ''} outside the typical range "
            "(--strict makes these errors):\n  " + "\n  ".join(loaded.warnings)
        )
    for message in loaded.warnings:
        warn(message)
    note = f" ({len(loaded.warnings)} warnings)" if loaded.warnings else ""
    if loaded.is_derived:
        note += f" (base chain: {' -> '.join(loaded.chain)})"
    print(f"{args.file}: ok{note}")
    return 0


def check_plot_file(value: str, option: str = "--plot") -> Path:
    """The PNG path of ``--plot``: not a folder, a .png name, in a writable folder."""
    path = Path(value)
    if path.is_dir() or value.endswith(("/", "\\")):
        raise CranksimError(
            f"{option} {value}: is a folder; give the name of the PNG file to write "
            f"(e.g. {option} {path / 'characteristic.png'})"
        )
    if path.suffix.lower() != ".png":
        raise CranksimError(f"{option} {value}: the figure is a PNG file; give a name ending .png")
    probe = check_parent_folder(path)
    if not os.access(probe, os.W_OK | os.X_OK):
        raise CranksimError(f"{option} {value}: cannot write there, {probe} is not writable")
    return path


# ---------------------------------------------------------------- characteristic
CHAR_COLUMNS = (
    ("load_torque_Nm", "{:.1f}"),
    ("current_A", "{:.1f}"),
    ("input_voltage_V", "{:.2f}"),
    ("output_power_kW", "{:.3f}"),
    ("output_speed_rpm", "{:.0f}"),
    ("efficiency", "{:.3f}"),
)


def cmd_characteristic(args: argparse.Namespace) -> int:
    from cranksim.studies.characteristic import characteristic, full_curve

    if args.plot is not None:
        check_plot_file(args.plot)
    if args.temperature is not None:
        warn_conflicts(args.set, {"conditions.temperature": "--temperature"})
    loaded = _load(args)
    temperature = _celsius_to_kelvin(args.temperature)
    char = characteristic(loaded, temperature, args.load)
    if args.plot is not None:
        from cranksim.plotting.run import plot_characteristic

        plot_characteristic(full_curve(loaded, temperature), args.plot)
    doc = char.to_json()
    if args.json:
        print_json(doc, indent=2)
        return 0
    print(
        f"Starter characteristic of {loaded.params.meta.name} at {doc['temperature_C']:+g} C "
        "(steady state; torque, speed and power at the starter output shaft)\n"
    )
    rows = [[fmt.format(r[name]) for name, fmt in CHAR_COLUMNS] for r in doc["rows"]]
    print(table([name for name, _ in CHAR_COLUMNS], rows))
    if args.plot is not None:
        print(f"\nfigure written to {args.plot}")
    return 0


# ---------------------------------------------------------------- validate
def cmd_validate(args: argparse.Namespace) -> int:
    from cranksim.studies.validation import run_validation

    cases = run_validation(_load(args))
    failed = [c for c in cases if not c.passed]
    if args.json:
        print_json({"cases": [c.to_json() for c in cases]}, indent=2)
    else:
        rows = [
            [c.name, f"{c.max_error:.4g}", f"{c.tolerance:g}", "pass" if c.passed else "FAIL"]
            for c in cases
        ]
        print(table(["case", "max error", "tolerance", "result"], rows, right=False))
        print()
        for c in cases:
            print(f"{c.name}: {c.detail}")
        print(f"\n{len(cases) - len(failed)} of {len(cases)} cases passed")
    return 1 if failed else 0


# ---------------------------------------------------------------- simulate
def _print_summary(loaded, summary: dict[str, Any]) -> None:
    audit = summary.get("energy_audit", {})
    head = {k: v for k, v in summary.items() if k != "energy_audit"}
    print(f"Cranking simulation of {loaded.params.meta.name} ({loaded.origin})\n")
    print(table(["metric", "value"], [[k, _fmt(v)] for k, v in head.items()], right=False))
    if audit:
        chem = audit.get("battery_chemical_J") or 0.0
        rows = []
        for k, v in audit.items():
            share = f"{100 * v / chem:.2f}" if chem and k.endswith("_J") else ""
            if k == "closure_error_fraction":
                share = f"{100 * v:.4f}"
            rows.append([k, _fmt(v), share])
        print(
            "\nEnergy audit (battery_chemical_J = losses + work on gas and valve springs + "
            "energy stored at the end)\n"
        )
        print(table(["energy", "value", "% of chemical"], rows, right=False))
        print(
            f"\nclosure error: {audit.get('closure_error_J', float('nan')):.4g} J = "
            f"{100 * audit.get('closure_error_fraction', float('nan')):.4f} % of the "
            "chemical energy"
        )


def cmd_simulate(args: argparse.Namespace) -> int:
    from cranksim.io.result_folder import write_result
    from cranksim.model.operating import operating_point
    from cranksim.params.loader import apply_overrides
    from cranksim.solve.simulate import simulate

    if args.plot and args.out is None:
        raise CranksimError("--plot needs --out DIR: the figures are written into that folder")
    extra = []
    if args.stiff_source:
        extra.append("models.battery=stiff")
    if args.no_solenoid:
        extra.append("solenoid.enabled=false")
    if args.duration is not None:
        extra.append(f"simulation.duration={args.duration!r}")
    if args.time_step is not None:
        extra.append(f"simulation.time_step={args.time_step!r}")
    if args.initial_angle is not None:
        extra.append(f"conditions.initial_crank_angle={math.radians(args.initial_angle)!r}")
    options = {
        "models.battery": "--stiff-source" if args.stiff_source else None,
        "solenoid.enabled": "--no-solenoid" if args.no_solenoid else None,
        "simulation.duration": None if args.duration is None else "--duration",
        "simulation.time_step": None if args.time_step is None else "--time-step",
        "conditions.initial_crank_angle": None if args.initial_angle is None else "--initial-angle",
        "conditions.temperature": None if args.temperature is None else "--temperature",
    }
    warn_conflicts(args.set, {k: v for k, v in options.items() if v})
    loaded = _load(args, extra)
    temperature = _celsius_to_kelvin(args.temperature)
    if temperature is not None:
        # check the range first (its message is in degC, as given), then record the value
        # in the parameters so that summary.json holds the conditions actually used
        operating_point(loaded, temperature)
        loaded = apply_overrides(loaded, {"conditions.temperature": temperature})
    out = None if args.out is None else Path(args.out)
    if out is not None:
        check_writable(out)
    # --out is locked from here to the written folder: a second run into it is refused
    with contextlib.nullcontext() if out is None else locked_folder(out):
        result = simulate(
            loaded, temperature, per_cylinder=args.per_cylinder, record_every=args.record_every
        )
        if out is not None:
            if args.plot:
                from cranksim.plotting.run import plot_result

                # plot_result into the temporary folder: what save_run does, in any format
                write_result(
                    result,
                    out,
                    extra=lambda tmp: plot_result(result, tmp),
                    format=args.table_format,
                )
            else:
                write_result(result, out, format=args.table_format)
    if args.json:
        print_json(result.summary, indent=2)
        return 0
    _print_summary(loaded, result.summary)
    if out is not None:
        print(f"\nresults written to {out}/")
    return 0


# ---------------------------------------------------------------- parser
def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``cranksim`` command."""
    from cranksim import __version__

    def common(default: str) -> argparse.ArgumentParser:
        p = argparse.ArgumentParser(add_help=False)
        add_params_arguments(
            p.add_argument_group("parameters"),
            default,
            params_help=PARAMS_HELP_COLON,
            set_help=SET_HELP_SI,
            dest="set",
        )
        return p

    json_opt = argparse.ArgumentParser(add_help=False)
    add_json_argument(json_opt)

    def command(subs, name: str, default: str, help: str, with_json: bool = True):
        parents = [common(default), json_opt] if with_json else [common(default)]
        return subs.add_parser(name, parents=parents, help=help)

    parser = argparse.ArgumentParser(
        prog=PROG,
        description="Simulator of engine cranking systems (battery, cable, PMDC starter, "
        "crank-angle resolved diesel engine losses).",
        epilog="Temperatures are in degC, angles in degrees; parameter values are SI.",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    # params
    p_params = sub.add_parser("params", help="list, show, check, derive and compare parameter sets")
    psub = p_params.add_subparsers(dest="params_command", metavar="ACTION", required=True)
    p = psub.add_parser("list", help="built-in parameter sets with their descriptions")
    p.set_defaults(func=cmd_params_list)
    p = command(
        psub, "show", DEFAULT_PARAMS, "every value of a set with SI unit, status and source"
    )
    p.add_argument(
        "name",
        nargs="?",
        metavar="NAME",
        default=None,
        help="set name or TOML file (default: --params)",
    )
    p.add_argument(
        "--toml",
        action="store_true",
        help="print the complete set as a parameter file (every value with its provenance; "
        "it loads back to the same values)",
    )
    p.set_defaults(func=cmd_params_show)
    p = psub.add_parser(
        "new",
        help="write a parameter file derived from a set (base = NAME), common fields as comments",
    )
    p.add_argument("file", metavar="FILE.toml", help="the file to write")
    p.add_argument(
        "--from",
        dest="base",
        metavar="NAME_OR_FILE",
        default=DEFAULT_PARAMS,
        help=f"the base: a built-in set or a parameter file (default: {DEFAULT_PARAMS})",
    )
    p.add_argument("--name", default=None, help="meta.name of the new set (default: FILE's stem)")
    p.add_argument("--force", action="store_true", help="replace FILE if it exists")
    p.set_defaults(func=cmd_params_new)
    p = psub.add_parser(
        "diff",
        parents=[json_opt],
        help="the fields in which two sets differ, with values, units and sources",
    )
    p.add_argument("a", metavar="A", help="set name or TOML file")
    p.add_argument("b", metavar="B", help="set name or TOML file")
    p.set_defaults(func=cmd_params_diff)
    p = command(
        psub,
        "check",
        DEFAULT_PARAMS,
        "validate a parameter file; exit 2 listing every problem",
        with_json=False,
    )
    p.add_argument("file", metavar="FILE", help="TOML file (or built-in set name)")
    p.add_argument(
        "--strict",
        action="store_true",
        help="values outside the typical range of cranking systems are errors, not warnings",
    )
    p.set_defaults(func=cmd_params_check)

    # characteristic
    p = command(
        sub, "characteristic", BENCH_PARAMS, "steady-state starter characteristic (thesis 3.8)"
    )
    add_temperature_argument(p, "ambient temperature [degC] (default: the set's, +20 C)")
    p.add_argument(
        "--load",
        type=finite,
        nargs="+",
        metavar="NM",
        default=[0.0, 5.0, 10.0, 15.0, 20.0],
        help="load torques at the starter output shaft [N m] (default: 0 5 10 15 20)",
    )
    p.add_argument(
        "--plot",
        metavar="FILE.png",
        default=None,
        help="also draw the full curve, no load to stall (thesis Figure 3.2)",
    )
    p.set_defaults(func=cmd_characteristic)

    # validate
    p = command(
        sub,
        "validate",
        BENCH_PARAMS,
        "compare with the thesis's published tables; exit 1 on a failure",
    )
    p.set_defaults(func=cmd_validate)

    # simulate
    p = command(sub, "simulate", DEFAULT_PARAMS, "simulate a cranking run of the complete system")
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
    p.add_argument("--plot", action="store_true", help="also write PNG figures into --out DIR")
    p.set_defaults(func=cmd_simulate)

    # the study commands live in their own modules (same conventions: func(args) -> code)
    from cranksim.cli.calibrate import add_calibrate_command
    from cranksim.cli.compare import add_compare_command
    from cranksim.cli.compression import add_compression_command
    from cranksim.cli.fmu import add_fmu_command
    from cranksim.cli.montecarlo import add_montecarlo_command
    from cranksim.cli.report import add_report_command
    from cranksim.cli.start import add_start_command
    from cranksim.cli.studies import add_study_commands

    add_study_commands(sub)
    add_calibrate_command(sub)
    add_fmu_command(sub)
    add_compare_command(sub)
    add_compression_command(sub)
    add_start_command(sub)
    add_report_command(sub)
    add_montecarlo_command(sub)
    __import__("cranksim.cli.friction", fromlist=["add"]).add(sub)
    allow_negative_values(parser)  # -1e1, -1e-3, -30:90:10 are values in every command
    return parser


def _warning_printer(texts: set[str], more: list[str]):
    """A ``warnings.showwarning`` that prints cranksim's own warnings (extrapolation) on
    stderr as ``cranksim: warning: ...``: the first of each kind (its text before ``"; at "``)
    in full, other new texts of that kind only collected in ``more``; other warnings as
    Python does."""
    default = warnings.showwarning

    def show(message, category, filename, lineno, file=None, line=None) -> None:
        if not issubclass(category, CranksimWarning):
            default(message, category, filename, lineno, file, line)
            return
        text = str(message)
        if text in texts:
            return
        kinds = {t.split("; at ")[0] for t in texts}
        texts.add(text)
        if text.split("; at ")[0] in kinds:
            more.append(text)
        else:
            warn(text)

    return show


def _run(args: argparse.Namespace) -> int:
    """``args.func(args)`` with cranksim's warnings printed by :func:`_warning_printer`."""
    texts: set[str] = set()
    more: list[str] = []
    with warnings.catch_warnings():
        warnings.simplefilter("always", CranksimWarning)
        warnings.showwarning = _warning_printer(texts, more)
        try:
            return int(args.func(args))
        finally:
            if more:
                warn(f"... and at {len(more)} more temperature(s) outside the fitted range")


def main(argv: list[str] | None = None) -> int:
    """Run the ``cranksim`` command; returns the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # usage errors (2), --help/--version (0)
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
    try:
        from cranksim.io.atomic import forcing

        with forcing(getattr(args, FORCE_DEST, False)):  # --force of the --out DIR commands
            return _run(args)
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:  # e.g. `cranksim params show | head`
        try:
            sys.stdout = open(os.devnull, "w")  # silence the flush at exit
        except OSError:
            pass
        return 141
    except (CranksimError, OSError) as exc:
        message = str(exc)
        if isinstance(exc, OSError) and not isinstance(exc, CranksimError):
            where = f": {exc.filename}" if getattr(exc, "filename", None) else ""
            message = f"{exc.strerror or exc}{where}"
        error(message)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
