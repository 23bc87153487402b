"""Timing helpers shared by the in-process benchmarks (bench_simulate, bench_start,
bench_attempts): wall time by ``time.perf_counter``, CPU time by ``time.process_time``, and
their medians over repeated calls (the machines are shared: medians, with CPU beside wall)."""

from __future__ import annotations

import statistics
import time


def timed(fn, *args, **kwargs):
    """``(fn(*args, **kwargs), wall [s], CPU [s])`` of one call."""
    w0, c0 = time.perf_counter(), time.process_time()
    out = fn(*args, **kwargs)
    return out, time.perf_counter() - w0, time.process_time() - c0


def medians(fn, repeats, *args, **kwargs):
    """(last result, median wall [s], median CPU [s], all walls) of ``repeats`` calls."""
    walls, cpus = [], []
    out = None
    for _ in range(repeats):
        out, w, c = timed(fn, *args, **kwargs)
        walls.append(w)
        cpus.append(c)
    return out, statistics.median(walls), statistics.median(cpus), walls
