"""Speed benchmark of a whole start (``simulate_start``: key-on to idle) at +20 C.

Runs, in one process:

(a) ``simulate_start()`` on the default set ``ned-r78m45`` at +20 C: the first call
    (compilation or loading of numba's on-disk cache: ``compile_s``), then the median of
    ``--repeats`` calls (``start_s``), against the target of at most 0.1 s (PASS/FAIL);
(b) the baseline, measured in the same run: cranksim's cranking run ``simulate()`` (the
    motored cranking model of cranksim 0.1's kind, no pull-in, no fuel) over the same
    simulated time as the start (its ``end_time_s``), once with the start's step and
    recording stride (``start.time_step``, a row every 1 ms as the start records: like for
    like in steps, ``baseline_s``) and once with the set's own 1 ms step (``baseline_1ms_s``);
    the ratios ``start_s / baseline_s`` are printed. (``bench_simulate.py``'s SciPy baseline has no
    pull-in and no combustion, so it cannot run a start.)
(c) the split of a start: the pull-in and engagement phase (``run_engagement``, RK4 at
    ``start.engagement_time_step``), the cranking phases (the compiled integrator's
    ``Run.advance`` calls) and the rest (operating point, system, result; the set is loaded
    once, before), each the median over ``--repeats`` instrumented calls (not part of
    ``start_s``).

Ends with one JSON line ``{"start_s": ..., "baseline_s": ..., "ratio": ..., ...}``. Times are
wall-clock medians (``time.perf_counter``); CPU medians (``time.process_time``) are printed too,
as they are far less sensitive to other load on the machine.

Usage: ``python benchmarks/bench_start.py [--repeats N] [--strict]``. ``--strict`` exits 1
when the 0.1 s target is missed.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time

from timing import medians, timed  # benchmarks/timing.py (the script's folder)

TARGET_START_S = 0.1  # a full start (key-on to idle) at +20 C, median wall time
TEMPERATURE_K = 293.15


def _split(params, repeats):
    """Median wall time [s] of the engagement phase, of the cranking integration and of the
    whole instrumented start, over ``repeats`` starts."""
    import cranksim.solve.start as start_module
    from cranksim.solve.setup import Run

    eng_t: list[float] = []
    adv_t: list[float] = []
    run_engagement = start_module.run_engagement
    advance = Run.advance

    def timed_engagement(*a, **k):
        w0 = time.perf_counter()
        out = run_engagement(*a, **k)
        eng_t[-1] += time.perf_counter() - w0
        return out

    def timed_advance(self, *a, **k):
        w0 = time.perf_counter()
        out = advance(self, *a, **k)
        adv_t[-1] += time.perf_counter() - w0
        return out

    engagement, cranking, total = [], [], []
    start_module.run_engagement = timed_engagement
    Run.advance = timed_advance
    try:
        for _ in range(repeats):
            eng_t.append(0.0)
            adv_t.append(0.0)
            _, w, _ = timed(start_module.simulate_start, params, TEMPERATURE_K)
            engagement.append(eng_t[-1])
            cranking.append(adv_t[-1])
            total.append(w)
    finally:
        start_module.run_engagement = run_engagement
        Run.advance = advance
    rest = [t - e - c for t, e, c in zip(total, engagement, cranking, strict=True)]
    return (
        statistics.median(engagement),
        statistics.median(cranking),
        statistics.median(rest),
        statistics.median(total),
    )


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=15, help="timed calls of each kind (>= 5)")
    ap.add_argument("--strict", action="store_true", help="exit 1 when the target is missed")
    args = ap.parse_args(argv)
    repeats = max(5, args.repeats)

    w0 = time.perf_counter()
    from cranksim.params.loader import load_params
    from cranksim.solve.simulate import simulate
    from cranksim.solve.start import record_stride, simulate_start

    import_s = time.perf_counter() - w0
    params = load_params("ned-r78m45")
    st = params.params.start

    # (a) the start: first call = compile or cache load, then the median
    res, compile_s, compile_cpu = timed(simulate_start, params, TEMPERATURE_K)
    res, start_s, start_cpu, walls = medians(simulate_start, repeats, params, TEMPERATURE_K)
    s = res.summary
    end = s["end_time_s"]
    mesh = s["time_to_mesh_s"]
    eng_steps = s["engagement"]["steps"]
    crank_steps = int(round((end - mesh) / st.time_step))
    print(
        f"start      +20 C, default set: started {s['started']}, mesh {mesh * 1e3:.2f} ms, "
        f"first fire {s['time_to_first_fire_s'] * 1e3:.1f} ms, idle "
        f"{s['time_to_idle_s'] * 1e3:.1f} ms, end {end:.4f} s ({eng_steps} engagement steps "
        f"of {st.engagement_time_step * 1e6:g} us, {crank_steps} cranking steps of "
        f"{st.time_step * 1e3:g} ms)"
    )
    print(
        f"start      first call {compile_s:.3f} s (compile/cache load), then median "
        f"{start_s * 1e3:.1f} ms wall / {start_cpu * 1e3:.1f} ms CPU over {repeats} calls "
        f"(min {min(walls) * 1e3:.1f}, max {max(walls) * 1e3:.1f} ms)"
    )

    # (b) the baseline: the cranking run over the same simulated time
    every = record_stride(st.time_step)  # the start's recording stride
    base_kw = {"duration": end, "time_step": st.time_step, "record_every": every}
    timed(simulate, params, TEMPERATURE_K, **base_kw)
    base, baseline_s, baseline_cpu, _ = medians(simulate, repeats, params, TEMPERATURE_K, **base_kw)
    timed(simulate, params, TEMPERATURE_K, duration=end)
    base1, baseline_1ms_s, baseline_1ms_cpu, _ = medians(
        simulate, repeats, params, TEMPERATURE_K, duration=end
    )
    ratio = start_s / baseline_s
    ratio_1ms = start_s / baseline_1ms_s
    print(
        f"baseline   simulate(duration={end:.4f} s) cranking only, step "
        f"{st.time_step * 1e3:g} ms, every {every}th recorded: median {baseline_s * 1e3:.1f} ms "
        f"wall / {baseline_cpu * 1e3:.1f} ms CPU; start / baseline = {ratio:.2f}"
    )
    h_set = params.params.simulation.time_step
    print(
        f"baseline   simulate(duration={end:.4f} s) cranking only, the set's step "
        f"{h_set * 1e3:g} ms: median {baseline_1ms_s * 1e3:.1f} ms wall / "
        f"{baseline_1ms_cpu * 1e3:.1f} ms CPU; start / baseline = {ratio_1ms:.2f}"
    )

    # (c) the split
    eng_s, crank_s, rest_s, instrumented_s = _split(params, repeats)
    print(
        f"split      (medians of {repeats} instrumented starts, {instrumented_s * 1e3:.1f} ms "
        f"each): engagement {eng_s * 1e3:.1f} ms ({eng_s / eng_steps * 1e6:.2f} us/step), "
        f"cranking phases {crank_s * 1e3:.1f} ms ({crank_s / crank_steps * 1e6:.2f} us/step), "
        f"rest (operating point, system, result) {rest_s * 1e3:.1f} ms"
    )

    passed = start_s <= TARGET_START_S
    print(
        f"target     median start <= {TARGET_START_S * 1e3:.0f} ms wall: "
        f"{'PASS' if passed else 'FAIL'} ({start_s * 1e3:.1f} ms)"
    )
    try:
        load = os.getloadavg()[0]
    except OSError:
        load = None
    doc = {
        "start_s": round(start_s, 5),
        "start_cpu_s": round(start_cpu, 5),
        "baseline_s": round(baseline_s, 5),
        "baseline_cpu_s": round(baseline_cpu, 5),
        "ratio": round(ratio, 3),
        "baseline_1ms_s": round(baseline_1ms_s, 5),
        "ratio_1ms": round(ratio_1ms, 3),
        "engagement_s": round(eng_s, 5),
        "cranking_s": round(crank_s, 5),
        "rest_s": round(rest_s, 5),
        "compile_s": round(compile_s, 3),
        "compile_cpu_s": round(compile_cpu, 3),
        "import_s": round(import_s, 3),
        "repeats": repeats,
        "simulated_s": round(end, 6),
        "engagement_steps": eng_steps,
        "cranking_steps": crank_steps,
        "started": bool(s["started"]),
        "time_to_idle_s": s["time_to_idle_s"],
        "baseline_mean_crank_speed_rpm": round(base.summary["mean_crank_speed_rpm"], 3),
        "baseline_1ms_mean_crank_speed_rpm": round(base1.summary["mean_crank_speed_rpm"], 3),
        "target_s": TARGET_START_S,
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
