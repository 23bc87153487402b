"""Mean engine friction from the Patton-Nitschke-Heywood correlation (cross-check, not the model).

K. J. Patton, R. G. Nitschke, J. B. Heywood, "Development and evaluation of a friction model
for spark-ignition engines", SAE 890836 (1989) ("PNH"), revised by D. Sandoval and
J. B. Heywood, "An improved friction model for spark-ignition engines", SAE 2003-01-0725 and
D. Sandoval, B.S. thesis, MIT 2002 ("SH"); Heywood, *Internal Combustion Engine
Fundamentals* (1988), section 13.6, discusses the same scaling [L].  Each term is a friction
mean effective pressure (fmep) that scales as one lubrication regime: independent of speed
(boundary), proportional to speed (hydrodynamic) or to speed squared (turbulent dissipation).

The published correlation takes lengths in mm, the speed ``N`` in rev/min and the mean piston
speed in m/s, and gives kPa.  The functions here take SI arguments (m, rad/s, Pa s) and return
Pa; the conversion happens inside, next to the published coefficients.  The coefficients were
read from two independent implementations of the correlation in public repositories (a C#
engine simulator citing Sandoval's equation and page numbers, and a JavaScript one) and one
reconstruction of PNH's eqs. 7-13 from Sandoval's thesis in a public design note; the
originals (SAE papers, the thesis scan) were not reachable [L, secondary].  They agree on every
coefficient below.  The two versions differ in:

* the ring (and valve-train mixed) speed term ``1 + N_x / N``: ``N_x = 1000`` rev/min (PNH),
  ``500`` (SH);
* the ring gas-loading exponent ``1.33 - k K S_p``: ``k = 1`` (PNH), ``2`` (SH), ``K = 2.38e-2
  s/m``;
* SH multiply the hydrodynamic terms by ``(mu / mu_ref)**0.5``; the reference oil is a 10W-30
  of 10.6 mm2/s at 90 C (about 8.8 mPa s).  ``viscosity_ratio = 1`` is the original PNH.

PNH was fitted to warm SI engines at 1000-6000 rev/min; at cranking speed (100-300 rev/min) and
in the cold it is an extrapolation (the ``1 + N_x / N`` terms grow as ``1 / N``).  Shayler,
Leong and Murphy (SAE 2005-01-1654) re-fitted the PNH terms for cold, low-speed diesels; their
coefficients were not found.
"""

from __future__ import annotations

import numpy as np

from cranksim.physics._jit import physics

#: rev/min per rad/s.
RPM_PER_RAD_S = 30.0 / np.pi
#: Ring gas-loading constant ``K`` of PNH [s/m].
GAS_LOADING_K = 2.38e-2
#: Reference oil of Sandoval-Heywood's viscosity scaling: a 10W-30 of 10.6 mm2/s at 90 C,
#: times an assumed 830 kg/m3 at 90 C: 8.8 mPa s [Pa s] (the module docstring).
SH_REFERENCE_VISCOSITY = 8.8e-3


@physics
def pnh_crankshaft_fmep(
    omega, bore, stroke, cylinders, main_diameter, main_length, main_bearings, viscosity_ratio
):
    """Crankshaft friction mean effective pressure (main bearings, seals, oil churning).

    Parameters
    ----------
    omega : float or ndarray
        Crank speed [rad/s].
    bore, stroke : float or ndarray
        Bore ``B`` and stroke ``S`` [m].
    cylinders : float or ndarray
        Number of cylinders ``n_c`` [-].
    main_diameter, main_length : float or ndarray
        Main-bearing journal diameter ``D_b`` and length ``L_b`` [m].
    main_bearings : float or ndarray
        Number of main bearings ``n_b`` [-].
    viscosity_ratio : float or ndarray
        ``mu / mu_ref`` (SH); 1 for the original PNH [-].

    Returns
    -------
    float or ndarray
        ``cfmep = 1.22e5 D_b / (B**2 S n_c) + 3.03e-4 (mu/mu_ref)**0.5 N D_b**3 L_b n_b /
        (B**2 S n_c) + 1.35e-10 D_b**2 N**2 n_b / n_c`` [kPa, mm, rev/min], returned in Pa.

    Notes
    -----
    PNH eq. 7 / Sandoval eq. 7.b: seals (boundary), main-bearing hydrodynamic friction, and
    turbulent dissipation of the oil pumped through the bearings.

    Examples
    --------
    >>> # D5 at 200 rpm: B 81, S 93.2, D_b 65, L_b 20 mm, 6 mains, PNH (ratio 1):
    >>> # seals 1.22e5 * 65 / (6561 * 93.2 * 5) = 2.5937 kPa; hydrodynamic 3.03e-4 * 200 *
    >>> # 274625 * 20 * 6 / 3057426 = 0.6532 kPa; turbulent 1.35e-10 * 4225 * 40000 * 6 / 5
    >>> # = 0.0274 kPa; total 3.2743 kPa
    >>> w = 200 / RPM_PER_RAD_S
    >>> round(float(pnh_crankshaft_fmep(w, 0.081, 0.0932, 5, 0.065, 0.020, 6, 1.0)) / 1e3, 4)
    3.2743
    """
    n = omega * RPM_PER_RAD_S
    b = bore * 1e3
    s = stroke * 1e3
    db = main_diameter * 1e3
    lb = main_length * 1e3
    seals = 1.22e5 * db / (b * b * s * cylinders)
    hydro = (
        3.03e-4
        * np.sqrt(viscosity_ratio)
        * n
        * db**3
        * lb
        * main_bearings
        / (b * b * s * cylinders)
    )
    turbulent = 1.35e-10 * db * db * n * n * main_bearings / cylinders
    return 1e3 * (seals + hydro + turbulent)


@physics
def pnh_reciprocating_fmep(
    omega,
    bore,
    stroke,
    cylinders,
    rod_diameter,
    rod_length,
    rod_bearings,
    viscosity_ratio,
    ring_speed_constant,
):
    """Reciprocating friction mean effective pressure without gas loading (skirt, rings, rods).

    Parameters
    ----------
    omega : float or ndarray
        Crank speed [rad/s].
    bore, stroke : float or ndarray
        Bore and stroke [m].
    cylinders : float or ndarray
        Number of cylinders [-].
    rod_diameter, rod_length : float or ndarray
        Big-end journal diameter and length [m].
    rod_bearings : float or ndarray
        Number of big-end bearings [-].
    viscosity_ratio : float or ndarray
        ``mu / mu_ref`` (SH); 1 for the original PNH [-].
    ring_speed_constant : float or ndarray
        ``N_x`` of the ring term ``1 + N_x / N``: 1000 rev/min (PNH) or 500 (SH) [rev/min].

    Returns
    -------
    float or ndarray
        ``rfmep = 2.94e2 (mu/mu_ref)**0.5 S_p / B + 4.06e4 (1 + N_x / N) / B**2 + 3.03e-4
        (mu/mu_ref)**0.5 N D_b**3 L_b n_b / (B**2 S n_c)`` [kPa, mm, rev/min, S_p in m/s],
        returned in Pa.

    Notes
    -----
    PNH eq. 8 / Sandoval eq. 8.b: piston skirt (hydrodynamic), rings without gas pressure
    (mixed; the ``1 + N_x / N`` factor makes the friction coefficient fall with speed), and
    the big-end bearings (hydrodynamic).  The mean piston speed is ``S_p = 2 S N / 60``.

    Examples
    --------
    >>> # D5 at 200 rpm, PNH: S_p = 0.62133 m/s; skirt 294 * 0.62133 / 81 = 2.2552 kPa;
    >>> # rings 4.06e4 * 6 / 6561 = 37.1285 kPa; rods 3.03e-4 * 200 * 125000 * 18 * 5 /
    >>> # 3057426 = 0.2230 kPa; total 39.6067 kPa
    >>> w = 200 / RPM_PER_RAD_S
    >>> t = pnh_reciprocating_fmep(w, 0.081, 0.0932, 5, 0.050, 0.018, 5, 1.0, 1000.0)
    >>> round(float(t) / 1e3, 4)
    39.6067
    """
    n = omega * RPM_PER_RAD_S
    b = bore * 1e3
    s = stroke * 1e3
    db = rod_diameter * 1e3
    lb = rod_length * 1e3
    piston_speed = 2.0 * stroke * n / 60.0
    root = np.sqrt(viscosity_ratio)
    skirt = 2.94e2 * root * piston_speed / b
    rings = 4.06e4 * (1.0 + ring_speed_constant / n) / (b * b)
    rods = 3.03e-4 * root * n * db**3 * lb * rod_bearings / (b * b * s * cylinders)
    return 1e3 * (skirt + rings + rods)


@physics
def pnh_gas_loading_fmep(
    omega, stroke, compression_ratio, intake_pressure_ratio, viscosity_ratio, k_factor
):
    """Extra ring friction from the gas pressure behind the rings, fmep.

    Parameters
    ----------
    omega : float or ndarray
        Crank speed [rad/s].
    stroke : float or ndarray
        Stroke [m].
    compression_ratio : float or ndarray
        Compression ratio ``r_c`` [-].
    intake_pressure_ratio : float or ndarray
        Intake over atmospheric pressure ``p_i / p_a`` (1 for an unthrottled engine at
        cranking) [-].
    viscosity_ratio : float or ndarray
        ``mu / mu_ref`` (SH); 1 for the original PNH [-].
    k_factor : float or ndarray
        Multiplier ``k`` of ``K`` in the exponent: 1 (PNH) or 2 (SH) [-].

    Returns
    -------
    float or ndarray
        ``6.89 (p_i / p_a) [0.088 (mu/mu_ref)**0.5 r_c + 0.182 r_c**(1.33 - k K S_p)]``
        [kPa, S_p in m/s], ``K = 2.38e-2 s/m``, returned in Pa.

    Notes
    -----
    PNH eq. 9 / Sandoval eq. 9.b.  Fitted to FIRED engines: with motoring (cranking)
    pressures, far lower than firing ones, it overstates the gas-loading friction.

    Examples
    --------
    >>> # D5 at 200 rpm, r_c 18, PNH: exponent 1.33 - 0.0238 * 0.62133 = 1.315212;
    >>> # 18**1.315212 = 44.7664; 6.89 * (1.584 + 0.182 * 44.7664) = 6.89 * 9.73148 = 67.0499 kPa
    >>> w = 200 / RPM_PER_RAD_S
    >>> round(float(pnh_gas_loading_fmep(w, 0.0932, 18.0, 1.0, 1.0, 1.0)) / 1e3, 2)
    67.05
    """
    n = omega * RPM_PER_RAD_S
    piston_speed = 2.0 * stroke * n / 60.0
    exponent = 1.33 - k_factor * GAS_LOADING_K * piston_speed
    return (
        1e3
        * 6.89
        * intake_pressure_ratio
        * (
            0.088 * np.sqrt(viscosity_ratio) * compression_ratio
            + 0.182 * compression_ratio**exponent
        )
    )


@physics
def pnh_valvetrain_fmep(
    omega,
    bore,
    stroke,
    cylinders,
    cam_bearings,
    valves,
    valve_lift,
    c_ff,
    c_rf,
    c_oh,
    c_om,
    seal_fmep,
    viscosity_ratio,
    mixed_speed_constant,
):
    """Valve-train friction mean effective pressure.

    Parameters
    ----------
    omega : float or ndarray
        Crank speed [rad/s].
    bore, stroke : float or ndarray
        Bore and stroke [m].
    cylinders : float or ndarray
        Number of cylinders [-].
    cam_bearings : float or ndarray
        Number of camshaft bearings ``n_b`` (all camshafts) [-].
    valves : float or ndarray
        Number of valves in the engine ``n_v`` [-].
    valve_lift : float or ndarray
        Maximum valve lift ``L_v`` [m].
    c_ff, c_rf, c_oh, c_om : float or ndarray
        Flat-follower, roller-follower, oscillating-hydrodynamic and oscillating-mixed
        constants (Sandoval Table 4.2; set ``c_ff = 0`` for roller followers or ``c_rf = 0``
        for flat ones) [-].
    seal_fmep : float or ndarray
        Camshaft-seal term, 4.12 kPa in Sandoval (0 in PNH) [Pa].
    viscosity_ratio : float or ndarray
        ``mu / mu_ref`` (SH); 1 for the original PNH [-].
    mixed_speed_constant : float or ndarray
        ``N_x`` of the mixed terms ``1 + N_x / N`` [rev/min].

    Returns
    -------
    float or ndarray
        ``vfmep = 244 (mu/mu_ref)**0.5 N n_b / (B**2 S n_c) + seals + c_ff (1 + N_x / N)
        n_v / (S n_c) + c_rf N n_v / (S n_c) + c_oh (mu/mu_ref)**0.5 L_v**1.5 N**0.5 n_v /
        (B S n_c) + c_om (1 + N_x / N) L_v n_v / (S n_c)`` [kPa, mm, rev/min], in Pa.

    Notes
    -----
    PNH eq. 10 / Sandoval eq. 10.b.  Table 4.2 constants (``c_ff, c_rf, c_oh, c_om``): DOHC
    direct acting (flat) 133 / 0.0050 / 0.5 / 10.7; DOHC finger follower 600 / 0.0227 / 0.2 /
    25.8; SOHC direct acting 200 / 0.0076 / 0.5 / 10.7.

    Examples
    --------
    >>> # D5 at 200 rpm, DOHC finger follower with rollers (c_ff = 0), 12 cam bearings,
    >>> # 20 valves, lift 8 mm, SH seals, ratio 1, N_x = 500:
    >>> # cam bearings 244 * 200 * 12 / 3057426 = 0.19154; seals 4.12; roller 0.0227 * 200 * 20
    >>> # / 466 = 0.19485; osc. hydro 0.2 * 22.6274 * 14.1421 * 20 / 37749.2 = 0.03391;
    >>> # osc. mixed 25.8 * 3.5 * 8 * 20 / 466 = 31.00429; total 35.5446 kPa
    >>> w = 200 / RPM_PER_RAD_S
    >>> t = pnh_valvetrain_fmep(w, 0.081, 0.0932, 5, 12, 20, 0.008, 0.0, 0.0227, 0.2, 25.8,
    ...                         4120.0, 1.0, 500.0)
    >>> round(float(t) / 1e3, 4)
    35.5446
    """
    n = omega * RPM_PER_RAD_S
    b = bore * 1e3
    s = stroke * 1e3
    lv = valve_lift * 1e3
    root = np.sqrt(viscosity_ratio)
    mixed = 1.0 + mixed_speed_constant / n
    cam = 244.0 * root * n * cam_bearings / (b * b * s * cylinders)
    flat = c_ff * mixed * valves / (s * cylinders)
    roller = c_rf * n * valves / (s * cylinders)
    osc_hydro = c_oh * root * lv**1.5 * np.sqrt(n) * valves / (b * s * cylinders)
    osc_mixed = c_om * mixed * lv * valves / (s * cylinders)
    return 1e3 * (cam + flat + roller + osc_hydro + osc_mixed) + seal_fmep


@physics
def pnh_auxiliary_fmep(omega):
    """Auxiliary friction mean effective pressure (oil pump, water pump, unloaded alternator).

    Parameters
    ----------
    omega : float or ndarray
        Crank speed [rad/s].

    Returns
    -------
    float or ndarray
        ``afmep = 6.23 + 5.22e-3 N - 1.79e-7 N**2`` [kPa, rev/min], returned in Pa.

    Notes
    -----
    PNH eq. 11 / Sandoval eq. 11, fitted to "a group of small, high-speed diesel engines".  Not
    scaled with the engine size or the oil.

    Examples
    --------
    >>> # 200 rpm: 6.23 + 1.044 - 0.00716 = 7.26684 kPa
    >>> round(float(pnh_auxiliary_fmep(200 / RPM_PER_RAD_S)) / 1e3, 5)
    7.26684
    """
    n = omega * RPM_PER_RAD_S
    return 1e3 * (6.23 + 5.22e-3 * n - 1.79e-7 * n * n)


@physics
def fmep_to_mean_torque(fmep, displacement):
    """Mean crank torque of a four-stroke engine from a mean effective pressure.

    Parameters
    ----------
    fmep : float or ndarray
        Mean effective pressure [Pa].
    displacement : float or ndarray
        Total displacement ``V_d`` of the engine [m^3].

    Returns
    -------
    float or ndarray
        ``T = fmep V_d / (4 pi)`` [N m].

    Notes
    -----
    Work per cycle ``fmep V_d`` over the ``4 pi`` rad of crank rotation of one 4-stroke
    cycle (Heywood 1988, eq. 2.20 with ``n_R = 2``).

    Examples
    --------
    >>> # 100 kPa * 2.4013e-3 m3 / (4 pi) = 19.109 N m
    >>> round(float(fmep_to_mean_torque(1e5, 2.4013e-3)), 3)
    19.109
    """
    return fmep * displacement / (4.0 * np.pi)


@physics
def pnh_total_fmep(
    omega,
    bore,
    stroke,
    cylinders,
    main_diameter,
    main_length,
    main_bearings,
    rod_diameter,
    rod_length,
    cam_bearings,
    valves,
    valve_lift,
    c_ff,
    c_rf,
    c_oh,
    c_om,
    compression_ratio,
    intake_pressure_ratio,
    viscosity_ratio,
    speed_constant,
    k_factor,
    seal_fmep,
):
    """Total rubbing and auxiliary fmep of the PNH family of correlations (no pumping).

    Parameters
    ----------
    omega : float or ndarray
        Crank speed [rad/s].
    bore, stroke : float or ndarray
        Bore and stroke [m].
    cylinders : float or ndarray
        Number of cylinders (one big end each) [-].
    main_diameter, main_length, main_bearings : float or ndarray
        Main-bearing journal diameter and length [m], number of main bearings [-].
    rod_diameter, rod_length : float or ndarray
        Big-end journal diameter and length [m].
    cam_bearings, valves, valve_lift : float or ndarray
        Camshaft bearings [-], valves [-], maximum valve lift [m].
    c_ff, c_rf, c_oh, c_om : float or ndarray
        Valve-train constants of :func:`pnh_valvetrain_fmep` (Sandoval Table 4.2) [-].
    compression_ratio, intake_pressure_ratio : float or ndarray
        ``r_c`` and ``p_i / p_a`` [-].
    viscosity_ratio : float or ndarray
        ``mu / mu_ref`` (1 for the original PNH) [-].
    speed_constant : float or ndarray
        ``N_x`` of the ``1 + N_x / N`` terms [rev/min].
    k_factor : float or ndarray
        ``k`` of the gas-loading exponent [-].
    seal_fmep : float or ndarray
        Camshaft-seal term [Pa].

    Returns
    -------
    float or ndarray
        ``cfmep + rfmep + gas loading + vfmep + afmep`` [Pa].

    Notes
    -----
    The sum of PNH eqs. 7-11 (Sandoval eqs. 7.b-11); the pumping terms (eqs. 12-13) are left
    out, as a cycle simulation computes the pumping work from the cylinder pressure.

    Examples
    --------
    >>> # D5 at 200 rpm, PNH (see the component examples; DOHC direct acting, flat followers
    >>> # 133 / 0.005 / 0.5 / 10.7): 3.2743 + 39.6067 + 67.0499 + 56.5682 + 7.2668 kPa
    >>> t = pnh_total_fmep(200 / RPM_PER_RAD_S, 0.081, 0.0932, 5, 0.065, 0.02, 6, 0.05, 0.018,
    ...                    12, 20, 0.008, 133.0, 0.0, 0.5, 10.7, 18.0, 1.0, 1.0, 1000.0, 1.0,
    ...                    0.0)
    >>> round(float(t) / 1e3, 3)
    173.766
    """
    crank = pnh_crankshaft_fmep(
        omega, bore, stroke, cylinders, main_diameter, main_length, main_bearings, viscosity_ratio
    )
    recip = pnh_reciprocating_fmep(
        omega,
        bore,
        stroke,
        cylinders,
        rod_diameter,
        rod_length,
        cylinders,
        viscosity_ratio,
        speed_constant,
    )
    gas = pnh_gas_loading_fmep(
        omega, stroke, compression_ratio, intake_pressure_ratio, viscosity_ratio, k_factor
    )
    valve = pnh_valvetrain_fmep(
        omega,
        bore,
        stroke,
        cylinders,
        cam_bearings,
        valves,
        valve_lift,
        c_ff,
        c_rf,
        c_oh,
        c_om,
        seal_fmep,
        viscosity_ratio,
        speed_constant,
    )
    return crank + recip + gas + valve + pnh_auxiliary_fmep(omega)


@physics
def sandoval_heywood_fmep(
    omega,
    bore,
    stroke,
    cylinders,
    main_diameter,
    main_length,
    main_bearings,
    rod_diameter,
    rod_length,
    cam_bearings,
    valves,
    valve_lift,
    c_ff,
    c_rf,
    c_oh,
    c_om,
    compression_ratio,
    intake_pressure_ratio,
    viscosity_ratio,
):
    """Total rubbing and auxiliary fmep of Sandoval and Heywood (SAE 2003-01-0725), no pumping.

    Parameters
    ----------
    omega, bore, stroke, cylinders, main_diameter, main_length, main_bearings : float
        As in :func:`pnh_total_fmep` [rad/s, m, m, -, m, m, -].
    rod_diameter, rod_length, cam_bearings, valves, valve_lift : float
        As in :func:`pnh_total_fmep` [m, m, -, -, m].
    c_ff, c_rf, c_oh, c_om, compression_ratio, intake_pressure_ratio : float
        As in :func:`pnh_total_fmep` [-].
    viscosity_ratio : float or ndarray
        ``mu / mu_ref``, ``mu_ref`` the 10W-30 of 10.6 mm2/s at 90 C (about 8.8 mPa s) [-].

    Returns
    -------
    float or ndarray
        :func:`pnh_total_fmep` with ``N_x = 500`` rev/min, ``k = 2``, camshaft seals 4.12 kPa
        [Pa].

    Notes
    -----
    Sandoval (B.S. thesis, MIT 2002) eqs. 7.b-11 with the hydrodynamic terms scaled by
    ``(mu / mu_ref)**0.5``; fitted to motored and fired SI engines at 1000-6000 rev/min.

    Examples
    --------
    >>> # D5 at 2000 rpm, 90 C oil of the reference viscosity (ratio 1), flat followers
    >>> t = sandoval_heywood_fmep(2000 / RPM_PER_RAD_S, 0.081, 0.0932, 5, 0.065, 0.02, 6, 0.05,
    ...                           0.018, 12, 20, 0.008, 133.0, 0.0, 0.5, 10.7, 18.0, 1.0, 1.0)
    >>> round(float(t) / 1e3, 2)
    114.2
    """
    return pnh_total_fmep(
        omega,
        bore,
        stroke,
        cylinders,
        main_diameter,
        main_length,
        main_bearings,
        rod_diameter,
        rod_length,
        cam_bearings,
        valves,
        valve_lift,
        c_ff,
        c_rf,
        c_oh,
        c_om,
        compression_ratio,
        intake_pressure_ratio,
        viscosity_ratio,
        500.0,
        2.0,
        4120.0,
    )
