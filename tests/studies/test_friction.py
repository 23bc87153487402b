"""studies.friction: motored FMEP curves and the decay after a cold soak.

References: with ``models.friction = thesis`` the bearings are Petroff's law at the bulk
viscosity (thesis eq. 4.19, ``T = 2 pi mu omega r^3 L / c``), constant over the cycle, so
their motored FMEP is the hand sum over 5 big ends, 6 mains and 12 cam journals (at half
speed, referred to the crank by power: x 1/2) times ``4 pi / V_d`` with the Vogel viscosity
of the set's oil (eq. 4.22) -- tolerance 1e-9; the thesis variant has no film state, so its
decay is flat (its cycles repeat to 1e-9 after the first, where the gas settles); the
components variant's decay falls (the films heat by their own shear, ICEF2001's qualitative
finding).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from cranksim.errors import SimulationError
from cranksim.params.loader import apply_overrides, load_params
from cranksim.studies.friction import friction_curves, friction_decay

RPM = math.pi / 30.0


def _thesis():
    return apply_overrides(load_params("ned-r78m45"), {"models.friction": "thesis"})


def test_thesis_bearing_fmep_is_petroff_summed_by_hand():
    loaded = _thesis()
    e, oil = loaded.params.engine, loaded.params.oil
    t = 273.15 + 90.0
    mu = oil.vogel_a * math.exp(oil.vogel_b / (t - oil.vogel_t_inf))
    w = np.array([1000.0, 2000.0]) * RPM

    def petroff(omega, d, length, c):
        return 2 * math.pi * mu * omega * (d / 2) ** 3 * length / c

    hand = e.scale_bearings * (
        e.cylinders * petroff(w, e.big_end_diameter, e.big_end_length, e.big_end_clearance)
        + e.main_bearings
        * petroff(w, e.main_bearing_diameter, e.main_bearing_length, e.main_bearing_clearance)
        + 0.5 * e.cam_bearings
        * petroff(w / 2, e.cam_bearing_diameter, e.cam_bearing_length, e.cam_bearing_clearance)
    )  # fmt: skip
    c = friction_curves(loaded, [t], w)
    np.testing.assert_allclose(c.fmep["bearings"][0], 4 * math.pi * hand / c.displacement,
                               rtol=1e-9)  # fmt: skip
    # V_d: five cylinders of pi/4 B^2 S within the pin offset's effect (1e-3)
    assert c.displacement == pytest.approx(5 * math.pi / 4 * e.bore**2 * e.stroke, rel=1e-3)
    assert c.friction == "thesis"
    out = c.to_json()
    assert out["speeds_rpm"] == pytest.approx([1000.0, 2000.0], rel=1e-12)
    assert out["total_kPa"][0] == pytest.approx(list(c.total[0] / 1e3), rel=1e-12)


def test_thesis_decay_is_flat_and_components_decay_falls():
    flat = friction_decay(_thesis(), 253.15, 1000 * RPM, 1.0)
    # after the first cycle (the gas of the engine at rest settles in one; rings see it)
    np.testing.assert_allclose(flat.total[1:], flat.total[-1], rtol=1e-9)
    assert flat.films == {}
    falls = friction_decay("ned-r78m45", 253.15, 1000 * RPM, 2.0)
    assert falls.total_at(2.0) < falls.total_at(0.5)
    assert all(v[-1] > 253.15 for v in falls.films.values())  # every film heated
    j = falls.to_json()
    assert j["ratio_to_first"]["0.5"] == 1.0 and j["ratio_to_first"]["2"] < 1.0
    with pytest.raises(SimulationError, match="outside the decay"):
        falls.total_at(5.0)


def test_bad_requests_are_refused():
    with pytest.raises(SimulationError, match="speeds > 0"):
        friction_curves(_thesis(), [300.0], [0.0])
    with pytest.raises(SimulationError, match="duration > 0"):
        friction_decay(_thesis(), 300.0, 100.0, 0.0)
