"""The source the starter sees with a start aid across the battery terminals
(:func:`cranksim.model.electrical.make_source`), against the network solved by hand (nodal
analysis), and with no aid the source of before (bit for bit)."""

from __future__ import annotations

import numpy as np
import pytest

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
