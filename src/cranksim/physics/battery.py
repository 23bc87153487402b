"""Starter battery: a constant source behind an internal resistance (thesis chapter 2).

The thesis (2.2.1, 2.3.1) models the lead-acid starter battery as a constant voltage ``U0`` in
series with an internal resistance ``Ri`` that is read off the supplier's characteristic in
the high-current range used while cranking (thesis Fig. 2.1).  ``Ri`` rises as the temperature
falls; the thesis gives no law for it, so an Arrhenius law is provided here.  The solenoid
hold-in winding (thesis 3.7.4) sits in parallel with the motor and is folded into the source
with :func:`thevenin_with_shunt`.
"""

from __future__ import annotations

import numpy as np

from cranksim.physics._jit import physics

#: Molar gas constant [J/(mol K)] (CODATA 2018, exact).
GAS_CONSTANT = 8.314462618


@physics
def internal_resistance_from_test(u0, u_test, i_test):
    """Internal resistance of the battery from one point of its high-current characteristic.

    Parameters
    ----------
    u0 : float or ndarray
        Steady-state source voltage ``U0``, the intercept of the linear high-current part of
        the characteristic (thesis Fig. 2.1) [V].
    u_test : float or ndarray
        Terminal voltage ``Uf`` measured at the low-temperature test current [V].
    i_test : float or ndarray
        Low-temperature test current ``Icc`` [A].

    Returns
    -------
    float or ndarray
        Internal resistance ``Ri`` [Ohm].

    Notes
    -----
    Thesis eq. (2.1): ``Ri = (U0 - Uf) / Icc``.

    Examples
    --------
    >>> round(float(internal_resistance_from_test(12.6, 8.4, 420.0)), 6)
    0.01
    """
    return (u0 - u_test) / i_test


@physics
def terminal_voltage(u0, r_internal, current):
    """Battery terminal voltage of the simplified (linear) battery characteristic.

    Parameters
    ----------
    u0 : float or ndarray
        Source voltage ``U0`` [V].
    r_internal : float or ndarray
        Internal resistance ``Ri`` [Ohm].
    current : float or ndarray
        Discharge current ``I`` drawn from the battery (positive when discharging) [A].

    Returns
    -------
    float or ndarray
        Terminal voltage ``Uk`` [V].

    Notes
    -----
    Thesis eq. (2.2): ``Uk = U0 - Ri I`` (thesis Fig. 2.2).

    Examples
    --------
    >>> round(float(terminal_voltage(12.6, 0.01, 300.0)), 6)
    9.6
    """
    return u0 - r_internal * current


@physics
def internal_resistance_at_temperature(r_ref, temperature, t_ref, activation_energy):
    """Battery internal resistance at a temperature, Arrhenius law.

    Parameters
    ----------
    r_ref : float or ndarray
        Internal resistance at the reference temperature [Ohm].
    temperature : float or ndarray
        Battery (electrolyte) temperature ``T`` [K].
    t_ref : float or ndarray
        Reference temperature ``T_ref`` [K].
    activation_energy : float or ndarray
        Apparent activation energy ``Ea`` of the resistance [J/mol].

    Returns
    -------
    float or ndarray
        Internal resistance ``R(T)`` [Ohm].

    Notes
    -----
    ``R(T) = R_ref exp(Ea / Rgas (1/T - 1/T_ref))`` with ``Rgas = 8.314462618 J/(mol K)``.

    The thesis (2.2.1) states only that the internal resistance rises as the temperature
    falls (it calls ``Ri`` "inversely proportional" to the temperature, which is meant
    qualitatively) and takes ``Ri`` at each temperature from the supplier's data (2.3.1).  The
    Arrhenius form is the usual temperature law of lead-acid battery resistances in
    equivalent-circuit models (e.g. R. Jackey, "A Simple, Effective Lead-Acid Battery Modeling
    Process for Electrical System Component Selection", SAE 2007-01-0778).  ``Ea`` is a fit
    parameter; with ``Ea = 10 kJ/mol`` the resistance doubles roughly between +25 and -18 degC.

    Examples
    --------
    >>> round(float(internal_resistance_at_temperature(1.0, 243.15, 298.15, 1.0e4)), 4)
    2.4905
    """
    return r_ref * np.exp(activation_energy / GAS_CONSTANT * (1.0 / temperature - 1.0 / t_ref))


@physics
def thevenin_with_shunt(u0, r_source, r_shunt):
    """Thevenin equivalent of a source with a shunt resistance across the load terminals.

    Parameters
    ----------
    u0 : float or ndarray
        Open-circuit source voltage [V].
    r_source : float or ndarray
        Series resistance of the source (battery internal resistance plus cable) [Ohm].
    r_shunt : float or ndarray
        Resistance connected across the load terminals, e.g. the solenoid hold-in winding
        [Ohm].

    Returns
    -------
    u_th : float or ndarray
        Thevenin (open-circuit) voltage seen by the load [V].
    r_th : float or ndarray
        Thevenin resistance seen by the load [Ohm].

    Notes
    -----
    Thesis 3.7.4 models the solenoid as the hold-in winding only, a resistance in parallel
    with the starter motor (the pull-in winding is shunted off once the main contacts close).
    Seen from the motor, ``u0`` behind ``r_source`` with ``r_shunt`` across the terminals is
    equivalent to ``u_th = u0 r_shunt / (r_source + r_shunt)`` behind
    ``r_th = r_source r_shunt / (r_source + r_shunt)`` (Thevenin's theorem: voltage divider for
    the open-circuit voltage, parallel combination with the source shorted).  The current the
    motor draws is then ``(u_th - U_motor) / r_th``; the battery supplies that plus the
    shunt current ``U_motor / r_shunt``.

    Examples
    --------
    >>> u_th, r_th = thevenin_with_shunt(11.91, 4.5e-3, 1.17)
    >>> round(float(u_th), 4), round(float(r_th) * 1e3, 4)
    (11.8644, 4.4828)
    """
    total = r_source + r_shunt
    return u0 * r_shunt / total, r_source * r_shunt / total


@physics
def open_circuit_voltage(state_of_charge, ocv_empty, ocv_full):
    """Open-circuit voltage of a lead-acid battery from its state of charge [V].

    Parameters
    ----------
    state_of_charge : float or ndarray
        State of charge, 0 (empty) .. 1 (full) [-].
    ocv_empty : float or ndarray
        Open-circuit voltage when nearly empty [V].
    ocv_full : float or ndarray
        Open-circuit voltage when full [V].

    Returns
    -------
    float or ndarray
        ``ocv_empty + (ocv_full - ocv_empty) SoC`` [V].

    Notes
    -----
    The rest voltage of a lead-acid cell is nearly linear in the acid density and hence in
    the state of charge; 12.65 V full, 12.53 V at about 85 %, 12.24 V at 50 %, 11.89 V nearly
    empty for a 12 V battery lie within 0.03 V of the line through the end points.
    Thesis 2.2.1 and 3.9 (a better battery model).

    Examples
    --------
    >>> round(float(open_circuit_voltage(0.5, 11.89, 12.65)), 2)
    12.27
    """
    return ocv_empty + (ocv_full - ocv_empty) * state_of_charge


@physics
def resistance_state_of_charge_factor(state_of_charge, coefficient):
    """Rise of the ohmic resistance as the battery discharges [-].

    Parameters
    ----------
    state_of_charge : float or ndarray
        State of charge 0..1 [-].
    coefficient : float or ndarray
        Strength of the rise [-] (0: no dependence).

    Returns
    -------
    float or ndarray
        ``1 + coefficient (1 - SoC)^2 / max(SoC, 0.02)`` [-].

    Notes
    -----
    The resistance of a lead-acid battery rises as the state of charge falls, steeply below
    40-50 % (sulphation, acid dilution; Jackey, SAE 2007-01-0778). This one-parameter shape
    is 1 at full charge and grows without bound towards empty.

    Examples
    --------
    >>> round(float(resistance_state_of_charge_factor(0.5, 0.5)), 3)
    1.25
    """
    soc = np.maximum(state_of_charge, 0.02)
    return 1.0 + coefficient * (1.0 - state_of_charge) ** 2 / soc


@physics
def rc_branch_voltage_after(v_start, current, r1, c1, dt):
    """Voltage of a parallel R1-C1 branch after ``dt`` with a constant current [V].

    Parameters
    ----------
    v_start : float or ndarray
        Branch voltage at the start [V].
    current : float or ndarray
        Current through the branch (constant over ``dt``) [A].
    r1 : float or ndarray
        Polarisation resistance [Ohm] (> 0).
    c1 : float or ndarray
        Polarisation capacitance [F] (> 0).
    dt : float or ndarray
        Time step [s].

    Returns
    -------
    float or ndarray
        ``R1 I + (v_start - R1 I) exp(-dt / (R1 C1))`` [V], the exact solution of
        ``C1 dv/dt = I - v / R1``.

    Notes
    -----
    The one-RC Thevenin battery model (Ceraolo, IEEE Trans. Power Systems 15(4):1184, 2000;
    Jackey, SAE 2007-01-0778) adds to the thesis's source behind Ri (eq. 2.2) the slower
    polarisation voltage of the electrode double layers.

    Examples
    --------
    >>> round(float(rc_branch_voltage_after(0.0, 300.0, 2e-3, 1000.0, 2.0)), 4)
    0.3793
    """
    vinf = r1 * current
    return vinf + (v_start - vinf) * np.exp(-dt / (r1 * c1))


def thevenin_from_cca(
    cca,
    standard="EN",
    ocv=12.6,
    split=0.7,
    tau=2.0,
    margin=0.85,
    activation_energy=10000.0,
    t_ref=298.15,
):
    """Parameters of the one-RC battery model from a cold-cranking-amps rating.

    Parameters
    ----------
    cca : float
        Rated cold-cranking current [A].
    standard : {"EN", "SAE"}
        EN 50342-1: -18 C, the rated current for 10 s, >= 7.5 V. SAE J537: -18 C, 30 s,
        >= 7.2 V.
    ocv : float
        Open-circuit voltage of the charged battery [V].
    split : float
        Share of the total resistance at the end of the test that is ohmic (R0) [-].
    tau : float
        Polarisation time constant R1 C1 [s].
    margin : float
        Share of the allowed voltage drop a new battery actually shows [-] (1: just passes).
    activation_energy : float
        Arrhenius activation energy of both resistances [J/mol].
    t_ref : float
        Temperature the returned resistances refer to [K].

    Returns
    -------
    tuple of float
        ``(r0_ref, r1_ref, c1)``: [Ohm] at ``t_ref``, [Ohm] at ``t_ref``, [F].

    Notes
    -----
    A battery that passes the cold test with ``margin`` of the allowed drop has, at -18 C
    and after the test time ``t_test``: ``R0 + R1 (1 - exp(-t_test/tau)) = margin (ocv -
    U_min) / I_cc``. The split between R0 and R1 and tau are estimates (Ceraolo 2000, Jackey
    2007 report polarisation a third or less of the resistance, seconds-scale time
    constants); the temperature law is the Arrhenius law of
    :func:`internal_resistance_at_temperature`. Plain Python (not compiled): it sets up
    parameters, it is not part of the right-hand side.

    Examples
    --------
    >>> r0, r1, c1 = thevenin_from_cca(700.0)
    >>> round(r0 * 1e3, 3), round(r1 * 1e3, 3)
    (2.197, 0.948)
    """
    import math

    if standard == "EN":
        u_min, t_test = 7.5, 10.0
    elif standard == "SAE":
        u_min, t_test = 7.2, 30.0
    else:
        raise ValueError(f"standard must be 'EN' or 'SAE', got {standard!r}")
    if not cca > 0:
        raise ValueError(f"cca must be > 0, got {cca!r}")
    r_test = margin * (ocv - u_min) / cca  # [Ohm] at -18 C after t_test
    r0_cold = split * r_test
    r1_cold = (1.0 - split) * r_test / (1.0 - math.exp(-t_test / tau))
    t_cold = 255.15
    factor = math.exp(activation_energy / GAS_CONSTANT * (1.0 / t_cold - 1.0 / t_ref))
    r0, r1 = r0_cold / factor, r1_cold / factor
    return r0, r1, tau / r1
