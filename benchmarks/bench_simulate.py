"""Speed benchmark of cranksim's default 20 s cranking simulation.

Runs, in one process:

(a) cranksim's ``simulate()`` on the default set ``ned-r78m45``: the first call (compilation
    or loading of numba's on-disk cache: ``compile_s``) and the median of repeated calls
    (``cranksim_s``);
(b) the SciPy baseline of ``baseline_scipy.py`` on the same default set (the same equations,
    the first-law gas of every cylinder as ODE states with valve events, a plain NumPy
    right-hand side calling the pure-Python originals of the physics functions, ``solve_ivp``
    with a switched clutch): the median of ``--baseline-repeats`` runs (``baseline_s``);
    ``speedup = baseline_s / cranksim_s``, like for like (cranksim on the polytrope is timed
    as well, for the cost of the gas model);

checks that both give the same mean crank speed over the settled window within 0.5 % (exit
code 1 otherwise), times a fresh process running ``simulate()`` (``second_process_s``: numba's
cache must make it fast), and ends with one JSON line::

    {"cranksim_s": ..., "baseline_s": ..., "speedup": ..., "compile_s": ..., ...}

Times are wall-clock medians (``time.perf_counter``); CPU times (``time.process_time``) are
reported as well because they are far less sensitive to other load on the machine.

Usage: ``python benchmarks/bench_simulate.py [--repeats N] [--baseline-repeats N]
[--method RK45|LSODA] [--duration S] [--strict]``. ``--strict`` also exits 1 when a speed
target of the issue is missed.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from timing import medians, timed  # noqa: E402  (benchmarks/timing.py)

MEAN_SPEED_TOLERANCE = 0.005  # relative, the 0.5 %
PEAK_CURRENT_TOLERANCE = 0.02  # relative, the 2 % (reported, not a failure here)
TARGET_CRANKSIM_S = 0.06  # issue 10: the default run (first-law gas) at most 60 ms
TARGET_SPEEDUP = 300.0  # issue 10: at least 300x the plain baseline, like for like
TARGET_SECOND_PROCESS_S = 0.8  # issue 23: a second run of `cranksim simulate` at most 0.8 s
SECOND_PROCESS_CODE = "from cranksim.solve.simulate import simulate; simulate()"
IMPORT_ONLY_CODE = "import cranksim.solve.simulate"


def _numba_cache_files() -> int:
    """Number of numba index files of cranksim's compiled model (0: a cold cache)."""
    from cranksim.jit import numba_cache_dir

    return len(list(numba_cache_dir().rglob("*.nbi")))


def _children_cpu() -> float:
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def _second_process(repeats: int, code: str = SECOND_PROCESS_CODE):
    """Median wall and CPU time [s] of a fresh ``python -c code``, and all the walls."""
    walls, cpus = [], []
    for _ in range(repeats):
        c0 = _children_cpu()
        w0 = time.perf_counter()
        proc = subprocess.run(
            [sys.executable, "-c", code],
            capture_output=True,
            text=True,
            env=os.environ.copy(),
        )
        walls.append(time.perf_counter() - w0)
        cpus.append(_children_cpu() - c0)
        if proc.returncode != 0:
            raise RuntimeError(f"second process failed:\n{proc.stderr}")
    return statistics.median(walls), statistics.median(cpus), walls


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7, help="timed cranksim calls (>= 5)")
    ap.add_argument("--baseline-repeats", type=int, default=1, help="timed baseline runs")
    ap.add_argument("--second-process-repeats", type=int, default=3)
    ap.add_argument("--method", default="RK45", help="solve_ivp method of the baseline")
    ap.add_argument("--rtol", type=float, default=1e-6, help="baseline relative tolerance")
    ap.add_argument(
        "--duration", type=float, default=None, help="simulated time [s] (default: the set's, 20 s)"
    )
    ap.add_argument(
        "--strict", action="store_true", help="exit 1 also when a speed target is missed"
    )
    args = ap.parse_args(argv)
    repeats = max(5, args.repeats)

    w0 = time.perf_counter()
    from cranksim.params.loader import apply_overrides, load_params
    from cranksim.solve.simulate import simulate

    import_s = time.perf_counter() - w0
    # like for like: cranksim and the baseline both on the default set (the first-law gas)
    # with the friction laws the baseline writes (models.friction = thesis; the set's default
    # is components since issue 19, which the baseline does not have);
    params = apply_overrides(load_params("ned-r78m45"), {"models.friction": "thesis"})
    # cranksim on the polytrope only for the cost of the gas model
    poly = apply_overrides(params, {"models.cylinder_gas": "polytrope"})
    duration = params.params.simulation.duration if args.duration is None else args.duration
    cache_files = _numba_cache_files()
    kw = {} if args.duration is None else {"duration": duration}

    # (a) cranksim: first call = compile or cache load, then repeated calls
    res, compile_s, compile_cpu = timed(simulate, params, **kw)
    res, cranksim_s, cranksim_cpu, walls = medians(simulate, repeats, params, **kw)
    gas_res = res
    timed(simulate, poly, **kw)
    res, poly_s, poly_cpu, _ = medians(simulate, repeats, poly, **kw)
    print(
        f"cranksim   polytrope: median {poly_s * 1e3:.1f} ms wall / "
        f"{poly_cpu * 1e3:.1f} ms CPU; the first-law gas costs {cranksim_s / poly_s:.2f}x"
    )
    # the set's own default friction (components: mixed lubrication, film temperatures),
    # which the issue-19 target (60 ms per 20 s run) is about; no baseline has it
    default = load_params("ned-r78m45")
    timed(simulate, default, **kw)
    _, default_s, default_cpu, _ = medians(simulate, repeats, default, **kw)
    print(
        f"cranksim   default friction ({default.params.models.friction}): median "
        f"{default_s * 1e3:.1f} ms wall / {default_cpu * 1e3:.1f} ms CPU; "
        f"{default_s / cranksim_s:.2f}x the thesis friction"
    )
    res = gas_res
    mean_c = res.summary["mean_crank_speed_rpm"]
    peak_c = res.summary["peak_current_A"]
    print(
        f"cranksim   {duration:g} s simulation (default set, "
        f"{params.params.models.cylinder_gas} gas): first call {compile_s:.3f} s "
        f"(compile/cache load; {cache_files} cache index files before it), then median "
        f"{cranksim_s * 1e3:.1f} ms wall / {cranksim_cpu * 1e3:.1f} ms CPU over {repeats} "
        f"calls (min {min(walls) * 1e3:.1f}, max {max(walls) * 1e3:.1f} ms)"
    )

    # (b) the SciPy baseline
    import baseline_scipy

    base, baseline_s, baseline_cpu, bwalls = medians(
        baseline_scipy.simulate_baseline,
        max(1, args.baseline_repeats),
        params,
        duration=duration,
        method=args.method,
        rtol=args.rtol,
    )
    print(
        f"baseline   solve_ivp {args.method} rtol {args.rtol:g}: median {baseline_s:.2f} s "
        f"wall / {baseline_cpu:.2f} s CPU over {len(bwalls)} run(s); {base.nfev} right-hand "
        f"side evaluations, {base.segments} solve_ivp segments, {base.separations} clutch "
        f"separations ({res.summary['clutch_separations']} in cranksim), "
        f"{base.extra['valve_events']} valve events ({base.extra['cylinder_gas']} gas)"
    )

    # agreement
    mean_b = base.mean_crank_speed_rpm
    rel_mean = (mean_c - mean_b) / mean_b
    rel_peak = (peak_c - base.peak_current_A) / base.peak_current_A
    agree = abs(rel_mean) <= MEAN_SPEED_TOLERANCE
    print(
        f"mean crank speed {base.settled_window_s[0]:g}-{base.settled_window_s[1]:g} s: "
        f"cranksim {mean_c:.3f} rpm, baseline {mean_b:.3f} rpm, relative difference "
        f"{rel_mean:+.3%} (tolerance {MEAN_SPEED_TOLERANCE:.1%}): "
        f"{'agree' if agree else 'DISAGREE'}"
    )
    print(
        f"peak current: cranksim {peak_c:.1f} A, baseline {base.peak_current_A:.1f} A on the "
        f"same grid ({rel_peak:+.3%}), {base.peak_current_dense_A:.1f} A from its dense output"
    )

    # (c) a fresh process: numba's cache
    second_s, second_cpu, second_all = _second_process(max(1, args.second_process_repeats))
    import_only_s, import_only_cpu, _ = _second_process(1, IMPORT_ONLY_CODE)
    print(
        f'second process `python -c "{SECOND_PROCESS_CODE}"`: median {second_s:.2f} s wall '
        f"({', '.join(f'{x:.2f}' for x in second_all)}), {second_cpu:.2f} s CPU; of which "
        f"the import alone `{IMPORT_ONLY_CODE}` {import_only_s:.2f} s wall, "
        f"{import_only_cpu:.2f} s CPU"
    )

    speedup = baseline_s / cranksim_s
    speedup_cpu = baseline_cpu / cranksim_cpu if cranksim_cpu > 0 else float("inf")
    targets = {
        "cranksim_under_60ms_wall": cranksim_s < TARGET_CRANKSIM_S,
        "default_friction_under_60ms_wall": default_s < TARGET_CRANKSIM_S,
        "cranksim_under_60ms_cpu": cranksim_cpu < TARGET_CRANKSIM_S,
        "speedup_at_least_300": speedup >= TARGET_SPEEDUP,
        "second_process_at_most_0.8s": second_s <= TARGET_SECOND_PROCESS_S,
    }
    print(
        f"speedup {speedup:.0f}x wall, {speedup_cpu:.0f}x CPU; targets: "
        + ", ".join(f"{k} {'yes' if v else 'NO'}" for k, v in targets.items())
    )
    try:
        load = os.getloadavg()[0]
    except OSError:
        load = None
    doc = {
        "cranksim_s": round(cranksim_s, 5),
        "cranksim_polytrope_s": round(poly_s, 5),
        "cranksim_default_friction_s": round(default_s, 5),
        "cranksim_default_friction_cpu_s": round(default_cpu, 5),
        "gas_cost_ratio": round(cranksim_s / poly_s, 3),
        "mean_speed_default_rpm": round(gas_res.summary["mean_crank_speed_rpm"], 4),
        "baseline_s": round(baseline_s, 3),
        "speedup": round(speedup, 1),
        "compile_s": round(compile_s, 3),
        "second_process_s": round(second_s, 3),
        "compile_cpu_s": round(compile_cpu, 3),
        "second_process_cpu_s": round(second_cpu, 3),
        "second_process_import_only_s": round(import_only_s, 3),
        "cranksim_cpu_s": round(cranksim_cpu, 5),
        "baseline_cpu_s": round(baseline_cpu, 3),
        "speedup_cpu": round(speedup_cpu, 1),
        "import_s": round(import_s, 3),
        "duration_s": duration,
        "baseline_method": args.method,
        "cylinder_gas": params.params.models.cylinder_gas,
        "baseline_cylinder_gas": base.extra["cylinder_gas"],
        "baseline_valve_events": base.extra["valve_events"],
        "baseline_rhs_evaluations": base.nfev,
        "clutch_separations_cranksim": int(res.summary["clutch_separations"]),
        "clutch_separations_baseline": base.separations,
        "mean_speed_cranksim_rpm": round(mean_c, 4),
        "mean_speed_baseline_rpm": round(mean_b, 4),
        "mean_speed_rel_diff": round(rel_mean, 6),
        "peak_current_rel_diff": round(rel_peak, 6),
        "speeds_agree": agree,
        "targets_met": targets,
        "numba_cache_files_before": cache_files,
        "load_average_1min": load,
        "cpus": os.cpu_count(),
    }
    print(json.dumps(doc))
    if not agree:
        return 1
    if args.strict and not all(targets.values()):
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
