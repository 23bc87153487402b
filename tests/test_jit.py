"""cranksim.jit: the start-up shortcuts of issue 23 (numba's BLAS probe without scipy, cached
code loaded without numba's library, the pruning of old cache folders at most once an hour).
Fresh processes, because they act at the first import or the first call."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

from cranksim import jit


def _fresh(code: str, env: dict | None = None) -> dict:
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=600,
        env={**os.environ, **(env or {})},
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout.strip().splitlines()[-1])


# a compiled physics function called from Python, then what the process imported
_CALL_AND_REPORT = (
    "import json, sys\n"
    "from cranksim.physics.oil import vogel_viscosity\n"
    "mu = float(vogel_viscosity(293.15, 6.8e-5, 1000.0, 150.0))\n"
    "report = {'arraymath': 'numba.np.arraymath' in sys.modules,\n"
    "          'scipy_linalg': 'scipy.linalg' in sys.modules, 'mu': mu}\n"
)


def test_a_compilation_and_a_load_probe_for_blas_without_scipy(tmp_path):
    """Its own numba cache folder, so that the first process compiles and the second loads."""
    env = {"NUMBA_CACHE_DIR": str(tmp_path)}
    compiled = _fresh(
        _CALL_AND_REPORT + "import numba.np.arraymath as am\n"
        "report['have_blas'] = am._HAVE_BLAS\n"
        "print(json.dumps(report))\n",
        env,
    )
    # the compilation imported numba's array library, its BLAS probe answered "no"
    assert compiled["arraymath"] is True and compiled["have_blas"] is False
    assert compiled["scipy_linalg"] is False
    loaded = _fresh(
        _CALL_AND_REPORT + "before = dict(report)\n"
        "import numba, numpy as np\n"
        "import numba.np.arraymath as am\n"
        "dot = numba.njit(lambda a, b: np.dot(a, b))\n"
        "eig = numba.njit(lambda m: np.linalg.eigh(m)[0])\n"
        "cor = numba.njit(lambda a, v: np.correlate(a, v))\n"
        "a, v = np.arange(1.0, 6.0), np.array([0.5, -1.0, 2.0])\n"
        "print(json.dumps({**before, 'dot': dot(np.ones(3), np.arange(3.0)),\n"
        "    'eig': eig(np.diag([2.0, 1.0])).tolist(),\n"
        "    'cor': cor(a, v).tolist(), 'cor_numpy': np.correlate(a, v).tolist()}))\n",
        env,
    )
    # the load (LazyCache) imports numba's array library with the probe answered "no" (loaded
    # code may call it), not scipy.linalg
    assert loaded["arraymath"] is True and loaded["scipy_linalg"] is False
    assert loaded["mu"] == compiled["mu"]  # the same compiled code, loaded
    assert loaded["dot"] == 3.0 and loaded["eig"] == [1.0, 2.0]  # BLAS and LAPACK compile
    assert loaded["cor"] == loaded["cor_numpy"]


def test_a_process_with_scipy_linalg_keeps_the_probe():
    doc = _fresh(
        "import json, scipy.linalg, cranksim.jit\n"
        "import numba.np.arraymath as am\n"
        "print(json.dumps({'have_blas': am._HAVE_BLAS}))\n"
    )
    assert doc["have_blas"] is True


def test_pruning_is_due_at_most_once_an_interval(tmp_path):
    now = time.time()
    assert jit._prune_due(tmp_path, now) is True  # no stamp yet: prune, stamp
    assert jit._prune_due(tmp_path, now + 10.0) is False
    stamp = tmp_path / jit._PRUNED
    old = now - jit.PRUNE_INTERVAL - 1.0
    os.utime(stamp, (old, old))
    assert jit._prune_due(tmp_path, now) is True
    assert jit._prune_due(tmp_path, now + 1.0) is False
    future = now + 10 * jit.PRUNE_INTERVAL  # a stamp from a clock set back: prune again
    os.utime(stamp, (future, future))
    assert jit._prune_due(tmp_path, now) is True
