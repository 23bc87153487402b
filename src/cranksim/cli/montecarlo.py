"""``cranksim montecarlo``: Monte Carlo, tornado and Sobol' indices from a spread file.

Only argument parsing and printing; the work is :func:`cranksim.studies.montecarlo.run_study`,
the figures (with ``--plot``) :func:`cranksim.plotting.montecarlo.write_study_figures`.
User errors raise :class:`~cranksim.errors.CranksimError` (the main CLI maps them to exit
code 2) before anything is written.
"""

from __future__ import annotations

import argparse
import math
import secrets
import sys
from pathlib import Path
from typing import Any

from cranksim.cli.common import (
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
    celsius_to_kelvin,
    check_duration,
    check_min_speed,
    check_study_temperature,
    load_from_args,
    positive_int,
    print_json,
    report_failures,
)
from cranksim.errors import CranksimError

EXIT_SOBOL_FAILED = 1  # the study was written, but the Sobol' indices could not be computed


def add(subparsers: Any) -> argparse.ArgumentParser:
    """Add the ``montecarlo`` sub-command to an argparse ``subparsers`` object."""
    p = subparsers.add_parser(
        "montecarlo",
        help="Monte Carlo study with Sobol' sensitivity from a spread file",
        description="Sample the parameter distributions of a spread file (TOML), simulate each "
        "sample at the study temperature, and report the percentiles and histograms of every "
        "metric, the probability of cranking below the minimum starting speed, a one-at-a-time "
        "tornado and Sobol' indices (SALib). Writes DIR/results.jsonl, samples.csv, "
        "summary.json and with --plot mc_histograms.png, tornado.png, sobol.png. Exit code "
        "1: the study was written but the Sobol' indices could not be computed (failed "
        "simulations).",
    )
    p.add_argument(
        "--samples",
        type=positive_int,
        required=True,
        metavar="N",
        help="number of Monte Carlo samples",
    )
    p.add_argument("--spread", required=True, metavar="FILE", help="spread file (TOML)")
    p.add_argument(
        "--seed",
        type=int,
        default=None,
        metavar="S",
        help="random seed (default: drawn, and recorded in summary.json)",
    )
    p.add_argument(
        "--sobol",
        type=int,
        default=64,
        metavar="N_BASE",
        help="Sobol' base sample size, a power of two: N_BASE x (parameters + 2) "
        "extra simulations; 0 skips the Sobol' analysis (default 64)",
    )
    p.add_argument(
        "--metric",
        default="mean_crank_speed_rpm",
        metavar="NAME",
        help="metric of the tornado and the Sobol' indices (default mean_crank_speed_rpm)",
    )
    add_params_arguments(p, set_help="override a parameter (repeatable)")
    add_temperature_argument(
        p, "study temperature [degC] (default: the spread file's temperature_C)", type=float
    )
    p.add_argument(
        "--min-speed",
        type=float,
        default=None,
        metavar="RPM",
        dest="min_speed",
        help="minimum starting speed [rpm] (default: the spread file's min_speed_rpm)",
    )
    add_cluster_arguments(p)
    add_resume_argument(p, "study (same seed and inputs)")
    add_progress_argument(p)
    add_duration_argument(p, "simulated time per case [s] (default: the set's simulation.duration)")
    add_out_argument(p, "DIR", "output folder (default montecarlo_<spread file name>)")
    add_plot_argument(p, "mc_histograms.png, tornado.png and sobol.png")
    add_format_argument(p, "the samples table")
    add_json_argument(p, "print one JSON object (the summary) and nothing else")
    return p


def _check_args(args: argparse.Namespace) -> None:
    if args.samples < 1:
        raise CranksimError(f"--samples {args.samples}: must be >= 1")
    if args.sobol < 0 or (args.sobol and args.sobol & (args.sobol - 1)) or args.sobol == 1:
        raise CranksimError(
            f"--sobol {args.sobol}: must be 0 (skip) or a power of two >= 2, e.g. 64"
        )
    if args.seed is not None and args.seed < 0:
        raise CranksimError(f"--seed {args.seed}: must be >= 0")
    if args.resume and args.seed is None:
        raise CranksimError(
            "--resume needs the --seed of the interrupted study (it was "
            "printed when that study started)"
        )
    if args.workers is not None and args.workers < 0:
        raise CranksimError(f"--workers {args.workers}: must be >= 0")
    if args.workers is not None and args.scheduler is not None:
        raise CranksimError(
            "give --workers (a local cluster) or --scheduler (an existing one), not both"
        )
    for name in ("temperature", "min_speed", "duration"):
        v = getattr(args, name)
        if v is not None and not math.isfinite(v):
            raise CranksimError(f"--{name.replace('_', '-')} {v!r}: must be a finite number")
    check_study_temperature(args.temperature, "--temperature")
    check_duration(args.duration)
    if args.min_speed is not None:
        check_min_speed(args.min_speed)
    from cranksim.io.limits import check_study

    check_study(args.samples)  # before anything is read; again with the spread's parameters


def study_runs(samples: int, sobol: int, parameters: int) -> int:
    """Simulations of a study: the samples, a tornado (2 per parameter + the centre) and
    Saltelli's N (d + 2) for the Sobol' indices."""
    return samples + 2 * parameters + 1 + (sobol * (parameters + 2) if sobol else 0)


def run(args: argparse.Namespace) -> int:
    """Run the study described by the parsed ``args``; returns the exit code."""
    from cranksim.io.limits import check_study
    from cranksim.io.tables import table_name
    from cranksim.studies.montecarlo import check_metric, load_spread, run_study
    from cranksim.studies.runner import RESULTS_FILE

    _check_args(args)
    check_metric(args.metric)
    options: dict[str, tuple[str, Any]] = {}
    if args.temperature is not None:
        options["conditions.temperature"] = ("--temperature", celsius_to_kelvin(args.temperature))
    if args.duration is not None:
        options["simulation.duration"] = ("--duration", args.duration)
    base = load_from_args(args, options=options)
    spread = load_spread(args.spread, base)
    n_par = len(spread.parameters)
    check_study(study_runs(args.samples, args.sobol, n_par), n_par)
    out = Path(args.out) if args.out else Path(f"montecarlo_{Path(args.spread).stem}")
    seed = args.seed
    if seed is None:
        seed = secrets.randbits(32)  # on stderr now: an interrupted study needs it to resume
        print(
            f"cranksim montecarlo: seed {seed} (continue an interrupted study with "
            f"--seed {seed} --resume)",
            file=sys.stderr,
        )
    runner: dict[str, Any] = {"resume": args.resume, "progress": not args.no_progress}
    for name in ("workers", "scheduler", "duration"):
        if getattr(args, name) is not None:
            runner[name] = getattr(args, name)
    study = run_study(
        base,
        spread,
        args.samples,
        seed,
        sobol_n_base=args.sobol or None,
        metric=args.metric,
        temperature_C=args.temperature,
        min_speed_rpm=args.min_speed,
        out_dir=out,
        table_format=args.table_format,
        **runner,
    )
    from cranksim.plotting.montecarlo import write_study_figures

    write_study_figures(out, study, plot=args.plot)
    code = EXIT_SOBOL_FAILED if study.sobol_error else 0
    mc = study.montecarlo
    samples = out / table_name("samples", args.table_format)
    where = f"the status and error columns of {samples} and in {out / RESULTS_FILE}"
    if mc.samples and mc.failed >= mc.samples:  # an error (exit 2), and no table of NaN
        return report_failures("Monte Carlo samples", mc.failed, mc.samples, where)
    if args.json:
        doc = study.summary(with_parameters=False)
        doc["out_dir"] = str(out)
        print_json(doc, clean=False)
    else:
        print(report(study, out, samples.name))
    # every sample failed: an error (exit 2); some: a warning that says how many and where
    return report_failures("Monte Carlo samples", mc.failed, mc.samples, where) or code


def report(study: Any, out: Path, table_file: str = "samples.csv") -> str:
    """The human-readable summary of a study (``table_file``: the name of its samples table)."""
    mc = study.montecarlo
    lines = [
        f"Monte Carlo: {mc.samples} samples of {study.spread.source} on {study.base.origin} "
        f"at {mc.temperature_C:g} degC (seed {mc.seed}); {mc.failed} failed",
        "",
        f"{'metric':<26}" + "".join(f"{c:>10}" for c in ("p5", "p25", "p50", "p75", "p95")),
    ]
    for m in mc.percentiles.index:
        row = mc.percentiles.loc[m]
        lines.append(
            f"{m:<26}" + "".join(f"{row[c]:>10.4g}" for c in ("p5", "p25", "p50", "p75", "p95"))
        )
    if mc.probability_below_min_speed is not None:
        lo, hi = mc.probability_ci95
        lines += [
            "",
            f"P(mean crank speed < {mc.min_speed_rpm:g} rpm) = "
            f"{mc.probability_below_min_speed:.4f} (95 % CI {lo:.4f} .. {hi:.4f})",
        ]
    elif mc.min_speed_rpm is not None:
        lines += [
            "",
            f"P(mean crank speed < {mc.min_speed_rpm:g} rpm): not computed, no sample "
            "simulated successfully",
        ]
    else:
        lines += [
            "",
            "P(mean crank speed < minimum): no min_speed_rpm in the spread file (or --min-speed)",
        ]
    tor = study.tornado
    if tor is not None:
        lines += [
            "",
            f"Tornado of {tor.metric} (centre {tor.center_value:.4g}; each parameter "
            "at its 5th / 95th percentile):",
        ]
        for r in tor.table.itertuples():
            lines.append(
                f"  {r.parameter:<28} {r.metric_low:>10.4g} {r.metric_high:>10.4g}"
                f"   swing {r.swing:.4g}"
            )
    if study.sobol is not None:
        s = study.sobol
        lines += [
            "",
            f"Sobol' indices of {s.metric} (N = {s.n_base}, {s.evaluations} simulations; 95 % CI):",
            f"  {'rank':<5}{'parameter':<28}{'S1':>16}{'ST':>16}",
        ]
        for r in s.indices.itertuples():
            lines.append(
                f"  {r.rank:<5}{r.parameter:<28}{r.S1:>8.3f} +- {r.S1_conf:<5.3f}"
                f"{r.ST:>8.3f} +- {r.ST_conf:<5.3f}"
            )
    elif study.sobol_error:
        lines += ["", f"Sobol' indices not computed: {study.sobol_error}"]
    lines += [
        "",
        f"Written to {out}/: results.jsonl, {table_file}, summary.json"
        + ("" if not (out / "mc_histograms.png").exists() else ", figures (PNG)"),
    ]
    return "\n".join(lines)
