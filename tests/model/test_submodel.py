"""cranksim.model.submodel: the kernel a family's overload compiles into a compiled caller is
cached on disk under its own name, so that a caller compiled later (another submodel
combination, another process) loads it instead of compiling it again, and a Python call of
the same kernel never loads code that has no entry point for Python (it crashed the process
when both shared one cache entry). Fresh processes with their own numba cache folder, on a
family declared in a module written for the test."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap

TINY_MODULE = textwrap.dedent(
    '''
    from cranksim.jit import compiled
    from cranksim.model.layouts import Field, named_tuple
    from cranksim.model.submodel import Family

    TINY = Family("tiny_for_the_test", "a family of the test", chosen_by_models=False)


    @TINY.function
    def scale(p, x):
        """The variant's factor times x."""


    Twice = named_tuple("Twice", (Field("factor", "-", "the factor"),), __name__)


    @compiled
    def _times(p, x):
        return p.factor * x


    TINY.variant("times", Twice, {scale: _times})


    @compiled
    def first_caller(p, x):
        return scale(p, x) + 1.0


    @compiled
    def second_caller(p, x):
        return scale(p, x) - 1.0
    '''
)

# run one caller and a Python call of the family function; report what numba compiled
RUN = textwrap.dedent(
    """
    import json, sys
    from numba.core import event
    import tiny_family as t
    compiled = []
    class Listener(event.Listener):
        def on_start(self, ev):
            pass
        def on_end(self, ev):
            compiled.append(ev.data["dispatcher"].py_func.__name__)
    with event.install_listener("numba:compile", Listener()):
        caller = getattr(t, sys.argv[1])
        value = caller(t.Twice(2.0), 3.0)
        direct = t.scale(t.Twice(2.0), 3.0)
    print(json.dumps({"value": value, "direct": direct, "compiled": compiled}))
    """
)


def _run(tmp_path, caller: str) -> dict:
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    env["PYTHONPATH"] = os.pathsep.join([str(tmp_path), env.get("PYTHONPATH", "")])
    proc = subprocess.run(
        [sys.executable, "-c", RUN, caller], capture_output=True, text=True, env=env, timeout=300
    )
    assert proc.returncode == 0, proc.stderr  # a crash (-11) when the cache entries mixed
    return json.loads(proc.stdout.strip().splitlines()[-1])


def test_a_kernel_compiled_for_a_caller_is_loaded_by_the_next_caller(tmp_path):
    (tmp_path / "tiny_family.py").write_text(TINY_MODULE)
    first = _run(tmp_path, "first_caller")
    assert first["value"] == 7.0 and first["direct"] == 6.0  # 2 x 3 + 1, 2 x 3
    assert "_times_in_callers" in first["compiled"]  # the kernel, for its caller
    assert "_times" in first["compiled"]  # the kernel, for Python
    index = sorted(p.name for p in (tmp_path / "cache").rglob("*.nbi"))
    assert any("_times_in_callers" in name for name in index), index
    second = _run(tmp_path, "second_caller")
    assert second["value"] == 5.0 and second["direct"] == 6.0
    # the new caller is compiled; the kernel it calls, and the Python entry, are loaded
    assert second["compiled"] == ["second_caller"], second["compiled"]
