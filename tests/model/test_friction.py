"""The friction family (``models.friction``) in the assembled model, against independent
references (the physics functions themselves are tested in ``tests/physics/``):

* the cam-journal film of a motored run against an independent integration of its lumped heat
  balance with the Petroff power, and with a vanishing conductance against the analytic
  adiabatic Couette solution of the Vogel oil;
* the film heat booked by the nodes against the audit's own integration of the friction power;
* the valve train's cycle-mean torque against the follower friction work by quadrature (the
  spring torque is conservative);
* the global variants' motored FMEP against the correlations' worked example (the PNH sum at
  200 rpm by hand) and the map's own points.

References in tests/reference/README_friction.md.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp
from scipy.optimize import brentq
from scipy.special import exp1

from cranksim.errors import ParameterError
from cranksim.model.friction import FRICTION
from cranksim.model.friction_films import CAM, FILM_NODES, PISTON
from cranksim.model.friction_tables import CORRELATION_SPEEDS, engine_displacement
from cranksim.model.layouts import GROUP_NAMES, PER_CYLINDER_DTYPE
from cranksim.model.motored import motored_cycle_means, motored_steps
from cranksim.model.operating import operating_point
from cranksim.model.system import build_system
from cranksim.params.loader import apply_overrides, load_params
from cranksim.physics.friction_bearings import bearing_friction_torque
from cranksim.physics.oil import vogel_viscosity
from cranksim.solve.simulate import simulate

C0 = 273.15
RPM = math.pi / 30.0
NED = load_params("ned-r78m45")
MAP_FILE = Path(__file__).resolve().parents[1] / "reference" / "friction_map_ned_sh.csv"


def _engine(loaded, t_oil):
    op = operating_point(loaded, t_oil, t_oil)
    return op, build_system(op, loaded.params.conditions.initial_crank_angle).engine


def _percyl(loaded):
    return np.zeros(loaded.params.engine.cylinders, dtype=PER_CYLINDER_DTYPE)


def _motor(loaded, eng, w, duration, step_deg=1.0):
    """Motor ``eng`` at ``w`` for ``duration`` [s]; returns the cam film's temperatures at
    the end of each second."""
    h = math.radians(step_deg) / w
    per_second = int(round(1.0 / h))
    theta, temps = 1.0, []
    sums = np.zeros(len(GROUP_NAMES))
    for _ in range(int(round(duration))):
        theta = motored_steps(eng, w, theta, 1.0 / per_second, per_second, sums,
                              _percyl(loaded))  # fmt: skip
        temps.append(float(eng.friction.films[CAM]["temperature"]))
    return np.array(temps)


# a soaked engine at -20 C motored at 1000 rpm; the oil without shear thinning (the Cross
# plateau ratio 1, HTHS above the low-shear 3.19 mPa s at 150 C), so that the cam film's
# viscosity is the Vogel law at its temperature
COLD, W = C0 - 20.0, 1000.0 * RPM
PLAIN = apply_overrides(NED, {"oil.cross_ratio": 1.0, "oil.hths": 3.3e-3})


def _cam_power_coefficient(e):
    """K of the cam journal's Petroff power P = K mu(T): 2 pi omega_cam**2 r**3 L / c."""
    w_cam = 0.5 * W
    return (
        float(
            bearing_friction_torque(
                w_cam,
                1.0,
                0.5 * e.cam_bearing_diameter,
                e.cam_bearing_length,
                e.cam_bearing_clearance,
            )
        )
        * w_cam
    )


def test_cam_film_heats_as_its_lumped_heat_balance():
    # C dT/dt = K mu(T) - G (T - T_m) integrated by scipy (RK45, rtol 1e-10) from the soak:
    # the kernel's exact step with the power of each 1-degree step is first order in the step
    # (1.7e-4 s here): tolerance 1e-3 K on a rise of about 1.7 K in 10 s
    op, eng = _engine(PLAIN, COLD)
    f = eng.friction.films[CAM]
    cap, cond = float(f["capacity"]), float(f["conductance"])
    o, e = PLAIN.params.oil, PLAIN.params.engine
    k = _cam_power_coefficient(e)

    def rate(t, y):
        return [(k * vogel_viscosity(y[0], o.vogel_a, o.vogel_b, o.vogel_t_inf)
                 - cond * (y[0] - COLD)) / cap]  # fmt: skip

    ref = solve_ivp(rate, (0.0, 10.0), [COLD], t_eval=np.arange(1.0, 11.0), rtol=1e-10,
                    atol=1e-10)  # fmt: skip
    got = _motor(PLAIN, eng, W, 10.0)
    assert ref.y[0][-1] - COLD > 1.0  # the film heats
    np.testing.assert_allclose(got, ref.y[0], atol=1e-3)


def test_cam_film_nearly_adiabatic_is_the_couette_solution():
    # with the smallest contact conductance (10 W/(m2 K): tau = C/G about 1400 s) the film is
    # adiabatic to 0.2 % over 10 s: C dT/dt = K a exp(b / (T - t_inf)) integrates to
    # t = C [Phi(T - t_inf) - Phi(T0 - t_inf)] / (K a), Phi(x) = x exp(-b/x) - b E1(b/x)
    # (separation of variables); tolerance 0.5 % of the rise
    loaded = apply_overrides(PLAIN, {"engine.bearing_back_contact_conductance": 10.0})
    _, eng = _engine(loaded, COLD)
    cap = float(eng.friction.films[CAM]["capacity"])
    o = loaded.params.oil
    k = _cam_power_coefficient(loaded.params.engine)

    def phi(x):
        return x * np.exp(-o.vogel_b / x) - o.vogel_b * exp1(o.vogel_b / x)

    def time_to(t):
        return cap * (phi(t - o.vogel_t_inf) - phi(COLD - o.vogel_t_inf)) / (k * o.vogel_a)

    expected = brentq(lambda t: time_to(t) - 10.0, COLD, COLD + 50.0, xtol=1e-10)
    got = _motor(loaded, eng, W, 10.0)[-1]
    assert got - COLD == pytest.approx(expected - COLD, rel=5e-3)


def test_film_heat_is_the_friction_work_the_audit_books():
    # two integrations of the same power: the audit's trapezoid of torque x speed per row,
    # the film nodes' own (per contact, times the contacts); bearings all go to their films,
    # the skirts half to the pistons (tolerance 1e-4); the node balance heat = stored +
    # conducted (1e-9); the audit closes (1e-3, the invariant tolerance)
    r = simulate(NED, C0 - 19.0, duration=2.0)
    a = r.summary["energy_audit"]
    assert a["closure_error_fraction"] < 1e-3
    assert a["of_which_friction_film_heat_bearings_J"] == pytest.approx(
        a["engine_bearings_J"], rel=1e-4
    )
    assert a["of_which_friction_film_heat_pistons_J"] == pytest.approx(
        0.5 * a["engine_skirt_J"], rel=1e-4
    )
    heat = sum(a[f"of_which_friction_film_heat_{k}_J"] for k in ("bearings", "pistons", "pump"))
    assert heat == pytest.approx(
        a["of_which_friction_film_heat_to_metal_J"] + a["of_which_friction_film_heat_stored_J"],
        rel=1e-9,
    )
    # the films warm from the soak, the hottest trace column with them
    t_film = r.signals["film_temperature_max"]
    assert t_film[0] == pytest.approx(C0 - 19.0) and t_film[-1] > t_film[0] + 0.5


def test_the_thesis_variant_has_no_film_state_in_the_run():
    r = simulate(apply_overrides(NED, {"models.friction": "thesis"}), C0 + 20.0, duration=0.2)
    assert "film_temperature_max" not in r.signals
    assert not any(k.startswith("of_which_friction") for k in r.summary["energy_audit"])


def test_valve_train_mean_is_the_follower_friction_work():
    # the spring torque E_max (pi / D) sin(2 pi x) is conservative: the cycle mean of the valve
    # train is the cam friction f F (r_b + h) integrated over one cam revolution per valve
    # (lift h of the energy-sine law in plain NumPy), times the valves, over 4 pi; scipy quad,
    # tolerance 2e-3 (the 0.25-degree trapezoid of the motored run)
    e = NED.params.engine
    f0, k, hmax, rb, f = (e.valve_spring_preload, e.valve_spring_rate, e.valve_lift,
                          e.cam_base_radius, e.cam_follower_coefficient)  # fmt: skip
    e_max = f0 * hmax + 0.5 * k * hmax**2
    dur_cam = e.valve_duration

    def friction(phi):  # cam torque of one lobe at cam angle phi since opening
        x = phi / dur_cam
        en = e_max * math.sin(math.pi * x) ** 2
        h = 2 * en / (f0 + math.sqrt(f0**2 + 2 * k * en))
        return f * (f0 + k * h) * (rb + h)

    work = quad(friction, 0.0, dur_cam, epsabs=1e-12)[0]  # J per lobe and cam revolution
    valves = e.valves_per_event * len(e.valve_events) * e.cylinders
    expected = valves * work / (4 * math.pi)
    _, eng = _engine(NED, C0 + 20.0)
    g, theta = motored_cycle_means(eng, 500 * RPM, 1.0, math.radians(0.25), _percyl(NED))
    g, _ = motored_cycle_means(eng, 500 * RPM, theta, math.radians(0.25), _percyl(NED))
    assert g[GROUP_NAMES.index("valvetrain")] == pytest.approx(expected, rel=2e-3)


def _motored_fmep(loaded, t_oil, rpm, step_deg=0.5):
    _, eng = _engine(loaded, t_oil)
    percyl = _percyl(loaded)
    _, theta = motored_cycle_means(eng, rpm * RPM, 1.0, math.radians(step_deg), percyl)
    g, _ = motored_cycle_means(eng, rpm * RPM, theta, math.radians(step_deg), percyl)
    groups = ("rings", "skirt", "bearings", "valvetrain", "oil_pump", "timing_drive")
    fric = sum(g[GROUP_NAMES.index(n)] for n in groups)
    return 4 * math.pi * fric / engine_displacement(loaded.params.engine)


POLY = {"models.cylinder_gas": "polytrope"}


def test_pnh_run_reproduces_the_published_sum_at_200_rpm():
    # the worked example of tests/physics/test_friction_pnh.py: the PNH sum at 200 rpm by hand
    # from the published coefficients (SAE 890836; DOHC direct acting, flat followers) is
    # 3.2743 + 39.6067 + 67.0499 + 56.5682 + 7.2668 = 173.766 kPa. The motored run spreads it
    # with the components' shape; its cycle mean on the polytrope (the table's pressure) gives
    # the sum back; tolerance 1e-3 (a 0.5-degree trapezoid on another grid than the table's)
    loaded = apply_overrides(NED, {"models.friction": "pnh", **POLY})
    assert _motored_fmep(loaded, C0 + 20.0, 200.0) / 1e3 == pytest.approx(173.766, rel=1e-3)


def test_sandoval_heywood_run_follows_the_viscosity():
    # SH scales its hydrodynamic terms by (mu / mu_ref)**0.5: the colder run has the larger FMEP,
    # the run's mean is the correlation's (1e-3) at the bulk viscosity of each temperature
    from cranksim.model.friction_tables import sandoval_heywood

    loaded = apply_overrides(NED, {"models.friction": "sandoval_heywood", **POLY})
    out = []
    for t in (C0 - 20.0, C0 + 90.0):
        op = operating_point(loaded, t, t)
        sh = float(sandoval_heywood(loaded.params.engine, np.array([1000 * RPM]),
                                    op.oil_viscosity)[0])  # fmt: skip
        got = _motored_fmep(loaded, t, 1000.0)
        assert got == pytest.approx(sh, rel=1e-3)
        out.append(got)
    assert out[0] > 1.5 * out[1]


def test_map_run_reproduces_the_map_point():
    # the synthetic map gives 172 kPa at 200 rpm, +20 C (a map point): the run's cycle mean
    # (the file read in rpm, degC, kPa) gives it back; 1e-3
    loaded = apply_overrides(NED, {"models.friction": "map", "engine.friction_map_file":
                                   str(MAP_FILE), **POLY})  # fmt: skip
    assert _motored_fmep(loaded, C0 + 20.0, 200.0) / 1e3 == pytest.approx(172.0, rel=1e-3)


def test_map_outside_its_temperatures_is_refused():
    loaded = apply_overrides(NED, {"models.friction": "map", "engine.friction_map_file":
                                   str(MAP_FILE)})  # fmt: skip
    op = operating_point(loaded, C0 + 20.0, C0 + 95.0, check_range=False)
    with pytest.raises(ParameterError, match=r"-30\.\.\+90 C; the run is at \+95 C"):
        build_system(op, 1.0)
    bare = apply_overrides(NED, {"models.friction": "map"})
    with pytest.raises(ParameterError, match="needs engine.friction_map_file"):
        simulate(bare, C0 + 20.0, duration=0.1)


def test_scaled_variants_hold_the_end_ratios_and_keep_the_shape():
    # below the table's lowest speed the ratio holds (no 1 + N_x / N blow-up at rest); the
    # groups keep the components' proportions at every speed
    loaded = apply_overrides(NED, {"models.friction": "pnh"})
    op, eng = _engine(loaded, C0 + 20.0)
    fr = eng.friction
    assert FRICTION.traits_of(fr) == {"film_state": False}
    assert np.all(np.isfinite(fr.ratios)) and np.all(fr.ratios > 0)
    assert np.array_equal(fr.ratio_speeds, CORRELATION_SPEEDS)
    assert np.interp(0.0, fr.ratio_speeds, fr.ratios) == fr.ratios[0]


def test_film_nodes_start_at_the_soak_with_their_sourced_capacities():
    # C = 2 pi r L t rho c and G = 2 pi r L / (t/k + 1/h_c) of a D5 main bearing (engine
    # friction sources 8.5: 55.9 J/K, 29.2 W/K); the piston node the set's 405 J/K, 20 W/K
    _, eng = _engine(NED, C0 - 19.0)
    f = eng.friction.films
    assert list(FILM_NODES) == ["main_bearing", "big_end", "cam_bearing", "piston", "oil_pump"]
    assert np.all(f["temperature"] == C0 - 19.0)
    assert f[0]["capacity"] == pytest.approx(55.87, abs=0.01)
    assert f[0]["conductance"] == pytest.approx(29.17, abs=0.01)
    assert (f[PISTON]["capacity"], f[PISTON]["conductance"]) == (405.0, 20.0)
