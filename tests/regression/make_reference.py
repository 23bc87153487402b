"""Record the regression reference of the restructure (issue 9).

Run from the repository root with the code *before* a refactor:

    python tests/regression/make_reference.py

It writes ``tests/regression/reference_current.json`` (or the path given): the summaries of
``validate``, the starter characteristic, ``simulate`` at -30, -19, +22 and +90 C for the
engine sets, the bench run of the starter set, and a co-simulation session run (the engine
inside the FMU). ``python tests/regression/make_reference.py --physics-0.1 PATH`` runs the
same cases with the engine physics of cranksim 0.1 (:data:`PHYSICS_0_1`: the polytrope, the
5W-30 oil, no accessories, the thesis's friction laws), which ``reference_0_1.json`` recorded
before the restructure; ``--friction NAME`` sets ``models.friction`` of the engine sets, and
``--parts simulate,cosim`` records only those parts. Since issue 19 the engine sets default to
``models.friction = "components"``: ``reference_current.json`` is recorded with ``--friction
thesis`` (the 0.3 friction laws, bit-identical to its recording before issue 19) and
``reference_components.json`` (the default friction; the parts that run the engine) with

    python tests/regression/make_reference.py --friction components --parts simulate,cosim \
        tests/regression/reference_components.json

The test ``tests/regression/test_regression.py`` compares the current code with all three.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
OUT = HERE / "reference_current.json"
# what changed in the engine sets after cranksim 0.1 (issue 10): restoring it gives the 0.1 engine
PHYSICS_0_1 = {
    "models.cylinder_gas": "polytrope",
    "oil.vogel_a": 4.322e-5,
    "oil.vogel_b": 1296.7,
    "oil.vogel_t_inf": 133.32,
    "engine.timing_drive_torque": 0.0,
    "engine.timing_drive_viscous": 0.0,
    # 0.1 kept the hold-in winding at 1.17 Ohm at every temperature (issue 18 put it on its
    # copper law, as the pull-in phase had it): no law restores that
    "solenoid.winding_alpha": 0.0,
    # 0.1 had the thesis's friction laws (issue 19 made models.friction = components the default)
    "models.friction": "thesis",
}
ENGINE_SETS = ("ned-r78m45", "ned-r78m45-improved")
TEMPERATURES_C = (-30.0, -19.0, 22.0, 90.0)
LOADS = (0.0, 5.0, 10.0, 15.0, 20.0)


def _clean(obj):
    if isinstance(obj, dict):
        return {str(k): _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    if hasattr(obj, "item"):
        return obj.item()
    return obj


#: the parts of a reference, in the order they are run
PARTS = ("validate", "characteristic", "simulate", "bench", "cosim")


def collect(
    physics_0_1: bool = False, friction: str | None = None, parts: tuple[str, ...] = PARTS
) -> dict:
    """The reference cases of ``parts``; ``friction`` sets ``models.friction`` of the engine
    sets (e.g. ``"thesis"``: the laws the reference was recorded with before issue 19)."""
    from cranksim.params.loader import apply_overrides
    from cranksim.params.loader import load_params as _load

    def load_params(name):
        loaded = _load(name)
        if physics_0_1 and name in ENGINE_SETS:
            loaded = apply_overrides(loaded, PHYSICS_0_1)
        if friction is not None and name in ENGINE_SETS:
            loaded = apply_overrides(loaded, {"models.friction": friction})
        return loaded

    from cranksim.solve.simulate import simulate, simulate_bench
    from cranksim.studies.characteristic import characteristic
    from cranksim.studies.validation import run_validation

    ref: dict = {}
    if "validate" in parts:
        ref["validate"] = [c.to_json() for c in run_validation()]
    if "characteristic" in parts:
        ref["characteristic"] = {}
        for name in ("r78m45-bench", "ned-r78m45", "ned-r78m45-improved"):
            for t_c in (-30.0, 20.0):
                ch = characteristic(load_params(name), 273.15 + t_c, list(LOADS))
                ref["characteristic"][f"{name}@{t_c:+.0f}"] = ch.to_json()
    if "simulate" in parts:
        ref["simulate"] = {}
        for name in ENGINE_SETS:
            for t_c in TEMPERATURES_C:
                r = simulate(load_params(name), 273.15 + t_c, duration=4.0)
                ref["simulate"][f"{name}@{t_c:+.0f}"] = r.summary
        r = simulate(load_params("ned-r78m45"), 273.15 - 19.0, duration=2.0, per_cylinder=True,
                     record_every=3)  # fmt: skip
        ref["simulate"]["ned-r78m45@-19/per_cylinder"] = r.summary
    if "bench" in parts:
        bench = simulate_bench("r78m45-bench", 293.15, load_torque=10.0, duration=0.5)
        ref["bench"] = bench.summary
    if "cosim" in parts:
        ref["cosim"] = _cosim(load_params)
    return _clean(ref)


def _cosim(load_params) -> list:
    """A co-simulation session (the engine inside the FMU): 40 steps of 25 ms at -10 C."""
    from cranksim.solve.cosim import CrankingSession

    s = CrankingSession(load_params("ned-r78m45"), 273.15 - 10.0)
    outs = []
    for k in range(40):
        o = s.do_step(0.025, supply_voltage=None if k < 20 else 11.0, solenoid_on=k < 30)
        outs.append(
            [
                o.time,
                o.crank_speed,
                o.motor_speed,
                o.current,
                o.starter_voltage,
                o.battery_voltage,
                o.drag_torque,
                float(o.clutch_engaged),
            ]
        )
    return outs


if __name__ == "__main__":
    args = sys.argv[1:]
    old = "--physics-0.1" in args
    args = [a for a in args if a != "--physics-0.1"]
    friction = None
    if "--friction" in args:  # --friction NAME: models.friction of the engine sets
        at = args.index("--friction")
        friction = args[at + 1]
        del args[at : at + 2]
    parts = PARTS
    if "--parts" in args:  # --parts a,b: only those parts
        at = args.index("--parts")
        parts = tuple(args[at + 1].split(","))
        del args[at : at + 2]
    data = collect(physics_0_1=old, friction=friction, parts=parts)
    target = Path(args[0]) if args else OUT
    target.write_text(json.dumps(data, indent=1, sort_keys=True, default=str) + "\n")
    print(f"wrote {target}")
