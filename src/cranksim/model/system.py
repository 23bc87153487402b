"""The assembled starting system (thesis 5.2, Fig 5.3): one compiled tuple per part.

Each part's submodel is chosen by name in the parameter set and resolved by its family
(:mod:`cranksim.model.submodel`): the parts that do not depend on the run are resolved once
in the operating point (:func:`cranksim.model.operating.operating_point`), the engine (whose
state depends on the crank angle at rest) here. The compiled integrator
(:mod:`cranksim.solve.integrator`) is compiled once per combination of submodel types and
dispatches on them at compile time.
"""

from __future__ import annotations

from typing import Any, NamedTuple


class System(NamedTuple):
    """The parts of the starting system, each as its submodel's parameter tuple."""

    motor: Any  # cranksim.model.drivetrain.Motor
    kt: Any  # the starter family: ThesisKt | FluxKt
    brushes: Any  # ResistiveBrushes | DiodeBrushes
    core: Any  # NoCoreLoss | HysteresisEddy
    gear: Any  # cranksim.model.drivetrain.Gear
    battery: Any  # StaticBattery | RCBattery
    engine: Any  # CrankEngine | InertiaEngine | BenchBrake
    supply: Any  # NoTable | Table (measured terminal voltage [V])
    load: Any  # NoTable | Table (external load torque at the crank [N m])
    ecu: Any  # NoEcu | SupplyEcu (a whole start: reset, reboot, injector drivers)


def build_system(
    op: Any,
    theta0: float,
    *,
    engine: Any | None = None,
    supply: Any | None = None,
    load: Any | None = None,
    pinion_ratio: float | None = None,
) -> System:
    """The :class:`System` of the operating point ``op`` with the engine at rest at
    ``theta0`` [rad].

    ``engine`` replaces the engine submodel (a bench brake); ``supply`` (a measured terminal
    voltage table, which then replaces the battery model) and ``load`` are input tables;
    ``pinion_ratio`` replaces Ks (1 on a bench).
    """
    from cranksim.model.ecu import NoEcu
    from cranksim.model.electrical import NoTable, StaticBattery
    from cranksim.model.engine import ENGINE

    parts = op.parts
    gear = parts["gear"]
    if pinion_ratio is not None:
        gear = gear._replace(pinion_ratio=float(pinion_ratio))
    battery = parts["battery"]
    if supply is not None:  # the measured voltage replaces the battery model (thesis 5.3.1)
        battery = StaticBattery(u0=float(supply.values[0]), r_internal=0.0)
    if engine is None:
        engine = ENGINE.resolve(op.params.models.engine, op, theta0)
    return System(
        motor=parts["motor"],
        kt=parts["starter"],
        brushes=parts["brushes"],
        core=parts["core_losses"],
        gear=gear,
        battery=battery,
        engine=engine,
        supply=NoTable() if supply is None else supply,
        load=NoTable() if load is None else load,
        ecu=NoEcu(),
    )
