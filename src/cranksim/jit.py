"""The one way cranksim compiles code, and where numba keeps what it compiled.

:func:`compiled` is ``numba.njit(cache=True, error_model="numpy")``; every compiled function of
cranksim (the physics of layer 1, the kernels of ``model/``, the integrators of ``solve/``)
wears it, so all of them share one error model: a division by zero gives ``inf``/``nan`` as
NumPy does, never an exception path (which also keeps numba from eliding the reference
counting of arrays in the hot loops). A function decorated with it is callable from Python
with floats or NumPy arrays (numba compiles one specialisation per argument type) and from
other compiled functions, so the simulation's hot loop and the tests run the very same code.

numba's on-disk cache notices edits to the file of a compiled function but not to the files
of the functions it calls, nor to module-level constants. So the cache is pointed at a folder
keyed by a hash of every compiled source (:func:`numba_cache_dir`): code compiled from other
sources is never loaded. Folders of other source hashes are pruned when they are older than
:data:`PRUNE_AGE` and not in use (:func:`prune_cache_folders`).
"""

from __future__ import annotations

import hashlib
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

import numba

#: every package with numba-compiled code (their ``*.py`` files make the cache key)
COMPILED_PACKAGES = ("physics", "model", "solve")
CACHE_PREFIX = "cranksim-numba-"
#: a cache folder of other sources is removed once untouched this long [s] (a week)
PRUNE_AGE = 7 * 24 * 3600.0
_IN_USE = ".in-use-"  # marker files ``.in-use-<pid>`` of processes using a folder
#: the sibling folders are looked at (every file's time) at most this often [s] (an hour)
PRUNE_INTERVAL = 3600.0
_PRUNED = ".cranksim-numba-pruned"  # the time stamp of the last look, beside the folders


#: the options of every compiled function (and of the kernel a submodel overload picks)
JIT_OPTIONS = {"cache": True, "error_model": "numpy"}
#: the options of a submodel kernel compiled into its compiled callers (model/submodel.py):
#: no entry point for Python
CALLEE_OPTIONS = {**JIT_OPTIONS, "no_cpython_wrapper": True, "no_cfunc_wrapper": True}


def compiled(function=None, *, inline: bool = False):
    """Compile ``function`` with numba: ``cache=True``, ``error_model="numpy"``.

    ``inline=True`` makes numba inline it into its compiled callers (``inline="always"``),
    for the small helpers of the integrator's step. Usable as ``@compiled`` or
    ``@compiled(inline=True)``. The on-disk cache is numba's, opened at the function's first
    compilation or load (:class:`LazyCache`).
    """
    options = {**JIT_OPTIONS, "cache": False}  # the cache is LazyCache, set below
    if inline:
        options["inline"] = "always"
    decorate = numba.njit(**options)

    def with_cache(fn):
        dispatcher = decorate(fn)
        dispatcher._cache = LazyCache(dispatcher.py_func)
        return dispatcher

    return with_cache if function is None else with_cache(function)


class LazyCache:
    """numba's on-disk cache of one compiled function (``numba.core.caching.FunctionCache``),
    opened when the function is first compiled or loaded, and loading without a refresh.

    Two costs of a process that only runs what is cached (``benchmarks/bench_simulate.py``,
    ``second_process_s``): numba's cache of a function finds and checks its folder when the
    function is decorated (about 0.14 ms each, about 300 functions), though most of them are
    never called from Python; and every load first refreshes numba's target context
    (``BaseContext.refresh``), which imports numba's library of compiled implementations and
    registers every one of them with the typing and target contexts, which a load does not
    use: the cached machine code is linked already, and the modules its environments name
    are imported as it is rebuilt. A load needs numba's runtime (NRT), initialised here as
    the refresh would. A compilation refreshes the context itself
    (``numba.core.compiler.compile_extra``).
    """

    def __init__(self, py_func) -> None:
        self._py_func = py_func
        self._cache = None

    def _opened(self):
        if self._cache is None:
            from numba.core.caching import FunctionCache

            self._cache = FunctionCache(self._py_func)
        return self._cache

    def load_overload(self, sig, target_context):
        """The cached compile result of ``sig``, or None (numba then compiles)."""
        from numba.core.runtime import nrt

        cache = self._opened()
        nrt.rtsys.initialize(target_context)
        # loaded code that calls numba's array functions (np.interp) imports their module as
        # it is rebuilt, and a compilation (a miss) imports it too: its BLAS probe without
        # scipy either way (a dictionary look-up once it is imported)
        _arraymath_without_scipy()
        with cache._guard_against_spurious_io_errors():
            return cache._load_overload(sig, target_context)

    def __getattr__(self, name: str):
        return getattr(self._opened(), name)


def sources_digest() -> str:
    """SHA-256 of the compiled sources, numba's and Python's versions (16 hex digits)."""
    pkg = Path(__file__).resolve().parent
    digest = hashlib.sha256(f"{numba.__version__}|{sys.version}".encode())
    for folder in COMPILED_PACKAGES:
        for src in sorted((pkg / folder).glob("*.py")):
            digest.update(src.name.encode())
            digest.update(src.read_bytes())
    digest.update((pkg / "jit.py").read_bytes())
    return digest.hexdigest()[:16]


def _cache_roots() -> list[Path]:
    base = os.environ.get("NUMBA_CACHE_DIR") or os.environ.get("XDG_CACHE_HOME")
    roots = [Path(base)] if base else []
    return roots + [Path.home() / ".cache", Path(tempfile.gettempdir())]


def numba_cache_dir() -> Path:
    """The cache folder for this exact set of compiled sources.

    Below ``NUMBA_CACHE_DIR`` when the user set it, else below the per-user cache
    (``$XDG_CACHE_HOME`` or ``~/.cache``), else the temporary folder.
    """
    name = CACHE_PREFIX + sources_digest()
    for root in _cache_roots():
        folder = root / name
        try:
            folder.mkdir(parents=True, exist_ok=True)
            if os.access(folder, os.W_OK):
                return folder
        except OSError:
            continue
    return Path(tempfile.gettempdir()) / name


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's live process
        return True
    return True


def _in_use(folder: Path) -> bool:
    """True while a live process has marked ``folder`` as in use."""
    for marker in folder.glob(_IN_USE + "*"):
        try:
            pid = int(marker.name[len(_IN_USE) :])
        except ValueError:
            continue
        if _pid_alive(pid):
            return True
        try:
            marker.unlink()  # a process that died without removing its marker
        except OSError:
            pass
    return False


def _newest_mtime(folder: Path) -> float:
    newest = folder.stat().st_mtime
    for entry in folder.iterdir():
        try:
            newest = max(newest, entry.stat().st_mtime)
        except OSError:
            continue
    return newest


def prune_cache_folders(
    current: Path, *, age: float = PRUNE_AGE, now: float | None = None
) -> list[Path]:
    """Remove cranksim cache folders beside ``current`` that hold other sources' code.

    A folder is removed only when its name is ``cranksim-numba-<hash>`` of another hash, no
    file in it changed for ``age`` seconds, and no live process marked it in use (a Dask
    worker may still be loading from it). Returns the folders removed; errors are ignored
    (another process may prune at the same time).
    """
    now = time.time() if now is None else now
    removed = []
    try:
        siblings = list(current.parent.glob(CACHE_PREFIX + "*"))
    except OSError:
        return removed
    for folder in siblings:
        if folder == current or not folder.is_dir():
            continue
        try:
            if now - _newest_mtime(folder) < age or _in_use(folder):
                continue
            shutil.rmtree(folder)
            removed.append(folder)
        except OSError:
            continue
    return removed


def _mark_in_use(folder: Path) -> None:
    marker = folder / f"{_IN_USE}{os.getpid()}"
    try:
        marker.touch()
    except OSError:
        return
    import atexit

    atexit.register(lambda: marker.unlink(missing_ok=True))


def _prune_due(root: Path, now: float) -> bool:
    """True (and the stamp renewed) when the folders below ``root`` were not looked at for
    :data:`PRUNE_INTERVAL`: every process start would otherwise stat every file of every
    cache folder (70 folders: 10-15 ms)."""
    stamp = root / _PRUNED
    try:
        if 0.0 <= now - stamp.stat().st_mtime < PRUNE_INTERVAL:
            return False
    except OSError:
        pass
    try:
        stamp.touch()
    except OSError:
        pass
    return True


def _point_numba_cache() -> None:
    folder = numba_cache_dir()
    numba.config.CACHE_DIR = str(folder)
    _mark_in_use(folder)
    if _prune_due(folder.parent, time.time()):
        prune_cache_folders(folder)


def _arraymath_without_scipy() -> None:
    """Import numba's array functions with their BLAS probe answered "no BLAS".

    The first load of a compiled function from the on-disk cache makes numba import
    ``numba.np.arraymath``, whose import-time probe ``import scipy.linalg.cython_blas``
    loads scipy.linalg and its array-API layer: 0.2-0.3 s of CPU, about a sixth of a second
    run of ``cranksim simulate`` (benchmarks/bench_startup.py). The probe's answer
    (``numba.np.arraymath._HAVE_BLAS``) only chooses the inner product of ``np.correlate``
    and ``np.convolve`` in compiled code, a BLAS dot or a plain loop; no compiled function
    of cranksim calls them. ``np.dot``, ``@`` and ``np.linalg`` ask for BLAS and LAPACK
    when they are compiled (``numba.np.linalg.ensure_blas``), which imports scipy as usual.
    So the module is imported here with that one scipy module marked absent, and the mark
    removed at once. A process that imported numba's array functions or scipy.linalg
    before is left alone; in a process that imports cranksim first, the user's own compiled
    ``np.correlate``/``np.convolve`` take the loop (the same sums, another rounding).
    """
    if "numba.np.arraymath" in sys.modules or "scipy.linalg" in sys.modules:
        return
    probe = "scipy.linalg.cython_blas"
    sys.modules[probe] = None  # type: ignore[assignment]  # "import probe" raises ImportError
    try:
        import numba.np.arraymath  # noqa: F401
    finally:
        if probe in sys.modules and sys.modules[probe] is None:
            del sys.modules[probe]


_point_numba_cache()
