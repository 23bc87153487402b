"""The chamber wall of the first-law gas (:mod:`cranksim.model.wall`) against the analytic
first-order response of its node and the energy it can have taken up; the constant wall of
every cranking run stays at the soak temperature."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cranksim.model.cylinder_gas import GAS_STATE_DTYPE
from cranksim.model.operating import operating_point
from cranksim.model.wall import WALL, ConstantWall, LumpedWall, wall_advance, wall_surface
from cranksim.params.loader import load_params
from cranksim.physics.heat_transfer import wall_area
from cranksim.physics.thermo import h_air

SET = "ned-r78m45"


def _wall(temperature: float = 253.15) -> tuple:
    op = operating_point(load_params(SET), temperature)
    wall = WALL.resolve("lumped", op)
    gas = op  # the kernels read the gas only for the constant wall
    state = np.zeros(1, dtype=GAS_STATE_DTYPE)
    state[0]["wall_temperature"] = wall.deep_temperature
    return wall, gas, state, op


def test_the_node_follows_the_first_order_response_to_a_constant_flux():
    # constant heat flux q into the node from the soak: T(t) = T_deep + q/G (1 - exp(-t/tau)),
    # tau = C/G = 0.796 of the horizon (physics.chamber_wall); the kernel, stepped with the
    # uneven steps of a run with clutch events, is exact for any step (1e-9 K)
    wall, _, state, _ = _wall()
    q = 1.0e5  # [W/m^2]: about the mean flux of a fired cycle (section 9)
    rng = np.random.default_rng(3)
    t = 0.0
    for dt in rng.uniform(1e-5, 2e-4, 20000):
        wall_advance(wall, None, state[0], q * wall.area * dt, dt)
        t += dt
    tau = wall.heat_capacity / wall.conductance
    expected = wall.deep_temperature + q / wall.conductance * (1.0 - math.exp(-t / tau))
    assert state[0]["wall_temperature"] == pytest.approx(expected, abs=1e-9)
    assert tau == pytest.approx(0.796 * load_params(SET).params.start.wall_horizon, rel=1e-3)


def test_with_no_heat_the_node_relaxes_to_the_deep_metal():
    wall, _, state, _ = _wall()
    state[0]["wall_temperature"] = wall.deep_temperature + 10.0
    tau = wall.heat_capacity / wall.conductance
    for _ in range(1000):
        wall_advance(wall, None, state[0], 0.0, tau / 1000.0)
    assert state[0]["wall_temperature"] - wall.deep_temperature == pytest.approx(
        10.0 / math.e, rel=1e-12
    )


def test_the_node_stands_for_the_compression_tdc_area():
    wall, _, _, op = _wall()
    e = op.params.engine
    assert wall.area == pytest.approx(
        float(wall_area(e.squish_clearance, e.bore, e.piston_area_factor, e.head_area_factor))
    )
    assert 100e-4 < wall.area < 150e-4  # 125.7 cm^2 (section 9)


def test_the_surface_the_gas_sees():
    wall, _, state, _ = _wall()
    state[0]["wall_temperature"] = 300.0
    t, h = wall_surface(wall, None, state[0])
    assert t == 300.0 and h == pytest.approx(float(h_air(300.0)), rel=1e-14)


def test_the_constant_wall_stays_at_the_soak():
    from cranksim.model.system import build_system

    op = operating_point(load_params(SET), 253.15)
    gas = build_system(op, 0.3).engine.gas
    assert isinstance(gas.wall, ConstantWall)
    s = gas.state[0]
    wall_advance(gas.wall, gas, s, 1e3, 1e-3)
    assert wall_surface(gas.wall, gas, s) == (gas.wall_temperature, gas.wall_enthalpy)
    assert isinstance(WALL.resolve("lumped", op), LumpedWall)
