"""Speed benchmark of repeated attempts (issue 22): five 10 s attempts with 30 s pauses at
-25 C on the default set ``ned-r78m45``.

Runs, in one process:

(a) ``attempts(start=False)``: five cranking runs coupled to the thermal network (exchanges
    every 0.05 s, each preceded by the pull-in check of the engagement phase), the pauses as
    exact steps; the first call (compilation or numba's cache load) apart, then the median
    of ``--repeats`` calls (``cranking_s``), against the target of at most 2 s (PASS/FAIL);
(b) its baseline, measured in the same run: five plain ``simulate(duration=10)`` calls at
    -25 C (the same integrator, the same simulated time, no coupling): ``baseline_s`` and
    the ratio ``cranking_s / baseline_s`` (the cost of the coupling);
(c) ``attempts(start=True)``: five whole starts (``simulate_start``: pull-in, engagement,
    cranking to the 10 s key release, 2 s run-down; at -25 C without an aid none starts), the
    median ``starts_s``, against five plain ``simulate_start`` calls (``baseline_starts_s``)
    and their ratio. The whole start's cranking step is ``start.time_step`` (0.1 ms, ten times
    finer than the cranking run's 1 ms), so it is not held to the 2 s target: the target is
    stated for the cranking runs (the acceptance sequence of the README).

Ends with one JSON line ``{"cranking_s": ..., "baseline_s": ..., "ratio": ..., ...}``. Times
are wall-clock medians (``time.perf_counter``); CPU medians (``time.process_time``) are
printed too, as they are far less sensitive to other load on the machine.

Usage: ``python benchmarks/bench_attempts.py [--repeats N] [--strict]``. ``--strict`` exits 1
when the 2 s target is missed.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import warnings

from timing import medians, timed  # benchmarks/timing.py (the script's folder)

TARGET_S = 2.0  # five 10 s cranking attempts with 30 s pauses, median wall time
TEMPERATURE_K = 248.15  # -25 C
CRANK, PAUSE, COUNT = 10.0, 30.0, 5


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5, help="timed calls of each kind (>= 3)")
    ap.add_argument("--strict", action="store_true", help="exit 1 when the target is missed")
    args = ap.parse_args(argv)
    repeats = max(3, args.repeats)
    warnings.simplefilter("ignore")

    from cranksim.params.loader import load_params
    from cranksim.solve.simulate import simulate
    from cranksim.solve.start import simulate_start
    from cranksim.studies.attempts import attempts

    params = load_params("ned-r78m45")
    kw = {"crank": CRANK, "pause": PAUSE, "count": COUNT}

    def five_runs():
        return [simulate(params, TEMPERATURE_K, duration=CRANK) for _ in range(COUNT)]

    def five_starts():
        return [simulate_start(params, TEMPERATURE_K) for _ in range(COUNT)]

    # (a) and (b): cranking runs
    _, compile_s, _ = timed(attempts, params, TEMPERATURE_K, start=False, **kw)
    res, cranking_s, cranking_cpu, walls = medians(
        attempts, repeats, params, TEMPERATURE_K, start=False, **kw
    )
    timed(five_runs)
    _, baseline_s, baseline_cpu, _ = medians(five_runs, repeats)
    ratio = cranking_s / baseline_s
    last = res.attempts[-1]
    print(
        f"cranking   5 x {CRANK:g} s at -25 C, {PAUSE:g} s pauses: winding "
        f"{last.end_C['winding_C']:.1f} C, SoC {last.state_of_charge:.4f} after the fifth; "
        f"first call {compile_s:.2f} s, then median {cranking_s:.3f} s wall / "
        f"{cranking_cpu:.3f} s CPU over {repeats} (min {min(walls):.3f}, max {max(walls):.3f})"
    )
    print(
        f"baseline   5 x simulate(duration={CRANK:g} s) at -25 C: median {baseline_s:.3f} s "
        f"wall / {baseline_cpu:.3f} s CPU; attempts / baseline = {ratio:.2f}"
    )
    # (c): whole starts
    timed(attempts, params, TEMPERATURE_K, start=True, **kw)
    sres, starts_s, starts_cpu, _ = medians(
        attempts, repeats, params, TEMPERATURE_K, start=True, **kw
    )
    timed(five_starts)
    _, baseline_starts_s, baseline_starts_cpu, _ = medians(five_starts, repeats)
    ratio_starts = starts_s / baseline_starts_s
    print(
        f"starts     5 whole starts (10 s key, 0.1 ms step; {sres.attempts[0].reason}): median "
        f"{starts_s:.3f} s wall / {starts_cpu:.3f} s CPU; 5 x simulate_start: "
        f"{baseline_starts_s:.3f} s wall / {baseline_starts_cpu:.3f} s CPU; ratio "
        f"{ratio_starts:.2f}"
    )
    passed = cranking_s <= TARGET_S
    print(
        f"target     median five-attempt sequence (cranking runs) <= {TARGET_S:g} s wall: "
        f"{'PASS' if passed else 'FAIL'} ({cranking_s:.3f} s); whole starts "
        f"{'within' if starts_s <= TARGET_S else 'beyond'} it ({starts_s:.3f} s)"
    )
    try:
        load = os.getloadavg()[0]
    except OSError:
        load = None
    doc = {
        "cranking_s": round(cranking_s, 4),
        "cranking_cpu_s": round(cranking_cpu, 4),
        "baseline_s": round(baseline_s, 4),
        "baseline_cpu_s": round(baseline_cpu, 4),
        "ratio": round(ratio, 3),
        "starts_s": round(starts_s, 4),
        "starts_cpu_s": round(starts_cpu, 4),
        "baseline_starts_s": round(baseline_starts_s, 4),
        "baseline_starts_cpu_s": round(baseline_starts_cpu, 4),
        "ratio_starts": round(ratio_starts, 3),
        "compile_s": round(compile_s, 3),
        "repeats": repeats,
        "winding_end_C": round(last.end_C["winding_C"], 3),
        "state_of_charge_end": round(last.state_of_charge, 5),
        "target_s": TARGET_S,
        "target_met": passed,
        "load_average_1min": load,
        "cpus": os.cpu_count(),
    }
    print(json.dumps(doc))
    if args.strict and not passed:
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
