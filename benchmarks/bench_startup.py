"""Where the start-up time of a second ``cranksim simulate`` goes (issue 23).

A "second run" is a fresh process with numba's on-disk cache of the compiled model already
filled (the first run compiles, tens of seconds). This script measures, each as the median
of ``--repeats`` fresh processes:

- ``cli_s``: ``python -m cranksim simulate`` (the command a user types; its stdout discarded);
- ``library_s``: ``python -c "from cranksim.solve.simulate import simulate; simulate()"``
  (the method of ``bench_simulate.py``'s ``second_process_s``);
- ``python_s``: ``python -c pass`` (the interpreter alone);

and, in one more fresh process, a timed breakdown of the library run: wall and CPU time of
each step in the order it happens (NumPy, numba, pydantic, the parameter schema's model
building, ``cranksim.jit`` with its source hash, the rest of the model's import, loading the
set, numba's registries on the first cache load (and whether they imported scipy), the cache
load of the compiled functions, one 20 s run). Ends with one JSON line.

Python's own bytecode cache matters here: with ``PYTHONDONTWRITEBYTECODE`` set (as in some
sandboxes) every process compiles cranksim's ~100 modules from source again; an installed
cranksim has its ``.pyc`` files. ``--bytecode`` (default) unsets it for the measured
processes and points ``PYTHONPYCACHEPREFIX`` at a temporary folder, so that the source tree
is not written to; ``--no-bytecode`` measures as the environment is.

Usage: ``python benchmarks/bench_startup.py [--repeats N] [--no-bytecode]``.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

LIBRARY_CODE = "from cranksim.solve.simulate import simulate; simulate()"

BREAKDOWN = r"""
import json, sys, time
marks = []
def mark(name):
    marks.append((name, time.perf_counter(), time.process_time()))
mark("start")
import numpy; mark("numpy")
import numba; mark("numba")
import pydantic; mark("pydantic")
import cranksim.params.schema; mark("params.schema (pydantic model building)")
t0 = time.perf_counter()
import cranksim.jit
mark("cranksim.jit (numba cache folder)")
t1 = time.perf_counter(); cranksim.jit.sources_digest(); digest = time.perf_counter() - t1
import cranksim.solve.simulate; mark("rest of cranksim.solve.simulate (the model's modules)")
from cranksim.params.loader import load_params
p = load_params("ned-r78m45"); mark("load_params")
scipy_before = "scipy.linalg" in sys.modules
from numba.core.registry import cpu_target
cpu_target.target_context.refresh(); mark("numba registries (first cache load)")
scipy_after = "scipy.linalg" in sys.modules
from cranksim.solve.simulate import simulate
simulate(p); mark("cache load of the compiled functions + one run")
simulate(p); mark("one 20 s run (again)")
out = [{"step": n, "wall_s": w - marks[k][1], "cpu_s": c - marks[k][2]}
       for k, (n, w, c) in enumerate(marks[1:])]
out[-2]["step"] = "cache load of the compiled functions"
out[-2]["wall_s"] -= out[-1]["wall_s"]; out[-2]["cpu_s"] -= out[-1]["cpu_s"]
print(json.dumps({"steps": out, "source_hash_s": digest,
                  "scipy_linalg_by_registries": (not scipy_before) and scipy_after}))
"""


def _children_cpu() -> float:
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def _timed(argv: list[str], env: dict[str, str], repeats: int) -> tuple[float, float]:
    """Median wall and CPU time [s] of ``repeats`` fresh processes ``argv``."""
    walls, cpus = [], []
    for _ in range(repeats):
        c0, w0 = _children_cpu(), time.perf_counter()
        proc = subprocess.run(argv, env=env, capture_output=True, text=True)
        walls.append(time.perf_counter() - w0)
        cpus.append(_children_cpu() - c0)
        if proc.returncode != 0:
            raise RuntimeError(f"{argv} failed:\n{proc.stderr}")
    return statistics.median(walls), statistics.median(cpus)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5, help="fresh processes per figure")
    ap.add_argument(
        "--no-bytecode",
        dest="bytecode",
        action="store_false",
        help="keep the environment's PYTHONDONTWRITEBYTECODE",
    )
    args = ap.parse_args(argv)
    env = os.environ.copy()
    if args.bytecode:
        env.pop("PYTHONDONTWRITEBYTECODE", None)
        env["PYTHONPYCACHEPREFIX"] = os.path.join(tempfile.gettempdir(), "cranksim-bench-pyc")
    py = sys.executable
    _timed([py, "-m", "cranksim", "simulate"], env, 1)  # fills the caches (numba, bytecode)
    doc: dict = {"bytecode_cache": args.bytecode, "repeats": args.repeats}
    for name, cmd in (
        ("python_s", [py, "-c", "pass"]),
        ("library_s", [py, "-c", LIBRARY_CODE]),
        ("cli_s", [py, "-m", "cranksim", "simulate"]),
        ("cli_help_s", [py, "-m", "cranksim", "--help"]),
    ):
        wall, cpu = _timed(cmd, env, args.repeats)
        doc[name], doc[name.replace("_s", "_cpu_s")] = round(wall, 3), round(cpu, 3)
        print(f"{name:12s} median {wall:.3f} s wall, {cpu:.3f} s CPU ({' '.join(cmd[1:])})")
    proc = subprocess.run([py, "-c", BREAKDOWN], env=env, capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(proc.stderr)
    breakdown = json.loads(proc.stdout)
    print("\nbreakdown of the library run (one fresh process):")
    for s in breakdown["steps"]:
        print(f"  {s['step']:55s} {s['wall_s']:6.3f} s wall {s['cpu_s']:6.3f} s CPU")
    print(
        f"  (of cranksim.jit: the source hash {breakdown['source_hash_s']:.3f} s; numba's "
        f"registries imported scipy.linalg: {breakdown['scipy_linalg_by_registries']})"
    )
    try:
        doc["load_average_1min"] = os.getloadavg()[0]
    except OSError:
        doc["load_average_1min"] = None
    doc["cpus"] = os.cpu_count()
    doc["breakdown"] = breakdown
    print(json.dumps(doc))
    return 0


if __name__ == "__main__":
    sys.exit(main())
