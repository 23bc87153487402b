"""``cranksim validate``: the starter model against the thesis's published tables and the
supplier's rows (:func:`cranksim.run_validation`); exit code 1 when a case fails."""

from __future__ import annotations

import argparse

from cranksim.cli.common import (
    BENCH_PARAMS,
    PARAMS_HELP_COLON,
    add_json_argument,
    add_params_arguments,
    load_from_args,
    print_json,
    table,
)


def add(subparsers) -> None:
    p = subparsers.add_parser(
        "validate", help="compare with the thesis's published tables; exit 1 on a failure"
    )
    add_params_arguments(
        p.add_argument_group("parameters"), BENCH_PARAMS, params_help=PARAMS_HELP_COLON
    )
    add_json_argument(p)


def run(args: argparse.Namespace) -> int:
    from cranksim import run_validation

    cases = run_validation(load_from_args(args))
    failed = [c for c in cases if not c.passed]
    if args.json:
        print_json({"cases": [c.to_json() for c in cases]}, indent=2)
        return 1 if failed else 0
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
