"""The acceptance numbers of issue 19 (friction), measured with the package as it is.

Usage (from the repository root)::

    PYTHONPATH=src python docs/friction_acceptance.py [--friction components,thesis] [--json]
    PYTHONPATH=src python docs/friction_acceptance.py --sh-terms

For ``ned-r78m45-improved`` and ``ned-r78m45`` and each ``models.friction`` given (default
``components`` and ``thesis``):

* cranking runs (``simulate``, 4 s, the settled window of the summary, as the issue's table
  and ``tests/regression``) at +22 C and -19 C: mean crank speed, mean drag torque, mean
  friction torque (the six friction groups; drag = friction + gas torque) and each group;
* motored FMEP at 90 C oil and 1000 / 2000 / 3000 rpm (``studies.friction.friction_curves``)
  against Sandoval-Heywood (SAE 2003-01-0725) at the same bulk viscosity;
* cold idle: motored at 568 rpm after a -25 C soak (the speed the set holds after firing in
  the issue's table), the friction at 0.5 s and after the films have heated for 10 s and 30 s
  (``friction_decay``), beside Sandoval-Heywood at the bulk viscosity;
* decay after a -20 C soak, motored at 1000 rpm: friction at 0.5 s and 10 s and their ratio.

``--sh-terms`` prints the Sandoval-Heywood terms (crankshaft, reciprocating: skirt, ring
tension, rod bearings; gas loading; valve train; auxiliaries) at the cases' speeds and oil
temperatures instead, to compare group by group.

The motored numbers are engine-only (the two sets share the engine), measured once per
friction variant. Nothing is fitted. Not part of the package or the tests.
"""

from __future__ import annotations

import json
import math
import sys

from cranksim.params.loader import apply_overrides, load_params
from cranksim.solve.simulate import simulate
from cranksim.studies.friction import FRICTION_GROUPS, friction_curves, friction_decay

SETS = ("ned-r78m45-improved", "ned-r78m45")
C0 = 273.15
RPM = math.pi / 30.0


def cranking(name: str, friction: str, t_c: float) -> dict:
    loaded = apply_overrides(load_params(name), {"models.friction": friction})
    s = simulate(loaded, C0 + t_c, duration=4.0).summary
    groups = s["mean_torque_by_group_Nm"]
    return {
        "speed_rpm": s["mean_crank_speed_rpm"],
        "drag_Nm": s["mean_drag_torque_Nm"],
        "friction_Nm": sum(groups[g] for g in FRICTION_GROUPS),
        "groups_Nm": {g: groups[g] for g in (*FRICTION_GROUPS, "compression")},
    }


def motored(friction: str) -> dict:
    loaded = apply_overrides(load_params(SETS[1]), {"models.friction": friction})
    c = friction_curves(loaded, [C0 + 90.0], [1000 * RPM, 2000 * RPM, 3000 * RPM])
    out = {
        "fmep_90C_kPa": (c.total[0] / 1e3).tolist(),
        "sh_90C_kPa": (c.sandoval_heywood[0] / 1e3).tolist(),
        "groups_90C_kPa": {g: (c.fmep[g][0] / 1e3).tolist() for g in FRICTION_GROUPS},
    }
    idle = friction_curves(loaded, [C0 - 25.0], [568 * RPM])
    d = friction_decay(loaded, C0 - 25.0, 568 * RPM, 30.0)
    vd = c.displacement
    out["idle_m25C"] = {
        "t_0.5s_Nm": d.total_at(0.5),
        "t_10s_Nm": d.total_at(10.0),
        "t_30s_Nm": d.total_at(min(30.0, float(d.times[-1]))),
        "fmep_30s_kPa": 4 * math.pi * d.total_at(min(30.0, float(d.times[-1]))) / vd / 1e3,
        "sh_kPa": float(idle.sandoval_heywood[0, 0]) / 1e3,
        "sh_Nm": float(idle.sandoval_heywood[0, 0]) * vd / (4 * math.pi),
        "groups_0.5s_Nm": {g: float(d.groups[g][0]) for g in FRICTION_GROUPS},
        "groups_30s_Nm": {g: float(d.groups[g][-1]) for g in FRICTION_GROUPS},
        "films_end_C": {k: float(v[-1]) - C0 for k, v in d.films.items()},
    }
    d = friction_decay(loaded, C0 - 20.0, 1000 * RPM, 10.0)
    out["decay_m20C_1000rpm"] = {
        "t_0.5s_Nm": d.total_at(0.5),
        "t_10s_Nm": d.total_at(10.0),
        "ratio_10s_to_0.5s": d.total_at(10.0) / d.total_at(0.5),
        "groups_first_Nm": {g: float(d.groups[g][0]) for g in FRICTION_GROUPS},
        "groups_last_Nm": {g: float(d.groups[g][-1]) for g in FRICTION_GROUPS},
    }
    return out


def sh_terms() -> dict:
    """Sandoval-Heywood's terms [kPa] at the acceptance cases (SH: N_x = 500, k = 2, seals
    4.12 kPa, hydrodynamic terms x sqrt(mu / mu_ref))."""
    from cranksim.model.friction_tables import SH_REFERENCE_VISCOSITY, _geometry
    from cranksim.physics import friction_pnh as p
    from cranksim.physics.oil import vogel_viscosity

    loaded = load_params(SETS[1])
    e, o = loaded.params.engine, loaded.params.oil
    bore, stroke, cyl, md, ml, mb, rd, rl, cb, valves, lift, cff, crf, coh, com, cr, ipr = (
        _geometry(e)
    )
    out = {}
    for t_c, rpms in ((90.0, (1000, 2000, 3000)), (-25.0, (568,)), (22.0, (245,)),
                      (-19.0, (160,)), (-20.0, (1000,))):  # fmt: skip
        mu = float(vogel_viscosity(C0 + t_c, o.vogel_a, o.vogel_b, o.vogel_t_inf))
        vr = mu / SH_REFERENCE_VISCOSITY
        for n in rpms:
            w = n * RPM
            n_b, n_s = bore * 1e3, stroke * 1e3
            root = math.sqrt(vr)
            terms = {
                "crankshaft": p.pnh_crankshaft_fmep(w, bore, stroke, cyl, md, ml, mb, vr),
                "skirt": 1e3 * 2.94e2 * root * (2 * stroke * n / 60) / n_b,
                "ring_tension": 1e3 * 4.06e4 * (1 + 500 / n) / n_b**2,
                "rod_bearings": 1e3 * 3.03e-4 * root * n * (rd * 1e3) ** 3 * rl * 1e3 * cyl
                / (n_b**2 * n_s * cyl),
                "gas_loading": p.pnh_gas_loading_fmep(w, stroke, cr, ipr, vr, 2.0),
                "valvetrain": p.pnh_valvetrain_fmep(w, bore, stroke, cyl, cb, valves, lift, cff,
                                                    crf, coh, com, 4.12e3, vr, 500.0),
                "auxiliary": p.pnh_auxiliary_fmep(w),
            }  # fmt: skip
            kpa = {k: float(v) / 1e3 for k, v in terms.items()}
            kpa["total"] = sum(kpa.values())
            out[f"{t_c:+.0f}C@{n}rpm"] = {"mu_Pa_s": mu, **kpa}
    return out


def main(argv: list[str]) -> dict:
    if "--sh-terms" in argv:
        return sh_terms()
    frictions = ("components", "thesis")
    if "--friction" in argv:
        frictions = tuple(argv[argv.index("--friction") + 1].split(","))
    out: dict = {}
    for fr in frictions:
        out[fr] = {"motored": motored(fr)}
        for name in SETS:
            for t_c in (22.0, -19.0):
                out[fr][f"{name}@{t_c:+.0f}"] = cranking(name, fr, t_c)
    return out


if __name__ == "__main__":
    result = main(sys.argv[1:])
    print(json.dumps(result, indent=1) if "--json" in sys.argv else result)
