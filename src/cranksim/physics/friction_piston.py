"""Piston-skirt friction: the thesis's viscous skirt, the side force and a mixed-regime skirt.

Thesis 4.4.1.4 (eqs. 4.12 side-force term, 4.17 skirt; Zweiri, Whidborne, Seneviratne, Proc.
IMechE D 214 (2000) 809-824) in the dimensionally consistent forms, and a skirt whose film
thickness follows the side force it carries (a fixed-incline slider, Hamrock), with the
boundary share of :func:`cranksim.physics.lubrication.stribeck_boundary_share` when that film
is thin compared with the roughness.

Every torque is POSITIVE when it resists forward rotation and changes sign with the speed.
Divisions on the hot path are ``np.divide`` (see :mod:`cranksim.physics.kinematics`).
"""

from __future__ import annotations

import numpy as np

from cranksim.physics._jit import physics
from cranksim.physics.kinematics import g_lever
from cranksim.physics.lubrication import film_thickness_ratio, stribeck_boundary_share

#: Load coefficient of a fixed-incline slider at its optimum inlet/outlet ratio 2.2:
#: ``W = 0.1602 mu U l**2 b / h_o**2`` (Hamrock, *Fundamentals of Fluid Film Lubrication*,
#: ch. 8, fixed-incline slider bearing [L]).
SLIDER_LOAD_COEFFICIENT = 0.1602


@physics
def skirt_friction_torque_from_lever(g, theta_dot, mu, bore, skirt_length, oil_clearance, r):
    """Viscous friction torque of the piston skirt (positive = resisting).

    Parameters
    ----------
    g : float or ndarray
        Piston lever ``G`` at the crank angle
        (:func:`cranksim.physics.kinematics.slider_crank_state`) [-].
    theta_dot : float or ndarray
        Crank angular speed [rad/s].
    mu : float or ndarray
        Dynamic viscosity of the oil [Pa s].
    bore : float or ndarray
        Piston diameter ``d`` [m].
    skirt_length : float or ndarray
        Piston skirt length ``L_s`` [m].
    oil_clearance : float or ndarray
        Oil film thickness between skirt and liner ``O_c`` [m].
    r : float or ndarray
        Crank radius [m].

    Returns
    -------
    float or ndarray
        ``T_f2 = mu (r G theta_dot) / O_c * (d L_s) * r G`` [N m].

    Notes
    -----
    Thesis eq. (4.17) prints ``[mu theta_dot G / O_c] d L_s r G``, which lacks one ``r`` in the
    shear stress (the sliding speed is ``r G theta_dot``); the consistent Newtonian form is
    used.  It is proportional to ``G**2 theta_dot``: dissipative and odd in the speed.  The
    area ``d L_s`` is the printed one: two thrust faces of ONE RADIAN of arc each (1/pi of the
    circumference; a 120 deg arc per face would be ``2.09 d L_s``), see
    docs/engine_friction_sources.md.

    Examples
    --------
    >>> # 0.144 * (0.0466*20) / 20e-6 * (0.081*0.05) * 0.0466 = 6710.4 Pa * 4.05e-3 m2 * 0.0466 m
    >>> round(float(skirt_friction_torque_from_lever(1.0, 20.0, 0.144, 0.081, 0.05, 20e-6,
    ...                                              0.0466)), 4)
    1.2665
    """
    lever = r * g
    return np.divide(mu * lever * theta_dot, oil_clearance) * bore * skirt_length * lever


@physics
def skirt_friction_torque(theta, theta_dot, mu, bore, skirt_length, oil_clearance, r, L, delta):
    """:func:`skirt_friction_torque_from_lever` with ``G`` from the crank geometry.

    Parameters
    ----------
    theta : float or ndarray
        Crank angle from TDC [rad].
    theta_dot, mu, bore, skirt_length, oil_clearance, r : float or ndarray
        As in :func:`skirt_friction_torque_from_lever` [rad/s, Pa s, m, m, m, m].
    L, delta : float or ndarray
        Connecting-rod length and piston-pin offset [m].

    Returns
    -------
    float or ndarray
        ``T_f2`` [N m] (thesis eq. 4.17).

    Examples
    --------
    >>> round(float(skirt_friction_torque(np.pi / 2, 20.0, 0.144, 0.081, 0.05, 20e-6,
    ...                                   0.0466, 0.147, 0.0)), 4)
    1.2665
    """
    return skirt_friction_torque_from_lever(
        g_lever(theta, r, L, delta), theta_dot, mu, bore, skirt_length, oil_clearance, r
    )


@physics
def piston_side_force(p_cyl, p_atm, bore, mass, g1, g3, theta_dot):
    """Side (thrust) force of the piston on the liner.

    Parameters
    ----------
    p_cyl, p_atm : float or ndarray
        Cylinder and crankcase pressure [Pa].
    bore : float or ndarray
        Piston diameter [m].
    mass : float or ndarray
        Reciprocating mass ``M`` [kg].
    g1, g3 : float or ndarray
        ``G1`` [m] and ``G3 = |cot beta|`` [-] at the crank angle
        (:func:`cranksim.physics.kinematics.slider_crank_state`).
    theta_dot : float or ndarray
        Crank angular speed [rad/s].

    Returns
    -------
    float or ndarray
        ``N = |(P_c - P_atm) pi d**2 / 4 - M G1 theta_dot**2| / G3`` [N].

    Notes
    -----
    The rod is a two-force member: the pin's axial force (gas minus the ``theta_dot**2`` part
    of the inertia force, as in thesis eq. 4.12) times ``tan beta`` presses the piston on the
    liner; thesis eq. (4.12) divides by ``eta + G3`` (friction on the liner tilts the balance)
    in :func:`piston_side_force_friction_torque`.

    Examples
    --------
    >>> # mid-stroke, 11 bar: (5152.997 + 6.230) / 2.9918073 = 1724.45 N
    >>> round(float(piston_side_force(1.1e6, 1e5, 0.081, 1.0, -0.0155759, 2.9918073, 20.0)), 2)
    1724.45
    """
    axial = (p_cyl - p_atm) * 0.25 * np.pi * bore * bore - mass * g1 * theta_dot * theta_dot
    return np.divide(np.abs(axial), g3)


@physics
def connecting_rod_force(p_cyl, p_atm, bore, mass, g1, g3, theta_dot):
    """Force along the connecting rod, the load of the big-end bearing (signed).

    Parameters
    ----------
    p_cyl, p_atm : float or ndarray
        Cylinder and crankcase pressure [Pa].
    bore : float or ndarray
        Piston diameter [m].
    mass : float or ndarray
        Reciprocating mass ``M`` [kg].
    g1, g3 : float or ndarray
        ``G1`` [m] and ``G3 = |cot beta|`` [-] at the crank angle
        (:func:`cranksim.physics.kinematics.slider_crank_state`).
    theta_dot : float or ndarray
        Crank angular speed [rad/s].

    Returns
    -------
    float or ndarray
        ``F_rod = F_ax sqrt(1 + 1 / G3**2)`` [N] with the pin's axial force ``F_ax = (P_c -
        P_atm) pi d**2 / 4 - M G1 theta_dot**2`` (positive: the rod is compressed).

    Notes
    -----
    The rod as a two-force member (its own inertia neglected): the pin's axial force over
    ``cos beta``, ``1 / cos beta = sqrt(1 + tan(beta)**2)`` with ``tan beta = 1 / G3``; the
    side force of :func:`piston_side_force` is its other component.  As in thesis eq. (4.12)
    only the ``theta_dot**2`` part of the inertia force is included.

    Examples
    --------
    >>> # mid-stroke, 11 bar: F_ax = 5152.997 + 6.230 = 5159.227 N; G3 = 2.9918073:
    >>> # sqrt(1 + 0.111720) = 1.054381 -> 5439.79 N
    >>> round(float(connecting_rod_force(1.1e6, 1e5, 0.081, 1.0, -0.0155759, 2.9918073, 20.0)), 2)
    5439.79
    """
    axial = (p_cyl - p_atm) * 0.25 * np.pi * bore * bore - mass * g1 * theta_dot * theta_dot
    tan_beta = np.divide(1.0, g3)
    return axial * np.sqrt(1.0 + tan_beta * tan_beta)


@physics
def piston_side_force_friction_torque(
    theta_dot, coefficient, p_cyl, p_atm, bore, mass, r, g, g1, g3
):
    """Friction torque of the piston side (thrust) force on the liner (positive = resisting).

    Parameters
    ----------
    theta_dot : float or ndarray
        Crank angular speed [rad/s].
    coefficient : float or ndarray
        Friction coefficient ``eta`` of the side-force contact [-].
    p_cyl, p_atm : float or ndarray
        Cylinder and crankcase pressure [Pa].
    bore : float or ndarray
        Piston diameter [m].
    mass : float or ndarray
        Reciprocating mass ``M`` [kg].
    r : float or ndarray
        Crank radius [m].
    g, g1, g3 : float or ndarray
        ``G`` [-], ``G1`` [m] and ``G3`` [-] at the crank angle.

    Returns
    -------
    float or ndarray
        ``T = eta r |G| |(P_c - P_atm) pi d**2 / 4 - M G1 theta_dot**2| / (eta + G3)
        sign(theta_dot)`` [N m].

    Notes
    -----
    The third term of thesis eq. (4.12) on its own, so that a ring-by-ring law can be combined
    with it: the side force is carried by the skirt (Heywood 1988, 13.6), so ``eta`` is the
    skirt's coefficient, not a ring's.

    Examples
    --------
    >>> # mid-stroke (G = 1, G1 = -0.0155759 m, G3 = 2.9918073), 11 bar, eta = 0.1: side force
    >>> # 5159.23 / 3.0918073 = 1668.68 N; T = 0.1 * 0.0466 * 1668.68 = 7.7760 N m
    >>> t = piston_side_force_friction_torque(20.0, 0.1, 1.1e6, 1e5, 0.081, 1.0, 0.0466, 1.0,
    ...                                       -0.0155759, 2.9918073)
    >>> round(float(t), 4)
    7.776
    """
    axial = (p_cyl - p_atm) * 0.25 * np.pi * bore * bore - mass * g1 * theta_dot * theta_dot
    side = np.divide(np.abs(axial), coefficient + g3)
    return coefficient * r * np.abs(g) * side * np.sign(theta_dot)


@physics
def skirt_load_film_thickness(side_force, mu, sliding_speed, bore, skirt_length, clearance):
    """Film thickness under the piston skirt's thrust face carrying the side force.

    Parameters
    ----------
    side_force : float or ndarray
        Side force on the liner (its magnitude is used) [N].
    mu : float or ndarray
        Dynamic viscosity of the oil [Pa s].
    sliding_speed : float or ndarray
        Piston speed (its magnitude is used) [m/s].
    bore : float or ndarray
        Piston diameter ``d`` [m].
    skirt_length : float or ndarray
        Skirt length ``L_s`` (along the sliding direction) [m].
    clearance : float or ndarray
        Radial skirt-liner clearance ``c`` [m].

    Returns
    -------
    float or ndarray
        ``h = min(c, L_s sqrt(0.1602 mu |U| (d / 2) / |N|))`` [m].

    Notes
    -----
    The thrust face as a fixed-incline slider of length ``L_s`` and width ``d / 2`` (one of the
    two one-radian faces of thesis eq. 4.17) at its optimum incline, ``N = 0.1602 mu U L_s**2
    (d/2) / h**2`` (Hamrock [L]); a light side force leaves the skirt centred at ``h = c``.  A
    lower bound on the real film (the barrel profile and squeeze film add load capacity).

    Examples
    --------
    >>> # 1.5 kN at 0.64 m/s, 0.1 Pa s, d 81, L_s 40 mm: 0.04 sqrt(0.1602 * 0.064 * 0.0405
    >>> # / 1500) = 0.04 * 5.2630e-4 = 21.05 um (< 30 um clearance)
    >>> round(float(skirt_load_film_thickness(1500.0, 0.1, 0.64, 0.081, 0.04, 30e-6)) * 1e6, 2)
    21.05
    """
    load_film = skirt_length * np.sqrt(
        np.divide(
            SLIDER_LOAD_COEFFICIENT * mu * np.abs(sliding_speed) * 0.5 * bore,
            np.maximum(np.abs(side_force), 1e-300),
        )
    )
    return np.minimum(clearance, load_film)


@physics
def skirt_mixed_friction_torque(
    theta_dot,
    mu,
    p_cyl,
    p_atm,
    bore,
    mass,
    r,
    g,
    g1,
    g3,
    skirt_length,
    clearance,
    roughness,
    boundary_coefficient,
    transition_ratio,
):
    """Friction torque of the piston skirt, viscous to boundary with the side-force film.

    Parameters
    ----------
    theta_dot : float or ndarray
        Crank angular speed [rad/s].
    mu : float or ndarray
        Dynamic viscosity of the oil film [Pa s].
    p_cyl, p_atm : float or ndarray
        Cylinder and crankcase pressure [Pa].
    bore, mass, r : float or ndarray
        Piston diameter [m], reciprocating mass [kg], crank radius [m].
    g, g1, g3 : float or ndarray
        ``G`` [-], ``G1`` [m], ``G3`` [-] at the crank angle.
    skirt_length, clearance : float or ndarray
        Skirt length and radial skirt-liner clearance [m].
    roughness : float or ndarray
        Composite rms roughness of skirt and liner [m].
    boundary_coefficient : float or ndarray
        Boundary friction coefficient of skirt on liner [-].
    transition_ratio : float or ndarray
        ``Lambda_t`` of :func:`cranksim.physics.lubrication.stribeck_boundary_share` [-].

    Returns
    -------
    float or ndarray
        ``T = [(1 - w) F_v + w f_b N] r |G| sign(theta_dot)`` [N m], ``N`` of
        :func:`piston_side_force`, ``h`` of :func:`skirt_load_film_thickness`,
        ``F_v = mu |U| (d L_s / 2) (1/h + 1/(2c - h))`` (thrust face at ``h``, the other
        face at ``2c - h``), ``w = exp(-(h / (sigma Lambda_t))**2)``.

    Notes
    -----
    With a light side force (``h = c``) it is thesis eq. (4.17) exactly
    (:func:`skirt_friction_torque_from_lever`); the viscous force rises as the thrust face's
    film thins, and the boundary share takes over below ``Lambda ~ 2``.  Kernel inputs per
    cylinder and step: speed, film viscosity, cylinder pressure, ``G``, ``G1``, ``G3``.

    Examples
    --------
    >>> # mid-stroke, 20 rad/s, 11 bar, 0.144 Pa s, d 81, L_s 50, c 20 um: N = 1724.45 N,
    >>> # h = min(20 um, 0.05 sqrt(0.1602 * 0.144 * 0.932 * 0.0405 / 1724.45)) = 20 um
    >>> # (centred, 1/h + 1/(2c - h) = 2/c): the thesis value 1.2665 N m
    >>> t = skirt_mixed_friction_torque(20.0, 0.144, 1.1e6, 1e5, 0.081, 1.0, 0.0466, 1.0,
    ...                                 -0.0155759, 2.9918073, 0.05, 20e-6, 1e-6, 0.1, 2.0)
    >>> round(float(t), 4)
    1.2665
    """
    lever = r * np.abs(g)
    speed = lever * np.abs(theta_dot)
    side = piston_side_force(p_cyl, p_atm, bore, mass, g1, g3, theta_dot)
    # a floor for the film at rest (no load film at zero speed): finite, the speed is zero
    h = np.maximum(skirt_load_film_thickness(side, mu, speed, bore, skirt_length, clearance), 1e-12)
    gaps = np.divide(1.0, h) + np.divide(1.0, 2.0 * clearance - h)
    viscous = mu * speed * 0.5 * bore * skirt_length * gaps
    w = stribeck_boundary_share(film_thickness_ratio(h, roughness), transition_ratio)
    force = (1.0 - w) * viscous + w * boundary_coefficient * side
    return force * lever * np.sign(theta_dot)
