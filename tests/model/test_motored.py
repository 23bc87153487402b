"""The engine's cylinder gas driven at a constant speed (:mod:`cranksim.model.motored`,
through :func:`cranksim.studies.compression_test.motored_peak_pressures`) against the
isentropic compression of an ideal gas with cv(T) done by hand, and the gauge's dead
volume against the compression ratio it leaves."""

from __future__ import annotations

import math

import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

from cranksim.params.loader import apply_overrides, load_params
from cranksim.physics.thermo import R_AIR, cv_air
from cranksim.physics.volumes import cylinder_volume
from cranksim.studies.compression_test import gauge_compression_ratio, motored_peak_pressures

ADIABATIC = {
    "models.heat_transfer": "none",
    "engine.blowby_area": 0.0,
    "engine.crevice_volume": 0.0,
}


def _isentropic_peak(params, temperature: float, ratio: float | None = None) -> float:
    """p at TDC [Pa] of air trapped at IVC at (p_amb, T) compressed isentropically:
    integral cv(T)/T dT = R ln(V_ivc / V_tdc) (Burcat's cv), p2 = p1 V1/V2 T2/T1."""
    e = params.params.engine
    cr = e.compression_ratio if ratio is None else ratio
    r = 0.5 * e.stroke
    v1 = float(cylinder_volume(e.ivc, e.bore, r, e.rod_length, e.pin_offset, cr))
    v2 = float(cylinder_volume(2.0 * math.pi, e.bore, r, e.rod_length, e.pin_offset, cr))

    def entropy(t2: float) -> float:
        return quad(lambda t: float(cv_air(t)) / t, temperature, t2)[0] - R_AIR * math.log(v1 / v2)

    t2 = brentq(entropy, temperature, 3.0 * temperature * 10.0)
    return params.params.conditions.ambient_pressure * v1 / v2 * t2 / temperature


def test_an_adiabatic_tight_cylinder_reaches_the_isentropic_peak():
    # no heat transfer, no leak, no crevice: the compiled gas (Heun at 0.1 ms, 250 rpm:
    # 0.15 deg steps) peaks at the isentropic TDC pressure, 0.1 % (the TDC falls between
    # steps: cos(0.075 deg) of the volume)
    p = apply_overrides(load_params("ned-r78m45"), ADIABATIC)
    peaks = motored_peak_pressures(p, 293.15, 250.0 * math.pi / 30.0, cycles=3)
    expected = _isentropic_peak(p, 293.15)
    for x in peaks:
        assert x == pytest.approx(expected, rel=1e-3)


def test_the_gauges_dead_volume_lowers_the_compression_ratio():
    p = apply_overrides(load_params("ned-r78m45"), ADIABATIC)
    e = p.params.engine
    v_c = 0.25 * math.pi * e.bore**2 * e.stroke / (e.compression_ratio - 1.0)
    ratio = gauge_compression_ratio(e, 1e-6)
    assert ratio == pytest.approx((v_c * (e.compression_ratio - 1.0) + v_c + 1e-6) / (v_c + 1e-6),
                                  rel=1e-3)  # fmt: skip
    peaks = motored_peak_pressures(p, 293.15, 26.18, dead_volume=1e-6, cycles=3)
    assert peaks[0] == pytest.approx(_isentropic_peak(p, 293.15, ratio), rel=1e-3)


def test_heat_transfer_and_leak_lower_the_peak():
    base = load_params("ned-r78m45")
    ref = motored_peak_pressures(base, 293.15, 26.18, cycles=3)[0]
    more_heat = apply_overrides(base, {"engine.heat_transfer_multiplier": 2.0})
    more_leak = apply_overrides(base, {"engine.blowby_area": 1e-6})
    assert motored_peak_pressures(more_heat, 293.15, 26.18, cycles=3)[0] < ref
    assert motored_peak_pressures(more_leak, 293.15, 26.18, cycles=3)[0] < ref
    assert ref < _isentropic_peak(base, 293.15)
