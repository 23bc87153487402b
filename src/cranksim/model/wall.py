"""The combustion-chamber wall of the first-law gas: a family the run chooses (a cranking run
keeps the walls at the soak temperature, ``ConstantWall``; a whole start warms them,
``LumpedWall``), declared here with its kernels (``start.wall_model``).

``LumpedWall``: one surface node per cylinder (its temperature ``s.wall_temperature`` in the
gas state), heat capacity ``C`` and conductance ``G`` per area to the deep metal at the soak
temperature, chosen so that the node follows a semi-infinite wall of the chamber's
effusivity over the horizon ``start.wall_horizon`` (time constant ``0.796`` of it;
:func:`cranksim.physics.chamber_wall.equivalent_wall_node`). It takes the wall heat of every
step of the closed period over the compression-TDC wall area (piston crown, fire deck and
the squish band: where the heat goes near TDC) and relaxes to the deep metal while the
valves are open (the gas-exchange strokes' heat transfer is not modelled). The heat
transfer, the crevice (its gas at the wall temperature) and the enthalpy of gas coming back
from the crevice see the cylinder's node.
"""

from __future__ import annotations

from typing import Any

from cranksim.jit import compiled
from cranksim.model.layouts import Field
from cranksim.model.submodel import Family, compiled_tuple
from cranksim.physics.chamber_wall import equivalent_wall_node, wall_temperature_step
from cranksim.physics.heat_transfer import wall_area
from cranksim.physics.thermo import h_air

WALL = Family(
    "wall",
    "the combustion-chamber wall temperature the cylinder gas sees",
    chosen_by_models=False,
    resolver_arguments="op (a start: start.wall_model)",
)


@WALL.function
def wall_surface(wall, gas, s):
    """(wall temperature [K], enthalpy of air at it [J/kg]) of the cylinder with state ``s``
    of the first-law gas ``gas``."""


@WALL.function
def wall_advance(wall, gas, s, heat, dt):
    """Advance the cylinder's wall over ``dt`` [s] in which ``heat`` [J] went from the gas into
    it (0 while the valves are open)."""


ConstantWall = compiled_tuple("ConstantWall", __name__)
LumpedWall = compiled_tuple(
    "LumpedWall",
    __name__,
    (
        Field("heat_capacity", "J/(m^2 K)", "node heat capacity per area C"),
        Field("conductance", "W/(m^2 K)", "node conductance per area G to the deep metal"),
        Field("area", "m^2", "wall area the node stands for (the compression-TDC area)"),
        Field("deep_temperature", "K", "deep metal (the soak temperature)"),
    ),
)


@compiled
def _soak_surface(wall, gas, s):
    return gas.wall_temperature, gas.wall_enthalpy


@compiled
def _node_surface(wall, gas, s):
    return s.wall_temperature, h_air(s.wall_temperature)


@compiled
def _no_advance(wall, gas, s, heat, dt):
    return None


@compiled
def _node_advance(wall, gas, s, heat, dt):
    if dt > 0.0:  # the exact step at the step's mean flux
        s.wall_temperature = wall_temperature_step(
            s.wall_temperature, heat / (wall.area * dt), wall.heat_capacity, wall.conductance,
            wall.deep_temperature, dt,
        )  # fmt: skip
    return None


def lumped_wall(op: Any) -> Any:
    """The :data:`LumpedWall` of ``[start]`` and ``[engine]`` at the operating point."""
    st, e = op.params.start, op.params.engine
    c, g = equivalent_wall_node(st.wall_effusivity, st.wall_horizon)
    area = float(wall_area(e.squish_clearance, e.bore, e.piston_area_factor, e.head_area_factor))
    return LumpedWall(
        heat_capacity=float(c),
        conductance=float(g),
        area=area,
        deep_temperature=float(op.values["conditions"]["wall_temperature"]),
    )


WALL.variant("constant", ConstantWall, {wall_surface: _soak_surface, wall_advance: _no_advance},
             description="the walls stay at the soak temperature (a cranking run)")  # fmt: skip
WALL.variant(
    "lumped", LumpedWall, {wall_surface: _node_surface, wall_advance: _node_advance},
    lumped_wall, "one surface node per cylinder warmed by the gas's wall heat",
)  # fmt: skip
WALL.check()
