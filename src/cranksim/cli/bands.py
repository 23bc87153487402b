"""``--uncertainty FILE`` on ``simulate``, ``start``, ``sweep`` and ``limit --criterion
start``: the P10/P50/P90 bands of :mod:`cranksim.studies.montecarlo` and, with
``--drivers``, what drives them (Sobol' indices and a tornado).

Not a command: the options of the bands (:func:`add_band_arguments`), their checks, and the
runs, outputs and printing shared by those four commands. Every simulation goes through the
study runner (local Dask cluster by default, ``--workers 0`` in-process, ``--scheduler
ADDRESS`` an existing cluster); with ``--out DIR`` it streams to ``DIR/results.jsonl`` and
``--resume`` (with the same ``--seed``) continues a killed study with identical bands. The
outputs: ``bands.csv`` (or ``limit_band.csv``; one row per sample), ``summary.json`` (the
quantiles, the factors and the declaration used, the drivers) and with ``--plot`` the
figures of :mod:`cranksim.plotting.bands`.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import sys
from pathlib import Path
from typing import Any

from cranksim.cli.common import (
    EXIT_INTERRUPTED,
    PROG,
    add_cluster_arguments,
    add_progress_argument,
    add_resume_argument,
    check_writable,
    jsonable,
    non_negative_int,
    num,
    positive_int,
    print_json,
    report_failures,
    runner_options,
    table,
)
from cranksim.errors import CranksimError

BAND_ONLY = "band_only_options"  # the runner options a command has only for its bands


def add_band_arguments(p: Any, *, samples: int, sobol: int, drivers: str | None) -> None:
    """The options of the bands; ``drivers``: what ``--drivers`` analyses (None: none)."""
    g = p.add_argument_group("uncertainty bands (--uncertainty)")
    g.add_argument(
        "--uncertainty",
        default=None,
        metavar="FILE",
        help="P10/P50/P90 bands over the samples of an uncertainty file (TOML: "
        "model-form choices and sourced parameter ranges, docs/uncertainty.md); "
        "'default': the set's shipped file",
    )
    g.add_argument(
        "--samples",
        type=positive_int,
        default=None,
        metavar="N",
        help=f"Monte Carlo samples of the bands (default {samples})",
    )
    g.add_argument(
        "--seed",
        type=non_negative_int,
        default=None,
        metavar="S",
        help="seed of the samples (default: drawn, printed on stderr and recorded "
        "in summary.json; --resume needs it)",
    )
    if drivers is not None:
        g.add_argument(
            "--drivers",
            action="store_true",
            help=f"also what drives {drivers}: Sobol' indices (SALib) and a tornado",
        )
        g.add_argument(
            "--sobol",
            type=non_negative_int,
            default=None,
            metavar="N_BASE",
            help=f"Sobol' base sample of --drivers, a power of two: N_BASE x "
            f"(factors + 2) runs (default {sobol}); 0: the tornado only",
        )
    own = getattr(p, "_option_string_actions", {})
    added = []
    if "--workers" not in own:
        add_cluster_arguments(g)
        added += ["--workers", "--scheduler"]
    if "--resume" not in own:
        add_resume_argument(g, "band study")
        added.append("--resume")
    if "--no-progress" not in own:
        add_progress_argument(g)
    p.set_defaults(band_samples=samples, band_sobol=sobol, **{BAND_ONLY: tuple(added)})


def wanted(args: argparse.Namespace) -> bool:
    """True with ``--uncertainty``; a band option without it is an error."""
    if getattr(args, "uncertainty", None) is not None:
        return True
    stray = [o for o in ("--samples", "--seed", "--drivers", "--sobol") if _given(args, o)]
    stray += [o for o in getattr(args, BAND_ONLY, ()) if _given(args, o)]
    if stray:
        raise CranksimError(
            f"{', '.join(stray)} belong{'s' if len(stray) == 1 else ''} to the bands: give "
            "--uncertainty FILE (or --uncertainty default) too, or leave "
            f"{'it' if len(stray) == 1 else 'them'} out"
        )
    return False


def _given(args: argparse.Namespace, option: str) -> bool:
    return getattr(args, option[2:].replace("-", "_"), None) not in (None, False)


def temperature_C(args: argparse.Namespace, loaded) -> float:
    """The band's temperature [degC]: the set's (``--temperature`` is already in it)."""
    return round(float(loaded.params.conditions.temperature) - 273.15, 10)


def uncertainty_of(args: argparse.Namespace, loaded) -> Path:
    """The file of ``--uncertainty`` ('default': the set's shipped file)."""
    from cranksim.studies.montecarlo import default_uncertainty

    if args.uncertainty.strip().lower() == "default":
        return default_uncertainty(str(loaded.params.meta.name))
    path = Path(args.uncertainty)
    if not path.is_file():
        raise CranksimError(f"--uncertainty {args.uncertainty}: no such file")
    return path


def seed_of(args: argparse.Namespace, command: str) -> int:
    """``--seed``, or a drawn one printed on stderr (an interrupted study needs it)."""
    if args.seed is not None:
        return int(args.seed)
    if getattr(args, "resume", False):
        raise CranksimError(
            "--resume needs the --seed of the interrupted study (printed when "
            "it started, and in its summary.json)"
        )
    import secrets

    seed = secrets.randbits(32)
    print(
        f"{PROG} {command}: seed {seed} (continue an interrupted study with --seed {seed} "
        "--resume)",
        file=sys.stderr,
    )
    return seed


def _out(args: argparse.Namespace) -> Path | None:
    out = None if args.out is None else Path(args.out)
    if out is not None:
        check_writable(out)
    return out


def _locked(out: Path | None):
    if out is None:
        return contextlib.nullcontext()
    from cranksim.io.atomic import study_folder

    return study_folder(out)


def write_outputs(out: Path, stem: str, df: Any, doc: dict[str, Any], fmt: str) -> None:
    """``out/<stem>.csv`` (or .parquet) and ``out/summary.json``, each atomically."""
    from cranksim.io.atomic import ensure_study_folder, write_file_atomically
    from cranksim.io.tables import write_study_table
    from cranksim.results.columns import describe_columns

    doc = jsonable(doc)
    ensure_study_folder(out, doc["command"])
    write_study_table(
        out,
        stem,
        df,
        fmt,
        columns=describe_columns(df.columns),
        metadata={"kind": f"{doc['command']} {stem}"},
        float_format="%.10g",
    )
    write_file_atomically(out / "summary.json", json.dumps(doc, indent=2, allow_nan=False))


def _interrupted(command: str, out: Path | None, seed: int) -> int:
    where = (
        (
            f"finished runs are saved in {out / 'results.jsonl'}; run the same command with "
            f"--seed {seed} --resume to continue"
        )
        if out
        else "nothing was saved (no --out)"
    )
    print(f"{PROG} {command}: interrupted; {where}", file=sys.stderr)
    return EXIT_INTERRUPTED


def run_bands(
    args, loaded, temperatures: list[float], command: str, *, start=False, duration=None
) -> int:
    """The bands of ``simulate``/``start``/``sweep`` at ``temperatures`` [degC]; ``duration``:
    the simulated time of each cranking run [s] (default the set's)."""
    from cranksim.studies.montecarlo import bands, speed_drivers

    runner = runner_options(args)
    unc, seed, out = uncertainty_of(args, loaded), seed_of(args, command), _out(args)
    kw: dict[str, Any] = {"start": start}
    if duration is not None:
        kw["duration"] = duration
    if start and command == "start":  # the start's own metrics: a token cranking run beside
        from cranksim.studies.montecarlo.limit_band import CRANKING_DURATION

        kw.update(metrics=(), duration=CRANKING_DURATION)
    try:
        with _locked(out):
            b = bands(
                loaded, unc, temperatures, args.samples or args.band_samples, seed, **kw, **runner
            )
            d = None
            if getattr(args, "drivers", False):
                n = args.band_sobol if args.sobol is None else args.sobol
                d = speed_drivers(
                    loaded,
                    unc,
                    temperatures[0],
                    n or None,
                    seed,
                    **{**runner, "resume": out is not None},
                )
            doc = {
                "command": command,
                "uncertainty": str(unc),
                "bands": b.summary(),
                "drivers": None if d is None else d.summary(),
            }
            if out is not None:
                write_outputs(out, "bands", b.table, doc, getattr(args, "table_format", "csv"))
                if args.plot:
                    _band_figures(out, b, d)
    except KeyboardInterrupt:
        return _interrupted(command, out, seed)
    where = None if out is None else f"the status and error columns of {out}/bands.csv"
    if args.json:
        print_json(doc)
    else:
        print_bands(b, loaded, unc)
        if d is not None:
            print_drivers(d, f"at {temperatures[0]:+g} C")
        if out is not None:
            print(
                f"\nwritten: {out}/bands.csv, summary.json, results.jsonl"
                + (", bands.png" if args.plot else "")
            )
    return report_failures("runs", b.failed, len(b.table), where)


def _band_figures(out: Path, b, d) -> None:
    from cranksim.plotting.bands import plot_bands, plot_drivers

    plot_bands(b, out / "bands.png")
    if d is not None:
        plot_drivers(d, out / "drivers.png")


def print_bands(b, loaded, unc: Path) -> None:
    """The quantile table (and the started fractions) of a :class:`Bands`."""
    print(
        f"Bands of {loaded.params.meta.name}: {b.samples} samples of {len(b.factors)} "
        f"factors of {unc} (seed {b.seed}); {b.failed} failed\n"
    )
    rows = [
        [num(r["temperature_C"], "g"), r["metric"], *(num(r[p], ".4g") for p in QS), str(r["n"])]
        for r in b.quantiles.to_dict("records")
    ]
    print(table(["T [C]", "metric", "P10", "P50", "P90", "n"], rows))
    for r in [] if b.started is None else b.started.to_dict("records"):
        print(
            f"started at {r['temperature_C']:+g} C: {r['started']} of {r['n']} "
            f"({num(r['fraction'], '.3f')}; 95 % interval {num(r['ci_low'], '.3f')} .. "
            f"{num(r['ci_high'], '.3f')})"
        )
    if "time_to_idle_s" in set(b.quantiles["metric"]):
        print("(time_to_idle_s: a start that does not reach idle counts as infinitely long, '-')")


QS = ("p10", "p50", "p90")


def print_drivers(d, where: str) -> None:
    """The tornado and Sobol' indices of a :class:`Drivers`, largest first."""
    tor = d.tornado.table.set_index("parameter")
    sob = None if d.sobol is None else d.sobol.indices.set_index("parameter")
    order = list(tor.index) if sob is None else list(sob.index)
    head = f"\nWhat drives {d.metric} {where} (tornado: each factor alone at its 5th/95th "
    head += "percentile or every choice"
    if sob is not None:
        head += f"; Sobol' N = {d.sobol.n_base}, {d.sobol.evaluations} runs, 95 % CI"
    print(head + f"; centre {d.tornado.center_value:.4g}):")
    rows = []
    for k, name in enumerate(order, 1):
        t = tor.loc[name]
        cells = [
            str(k),
            name,
            f"{_v(t['value_low'])} .. {_v(t['value_high'])}",
            num(t["swing"], ".3g"),
        ]
        if sob is not None:
            s = sob.loc[name]
            cells += [
                f"{s['ST']:.3f} +- {s['ST_conf']:.3f}",
                f"{s['S1']:.3f} +- {s['S1_conf']:.3f}",
            ]
        rows.append(cells)
    heads = ["rank", "factor", "low .. high", "swing", *(["ST", "S1"] if sob is not None else [])]
    print(table(heads, rows, right=False))
    if d.censored:
        print(f"({d.censored} Sobol' runs at a range end: a limit outside the search range)")


def _v(x: Any) -> str:
    return x if isinstance(x, str) else num(float(x), ".4g")


def _limit_text(value: float, lo: float, hi: float) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "-"
    if value == -math.inf:
        return f"below {lo:+g} C"
    if value == math.inf:
        return f"above {hi:+g} C"
    return f"{value:+.1f} C"


def run_limit_band(args, loaded, t_low: float, t_high: float) -> int:
    """``limit --criterion start --uncertainty``: the start-limit band (and its drivers)."""
    from cranksim.studies.montecarlo import limit_drivers, start_limit_band

    runner = runner_options(args)
    unc, seed, out = uncertainty_of(args, loaded), seed_of(args, "limit"), _out(args)
    window = {"aid": args.aid, "t_low_C": t_low, "t_high_C": t_high}
    try:
        with _locked(out):
            lb = start_limit_band(
                loaded, unc, args.samples or args.band_samples, seed, **window, **runner
            )
            d = None
            if args.drivers:
                n = args.band_sobol if args.sobol is None else args.sobol
                run = {k: v for k, v in runner.items() if k != "out_dir"}
                d = limit_drivers(loaded, unc, n or None, seed, out_dir=out, **window, **run)
            doc = {
                "command": "limit",
                "criterion": "start",
                "uncertainty": str(unc),
                "band": lb.summary(),
                "drivers": None if d is None else d.summary(),
            }
            if out is not None:
                write_outputs(out, "limit_band", lb.table, doc, "csv")
                if args.plot:
                    from cranksim.plotting.bands import plot_limit_band

                    plot_limit_band(lb, out / "limit_band.png")
                    _band_figures_drivers(out, d)
    except KeyboardInterrupt:
        return _interrupted("limit", out, seed)
    if args.json:
        print_json(doc)
        return 0
    q, counts = lb.quantiles, doc["band"]["status_counts"]
    print(
        f"Start-limit band of {loaded.params.meta.name} (aid {lb.aid}): {lb.samples} samples "
        f"of {unc} (seed {lb.seed}), {lb.resolution_K:g} K resolution on {t_low:+g} .. "
        f"{t_high:+g} C; {lb.evaluations} starts"
    )
    print(
        "  "
        + "   ".join(f"{p.upper()} {_limit_text(q[p], t_low, t_high)}" for p in QS)
        + "   ("
        + ", ".join(f"{k} {v}" for k, v in counts.items())
        + ")"
    )
    if d is not None:
        print_drivers(d, "(the lowest temperature that reaches idle)")
    if out is not None:
        print(f"\nwritten: {out}/limit_band.csv, summary.json, results.jsonl")
    return 0


def _band_figures_drivers(out: Path, d) -> None:
    if d is not None:
        from cranksim.plotting.bands import plot_drivers

        plot_drivers(d, out / "drivers.png")
