"""``cranksim params``: list, show, derive (``new``), compare (``diff``) and check parameter
sets (:mod:`cranksim.params`)."""

from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import Any

from cranksim.cli.common import (
    DEFAULT_PARAMS,
    PARAMS_HELP_COLON,
    PROG,
    add_json_argument,
    add_params_arguments,
    fmt,
    load_from_args,
    print_json,
    table,
    warn,
)
from cranksim.cli.output import fit_terminal, parameter_doc, source_text
from cranksim.errors import CranksimError


def add(subparsers) -> None:
    p = subparsers.add_parser("params", help="list, show, check, derive and compare parameter sets")
    sub = p.add_subparsers(dest="params_command", metavar="ACTION", required=True)
    sub.add_parser("list", help="built-in parameter sets with their descriptions")
    s = sub.add_parser("show", help="every value of a set with SI unit, status and source")
    add_params_arguments(
        s.add_argument_group("parameters"), DEFAULT_PARAMS, params_help=PARAMS_HELP_COLON
    )
    add_json_argument(s)
    s.add_argument(
        "name",
        nargs="?",
        metavar="NAME",
        default=None,
        help="set name or TOML file (default: --params)",
    )
    s.add_argument(
        "--toml",
        action="store_true",
        help="print the complete set as a parameter file (every value with its "
        "provenance; it loads back to the same values)",
    )
    n = sub.add_parser(
        "new",
        help="write a parameter file derived from a set (base = NAME), common fields as comments",
    )
    n.add_argument("file", metavar="FILE.toml", help="the file to write")
    n.add_argument(
        "--from",
        dest="base",
        metavar="NAME_OR_FILE",
        default=DEFAULT_PARAMS,
        help=f"the base: a built-in set or a parameter file (default: {DEFAULT_PARAMS})",
    )
    n.add_argument("--name", default=None, help="meta.name of the new set (default: FILE's stem)")
    n.add_argument("--force", action="store_true", help="replace FILE if it exists")
    d = sub.add_parser(
        "diff", help="the fields in which two sets differ, with values, units and sources"
    )
    add_json_argument(d)
    d.add_argument("a", metavar="A", help="set name or TOML file")
    d.add_argument("b", metavar="B", help="set name or TOML file")
    c = sub.add_parser("check", help="validate a parameter file; exit 2 listing every problem")
    add_params_arguments(
        c.add_argument_group("parameters"), DEFAULT_PARAMS, params_help=PARAMS_HELP_COLON
    )
    c.add_argument("file", metavar="FILE", help="TOML file (or built-in set name)")
    c.add_argument(
        "--strict",
        action="store_true",
        help="values outside the typical range of cranking systems are errors, not warnings",
    )


def run(args: argparse.Namespace) -> int:
    return ACTIONS[args.params_command](args)


def _list(args: argparse.Namespace) -> int:
    from cranksim import available_sets, load_params

    rows = [[name, load_params(name).params.meta.description] for name in available_sets()]
    print(table(["name", "description"], rows, right=False))
    return 0


def _show(args: argparse.Namespace) -> int:
    if args.name is not None:
        args.params = args.name
    if args.toml and args.json:
        raise CranksimError("params show: --toml and --json exclude each other; give one")
    loaded = load_from_args(args)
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
    doc = parameter_doc(loaded)
    if args.json:
        out: dict[str, Any] = {"name": loaded.params.meta.name, "parameters": doc}
        if loaded.is_derived:
            out["base_chain"] = loaded.chain
        print_json(out, indent=2)
        return 0
    rows = [  # meta (name, description) is in the heading line
        [
            f"{s}.{k}",
            fmt(e["value"], exact=True),
            e["unit"] or "-",
            e["status"] or "-",
            source_text(e),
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
    print(fit_terminal(text))
    return 0


def _new(args: argparse.Namespace) -> int:
    from cranksim import available_sets, load_params
    from cranksim.io.atomic import write_file_atomically
    from cranksim.params.derive import derived_template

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


def _diff(args: argparse.Namespace) -> int:
    from cranksim import load_params
    from cranksim.params.derive import diff_params

    a, b = load_params(args.a), load_params(args.b)
    for message in [*a.warnings, *b.warnings]:  # on stderr, as every command's
        warn(message)
    rows = diff_params(a, b)
    if args.json:
        side = {"a": a, "b": b}
        doc = {
            k: {"origin": v.origin, "name": v.params.meta.name, "base_chain": v.chain}
            for k, v in side.items()
        }
        print_json({**doc, "count": len(rows), "differences": rows}, indent=2)
        return 0
    print(f"A: {a.params.meta.name} ({' -> '.join(a.chain)})")
    print(f"B: {b.params.meta.name} ({' -> '.join(b.chain)})\n")
    if not rows:
        print("no parameter differs")
        return 0

    def side_text(entry: dict[str, Any]) -> str:
        parts = [entry["status"] or "", source_text(entry)]
        return ": ".join(p for p in parts if p) or "-"

    body = [
        [
            r["parameter"],
            fmt(r["a"]["value"], exact=True),
            fmt(r["b"]["value"], exact=True),
            r["unit"] or "-",
            "" if r["relative_change"] is None else f"{100 * r['relative_change']:+.3g} %",
            side_text(r["a"]),
            side_text(r["b"]),
        ]
        for r in rows
    ]
    headers = ["parameter", "A", "B", "unit [SI]", "change", "source A", "source B"]
    print(fit_terminal(table(headers, body, right=False)))
    print(f"\n{len(rows)} parameter{'s' if len(rows) != 1 else ''} differ")
    return 0


def _check(args: argparse.Namespace) -> int:
    from cranksim import load_params, operating_point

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


ACTIONS = {"list": _list, "show": _show, "new": _new, "diff": _diff, "check": _check}
