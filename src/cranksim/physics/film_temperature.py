"""Effective oil-film temperature of a contact: a lumped heat balance with time as a state.

Motored friction after a cold soak is highest in the first seconds and then decays onto a
curve set by the bulk oil viscosity (Shayler et al., ICEF2001); in the main bearings "the
temperatures of the bearing oil film and adjacent metal are strongly coupled", and the heat
sink is the metal around the film, chiefly through the bearing shells and their back contact
(ICEF2002).  The model here is the lumped form of that balance: one node, the film with the
metal layer that follows it (heat capacity ``C``), heated by the contact's friction power ``P``
and cooled through a conductance ``G`` into the surrounding metal, which stays at the soak
temperature over the seconds of cranking:

    ``C dT/dt = P - G (T - T_m)``.

For a fixed ``P`` over a step the solution is exact (:func:`film_temperature_step`), so a
compiled kernel can advance ``T`` as a state with the friction power of the step.
"""

from __future__ import annotations

import numpy as np

from cranksim.physics._jit import physics


@physics
def film_temperature_rate(temperature, heating_power, metal_temperature, capacity, conductance):
    """Rate of change of a contact's film temperature.

    Parameters
    ----------
    temperature : float or ndarray
        Effective film temperature ``T`` [K].
    heating_power : float or ndarray
        Friction power dissipated in the contact ``P`` (``>= 0``) [W].
    metal_temperature : float or ndarray
        Temperature of the surrounding metal ``T_m`` [K].
    capacity : float or ndarray
        Heat capacity of the film node ``C`` (``> 0``) [J/K].
    conductance : float or ndarray
        Conductance to the surrounding metal ``G`` (``>= 0``) [W/K].

    Returns
    -------
    float or ndarray
        ``dT/dt = (P - G (T - T_m)) / C`` [K/s].

    Notes
    -----
    Lumped heat balance of the film and the metal layer that follows it (ICEF2002: film and
    adjacent metal strongly coupled).  The energy audit books ``P`` as heat into the film.

    Examples
    --------
    >>> # 600 W into 55.8 J/K, 20 K above the metal through 29.2 W/K: (600 - 584) / 55.8
    >>> round(float(film_temperature_rate(273.15, 600.0, 253.15, 55.8, 29.2)), 6)
    0.286738
    """
    return np.divide(heating_power - conductance * (temperature - metal_temperature), capacity)


@physics
def film_temperature_step(temperature, heating_power, metal_temperature, capacity, conductance, dt):
    """Film temperature after a step ``dt`` with a fixed heating power (exact).

    Parameters
    ----------
    temperature : float or ndarray
        Film temperature at the start of the step [K].
    heating_power : float or ndarray
        Friction power over the step [W].
    metal_temperature : float or ndarray
        Surrounding metal temperature [K].
    capacity : float or ndarray
        Heat capacity of the film node [J/K].
    conductance : float or ndarray
        Conductance to the metal (``0``: adiabatic) [W/K].
    dt : float or ndarray
        Step [s].

    Returns
    -------
    float or ndarray
        ``T + (P / C - (G / C)(T - T_m)) dt phi(x)`` with ``x = G dt / C`` and
        ``phi(x) = (1 - exp(-x)) / x`` (``phi(0) = 1``) [K].

    Notes
    -----
    The exact solution of :func:`film_temperature_rate` for constant ``P``: ``T(t) = T_eq +
    (T_0 - T_eq) exp(-G t / C)``, ``T_eq = T_m + P / G``, written through ``phi`` so that it
    is exact and finite for ``G -> 0`` (adiabatic film: ``T + P dt / C``).  Unconditionally
    stable for any ``dt``; with ``P`` re-evaluated each step (it falls with the viscosity) it is
    first-order in ``dt``.

    Examples
    --------
    >>> # tau = C / G = 1.911 s; after 1 s from 253.15 K with 600 W: T_eq = 253.15 + 20.548,
    >>> # T = 273.698 - 20.548 exp(-0.52330) = 273.698 - 12.176 = 261.522 K
    >>> round(float(film_temperature_step(253.15, 600.0, 253.15, 55.8, 29.2, 1.0)), 3)
    261.522
    """
    x = np.divide(conductance * dt, capacity)
    # arithmetic masks, not np.where (which gives 0-d arrays for scalars in numba)
    small = (x < 1e-8) * 1.0
    phi = small * (1.0 - 0.5 * x) + (1.0 - small) * np.divide(-np.expm1(-x), np.maximum(x, 1e-300))
    rate = film_temperature_rate(
        temperature, heating_power, metal_temperature, capacity, conductance
    )
    return temperature + rate * dt * phi


@physics
def couette_shear_power(mu, sliding_speed, film_thickness, area):
    """Viscous power dissipated in a Couette film.

    Parameters
    ----------
    mu : float or ndarray
        Dynamic viscosity [Pa s].
    sliding_speed : float or ndarray
        Relative speed of the surfaces ``U`` [m/s].
    film_thickness : float or ndarray
        Film thickness ``h`` [m].
    area : float or ndarray
        Sheared area ``A`` [m^2].

    Returns
    -------
    float or ndarray
        ``P = mu U**2 A / h`` [W] (shear stress ``mu U / h`` times ``U A``).

    Examples
    --------
    >>> # D5 main bearing at 200 rpm: U = 0.6807 m/s, mu 0.1, h 15.5 um, A 4.084e-3 m2
    >>> round(float(couette_shear_power(0.1, 0.6807, 15.5e-6, 4.084e-3)), 2)
    12.21
    """
    return np.divide(mu * sliding_speed * sliding_speed * area, film_thickness)


@physics
def bearing_film_capacity(radius, length, layer_thickness, volumetric_heat_capacity):
    """Heat capacity of a bearing's film node: the metal layer that follows the film.

    Parameters
    ----------
    radius, length : float or ndarray
        Journal radius and bearing length [m].
    layer_thickness : float or ndarray
        Thickness of metal that follows the film temperature: the shell (steel back and
        lining) plus the journal's surface layer [m].
    volumetric_heat_capacity : float or ndarray
        ``rho c`` of the metal (steel 3.6e6) [J/(m^3 K)].

    Returns
    -------
    float or ndarray
        ``C = 2 pi r L t rho c`` [J/K] (the oil film itself, ``2 pi r L c_r rho_oil c_oil``, is
        below 1 % of it).

    Examples
    --------
    >>> # D5 main: 2 pi 0.0325 0.02 (1.8 + 2.0 mm) 3.6e6 = 55.87 J/K
    >>> round(float(bearing_film_capacity(0.0325, 0.02, 3.8e-3, 3.6e6)), 2)
    55.87
    """
    return 2.0 * np.pi * radius * length * layer_thickness * volumetric_heat_capacity


@physics
def bearing_film_conductance(
    radius, length, shell_thickness, shell_conductivity, contact_conductance
):
    """Conductance from a bearing's film to the housing: through the shell and its back contact.

    Parameters
    ----------
    radius, length : float or ndarray
        Journal radius and bearing length [m].
    shell_thickness : float or ndarray
        Shell wall thickness [m].
    shell_conductivity : float or ndarray
        Thermal conductivity of the shell (steel back about 45) [W/(m K)].
    contact_conductance : float or ndarray
        Thermal contact conductance between shell back and housing [W/(m^2 K)].

    Returns
    -------
    float or ndarray
        ``G = 2 pi r L / (t / k + 1 / h_c)`` [W/K].

    Notes
    -----
    The path ICEF2002 names (heat conduction through the shells, set by the contact resistance
    at their back), as two thermal resistances in series on the bearing area.

    Examples
    --------
    >>> # D5 main: 4.0841e-3 m2 / (1.8e-3 / 45 + 1 / 1e4) = 4.0841e-3 / 1.4e-4 = 29.17 W/K
    >>> round(float(bearing_film_conductance(0.0325, 0.02, 1.8e-3, 45.0, 1e4)), 2)
    29.17
    """
    area = 2.0 * np.pi * radius * length
    return np.divide(area, shell_thickness / shell_conductivity + 1.0 / contact_conductance)


@physics
def couette_effective_viscosity(mu_wall_1, mu_wall_2):
    """Effective viscosity of a Couette film whose walls are at different temperatures.

    Parameters
    ----------
    mu_wall_1, mu_wall_2 : float or ndarray
        Oil viscosity at the temperature of each wall (e.g. liner and piston skirt) [Pa s].

    Returns
    -------
    float or ndarray
        ``mu_eff = mu_1 mu_2 / LM(mu_1, mu_2)`` with the logarithmic mean ``LM = (mu_1 -
        mu_2) / ln(mu_1 / mu_2)``, i.e. ``mu_1 x / (exp(x) - 1)`` with ``x = ln(mu_1 /
        mu_2)`` [Pa s] (``mu_1`` when they are equal).

    Notes
    -----
    In a Couette film the shear stress is uniform across the gap, so ``tau = U / int_0^h dz /
    mu(z)`` and ``1 / mu_eff`` is the mean of ``1 / mu`` across the gap.  With the temperature
    linear across the gap and the viscosity exponential in temperature (locally Vogel/
    Reynolds), ``ln mu`` is linear in ``z``: ``mu(z) = mu_1 (mu_2 / mu_1)**(z/h)``, and the
    mean gives the form above [D].  It lies between the walls' values, nearer the thinner
    oil's (the warmer wall carries the shear).  Written with ``expm1``, finite when the walls
    agree.

    Examples
    --------
    >>> # liner at -20 C (2.0 Pa s), piston 10 K warmer (0.9 Pa s): x = 0.79851,
    >>> # 2.0 * 0.79851 / 1.22222 = 1.3066 Pa s
    >>> round(float(couette_effective_viscosity(2.0, 0.9)), 4)
    1.3066
    """
    x = np.log(np.divide(mu_wall_1, mu_wall_2))
    # arithmetic masks, not np.where (0-d arrays for scalars in numba); expm1(x) + small is
    # never 0 (x = 0 exactly is small)
    small = (np.abs(x) < 1e-8) * 1.0
    ratio = small * (1.0 - 0.5 * x) + (1.0 - small) * np.divide(x, np.expm1(x) + small)
    return mu_wall_1 * ratio
