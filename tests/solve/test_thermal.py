"""The thermal states between runs and the laws at the nodes (cranksim.solve.thermal),
against independent references: the matrix exponential of the network, the single-node and
RC solutions, the copper and ferrite laws by hand."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import expm

from cranksim.errors import SimulationError
from cranksim.model.operating import operating_point
from cranksim.params.loader import apply_overrides, load_params
from cranksim.physics.starter_thermal import NODE_NAMES, SOLENOID, StarterThermalDesign
from cranksim.solve.thermal import BATTERY_STATES, ThermalCoupling, ThermalModel, design_of

T_AMB = 248.15


def _coupling(name="ned-r78m45", t=T_AMB, **kw):
    return ThermalCoupling(ThermalModel(operating_point(load_params(name), t), **kw))


def test_the_section_is_the_design_of_phase_1():
    p = load_params("ned-r78m45").params
    assert design_of(p.starter_thermal) == StarterThermalDesign()
    assert set(BATTERY_STATES) == {"thesis", "thevenin_rc", "bench", "stiff"}


def test_a_pause_is_the_matrix_exponential_of_the_network():
    # C dT/dt = -K T + G_b T_b at rest: T(t) = T_ss + expm(-C^-1 K t) (T0 - T_ss), with the
    # engine boundary at 90 C and the air at -25 C (scipy.linalg.expm, an independent solver)
    c = _coupling(engine_temperature=363.15)
    c.reset(c.model.initial_state(273.15 + np.array([80.0, 70.0, 100.0, -17.0, -17.0, -7.0])))
    t0 = c.state.nodes.copy()
    net = c.model.network(0.0)
    t_ss = np.linalg.solve(net.k_matrix, net.boundary_conductance @ c.model.boundary)
    a = -net.k_matrix / net.capacitance[:, None]
    c.rest(30.0, samples=4)
    expected = t_ss + expm(a * 30.0) @ (t0 - t_ss)
    np.testing.assert_allclose(c.state.nodes, expected, rtol=0, atol=1e-9)
    h = c.history()
    mid = t_ss + expm(a * 12.0) @ (t0 - t_ss)  # the second of four samples: 2 x 30/5 s
    np.testing.assert_allclose([h[n][-4] for n in NODE_NAMES], mid, atol=1e-9)
    np.testing.assert_allclose(c.model.steady_state(), t_ss, rtol=1e-12)
    # the pause's heat out closes the balance: stored change = -out
    bal = c.balance()
    assert abs(bal["closure_error_J"]) < 1e-6 * abs(bal["stored_J"])


def test_the_electrolyte_cools_as_one_lumped_node():
    # T(t) = T_amb + (T0 - T_amb) exp(-G t / C), C = 14 x 185 + 5 x 3000 J/K, G = 1.7 W/K
    c = _coupling()
    c.state.electrolyte = T_AMB + 5.0
    c.rest(3600.0)
    tau = (14.0 * 185.0 + 5.0 * 3000.0) / 1.7
    assert c.state.electrolyte == pytest.approx(T_AMB + 5.0 * np.exp(-3600.0 / tau), abs=1e-9)


def test_the_polarisation_relaxes_as_its_rc_branch():
    # the one-RC battery (ned-r78m45-improved): v1(t) = v1(0) exp(-t / R1 C1), R1 by hand:
    # r1_ref Arrhenius (thesis 2.3.1, Ea 10 kJ/mol) times 1 + k (1 - soc)^2 / soc
    loaded = load_params("ned-r78m45-improved")
    b = loaded.params.battery
    c = _coupling("ned-r78m45-improved")
    c.state.polarisation_voltage, c.state.state_of_charge = 0.7, 0.9
    c.state.electrolyte = 253.15
    c.rest(5.0, samples=4)
    r1 = b.r1_ref * np.exp(b.activation_energy / 8.314462618 * (1 / 253.15 - 1 / b.t_ref))
    r1 *= 1.0 + b.r_soc_coefficient * 0.1**2 / 0.9
    h = c.history()
    times = h["time"][-5:]
    np.testing.assert_allclose(
        h["polarisation_voltage"][-5:], 0.7 * np.exp(-times / (r1 * b.c1)), rtol=1e-10
    )


def test_driving_recharges_up_to_full_and_warms_the_electrolyte():
    c = _coupling("ned-r78m45", 293.15)
    c.state.state_of_charge = 0.99
    c.charge(10.0, 3600.0)
    assert c.state.state_of_charge == 1.0  # 0.8 A h of room, 10 A h offered
    c2 = _coupling("ned-r78m45", 293.15)
    c2.state.state_of_charge = 0.5
    c2.charge(10.0, 360.0)  # 1 A h into 80 A h
    assert c2.state.state_of_charge == pytest.approx(0.5 + 1.0 / 80.0, rel=1e-12)
    # charging heat R0 I^2 + I T dU0/dT (Bernardi 1985; exothermic) at constant rate
    op = c2.model.op
    r0 = op.parts["battery"].r_internal
    q = r0 * 100.0 + 10.0 * 293.15 * 0.0012
    cap, g = 14.0 * 185.0 + 5.0 * 3000.0, 1.7
    rise = q / g * (1.0 - np.exp(-g * 360.0 / cap))
    assert c2.state.electrolyte - 293.15 == pytest.approx(rise, rel=1e-9)


def test_the_parts_at_the_node_temperatures_follow_the_set_laws():
    loaded = load_params("ned-r78m45")
    s, sol = loaded.params.starter, loaded.params.solenoid
    c = _coupling()
    c.state.nodes = 273.15 + np.array([100.0, 0.0, 0.0, 50.0, 0.0, 80.0])
    motor, kt, battery, src = c.electrical()
    assert motor.ra == pytest.approx(s.ra_ref * (1 + s.ra_alpha * (100.0 - 20.0)), rel=1e-12)
    assert kt.kt_load == pytest.approx(s.kt_load_ref * (1 - 0.002 * 50.0), rel=1e-12)
    assert kt.kt_no_load == pytest.approx(s.kt_no_load_ref * (1 - 0.002 * 50.0), rel=1e-12)
    r_hold = sol.hold_in_resistance * (1 + sol.winding_alpha * (80.0 - 20.0))
    assert src.g_solenoid == pytest.approx(1.0 / r_hold, rel=1e-12)
    # without the feedback: the operating point's own parts
    c.feedback = False
    motor0, _, _, src0 = c.electrical()
    # (the hold-in winding then at the ambient temperature by its copper law, as the plain run)
    t_amb = c.model.op.temperature - 273.15
    r_amb = sol.hold_in_resistance * (1 + sol.winding_alpha * (t_amb - 20.0))
    assert motor0 is c.model.op.parts["motor"]
    assert src0.g_solenoid == pytest.approx(1.0 / r_amb, rel=1e-12)
    assert src0.g_solenoid == c.model.op.values["solenoid"]["hold_in_conductance"]
    assert SOLENOID == NODE_NAMES.index("solenoid")


def test_a_network_with_an_isolated_node_is_refused():
    loaded = apply_overrides(
        load_params("ned-r78m45"),
        {
            "starter_thermal.solenoid_housing_conductance": 1e-300,
            "starter_thermal.field_housing_conductance": 0.0,
            "starter_thermal.flange_contact_coefficient": 0.0,
            "starter_thermal.housing_area": 0.0,
            "starter_thermal.winding_housing_conductance": 0.0,
            "starter_thermal.core_housing_conductance": 0.0,
            "starter_thermal.commutator_housing_conductance": 0.0,
        },
    )
    with pytest.raises(SimulationError, match="starter_thermal"):
        ThermalModel(operating_point(loaded, T_AMB))
