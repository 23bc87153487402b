"""cranksim.jit: the start-up shortcuts of issue 23 (numba's BLAS probe without scipy, the
pruning of old cache folders at most once an hour). Fresh processes, because both act at
the first import."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

from cranksim import jit


def _fresh(code: str) -> dict:
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout.strip().splitlines()[-1])


def test_a_run_imports_no_scipy_linalg_and_blas_still_works():
    doc = _fresh(
        "import json, sys\n"
        "from cranksim.solve.simulate import simulate\n"
        "simulate(duration=0.2)\n"
        "before = 'scipy.linalg' in sys.modules\n"
        "import numba, numpy as np\n"
        "import numba.np.arraymath as am\n"
        "dot = numba.njit(lambda a, b: np.dot(a, b))\n"
        "eig = numba.njit(lambda m: np.linalg.eigh(m)[0])\n"
        "cor = numba.njit(lambda a, v: np.correlate(a, v))\n"
        "a, v = np.arange(1.0, 6.0), np.array([0.5, -1.0, 2.0])\n"
        "print(json.dumps({'scipy_linalg_after_run': before, 'have_blas': am._HAVE_BLAS,\n"
        "    'dot': dot(np.ones(3), np.arange(3.0)), 'eig': eig(np.diag([2.0, 1.0])).tolist(),\n"
        "    'cor': cor(a, v).tolist(), 'cor_numpy': np.correlate(a, v).tolist()}))\n"
    )
    assert doc["scipy_linalg_after_run"] is False  # the probe did not import it
    assert doc["have_blas"] is False
    assert doc["dot"] == 3.0 and doc["eig"] == [1.0, 2.0]  # BLAS and LAPACK when compiled
    assert doc["cor"] == doc["cor_numpy"]  # the loop gives the same sums (small integers)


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
