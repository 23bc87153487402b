"""Cam and flat-follower friction at the valve-spring load (boundary/mixed regime).

Staron and Willermet (SAE 830165) account for motored valve-train friction by boundary and
mixed lubrication, with "only a limited effect" of the oil viscosity; Pieprzak, Willermet and
Dailey (SAE 902086) measured the cam/tappet and tappet/bore friction of a direct-acting bucket
tappet as a function of cam angle.  The Volvo D5 has DOHC direct-acting (bucket) tappets
(docs/engine_friction_sources.md).  The friction force ``f F`` of a flat follower lies in the
follower face, at ``r_b + h`` from the cam axis: its torque is ``f F (r_b + h)`` for the spring
force ``F`` of the lifted valve (the valve inertia is negligible at cranking speed), and the
conservative spring torque ``F dh/dphi`` is in :mod:`cranksim.physics.valvetrain`.

Every torque is POSITIVE when it resists forward rotation and changes sign with the speed.
"""

from __future__ import annotations

import numpy as np

from cranksim.physics._jit import physics
from cranksim.physics.kinematics import angle_mod


@physics
def energy_sine_lift(x, max_lift, preload, rate):
    """Valve lift of the energy-sine law over one event (compiled).

    Parameters
    ----------
    x : float or ndarray
        Normalised cam angle ``(cam angle since opening) / duration`` [-]; outside ``0..1`` the
        valve is closed.
    max_lift : float or ndarray
        Maximum valve lift ``h_max`` [m].
    preload : float or ndarray
        Installed spring force ``F_0`` [N], ``> 0``.
    rate : float or ndarray
        Spring rate ``k`` [N/m].

    Returns
    -------
    float or ndarray
        ``h = 2 E / (F_0 + sqrt(F_0**2 + 2 k E))`` with ``E = E(h_max) sin(pi x)**2`` and
        ``E(h) = F_0 h + k h**2 / 2``; zero outside the event [m].

    Notes
    -----
    The lift law of the set's valve-torque polynomial
    (:func:`cranksim.physics.valvetrain.valve_lift_profile`, ``"energy-sine"``), here compiled
    for a kernel: the spring energy follows ``sin**2`` of the cam angle.

    Examples
    --------
    >>> # x = 0.5: the full lift, 8 mm
    >>> round(float(energy_sine_lift(0.5, 8e-3, 200.0, 25e3)) * 1e3, 9)
    8.0
    """
    inside = (x >= 0.0) & (x <= 1.0)
    s = np.sin(np.pi * x)
    e = (preload * max_lift + 0.5 * rate * max_lift * max_lift) * s * s
    h = np.divide(2.0 * e, preload + np.sqrt(preload * preload + 2.0 * rate * e))
    return inside * h


@physics
def flat_follower_friction_torque(
    cam_angle_from_opening,
    duration,
    cam_speed,
    max_lift,
    preload,
    rate,
    base_radius,
    coefficient,
    base_load,
):
    """Friction torque at the camshaft of one cam lobe on a flat (bucket) follower.

    Parameters
    ----------
    cam_angle_from_opening : float or ndarray
        Camshaft angle since the start of the valve event [rad].
    duration : float or ndarray
        Event duration in camshaft angle [rad].
    cam_speed : float or ndarray
        Camshaft speed [rad/s] (only its sign is used).
    max_lift, preload, rate : float or ndarray
        Valve lift at the cam [m], installed spring force [N], spring rate [N/m]
        (:func:`energy_sine_lift`).
    base_radius : float or ndarray
        Cam base-circle radius ``r_b`` [m].
    coefficient : float or ndarray
        Cam/follower friction coefficient ``f`` (boundary/mixed, 0.08-0.12 [L]) [-].
    base_load : float or ndarray
        Contact force on the base circle (the lash adjuster's spring; 0 with mechanical
        clearance) [N].

    Returns
    -------
    float or ndarray
        ``T = f F (r_b + h) sign(omega_cam)`` [N m] with ``F = F_0 + k h`` during the event and
        ``F = base_load`` (``h = 0``) outside it.

    Notes
    -----
    Sliding speed of a non-rotating flat follower ``omega_cam (r_b + h)`` [D, from the contact
    kinematics]; the friction force lies in the follower face at ``r_b + h`` from the cam
    axis, so the torque times the cam speed is the dissipated power.  Work per cam revolution
    ``f int F (r_b + h) dphi``: with the set's spring (200 N, 25 N/mm, 8 mm, 110 deg, r_b
    18 mm) and ``f = 0.1`` it is 1.36 J per lobe; Winer et al. (J. Tribol. 108 (1986) 478)
    measured 1.75-3.9 J per revolution for flat lifters of a more heavily sprung valve train.

    Examples
    --------
    >>> # mid-event: F = 200 + 25e3 * 0.008 = 400 N; 0.1 * 400 * (0.018 + 0.008) = 1.04 N m
    >>> t = flat_follower_friction_torque(0.96, 1.92, 10.0, 8e-3, 200.0, 25e3, 0.018, 0.1, 0.0)
    >>> round(float(t), 6)
    1.04
    """
    x = np.divide(cam_angle_from_opening, duration)
    inside = (x >= 0.0) & (x <= 1.0)
    h = energy_sine_lift(x, max_lift, preload, rate)
    force = inside * (preload + rate * h) + (1.0 - inside) * base_load
    return coefficient * force * (base_radius + h) * np.sign(cam_speed)


@physics
def cam_friction_torque_at_crank(
    theta_cycle,
    theta_open,
    duration_crank,
    omega,
    max_lift,
    preload,
    rate,
    base_radius,
    coefficient,
    base_load,
):
    """Cam/follower friction torque of one valve event, referred to the crankshaft.

    Parameters
    ----------
    theta_cycle : float or ndarray
        Cycle crank angle of the cylinder (``4 pi`` periodic) [rad].
    theta_open : float or ndarray
        Cycle crank angle at which the valve starts to open [rad].
    duration_crank : float or ndarray
        Event duration in crank angle (``< 4 pi``) [rad].
    omega : float or ndarray
        Crank speed [rad/s] (only its sign is used).
    max_lift, preload, rate, base_radius, coefficient, base_load : float or ndarray
        As in :func:`flat_follower_friction_torque` [m, N, N/m, m, -, N].

    Returns
    -------
    float or ndarray
        ``T_crank = T_cam / 2`` [N m] with the cam angle ``mod(theta - theta_open, 4 pi) / 2``.

    Notes
    -----
    The camshaft turns at half the crank speed; a loss-free belt makes ``T_crank omega =
    T_cam omega / 2`` (thesis 4.4.1.4.3, as :func:`cranksim.physics.valvetrain.
    valve_torque_at_crank`).  Kernel inputs per cylinder and step: the cycle angle and the
    speed; the valve data are fixed for the run.

    Examples
    --------
    >>> # mid-event at the crank (110 deg after an opening at 0, 220 deg duration): 1.04 / 2
    >>> t = cam_friction_torque_at_crank(np.deg2rad(110.0), 0.0, np.deg2rad(220.0), 20.0,
    ...                                  8e-3, 200.0, 25e3, 0.018, 0.1, 0.0)
    >>> round(float(t), 6)
    0.52
    """
    since_open = angle_mod(theta_cycle - theta_open, 4.0 * np.pi)
    cam = flat_follower_friction_torque(
        0.5 * since_open,
        0.5 * duration_crank,
        omega,
        max_lift,
        preload,
        rate,
        base_radius,
        coefficient,
        base_load,
    )
    return 0.5 * cam


@physics
def flat_follower_torques_at_crank(
    theta_cycle,
    theta_open,
    duration_crank,
    omega,
    max_lift,
    preload,
    rate,
    base_radius,
    coefficient,
    base_load,
):
    """Spring and friction torque of one valve event on a flat follower, at the crankshaft.

    Parameters
    ----------
    theta_cycle : float or ndarray
        Cycle crank angle of the cylinder (``4 pi`` periodic) [rad].
    theta_open : float or ndarray
        Cycle crank angle at which the valve starts to open [rad].
    duration_crank : float or ndarray
        Event duration in crank angle (``< 4 pi``) [rad].
    omega : float or ndarray
        Crank speed [rad/s] (only its sign is used, by the friction).
    max_lift, preload, rate, base_radius, coefficient, base_load : float or ndarray
        As in :func:`flat_follower_friction_torque` [m, N, N/m, m, -, N].

    Returns
    -------
    spring : float or ndarray
        ``T_s = E_max (pi / D) sin(2 pi x)`` [N m] during the event, 0 outside it, with
        ``x = mod(theta - theta_open, 4 pi) / D``, ``D`` the crank-angle duration and
        ``E_max = F_0 h_max + k h_max**2 / 2`` (conservative: zero work over the event).
    friction : float or ndarray
        :func:`cam_friction_torque_at_crank` [N m] (``f F (r_b + h) sign(omega) / 2``).

    Notes
    -----
    With the energy-sine lift (:func:`energy_sine_lift`) the spring energy is ``E =
    E_max sin(pi x)**2``, so the spring's cam torque ``F dh/dphi = dE/dphi`` is exactly
    ``E_max (pi / D_cam) sin(2 pi x)`` (``D_cam = D / 2``; the polynomial of
    :func:`cranksim.physics.valvetrain.valve_polynomial_from_spring` fits the same curve);
    at the crank it is halved (``T_crank omega = T_cam omega / 2``), which gives ``E_max (pi /
    D) sin(2 pi x)``.  One ``sin``/``cos`` pair serves the spring and the lift, so a kernel
    pays for both once.

    Examples
    --------
    >>> # a quarter into a 220 deg event: E_max = 200 * 0.008 + 0.5 * 25e3 * 0.008**2 = 2.4 J;
    >>> # spring 2.4 pi / 3.83972 = 1.96364 N m; E = 1.2 J, h = 2.4 / (200 + sqrt(200**2 +
    >>> # 2 * 25e3 * 1.2)) = 4.6491 mm, F = 316.23 N, friction 0.1 * 316.23 * 0.0226491 / 2
    >>> s, f = flat_follower_torques_at_crank(np.deg2rad(55.0), 0.0, np.deg2rad(220.0), 20.0,
    ...                                       8e-3, 200.0, 25e3, 0.018, 0.1, 0.0)
    >>> round(float(s), 5), round(float(f), 5)
    (1.96364, 0.35811)
    """
    since_open = angle_mod(theta_cycle - theta_open, 4.0 * np.pi)
    x = np.divide(since_open, duration_crank)
    inside = (x <= 1.0) * 1.0
    s = np.sin(np.pi * x)
    c = np.cos(np.pi * x)
    e_max = preload * max_lift + 0.5 * rate * max_lift * max_lift
    spring = inside * e_max * np.divide(np.pi, duration_crank) * 2.0 * s * c
    e = e_max * s * s
    h = inside * np.divide(2.0 * e, preload + np.sqrt(preload * preload + 2.0 * rate * e))
    force = inside * (preload + rate * h) + (1.0 - inside) * base_load
    friction = 0.5 * coefficient * force * (base_radius + h) * np.sign(omega)
    return spring, friction
