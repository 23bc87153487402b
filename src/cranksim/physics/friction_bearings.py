"""Journal-bearing friction: Petroff, eccentric and loaded bearings, mixed lubrication.

Crankshaft main, big-end and camshaft bearings (thesis 4.4.1.4: eqs. 4.18-4.20, after Zweiri,
Whidborne, Seneviratne, Proc. IMechE D 214 (2000) 809-824), the short-bearing (Ocvirk)
eccentricity under a steady load, the minimum film and the Greenwood-Tripp asperity load that
adds boundary friction when that film is thin compared with the roughness, and the clearance
after differential thermal expansion.

Every torque is POSITIVE when it resists forward rotation and changes sign with the speed.
Divisions on the hot path are ``np.divide`` (see :mod:`cranksim.physics.kinematics`).
"""

from __future__ import annotations

import numpy as np

from cranksim.physics._jit import physics
from cranksim.physics.lubrication import film_thickness_ratio


@physics
def bearing_friction_torque(omega, mu, radius, length, clearance):
    """Hydrodynamic (Petroff) friction torque of a concentric journal bearing.

    Parameters
    ----------
    omega : float or ndarray
        Journal angular speed relative to the bearing [rad/s].
    mu : float or ndarray
        Dynamic viscosity of the oil [Pa s].
    radius : float or ndarray
        Journal radius ``r_b`` [m].
    length : float or ndarray
        Bearing length ``L_b`` [m].
    clearance : float or ndarray
        Radial clearance ``c_r`` [m].

    Returns
    -------
    float or ndarray
        ``T_f3 = 2 pi mu omega r_b**3 L_b / c_r`` [N m] (positive = resisting for
        ``omega > 0``).

    Notes
    -----
    Thesis eq. (4.19): eq. (4.18) with zero eccentricity (Petroff's law: shear stress
    ``mu omega r_b / c_r`` on the area ``2 pi r_b L_b`` at the lever ``r_b``).

    Examples
    --------
    >>> # 2 pi * 0.144 * 21 * 0.0325**3 * 0.02 / 25e-6 = 19.0004 * 3.43281e-5 * 800 = 0.52180
    >>> round(float(bearing_friction_torque(21.0, 0.144, 0.0325, 0.02, 25e-6)), 4)
    0.5218
    """
    return np.divide(2.0 * np.pi * mu * omega * radius**3 * length, clearance)


@physics
def bearing_friction_torque_eccentric(omega, mu, radius, length, clearance, force, eccentricity):
    """Hydrodynamic friction torque of a loaded, eccentric journal bearing.

    Parameters
    ----------
    omega : float or ndarray
        Journal angular speed relative to the bearing [rad/s].
    mu : float or ndarray
        Dynamic viscosity of the oil [Pa s].
    radius : float or ndarray
        Journal radius ``r_b`` [m].
    length : float or ndarray
        Bearing length ``L_b`` [m].
    clearance : float or ndarray
        Radial clearance ``c_r`` [m].
    force : float or ndarray
        Bearing load ``F_t`` [N] (its magnitude is used).
    eccentricity : float or ndarray
        Journal eccentricity ``epsilon`` (a length, ``0 <= epsilon < c_r``) [m].

    Returns
    -------
    float or ndarray
        ``T_f3 = |F_t| epsilon / 2 sign(omega) + 2 pi mu omega r_b**3 L_b G4 /
        sqrt(c_r**2 - epsilon**2)`` [N m] with ``G4 = 1``.

    Notes
    -----
    Thesis eq. (4.18) (Zweiri et al. 2000).  The geometric function ``G4`` is not given in the
    thesis and is set to 1, which makes the viscous term the Petroff torque increased by
    ``1 / sqrt(1 - (epsilon/c_r)**2)``; with ``epsilon = 0`` the result is eq. (4.19).  The
    load term is given ``sign(omega)`` so that the whole torque changes sign with the speed.
    The eccentricity is limited to ``(1 - 1e-9) c_r`` to keep the square root real.

    Examples
    --------
    >>> # 1000 N * 5e-6 m / 2 + 0.52180 / sqrt(1 - 0.2**2) = 0.0025 + 0.53256
    >>> round(float(bearing_friction_torque_eccentric(21.0, 0.144, 0.0325, 0.02, 25e-6,
    ...                                               1000.0, 5e-6)), 5)
    0.53506
    """
    eps = np.minimum(eccentricity, (1.0 - 1e-9) * clearance)
    viscous = 2.0 * np.pi * mu * omega * radius**3 * length / np.sqrt(clearance**2 - eps**2)
    return np.abs(force) * eps * 0.5 * np.sign(omega) + viscous


@physics
def bearing_mixed_friction_torque(coefficient, radius, force, omega=1.0):
    """Friction torque of a journal bearing in mixed lubrication.

    Parameters
    ----------
    coefficient : float or ndarray
        Mixed-lubrication friction coefficient ``eta_bm`` [-].
    radius : float or ndarray
        Journal radius ``r_b`` [m].
    force : float or ndarray
        Bearing load ``F`` (its magnitude is used) [N].
    omega : float or ndarray, optional
        Journal angular speed [rad/s]; only its sign is used.  The default 1.0 returns the
        magnitude (forward rotation).

    Returns
    -------
    float or ndarray
        ``T_f4 = eta_bm r_b |F| sign(omega)`` [N m].

    Notes
    -----
    Thesis eq. (4.20); ``sign(omega)`` added so that the torque changes sign with the speed
    (package convention; the thesis prepares but does not use this regime).

    Examples
    --------
    >>> # 0.1 * 0.0325 m * 2000 N = 6.5 N m
    >>> round(float(bearing_mixed_friction_torque(0.1, 0.0325, 2000.0)), 4)
    6.5
    """
    return coefficient * radius * np.abs(force) * np.sign(omega)


@physics
def short_bearing_load_number(eccentricity_ratio):
    """Dimensionless load of a short (Ocvirk) journal bearing, ``W c**2 / (mu U L**3)``.

    Parameters
    ----------
    eccentricity_ratio : float or ndarray
        ``eps = e / c_r``, ``0 <= eps < 1`` [-].

    Returns
    -------
    float or ndarray
        ``eps sqrt(16 eps**2 + pi**2 (1 - eps**2)) / (4 (1 - eps**2)**2)`` [-].

    Notes
    -----
    Short-bearing (Ocvirk) solution of the Reynolds equation with the half-Sommerfeld
    (Gumbel) cavitation condition: ``W = mu U L**3 eps / (4 c**2 (1 - eps**2)**2)
    [16 eps**2 + pi**2 (1 - eps**2)]**0.5`` with the surface speed ``U = omega r_b``
    (Hamrock, *Fundamentals of Fluid Film Lubrication*, short-width journal bearing; Ocvirk
    1952, NACA TN 2808) [L].  Valid for ``L / D`` below about 0.5 (crank bearings: 0.3-0.4).
    Small ``eps``: ``pi eps / 4``.

    Examples
    --------
    >>> # eps = 0.5: 0.5 * sqrt(4 + pi**2 * 0.75) / (4 * 0.5625) = 0.5 * 3.376716 / 2.25
    >>> round(float(short_bearing_load_number(0.5)), 5)
    0.75038
    """
    e2 = eccentricity_ratio * eccentricity_ratio
    q = 1.0 - e2
    return np.divide(eccentricity_ratio * np.sqrt(16.0 * e2 + np.pi * np.pi * q), 4.0 * q * q)


@physics
def short_bearing_eccentricity_ratio(load, omega, mu, radius, length, clearance):
    """Eccentricity ratio of a short journal bearing carrying a steady load.

    Parameters
    ----------
    load : float or ndarray
        Bearing load ``W`` (its magnitude is used) [N].
    omega : float or ndarray
        Journal angular speed relative to the bearing (its magnitude is used) [rad/s].
    mu : float or ndarray
        Dynamic viscosity of the oil [Pa s].
    radius : float or ndarray
        Journal radius ``r_b`` [m].
    length : float or ndarray
        Bearing length ``L`` [m].
    clearance : float or ndarray
        Radial clearance ``c_r`` [m].

    Returns
    -------
    float or ndarray
        ``eps`` in ``[0, 1 - 1e-9]`` with ``short_bearing_load_number(eps) = |W| c**2 /
        (mu |omega| r_b L**3)`` [-].

    Notes
    -----
    Inverts :func:`short_bearing_load_number` (monotonic from 0 to infinity): two Newton
    steps on ``F(eps) = eps sqrt(16 eps**2 + pi**2 (1 - eps**2)) - 4 S (1 - eps**2)**2`` (the
    load equation times ``4 (1 - eps**2)**2``, smooth on ``[0, 1]``) from the explicit start
    ``1 - eps0**2 = (1 + 6 S**2 / (1 + 6 S))**-0.5`` [D], which has the large-``S`` limit of
    the curve, ``1 - eps**2 ~ S**-0.5``, and lies within 4 % of the root elsewhere (where
    ``S`` is small, ``F ~ pi eps - 4 S`` is nearly linear and one step lands on ``eps ~ 4 S /
    pi``).  The fixed count makes it one smooth, deterministic expression on floats and arrays
    alike, cheap enough for the engine kernel (eleven bearings, twice per step): against a
    bracketing root finder on ``S = 1e-8 .. 1e6`` the error is below ``3e-7`` in ``eps`` and
    below ``2e-6`` relative in ``1 - eps`` (``tests/physics/test_friction_bearings.py``), far
    below what the short-bearing theory itself claims.
    The steady-load (Sommerfeld-number) eccentricity: the squeeze-film term of a dynamically
    loaded bearing (mobility method) is not included.  At zero speed with a load the journal
    rests on the shell: ``eps = 1 - 1e-9``.

    Examples
    --------
    >>> # load number 0.75038 (eps = 0.5): W = 0.75038 * mu U L**3 / c**2 with mu = 0.144,
    >>> # U = 21 * 0.0325 = 0.6825 m/s, L = 0.02 m, c = 25e-6 m: W = 943.96 N
    >>> w = 0.75038 * 0.144 * 0.6825 * 0.02**3 / 25e-6**2
    >>> round(float(short_bearing_eccentricity_ratio(w, 21.0, 0.144, 0.0325, 0.02, 25e-6)), 4)
    0.5
    """
    # the floor keeps the target finite at zero speed (journal on the shell, eps -> 1)
    target = np.divide(
        np.abs(load) * clearance * clearance,
        np.maximum(mu * np.abs(omega) * radius * length * length * length, 1e-300),
    )
    cap = 1.0 - 1e-9
    k = 16.0 - np.pi * np.pi
    start = np.divide(6.0 * target * target, 1.0 + 6.0 * target)
    eps = np.minimum(np.sqrt(1.0 - 1.0 / np.sqrt(1.0 + start)), cap)
    for _ in range(2):
        e2 = eps * eps
        q = 1.0 - e2
        root = np.sqrt(np.pi * np.pi + k * e2)
        f = eps * root - 4.0 * target * q * q
        df = root + np.divide(k * e2, root) + 16.0 * target * eps * q
        eps = np.minimum(np.maximum(eps - np.divide(f, df), 0.0), cap)
    return eps


@physics
def bearing_friction_torque_loaded(omega, mu, radius, length, clearance, load):
    """Viscous friction torque of a loaded journal bearing, Petroff with eccentricity.

    Parameters
    ----------
    omega : float or ndarray
        Journal angular speed relative to the bearing [rad/s].
    mu : float or ndarray
        Dynamic viscosity of the oil [Pa s].
    radius : float or ndarray
        Journal radius ``r_b`` [m].
    length : float or ndarray
        Bearing length ``L_b`` [m].
    clearance : float or ndarray
        Radial clearance ``c_r`` [m].
    load : float or ndarray
        Bearing load [N] (its magnitude is used).

    Returns
    -------
    float or ndarray
        ``T = 2 pi mu omega r_b**3 L_b / (c_r sqrt(1 - eps**2))`` [N m] with ``eps`` of
        :func:`short_bearing_eccentricity_ratio`.

    Notes
    -----
    The viscous (Couette) term of thesis eq. (4.18) with ``G4 = 1`` and ``epsilon = eps c_r``,
    i.e. the shear torque of a full film in an eccentric bearing, ``Petroff / sqrt(1 -
    eps**2)`` (Hamrock; Zweiri et al. 2000); ``eps`` from the steady short-bearing load
    capacity.  ``load = 0`` gives ``eps = 0`` and exactly the Petroff torque of
    :func:`bearing_friction_torque`.  The load term ``W e sin(phi) / 2`` of the journal
    torque is left out: with the short-bearing attitude angle ``tan(phi) = pi sqrt(1 -
    eps**2) / (4 eps)`` it is 3 % of the Couette term in the example below [D].  At cranking
    speed the factor matters: a steady 5 kN load on a D5 main bearing (r 32.5 mm, L 20 mm,
    c 25 um) at 200 rpm with 5W-30 at +20 C gives ``eps = 0.762`` and a factor of 1.55 [D].

    Examples
    --------
    >>> # eps = 0.5 (see short_bearing_eccentricity_ratio): 0.52180 / sqrt(0.75) = 0.60252
    >>> w = 0.75038 * 0.144 * 0.6825 * 0.02**3 / 25e-6**2
    >>> round(float(bearing_friction_torque_loaded(21.0, 0.144, 0.0325, 0.02, 25e-6, w)), 4)
    0.6025
    """
    eps = short_bearing_eccentricity_ratio(load, omega, mu, radius, length, clearance)
    # the viscous part of the eccentric bearing, Petroff / sqrt(1 - eps^2): no load moment
    return bearing_friction_torque_eccentric(
        omega, mu, radius, length, clearance, 0.0, eps * clearance
    )


@physics
def bearing_clearance_at_temperature(
    clearance_ref, radius, alpha_housing, alpha_journal, temperature, t_ref
):
    """Radial clearance of a journal bearing after differential thermal expansion.

    Parameters
    ----------
    clearance_ref : float or ndarray
        Radial clearance at ``t_ref`` (half the workshop's diametral clearance) [m].
    radius : float or ndarray
        Journal radius [m].
    alpha_housing : float or ndarray
        Linear expansion coefficient of the housing bore (e.g. aluminium 23e-6) [1/K].
    alpha_journal : float or ndarray
        Linear expansion coefficient of the journal (steel 11-12e-6) [1/K].
    temperature : float or ndarray
        Uniform temperature of housing and journal [K].
    t_ref : float or ndarray
        Temperature of ``clearance_ref`` (workshop values: about 293 K) [K].

    Returns
    -------
    float or ndarray
        ``c = c_ref + r_b (alpha_housing - alpha_journal) (T - T_ref)`` [m]; it may become
        zero or negative (seizure) for large differences: check before use.

    Notes
    -----
    Linear expansion of both radii, the steel-backed shells following the housing bore.  With
    an aluminium housing on a steel journal the clearance shrinks in the cold: for the D5 main
    bearing (r = 32.5 mm) by 0.37 um/K, 14 um from +20 C to -19 C.  Where the housing has
    cast-iron inserts or a cast-iron bedplate, use that coefficient (10-12e-6) [L].

    Examples
    --------
    >>> # 25 um + 0.0325 m * (23e-6 - 11.5e-6) /K * (-39 K) = 25 - 14.57625 = 10.42375 um
    >>> c = bearing_clearance_at_temperature(25e-6, 0.0325, 23e-6, 11.5e-6, 254.15, 293.15)
    >>> round(float(c) * 1e6, 3)
    10.424
    """
    return clearance_ref + radius * (alpha_housing - alpha_journal) * (temperature - t_ref)


# ---- mixed lubrication: minimum film, Greenwood-Tripp asperity load -------------------------

#: Exponent ``z`` of the ``F_5/2`` fit (:func:`cranksim.physics.lubrication.greenwood_tripp_f52`).
F52_EXPONENT = 6.804
#: ``int_-1^1 (1 - u**2)**z du = B(1/2, z + 1)`` for ``z = 6.804`` (scipy.special.beta).
F52_ARC_INTEGRAL = 0.64471511200761


@physics
def bearing_minimum_film(eccentricity_ratio, clearance):
    """Minimum oil-film thickness of a journal bearing.

    Parameters
    ----------
    eccentricity_ratio : float or ndarray
        ``eps = e / c_r`` (:func:`short_bearing_eccentricity_ratio`) [-].
    clearance : float or ndarray
        Radial clearance ``c_r`` [m].

    Returns
    -------
    float or ndarray
        ``h_min = c_r (1 - eps)`` [m] (film ``h = c_r (1 + eps cos phi)`` around the bearing,
        phi from the line of centres on the thick side; Hamrock, ch. 10 [L]).

    Examples
    --------
    >>> # eps 0.9 in a 20 um clearance: 2 um
    >>> round(float(bearing_minimum_film(0.9, 20e-6)) * 1e6, 6)
    2.0
    """
    return clearance * (1.0 - eccentricity_ratio)


@physics
def journal_asperity_load(eccentricity_ratio, clearance, roughness, radius, length, coefficient):
    """Greenwood-Tripp asperity load of a journal bearing near its minimum film.

    Parameters
    ----------
    eccentricity_ratio : float or ndarray
        ``eps`` [-].
    clearance : float or ndarray
        Radial clearance ``c_r`` [m].
    roughness : float or ndarray
        Composite rms roughness of journal and shell ``sigma`` [m].
    radius, length : float or ndarray
        Journal radius ``r_b`` and bearing length ``L`` [m].
    coefficient : float or ndarray
        ``K E*`` of :func:`cranksim.physics.lubrication.asperity_pressure_coefficient` [Pa].

    Returns
    -------
    float or ndarray
        ``W_a = K E* r_b L int F_5/2(Lambda(psi)) dpsi`` [N]; zero when ``Lambda_min >= 4``.

    Notes
    -----
    Near the minimum film the gap is ``h = h_min + c_r eps psi**2 / 2`` (``psi`` from the
    minimum-film line; ``1 - cos psi ~ psi**2 / 2``), so ``Lambda = Lambda_min + a psi**2`` with
    ``a = c_r eps / (2 sigma)``.  With the power law ``F_5/2 = A (4 - Lambda)**z`` of
    :func:`cranksim.physics.lubrication.greenwood_tripp_f52` the arc integral is closed [D]:
    ``int A (4 - Lambda_min - a psi**2)**z dpsi = A (4 - Lambda_min)**(z + 1/2) B(1/2, z + 1)
    / sqrt(a)``.  The asperity pressures are taken as normal to the load line (``cos psi ~ 1``
    over the contact arc, which is below 0.5 rad wherever ``Lambda_min < 4`` in crank
    bearings).  A one-way coupling: the film is the hydrodynamic one, the asperities do not
    lift the journal (cap the result at the bearing load, as
    :func:`bearing_mixed_friction_torque_loaded` does).

    Examples
    --------
    >>> # D5 main bearing: c 15.5 um, sigma 0.45 um, eps 0.97: Lambda_min = 1.0333, a = 16.706;
    >>> # W_a = 2.7666e7 * 0.0325 * 0.02 * 4.4086e-5 * 2.9667**7.304 * 0.644715 / 4.0873
    >>> round(float(journal_asperity_load(0.97, 15.5e-6, 0.45e-6, 0.0325, 0.02, 2.7666e7)), 1)
    352.0
    """
    lam = film_thickness_ratio(bearing_minimum_film(eccentricity_ratio, clearance), roughness)
    gap = np.maximum(4.0 - lam, 0.0)
    a = np.maximum(np.divide(clearance * eccentricity_ratio, 2.0 * roughness), 1e-300)
    arc = 4.4086e-5 * gap ** (F52_EXPONENT + 0.5) * F52_ARC_INTEGRAL / np.sqrt(a)
    return coefficient * radius * length * arc


@physics
def bearing_mixed_friction_torque_loaded(
    omega, mu, radius, length, clearance, load, roughness, coefficient, boundary_coefficient
):
    """Friction torque of a loaded journal bearing, hydrodynamic plus asperity contact.

    Parameters
    ----------
    omega : float or ndarray
        Journal speed relative to the bearing [rad/s].
    mu : float or ndarray
        Dynamic viscosity of the oil film [Pa s].
    radius, length, clearance : float or ndarray
        Journal radius, bearing length and radial clearance [m].
    load : float or ndarray
        Bearing load (its magnitude is used) [N].
    roughness : float or ndarray
        Composite rms roughness of journal and shell [m].
    coefficient : float or ndarray
        ``K E*`` of the asperity pressure [Pa].
    boundary_coefficient : float or ndarray
        Boundary friction coefficient of the asperity contacts ``f_b`` [-].

    Returns
    -------
    float or ndarray
        ``T = T_hydro + f_b min(W_a, |W|) r_b sign(omega)`` [N m] with ``T_hydro`` of
        :func:`bearing_friction_torque_loaded` and ``W_a`` of :func:`journal_asperity_load` at
        the short-bearing eccentricity.

    Notes
    -----
    The load-sharing idea of Johnson, Greenwood & Poon (Wear 19 (1972) 91) in its one-way form:
    the asperity load at the hydrodynamic minimum film, capped at the bearing load.  At rest the
    journal sits on the shell (``eps -> 1``, ``Lambda_min -> 0``) and the torque tends to the
    boundary value ``f_b |W| r_b`` (thesis eq. 4.20) for loads up to the asperity load at
    ``Lambda_min = 0`` (3.1 kN on a D5 main bearing with 0.45 um); above it the rigid journal
    of this one-way model leaves the rest of the load to the film, so the breakaway torque of
    a heavily loaded bearing is underestimated.  What a kernel needs per step: the relative
    speed, the film viscosity (film temperature) and the bearing load.

    Examples
    --------
    >>> # 5 kN on a D5 main bearing at 5 rad/s, hot oil (8 mPa s): eps = 0.95390, Lambda_min =
    >>> # 1.588, W_a = 78.27 N; 0.03709 (film) + 0.1 * 78.27 * 0.0325 (asperities) = 0.29147
    >>> t = bearing_mixed_friction_torque_loaded(5.0, 0.008, 0.0325, 0.02, 15.5e-6, 5000.0,
    ...                                          0.45e-6, 2.7666e7, 0.1)
    >>> round(float(t), 4)
    0.2915
    """
    eps = short_bearing_eccentricity_ratio(load, omega, mu, radius, length, clearance)
    hydro = bearing_friction_torque_eccentric(
        omega, mu, radius, length, clearance, 0.0, eps * clearance
    )
    asperity = journal_asperity_load(eps, clearance, roughness, radius, length, coefficient)
    contact = np.minimum(asperity, np.abs(load))
    return hydro + boundary_coefficient * contact * radius * np.sign(omega)
