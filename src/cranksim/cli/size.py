"""``cranksim size``: the cheapest (or lightest) battery, cable and starter of a catalogue
that start at a temperature with a stated probability over an uncertainty file
(:func:`cranksim.studies.montecarlo.size_system`)."""

from __future__ import annotations

import argparse
import contextlib

from cranksim.cli import bands
from cranksim.cli.common import (
    AIDS,
    IMPROVED_PARAMS,
    PER_CASE,
    add_json_argument,
    add_out_argument,
    add_params_arguments,
    add_plot_argument,
    finite,
    load_from_args,
    num,
    print_json,
    report_failures,
    runner_options,
    table,
)


def add(subparsers) -> None:
    p = subparsers.add_parser(
        "size",
        help="the cheapest battery, cable and starter that start at T with a stated probability",
        description="Start every combination of a catalogue's batteries (rated capacity and "
        "cold-cranking current, through the CCA-to-Thevenin derivation), cables (copper "
        "cross-section and length) and starters (a parameter-set fragment each) from key-on "
        "at --start-at for the same samples of an uncertainty file, and report the cheapest "
        "combination (by a column of the catalogue) that starts in at least --confidence of "
        "them, with the started fraction and margin of every combination. Example catalogue: "
        "examples/sizing_catalogue.toml.",
    )
    p.add_argument(
        "--start-at",
        type=finite,
        required=True,
        metavar="C",
        help="ambient temperature of the start [degC]",
    )
    p.add_argument(
        "--candidates",
        required=True,
        metavar="FILE",
        help="the catalogue (TOML: [[battery]], [[cable]], [[starter]] with a name, "
        "a source and numeric columns such as price_EUR, mass_kg)",
    )
    p.add_argument(
        "--confidence",
        type=finite,
        default=0.9,
        metavar="P",
        help="fraction of the samples that must start, 0 < P < 1 (default 0.9)",
    )
    p.add_argument(
        "--by",
        default="price_EUR",
        metavar="COLUMN",
        help="the catalogue column to minimise, e.g. price (price_EUR) or mass "
        "(mass_kg) (default price_EUR)",
    )
    p.add_argument(
        "--aid", choices=AIDS, default=None, help="start aid (default: the set's start.aid)"
    )
    add_params_arguments(p, IMPROVED_PARAMS)
    add_json_argument(p)
    add_out_argument(
        p, "DIR", "write sizing.csv, summary.json and results.jsonl (streamed) into DIR"
    )
    add_plot_argument(p, "sizing.png")
    bands.add_band_arguments(p, samples=40, sobol=0, drivers=None)
    p.set_defaults(uncertainty="default")


def _column(by: str, catalogue) -> str:
    """``--by``: a column of the catalogue, or the one column named ``by_<unit>``."""
    cols = catalogue.columns()
    if by in cols:
        return by
    prefixed = [c for c in cols if c.startswith(by + "_")]
    return prefixed[0] if len(prefixed) == 1 else by  # else the library names the columns


def run(args: argparse.Namespace) -> int:
    from cranksim.studies.montecarlo import load_catalogue, size_system

    cat = load_catalogue(args.candidates)
    by = _column(args.by, cat)
    options = {"conditions.temperature": ("--start-at", PER_CASE)}
    if args.aid is not None:
        options["start.aid"] = ("--aid", args.aid)
    base = load_from_args(args, options=options)
    runner = runner_options(args)
    unc, seed = bands.uncertainty_of(args, base), bands.seed_of(args, "size")
    out = bands._out(args)
    try:
        with bands._locked(out) if out is not None else contextlib.nullcontext():
            r = size_system(
                base,
                unc,
                cat,
                args.start_at,
                confidence=args.confidence,
                by=by,
                aid=args.aid,
                samples=args.samples or args.band_samples,
                seed=seed,
                **runner,
            )
            doc = {
                "command": "size",
                "uncertainty": str(unc),
                "catalogue": cat.origin,
                **r.summary(),
            }
            if out is not None:
                bands.write_outputs(out, "sizing", r.table, doc, "csv")
                if args.plot:
                    from cranksim.plotting.bands import plot_sizing

                    plot_sizing(r, out / "sizing.png")
    except KeyboardInterrupt:
        return bands._interrupted("size", out, seed)
    failed = int((r.samples_table["status"] != "ok").sum())
    where = None if out is None else f"{out}/results.jsonl"
    if args.json:
        print_json(doc)
    else:
        _print(r, cat, unc)
    return report_failures("starts", failed, len(r.samples_table), where)


def _print(r, cat, unc) -> None:
    print(
        f"Sizing at {r.temperature_C:+g} C (aid {r.aid}) for {r.confidence:g} of "
        f"{r.samples} samples of {unc} (seed {r.seed}), cheapest by {r.by}; {cat.origin}\n"
    )
    rows = [
        [
            t["battery"],
            t["cable"],
            t["starter"],
            num(t["cost"], "g"),
            f"{t['started']}/{t['n']}",
            f"{num(t['ci_low'], '.2f')} .. {num(t['ci_high'], '.2f')}",
            num(t["margin"], "+.2f"),
            "yes" if t["feasible"] else "no",
        ]
        for t in r.table.to_dict("records")
    ]
    heads = ["battery", "cable", "starter", r.by, "started", "95 % interval", "margin", "enough"]
    print(table(heads, rows, right=False))
    if r.chosen is None:
        best = r.table.sort_values("fraction", ascending=False, kind="stable").iloc[0]
        print(
            f"\nno combination starts in {r.confidence:g} of the samples; the best: "
            f"{best['battery']}, {best['cable']}, {best['starter']} "
            f"({best['started']} of {best['n']})"
        )
        return
    for label, k in (("chosen", r.chosen), ("next cheaper battery", r.neighbour)):
        if k is not None:
            t = r.table.loc[k]
            print(
                f"\n{label}: {t['battery']}, {t['cable']}, {t['starter']} ({r.by} "
                f"{t['cost']:g}): started {t['started']} of {t['n']}, margin "
                f"{t['margin']:+.2f}"
            )
