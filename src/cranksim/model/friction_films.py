"""The film temperature nodes of the ``components`` friction (:mod:`cranksim.model.friction`):
one node per kind of contact, its record fields and its state after a soak."""

from __future__ import annotations

from typing import Any

import numpy as np

from cranksim.model.layouts import Field, record_dtype
from cranksim.physics.film_temperature import bearing_film_capacity, bearing_film_conductance

#: the film nodes of ``components``: one per kind of contact (the contacts of a kind are alike
#: by the engine's symmetry), each heated by the mean friction power of one such contact
FILM_NODES = ("main_bearing", "big_end", "cam_bearing", "piston", "oil_pump")
MAIN, BIG_END, CAM, PISTON, PUMP = range(len(FILM_NODES))
FILM_FIELDS = (
    Field("temperature", "K", "effective film temperature of the node"),
    Field("viscosity", "Pa s", "film viscosity at that temperature (and shear rate)"),
    Field("power", "W", "friction power into one contact of the node, last evaluation"),
    Field("power_prev", "W", "that power at the end of the last accepted step"),
    Field("capacity", "J/K", "heat capacity of the node (film + the metal that follows it)"),
    Field("conductance", "W/K", "conductance to the metal at the soak temperature"),
    Field("contacts", "-", "contacts of this kind in the engine"),
    Field("heat_in", "J", "friction heat into the node's contacts, cumulative (all contacts)"),
    Field("conducted", "J", "heat conducted to the metal, cumulative (all contacts)"),
)
FILM_DTYPE = record_dtype(FILM_FIELDS)


def initial_films(e: Any, soak: float) -> np.ndarray:
    """The film nodes at rest after a soak at ``soak`` [K], with their heat capacities and
    conductances (:func:`cranksim.physics.film_temperature.bearing_film_capacity`,
    :func:`~cranksim.physics.film_temperature.bearing_film_conductance`)."""
    films = np.zeros(len(FILM_NODES), dtype=FILM_DTYPE)
    films["temperature"] = soak
    bearings = (
        (MAIN, e.main_bearing_diameter, e.main_bearing_length, e.main_bearings),
        (BIG_END, e.big_end_diameter, e.big_end_length, e.cylinders),
        (CAM, e.cam_bearing_diameter, e.cam_bearing_length, e.cam_bearings),
    )
    for node, d, length, count in bearings:
        f = films[node]
        f["capacity"] = float(
            bearing_film_capacity(
                0.5 * d, length, e.bearing_film_layer, e.metal_volumetric_heat_capacity
            )  # fmt: skip
        )
        f["conductance"] = float(
            bearing_film_conductance(
                0.5 * d,
                length,
                e.bearing_shell_thickness,
                e.bearing_shell_conductivity,
                e.bearing_back_contact_conductance,
            )  # fmt: skip
        )
        f["contacts"] = float(count)
    films[PISTON]["capacity"] = e.piston_heat_capacity
    films[PISTON]["conductance"] = e.piston_conductance
    films[PISTON]["contacts"] = float(e.cylinders)
    films[PUMP]["capacity"] = e.pump_rotor_heat_capacity
    films[PUMP]["contacts"] = 1.0
    return films


def film_heat_breakdown(films: np.ndarray, metal_temperature: float) -> dict[str, float]:
    """Where the friction heat of the film nodes ``films`` (:data:`FILM_DTYPE`) went [J],
    beside the energy balance: into the bearing films (part of ``engine_bearings_J``), the
    pistons (half the skirts' friction, part of ``engine_skirt_J``) and the pump film (the
    gerotor's drag, part of ``engine_oil_pump_J``); conducted to the metal at
    ``metal_temperature`` [K]; stored in the films."""
    f = films
    stored = f["contacts"] * f["capacity"] * (f["temperature"] - metal_temperature)
    return {
        "film_heat_bearings_J": float(f["heat_in"][[MAIN, BIG_END, CAM]].sum()),
        "film_heat_pistons_J": float(f["heat_in"][PISTON]),
        "film_heat_pump_J": float(f["heat_in"][PUMP]),
        "film_heat_to_metal_J": float(f["conducted"].sum()),
        "film_heat_stored_J": float(stored.sum()),
    }
