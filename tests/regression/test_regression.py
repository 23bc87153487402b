"""cranksim against its own regression reference (issue 9: results unchanged by the restructure).

``reference_0_1.json`` was recorded with cranksim 0.1 *before* the restructure by
``make_reference.py`` (same cases). Where the arithmetic is unchanged the numbers must be
identical (tolerance 0). Two changes move numbers on purpose (closing note of issue 9):

* the locked-clutch acceleration is the tested physics function
  ``cranksim.physics.clutch.locked_acceleration``, which subtracts the driven torque as one
  sum ``eta n T_m - (T_loss + T_rec)`` where the inline copy subtracted its two parts; the
  last-digit difference moves the simulate summaries by at most 3.3e-10 relative (the
  clutch-engagement energy, a sum over hundreds of impacts) -- tolerance 1e-9;
* the bench run is the compiled integrator at 10 us steps instead of scipy's LSODA with a
  second, Python copy of the starter model; its summary moves by at most 8.8e-9 relative --
  tolerance 1e-7 (LSODA's own rtol is 1e-8).

* the co-simulation output ``drag_torque`` sums eight torque groups (``timing_drive`` was
  added, zero in the 0.1 physics) where it summed seven: NumPy's summation order moves its
  last digit -- tolerance 1e-12.

The 0.1 physics is run by restoring what issue 10 changed in ``ned-r78m45``
(``make_reference.PHYSICS_0_1``; since issue 18 also the hold-in winding's copper law, which
0.1 did not apply). ``reference_current.json`` holds the current results and is compared at
1e-9 relative (:data:`REL_CURRENT`); an intended physics change re-records it in the same
commit with ``python tests/regression/make_reference.py`` and says which entries moved and why.

Issue 18 (the house) kept every result bit-identical through the restructure (an extended
reference of every variant and four whole starts, outside the repository), then re-recorded
``reference_current.json`` for two intended changes: the hold-in winding follows its copper
law at the ambient temperature while cranking, as it already did in the pull-in phase
(``solenoid_J`` moves by up to 24 % at -30 C, the characteristic at -30 C by up to 0.3 % in
power, the mean speeds by less than 0.1 %); and the trace's source at each row's own time
(the one-RC battery's voltages, :data:`MOVED_0_1`). The edges work (issue 23) re-recorded the
``starter-holdout-loads`` case (its power compared with each row's torque x speed).

Issue 13 (the improved starter's temperature law fitted to the Bosch rows at both
temperatures) re-recorded only what it changes: the ``ned-r78m45-improved`` entries of
``characteristic`` and ``simulate`` (refitted starter values; the +22 and +90 C runs also
carry ``"warnings"``: outside the fitted range -30..+20 C) and the two new ``validate`` cases
``starter-calibrated-both`` and ``starter-holdout-loads``. Every other entry is still the
cranksim 0.1 recording.

Issue 20 (the start's step) re-recorded ``reference_current.json`` and
``reference_components.json`` for one intended change of the first-law gas's numerics: its
Heun step evaluates the wall heat-transfer coefficient and the blow-by flow at both stages
instead of holding them at the step's start (which made the scheme first order). The engine
sets' cranking runs at their 1 ms step move by: compression-TDC temperature -1.3 to -3.8 K
(the old value 2.0 K above the converged one at +22 C, the new one 0.5 K below it), blow-by
fraction -0.2 %, mean crank speed below 0.05 %, the energy audit's closure error mostly
smaller; the polytrope runs (the 0.1 comparison) do not move. In the same change the gas's
pressure extrapolation takes its non-isentropic slope only from steps that turn the crank by
at least ``cylinder_gas.SLOPE_MIN_ANGLE`` (an engine at rest made it a leak over 1e-5 rad,
and a pause between attempts diverged): the first steps from rest move the mean speeds by
below 1e-5 relative.

Issue 19 made ``models.friction = "components"`` the default of the engine sets. The two
references above hold the thesis's friction laws: ``reference_0_1.json`` through
:data:`make_reference.PHYSICS_0_1` (which selects ``thesis``), ``reference_current.json`` by
running the current sets with ``models.friction = "thesis"``
(:func:`test_current_results_unchanged`; bit-identical to its recording before issue 19).
``reference_components.json`` holds the default friction, the parts that run the engine
(``simulate``, ``cosim``), recorded by ``make_reference.py --friction components --parts
simulate,cosim`` (the command is in that script's docstring and ``README.md`` here) and
compared at :data:`REL_CURRENT` by :func:`test_default_friction_results_unchanged`.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
# validate: the two supplier cases of issue 13 are least-squares fits (scipy least_squares,
# default tolerances 1e-8): input handling changes move their last digits (2e-7 seen)
REL = {"validate": 1e-6, "characteristic": 0.0, "cosim": 1e-12, "simulate": 1e-9, "bench": 1e-7}


def _compare(ref, new, path, problems, rel):
    if isinstance(ref, dict):
        for k, v in ref.items():
            if k not in new:
                problems.append(f"{path}.{k}: missing")
            else:
                _compare(v, new[k], f"{path}.{k}", problems, rel)
    elif isinstance(ref, list):
        if len(ref) != len(new):
            problems.append(f"{path}: length {len(new)} != {len(ref)}")
        for k, (a, b) in enumerate(zip(ref, new, strict=False)):
            _compare(a, b, f"{path}[{k}]", problems, rel)
    elif isinstance(ref, bool) or ref is None or isinstance(ref, str):
        if ref != new:
            problems.append(f"{path}: {new!r} != {ref!r}")
    elif isinstance(ref, (int, float)):
        if float(new) != float(ref) and not math.isclose(float(new), float(ref), rel_tol=rel):
            problems.append(f"{path}: {new!r} != {ref!r}")


def _collector():
    import importlib.util

    spec = importlib.util.spec_from_file_location("make_reference", HERE / "make_reference.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.collect


@pytest.fixture(scope="module")
def physics_0_1():
    return _collector()(physics_0_1=True)


@pytest.fixture(scope="module")
def current():
    # the thesis's friction laws, as reference_current.json was recorded (issue 19)
    return _collector()(friction="thesis")


#: the parts of reference_components.json: the ones that run the engine
COMPONENT_PARTS = ("simulate", "cosim")


@pytest.fixture(scope="module")
def default_friction():
    # the engine sets as they come (models.friction = components since issue 19)
    return _collector()(parts=COMPONENT_PARTS)


PARTS = ["validate", "characteristic", "simulate", "bench", "cosim"]


#: entries of the 0.1 recording moved on purpose since, with their tolerance: the one-RC
#: battery's terminal voltage in the trace is now taken at each row's own time, where it was
#: the step's start value (issue 23; measured: up to 8.7e-5 relative in the minimum)
MOVED_0_1 = {"min_battery_voltage_V": 2e-4, "mean_starter_voltage_V": 2e-5}
RC_SET = "ned-r78m45-improved"


def _without_moved(ref: dict, part: str) -> dict:
    """``ref`` of ``part`` with the moved entries of the RC set taken out (compared apart)."""
    if part != "simulate":
        return ref
    out = json.loads(json.dumps(ref))
    for key, run in out.items():
        if key.startswith(RC_SET + "@"):
            for name in MOVED_0_1:
                run.pop(name, None)
    return out


@pytest.mark.parametrize("part", PARTS)
def test_restructure_kept_the_0_1_results(physics_0_1, part):
    ref = json.loads((HERE / "reference_0_1.json").read_text())
    problems: list[str] = []
    _compare(_without_moved(ref[part], part), physics_0_1[part], part, problems, REL[part])
    if part == "simulate":
        for key, run in ref[part].items():
            if key.startswith(RC_SET + "@"):
                for name, tol in MOVED_0_1.items():
                    _compare(run[name], physics_0_1[part][key][name], f"{key}.{name}", problems,
                             tol)  # fmt: skip
    assert not problems, "\n".join(problems[:30])


#: the current reference at a stated tolerance (issue 18: not 0, which is brittle across numba
#: and CPU versions); validate's two supplier fits are least squares (scipy default 1e-8)
REL_CURRENT = {"validate": 1e-6, "characteristic": 1e-9, "simulate": 1e-9, "bench": 1e-9,
               "cosim": 1e-9}  # fmt: skip


@pytest.mark.parametrize("part", PARTS)
def test_current_results_unchanged(current, part):
    # reference_current.json: recorded by make_reference.py at the last intended change
    ref = json.loads((HERE / "reference_current.json").read_text())
    problems: list[str] = []
    _compare(ref[part], current[part], part, problems, REL_CURRENT[part])
    assert not problems, "\n".join(problems[:30])


def test_the_engine_sets_default_to_the_components_friction():
    # what reference_components.json is the default of
    from cranksim.params.loader import load_params

    for name in ("ned-r78m45", "ned-r78m45-improved"):
        assert load_params(name).params.models.friction == "components", name


@pytest.mark.parametrize("part", COMPONENT_PARTS)
def test_default_friction_results_unchanged(default_friction, part):
    # reference_components.json: make_reference.py --friction components --parts simulate,cosim
    ref = json.loads((HERE / "reference_components.json").read_text())
    problems: list[str] = []
    _compare(ref[part], default_friction[part], part, problems, REL_CURRENT[part])
    assert set(ref) == set(COMPONENT_PARTS)
    assert not problems, "\n".join(problems[:30])
