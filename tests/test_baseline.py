"""cranksim's compiled model against the plain NumPy/SciPy baseline of benchmarks/.

The baseline (benchmarks/baseline_scipy.py) integrates the same equations with
``scipy.integrate.solve_ivp`` and the pure-Python originals of the physics functions; a 1 s
run must agree with ``simulate()`` on the mean crank speed within 0.5 % and on the peak
current within 2 % (the tolerances of the speed-benchmark issue, issue 10). Both cylinder-gas
models are compared: the default first-law gas (in the baseline: mass and temperature of each
cylinder as ODE states with valve events at IVC and EVO; in cranksim advanced per accepted
step) and the thesis polytrope.
"""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from cranksim.params.loader import apply_overrides, load_params
from cranksim.physics import thermo
from cranksim.solve.simulate import simulate

BASELINE_PATH = Path(__file__).resolve().parents[1] / "benchmarks" / "baseline_scipy.py"
DURATION = 1.0  # [s]


def _load_baseline():
    name = "baseline_scipy"
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, BASELINE_PATH)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def baseline():
    return _load_baseline()


@pytest.fixture(scope="module", params=["first_law", "polytrope"])
def runs(request, baseline):
    # the default set (models.cylinder_gas = "first_law") with the friction laws the baseline
    # writes (the thesis's; the default is components since issue 19)
    params = apply_overrides(load_params("ned-r78m45"), {"models.friction": "thesis"})
    if request.param != params.params.models.cylinder_gas:
        params = apply_overrides(params, {"models.cylinder_gas": request.param})
    compiled = simulate(params, duration=DURATION)
    reference = baseline.simulate_baseline(params, duration=DURATION, method="RK45", rtol=1e-6)
    assert reference.extra["cylinder_gas"] == request.param
    return compiled, reference


def test_baseline_runs_no_compiled_code(baseline):
    for func in baseline.PHYSICS:
        assert not hasattr(func, "py_func")
        assert baseline.compiled_globals(func) == [], func.__name__


def test_mean_crank_speed_agrees(runs):
    compiled, reference = runs
    mean_c = compiled.summary["mean_crank_speed_rpm"]
    mean_b = reference.mean_crank_speed_rpm
    assert tuple(compiled.summary["settled_window_s"]) == pytest.approx(reference.settled_window_s)
    assert abs(mean_c - mean_b) <= 0.005 * abs(mean_b), (mean_c, mean_b)


def test_peak_current_agrees(runs):
    compiled, reference = runs
    peak_c = compiled.summary["peak_current_A"]
    # the true peak (dense output) and the peak on cranksim's output grid
    for peak_b in (reference.peak_current_dense_A, reference.peak_current_A):
        assert abs(peak_c - peak_b) <= 0.02 * peak_b, (peak_c, peak_b)


def test_clutch_switches_in_both(runs):
    compiled, reference = runs
    # both see the clutch overrun; the baseline resolves chattering that the fixed step
    # does not (see benchmarks/README.md), so only the presence is compared
    assert compiled.summary["clutch_separations"] > 0
    assert reference.separations > 0
    assert reference.engagements in (reference.separations, reference.separations - 1)


def test_valve_events_of_the_first_law_gas(runs):
    compiled, reference = runs
    if reference.extra["cylinder_gas"] != "first_law":
        pytest.skip("the polytrope has no gas states")
    # every cylinder closes (IVC) and opens (EVO) once per 4 pi of crank angle: the number
    # of valve events is 2 * 5 per 4 pi turned (+-1 per cylinder for where the run starts and
    # ends in its cycle)
    theta = reference.state[2]
    cycles = (theta[-1] - theta[0]) / (4.0 * math.pi)
    assert abs(reference.extra["valve_events"] - 10.0 * cycles) <= 5.0


def test_first_law_gas_without_losses_is_isentropic(baseline):
    """Adiabatic, leak-free first-law gas: the entropy of the trapped air stays that of the
    charge trapped at IVC, ``s0(T) - R ln(p) = s0(T_in) - R ln(p_atm)`` (ideal gas with
    cv(T), ``s0`` from Burcat's NASA polynomials, ``thermo.s0_air``), and the mass stays
    ``p_atm V_ivc / (R T_in)``: an analytic check of the baseline's gas states, independent
    of cranksim's compiled kernel."""
    params = apply_overrides(
        load_params("ned-r78m45"),
        {
            "models.friction": "thesis",
            "models.heat_transfer": "none",
            "engine.blowby_area": 0.0,
            "engine.crevice_volume": 0.0,
        },
    )
    res = baseline.simulate_baseline(params, duration=0.6, method="RK45", rtol=1e-8)
    p = params.params
    model = baseline.BaselineModel(
        baseline.build_system(
            baseline.operating_point(params, None), float(p.conditions.initial_crank_angle)
        ),
        baseline.battery_source(baseline.operating_point(params, None)),
        theta0=float(p.conditions.initial_crank_angle),
    )
    ep, gas = model.ep, model.gas_params
    n = model.n_cyl
    theta = res.state[2]
    s_ref = float(thermo.s0_air.py_func(gas.intake_temperature)) - thermo.R_AIR * math.log(
        ep.ambient_pressure
    )
    m_ref = ep.ambient_pressure * ep.ivc_volume / (thermo.R_AIR * gas.intake_temperature)
    # the isentropic entropy change s0(T_TDC) - s0(T_in) is about 600 J/(kg K); rtol 1e-8
    # keeps the integration error of T (and so of s) far below 1e-6 of it
    span = float(thermo.s0_air.py_func(700.0) - thermo.s0_air.py_func(293.15))
    checked = 0
    t_max = 0.0
    for k in range(n):
        th = theta - model.phases[k] - ep.ivc
        period = np.floor(th / (4.0 * math.pi))
        c = np.mod(theta - model.phases[k], 4.0 * math.pi)
        closed = (c > ep.ivc + 1e-6) & (c < ep.evo - 1e-6) & res.on_grid
        closed &= period > period[0]  # charges trapped at an IVC of this run
        if not closed.any():
            continue
        m = res.state[4 + k, closed]
        t_gas = res.state[4 + n + k, closed]
        vol = np.array([model.volume(float(x))[0][k] for x in theta[closed]])
        pressure = m * thermo.R_AIR * t_gas / vol
        s = np.array([float(thermo.s0_air.py_func(x)) for x in t_gas]) - thermo.R_AIR * np.log(
            pressure
        )
        assert np.max(np.abs(m - m_ref)) <= 1e-12 * m_ref
        assert np.max(np.abs(s - s_ref)) <= 1e-6 * span, (k, np.max(np.abs(s - s_ref)))
        t_max = max(t_max, float(t_gas.max()))
        checked += 1
    assert checked == n
    assert t_max > 600.0  # whole compressions were checked, not only their starts
