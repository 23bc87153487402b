"""Invariants every variant of every submodel family must satisfy in an assembled run.

The runs are generated from the registry (``cranksim.model.submodel.FAMILIES``): a covering
set of ``[models]`` combinations in which every variant of every family chosen in
``[models]`` appears at least once where it acts (a heat-transfer law with the first-law gas
on the crank-angle engine, a gas model on the crank-angle engine), so every variant's kernels
are compiled and run in a whole cranking simulation; a new variant is tested here without an
edit. A combination compiles the integrator once (numba compiles per combination of submodel
types), so covering the variants in a few combinations instead of one run per variant is what
keeps the suite short. The invariants, each an independent reference:

* the energy balance closes (conservation of energy; the audit's closure error below 1e-3 of
  the battery's chemical energy, the tolerance of the energy-audit tests);
* no signal is NaN or infinite;
* colder never cranks faster: with everything else equal, -10 C gives a mean crank speed no
  higher than +20 C (more viscous oil, higher battery resistance, colder charge);
* step convergence: the mean crank speed at the default 1 ms step and at a quarter of it
  differ by less than 0.5 % (the integrator is second order; the acceptance criterion of the
  friction work).

Runs are 1.5 s (the settled window 0.75-1.5 s): the invariants do not need the 20 s of a
cranking study. The ``inertia`` engine is loaded by a constant 20 N m so that it has a
steady speed to compare.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from cranksim.model.submodel import FAMILIES
from cranksim.params.loader import apply_overrides, load_params
from cranksim.solve.simulate import simulate

C0 = 273.15
DURATION = 1.5  # [s]
BASE = "ned-r78m45"
#: a family acts only when these choices are made (else its kernels are never called)
ACTS_WITH = {
    "cylinder_gas": {"engine": "crank_angle"},
    "heat_transfer": {"engine": "crank_angle", "cylinder_gas": "first_law"},
    "ignition_delay": {"engine": "crank_angle", "cylinder_gas": "first_law"},
    "friction": {"engine": "crank_angle"},
}
# parameters a variant needs besides its name (a measured friction map: the synthetic one of
# tests/reference, README_friction.md)
MAP_FILE = Path(__file__).resolve().parents[1] / "reference" / "friction_map_ned_sh.csv"
SETTINGS = {("friction", "map"): {"engine.friction_map_file": str(MAP_FILE)}}


def _chosen() -> dict[str, list[str]]:
    """Each family's variants, the base set's own choice first (so that the first combination
    is the base set's, which the rest of the suite compiles anyway)."""
    models = load_params(BASE).params.models
    out = {}
    for f in FAMILIES.values():
        if f.chosen_by_models:
            names = list(f.variants)
            own = getattr(models, f.name)
            out[f.name] = [own] + [n for n in names if n != own]
    return out


def _combinations() -> list[dict[str, str]]:
    """Combinations of ``[models]`` that together run every variant where it acts.

    Combination k takes variant k (cycling) of every family; the families whose variants
    switch others off (the engine, the gas) get their non-default variants in combinations
    of their own, after the others are covered with the acting choices."""
    chosen = _chosen()
    gating = {v for need in ACTS_WITH.values() for v in need}  # engine, cylinder_gas
    free = {f: v for f, v in chosen.items() if f not in gating}
    acting = {g: ACTS_WITH["heat_transfer"][g] for g in gating}
    combos = []
    for k in range(max(len(v) for v in free.values())):
        combos.append({**acting, **{f: v[k % len(v)] for f, v in free.items()}})
    for family in sorted(gating):
        for variant in chosen[family]:
            if variant != acting[family]:
                combos.append({**acting, family: variant})
    return combos


COMBOS = _combinations()
IDS = ["+".join(f"{f}={v}" for f, v in sorted(c.items())) for c in COMBOS]


def _run(models: dict[str, str], temperature: float, time_step: float = 1e-3):
    settings = {f"models.{f}": v for f, v in models.items()}
    for family, variant in models.items():
        settings.update(SETTINGS.get((family, variant), {}))
    loaded = apply_overrides(load_params(BASE), settings)
    kw = {"load_torque": 20.0} if models.get("engine") == "inertia" else {}
    return simulate(loaded, temperature, duration=DURATION, time_step=time_step, **kw)


def test_the_combinations_run_every_declared_variant_where_it_acts():
    # every variant of every family chosen in [models] appears in a combination whose other
    # choices let it act (a variant that is never compiled would go untested)
    for family, variants in _chosen().items():
        need = ACTS_WITH.get(family, {})
        for variant in variants:
            assert any(
                c[family] == variant and all(c[g] == v for g, v in need.items()) for c in COMBOS
            ), (family, variant)
    # and the covering is small: a few compilations, not one per variant
    assert len(COMBOS) < sum(len(v) for v in _chosen().values())


@pytest.fixture(scope="module", params=COMBOS, ids=IDS)
def runs(request):
    models = request.param
    return models, {
        "cold": _run(models, C0 - 10.0),
        "warm": _run(models, C0 + 20.0),
        "fine": _run(models, C0 - 10.0, time_step=2.5e-4),
    }


def test_every_variant_closes_the_energy_balance_without_nan(runs):
    models, r = runs
    for key in ("cold", "warm"):
        for name, x in r[key].signals.items():
            assert np.all(np.isfinite(x)), f"{models} {key}: {name} has NaN/inf"
        off = r[key].summary["energy_audit"]["closure_error_fraction"]
        assert off < 1e-3, (models, key, off)


def test_colder_never_cranks_faster(runs):
    models, r = runs
    cold = r["cold"].summary["mean_crank_speed_rpm"]
    warm = r["warm"].summary["mean_crank_speed_rpm"]
    assert cold <= warm * (1.0 + 1e-9), (models, cold, warm)


def test_mean_speed_converges_with_the_step(runs):
    models, r = runs
    coarse = r["cold"].summary["mean_crank_speed_rpm"]
    fine = r["fine"].summary["mean_crank_speed_rpm"]
    assert math.isfinite(coarse), models
    assert abs(coarse - fine) / fine < 5e-3, (models, coarse, fine)
