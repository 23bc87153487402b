"""Motored engine friction: FMEP against speed and oil temperature, and its decay after a soak.

What a motoring rig measures, with the engine's own kernels (:mod:`cranksim.model.motored`):
the engine, soaked at the oil temperature, is driven at a constant crank speed; the cycle
means of its friction groups (rings, skirt, bearings, valve train, oil pump, timing drive;
the gas torque is not friction) are friction mean effective pressures ``fmep = 4 pi T /
V_d``. Beside them the published correlations of Patton-Nitschke-Heywood (SAE 890836) and
Sandoval-Heywood (SAE 2003-01-0725) at the same speed and bulk viscosity
(:mod:`cranksim.model.friction_tables`).

* :func:`friction_curves` -- FMEP per group against speed at several oil temperatures (after
  ``settle_cycles`` cycles: the cylinder gas of a soaked engine settles in one);
* :func:`friction_decay` -- the cycle-mean friction against time at one speed after a cold
  soak, as the films heat (Shayler et al., ICEF2001: motored FMEP highest in the first
  seconds, then decaying onto the curve of the bulk viscosity).

Both return data (SI); ``cranksim friction`` prints or plots it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from cranksim.errors import SimulationError
from cranksim.model.friction import FRICTION
from cranksim.model.friction_films import FILM_NODES
from cranksim.model.friction_tables import engine_displacement, pnh_fmep, sandoval_heywood
from cranksim.model.layouts import GROUP_NAMES, PER_CYLINDER_DTYPE
from cranksim.model.motored import motored_cycle_means
from cranksim.model.operating import operating_point
from cranksim.model.system import build_system
from cranksim.params.loader import LoadedParameters, load_params
from cranksim.units import ZERO_CELSIUS_K

#: the friction groups (the gas torque and the tests' constant drag are not friction)
FRICTION_GROUPS = ("rings", "skirt", "bearings", "valvetrain", "oil_pump", "timing_drive")
#: crank angle per step of the motored runs [rad] (1 deg)
ANGLE_STEP = math.pi / 180.0


def _loaded(params: LoadedParameters | str) -> LoadedParameters:
    return load_params(params) if isinstance(params, str) else params


def _engine(loaded: LoadedParameters, oil_temperature: float) -> tuple[Any, Any]:
    """(operating point, engine at rest) of a set soaked at ``oil_temperature`` [K]."""
    p = loaded.params
    if p.engine is None or p.models.engine != "crank_angle":
        raise SimulationError(
            f"{loaded.origin}: motored friction needs models.engine = 'crank_angle' and an "
            "[engine] section"
        )
    op = operating_point(loaded, oil_temperature, oil_temperature)
    return op, build_system(op, p.conditions.initial_crank_angle).engine


def _means(g: np.ndarray) -> dict[str, float]:
    return {name: float(g[GROUP_NAMES.index(name)]) for name in FRICTION_GROUPS}


@dataclass(frozen=True)
class FrictionCurves:
    """Motored FMEP [Pa] per group: ``fmep[group][j, i]`` at ``oil_temperatures[j]`` [K] and
    ``speeds[i]`` [rad/s]; ``total`` their sum; ``pnh`` and ``sandoval_heywood`` the
    correlations there; ``friction`` the set's ``models.friction``."""

    speeds: np.ndarray
    oil_temperatures: np.ndarray
    fmep: dict[str, np.ndarray]
    total: np.ndarray
    pnh: np.ndarray
    sandoval_heywood: np.ndarray
    friction: str
    displacement: float  # [m^3]
    notes: tuple[str, ...] = ()

    def to_json(self) -> dict[str, Any]:
        """The curves in display units (rpm, degC, kPa)."""

        def kpa(a: np.ndarray) -> list:
            return (np.asarray(a) / 1e3).tolist()

        return {
            "friction": self.friction,
            "speeds_rpm": (self.speeds * 30.0 / math.pi).tolist(),
            "oil_temperatures_C": (self.oil_temperatures - ZERO_CELSIUS_K).tolist(),
            "fmep_kPa": {g: kpa(v) for g, v in self.fmep.items()},
            "total_kPa": kpa(self.total),
            "pnh_kPa": kpa(self.pnh),
            "sandoval_heywood_kPa": kpa(self.sandoval_heywood),
            "displacement_m3": self.displacement,
            "warnings": list(self.notes),
        }


def friction_curves(
    params: LoadedParameters | str,
    oil_temperatures: Sequence[float],
    speeds: Sequence[float],
    *,
    settle_cycles: int = 1,
) -> FrictionCurves:
    """Motored FMEP per group against ``speeds`` [rad/s] at ``oil_temperatures`` [K].

    Each point is a fresh engine soaked at the oil temperature, motored for
    ``settle_cycles`` cycles (the cylinder gas of the engine at rest settles in one) and then
    one more, whose cycle means are reported; the films have then heated for that long only
    (the curves of the bulk viscosity; :func:`friction_decay` follows the heating).

    Examples
    --------
    >>> c = friction_curves("ned-r78m45", [363.15], [1000 * math.pi / 30])
    >>> round(float(c.total[0, 0]) / 1e3)  # kPa at 90 C, 1000 rpm (SH: 110 kPa)
    44
    """
    loaded = _loaded(params)
    temps = np.asarray(oil_temperatures, dtype=float)
    w_all = np.asarray(speeds, dtype=float)
    if np.any(w_all <= 0.0) or len(w_all) == 0 or len(temps) == 0:
        raise SimulationError("friction curves need oil temperatures and speeds > 0")
    e = loaded.params.engine
    vd = engine_displacement(e)
    fmep = {g: np.zeros((len(temps), len(w_all))) for g in FRICTION_GROUPS}
    pnh = np.zeros((len(temps), len(w_all)))
    sh = np.zeros_like(pnh)
    percyl = np.zeros(e.cylinders, dtype=PER_CYLINDER_DTYPE)
    notes: list[str] = []
    for j, t in enumerate(temps):
        op = None
        for i, w in enumerate(w_all):
            op, eng = _engine(loaded, float(t))
            theta = loaded.params.conditions.initial_crank_angle
            for _ in range(max(0, int(settle_cycles))):
                _, theta = motored_cycle_means(eng, w, theta, ANGLE_STEP, percyl)
            g, _ = motored_cycle_means(eng, w, theta, ANGLE_STEP, percyl)
            for name, value in _means(g).items():
                fmep[name][j, i] = 4.0 * math.pi * value / vd
        assert op is not None
        notes += [n for n in op.warnings if n not in notes]
        pnh[j] = pnh_fmep(e, w_all)
        sh[j] = sandoval_heywood(e, w_all, float(op.oil_viscosity))
    total = sum(fmep.values())
    return FrictionCurves(
        speeds=w_all, oil_temperatures=temps, fmep=fmep, total=np.asarray(total), pnh=pnh,
        sandoval_heywood=sh, friction=loaded.params.models.friction, displacement=vd,
        notes=tuple(notes),
    )  # fmt: skip


@dataclass(frozen=True)
class FrictionDecay:
    """Cycle-mean motored friction after a soak: at ``times`` [s] (cycle mid-points), the
    friction groups [N m] (``groups[name]``), their sum ``total`` [N m] and each film node's
    temperature at the cycle's end ``films[node]`` [K] (empty without film states)."""

    speed: float  # [rad/s]
    oil_temperature: float  # [K]
    times: np.ndarray
    groups: dict[str, np.ndarray]
    total: np.ndarray
    films: dict[str, np.ndarray] = field(default_factory=dict)
    friction: str = ""

    def to_json(self, at: Sequence[float] = (0.5, 1.0, 2.0, 5.0, 10.0)) -> dict[str, Any]:
        """The decay in display units (rpm, degC, N m), with the totals at the times ``at``
        [s] that it covers and their ratio to the first."""
        at = [t for t in at if self.times[0] <= t <= self.times[-1]]
        totals = {f"{t:g}": self.total_at(t) for t in at}
        first = totals[f"{at[0]:g}"] if at else 1.0
        return {
            "friction": self.friction,
            "speed_rpm": self.speed * 30.0 / math.pi,
            "oil_temperature_C": self.oil_temperature - ZERO_CELSIUS_K,
            "times_s": self.times.tolist(),
            "total_Nm": self.total.tolist(),
            "groups_Nm": {k: v.tolist() for k, v in self.groups.items()},
            "films_C": {k: (v - ZERO_CELSIUS_K).tolist() for k, v in self.films.items()},
            "total_at_s_Nm": totals,
            "ratio_to_first": {k: v / first for k, v in totals.items()},
        }

    def total_at(self, t: float) -> float:
        """The cycle-mean friction at ``t`` [s], linear between the cycles' mid-points."""
        if not self.times[0] - 1e-12 <= t <= self.times[-1] + 1e-12:
            raise SimulationError(
                f"t = {t:g} s lies outside the decay's cycles "
                f"({self.times[0]:.3g}..{self.times[-1]:.3g} s)"
            )
        return float(np.interp(t, self.times, self.total))


def friction_decay(
    params: LoadedParameters | str,
    oil_temperature: float = 253.15,
    speed: float = 1000.0 * math.pi / 30.0,
    duration: float = 10.0,
) -> FrictionDecay:
    """Motored friction at ``speed`` [rad/s] for ``duration`` [s] after a soak at
    ``oil_temperature`` [K] (the metal stays at the soak temperature; the films heat by
    their own friction, :mod:`cranksim.model.friction`).

    Examples
    --------
    >>> d = friction_decay("ned-r78m45", 253.15, 1000 * math.pi / 30, 2.0)
    >>> bool(d.total_at(1.5) < d.total_at(0.5))
    True
    """
    loaded = _loaded(params)
    if speed <= 0.0 or duration <= 0.0:
        raise SimulationError("the decay needs a speed > 0 and a duration > 0")
    _, eng = _engine(loaded, float(oil_temperature))
    percyl = np.zeros(loaded.params.engine.cylinders, dtype=PER_CYLINDER_DTYPE)
    with_films = bool(FRICTION.traits_of(eng.friction).get("film_state"))
    period = 4.0 * math.pi / speed
    # cycles whose mid-points reach ``duration``
    n_cycles = max(1, int(math.ceil(duration / period + 0.5)))
    times, rows = [], []
    films: dict[str, list[float]] = {name: [] for name in FILM_NODES} if with_films else {}
    theta = loaded.params.conditions.initial_crank_angle
    for c in range(n_cycles):
        g, theta = motored_cycle_means(eng, speed, theta, ANGLE_STEP, percyl)
        times.append((c + 0.5) * period)
        rows.append(_means(g))
        for k, name in enumerate(films):
            films[name].append(float(eng.friction.films[k]["temperature"]))
    groups = {name: np.array([r[name] for r in rows]) for name in FRICTION_GROUPS}
    return FrictionDecay(
        speed=float(speed), oil_temperature=float(oil_temperature), times=np.array(times),
        groups=groups, total=np.asarray(sum(groups.values())),
        films={k: np.array(v) for k, v in films.items()},
        friction=loaded.params.models.friction,
    )  # fmt: skip
