"""The source the starter sees with a start aid across the battery terminals
(:func:`cranksim.model.electrical.make_source`), against the network solved by hand (nodal
analysis), and with no aid the source of before (bit for bit)."""

from __future__ import annotations

import numpy as np
import pytest

from cranksim.model import electrical as el
from cranksim.model.electrical import (
    battery_terminal_voltage,
    cable_current,
    make_source,
    source_current,
)

U, RB, RC, GS, GA = 12.4, 6.8e-3, 0.8e-3, 1.0 / 1.17, 1.0 / 0.085  # V, Ohm, Ohm, S, S


@pytest.mark.parametrize("i", [0.0, 150.0, 900.0])
def test_the_aid_network_against_nodal_analysis(i):
    # nodes: battery terminals B (u_b), starter terminals S (u_s); unknowns u_b, u_s with the
    # motor drawing i: (U - u_b)/r_b = g_a u_b + (u_b - u_s)/r_c, (u_b - u_s)/r_c = g_s u_s + i
    a = np.array([[1.0 / RB + GA + 1.0 / RC, -1.0 / RC], [1.0 / RC, -(1.0 / RC + GS)]])
    u_b, u_s = np.linalg.solve(a, [U / RB, i])
    src = make_source(U, RB, RC, GS, 0.0, 0.0, U, GA)
    assert src.u_th - src.r_th * i == pytest.approx(u_s, rel=1e-12)
    assert battery_terminal_voltage(src, i) == pytest.approx(u_b, rel=1e-12)
    assert source_current(src, i) == pytest.approx((U - u_b) / RB, rel=1e-10)
    assert cable_current(src, i) == pytest.approx((u_b - u_s) / RC, rel=1e-10)


def test_no_aid_is_the_source_of_before():
    # the cranking runs of simulate have g_aux = 0: the old algebra, bit for bit
    src = make_source(U, RB, RC, GS, 0.0, 0.0, U, 0.0)
    r_src = RB + RC
    u_th = U * (1.0 / GS) / (r_src + 1.0 / GS)
    assert src.r_th == pytest.approx(r_src * (1.0 / GS) / (r_src + 1.0 / GS), rel=1e-15)
    assert src.u_th == pytest.approx(u_th, rel=1e-15)
    i = 500.0
    assert source_current(src, i) == cable_current(src, i) == i + GS * (src.u_th - src.r_th * i)


# ---- the input tables: one tuple type, three kinds -----------------------------------------
def test_every_kind_of_input_table_gives_its_own_value():
    """``load_at`` and ``supply_source`` on the three kinds of ``InputTable``, against
    np.interp and tanh by hand (rel 1e-15: the same operations); the kinds are one type."""
    times, values = np.array([0.0, 1.0, 2.0]), np.array([10.0, 20.0, 5.0])
    t, w = 0.25, 3.0
    expected = float(np.interp(t, times, values))  # 12.5 N m
    none, given, resisting = (
        el.no_table(),
        el.table(times, values),
        el.resisting_table(times, values, 2.0),
    )
    assert type(none) is type(given) is type(resisting) is el.InputTable
    assert el.load_at(none, t, w) == 0.0
    assert el.load_at(given, t, w) == pytest.approx(expected, rel=1e-15)
    assert el.load_at(resisting, t, w) == pytest.approx(expected * np.tanh(w / 2.0), rel=1e-15)
    assert el.load_at(resisting, t, -w) == pytest.approx(-expected * np.tanh(w / 2.0), rel=1e-15)
    assert el.load_at(resisting, t, 0.0) == 0.0  # a resisting load vanishes at rest
    src = el.make_source(12.0, 0.01, 0.001, 0.0, 0.0, 0.0, 12.0, 0.0)  # battery, cable
    assert el.supply_source(none, src, t) == src
    supplied = el.supply_source(el.table(times, values), src, t)
    assert supplied.u0 == pytest.approx(expected, rel=1e-15)  # the table's voltage, 12.5 V
    assert supplied.r_battery == src.r_battery and supplied.r_cable == src.r_cable
