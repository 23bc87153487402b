"""Invariants every variant of every submodel family must satisfy in an assembled run.

The matrix is generated from the registry (``cranksim.model.submodel.FAMILIES``): each variant
of each family chosen in ``[models]`` is put into the default set ``ned-r78m45`` in turn (the
others at the set's choice), so every variant's kernels are compiled and run in a whole
cranking simulation. A new variant is tested here without an edit. The invariants, each an
independent reference:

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
# what a variant needs besides its name (an engine without cylinders needs a load)
NEEDS = {("engine", "inertia"): {"load_torque": 20.0}}
# parameters a variant needs besides its name (a measured friction map: the synthetic one of
# tests/reference, README_friction.md)
MAP_FILE = Path(__file__).resolve().parents[1] / "reference" / "friction_map_ned_sh.csv"
SETTINGS = {("friction", "map"): {"engine.friction_map_file": str(MAP_FILE)}}
# the polytrope carries no gas state: the ignition and heat-transfer closures need first_law,
# which the base set uses


def _matrix() -> list[tuple[str, str]]:
    return [
        (fam.name, name)
        for fam in FAMILIES.values()
        if fam.chosen_by_models
        for name in fam.variants
    ]


MATRIX = _matrix()


def _run(family: str, variant: str, temperature: float, time_step: float = 1e-3):
    settings = {f"models.{family}": variant, **SETTINGS.get((family, variant), {})}
    loaded = apply_overrides(load_params(BASE), settings)
    kw = NEEDS.get((family, variant), {})
    return simulate(loaded, temperature, duration=DURATION, time_step=time_step, **kw)


def test_the_matrix_covers_every_declared_variant():
    # every family chosen in [models] appears with all its variants (a family whose variants
    # were not generated would go untested)
    covered = {f for f, _ in MATRIX}
    assert covered == {f.name for f in FAMILIES.values() if f.chosen_by_models}
    assert len(MATRIX) == sum(len(f.variants) for f in FAMILIES.values() if f.chosen_by_models)


@pytest.mark.parametrize(("family", "variant"), MATRIX, ids=[f"{f}={v}" for f, v in MATRIX])
def test_every_variant_closes_the_energy_balance_without_nan(family, variant):
    r = _run(family, variant, C0 - 10.0)
    for name, x in r.signals.items():
        assert np.all(np.isfinite(x)), f"{family}={variant}: {name} has NaN/inf"
    audit = r.summary["energy_audit"]
    assert audit["closure_error_fraction"] < 1e-3, (
        family,
        variant,
        audit["closure_error_fraction"],
    )


@pytest.mark.parametrize(("family", "variant"), MATRIX, ids=[f"{f}={v}" for f, v in MATRIX])
def test_colder_never_cranks_faster(family, variant):
    cold = _run(family, variant, C0 - 10.0).summary["mean_crank_speed_rpm"]
    warm = _run(family, variant, C0 + 20.0).summary["mean_crank_speed_rpm"]
    assert cold <= warm * (1.0 + 1e-9), (family, variant, cold, warm)


@pytest.mark.parametrize(("family", "variant"), MATRIX, ids=[f"{f}={v}" for f, v in MATRIX])
def test_mean_speed_converges_with_the_step(family, variant):
    coarse = _run(family, variant, C0 - 10.0).summary["mean_crank_speed_rpm"]
    fine = _run(family, variant, C0 - 10.0, time_step=2.5e-4).summary["mean_crank_speed_rpm"]
    assert math.isfinite(coarse) and abs(coarse - fine) / fine < 5e-3, (
        family,
        variant,
        coarse,
        fine,
    )
