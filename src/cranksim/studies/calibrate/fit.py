"""The fit: bounded nonlinear least squares of chosen parameters to data.

:func:`calibrate` fits the values named by :class:`~cranksim.studies.calibrate.data.FitSpec`
with ``scipy.optimize.least_squares`` (trust-region reflective, bounded). Before the fit, the
Jacobian at the initial values must show that the data determine every parameter: a zero
column (the residuals do not depend on the parameter) or a rank-deficient Jacobian (two or
more parameters change the residuals in the same way) is refused, naming the parameters.

Notes
-----
*Uncertainties.* ``cov = s^2 (J^T J)^-1`` with ``s^2 = 2 cost / (m - n)`` (the residual
variance) and ``J`` the forward-difference Jacobian at the solution in parameter units (the
internal scaling of each parameter by its initial magnitude is undone). This assumes
independent residuals of one common variance; with the default channel scales (100 rpm,
100 A, 1 V) and typical sensor noise it is conservative for the parameters the speed and
voltage determine.

*Identifiability.* Checked on the Jacobian in scaled units (each column is the change of
the residuals per relative change of its parameter, normalised): a column whose norm is
below :data:`ZERO_COLUMN` times the largest is a parameter the data do not see; a singular
value below :data:`RANK_TOLERANCE` times the largest is a combination of parameters the data
hardly see (its uncertainty would be 1e5 times that of the best-determined one), named by the
largest entries of its singular vector. Measured: two parameters that enter only through
their sum (``starter.ra_ref`` and ``starter.r_stray_ref`` against the +20 C rows) give
6.7e-8 (the forward difference's curvature error at the 1e-3 step); the fits of the
validation (the improved starter's nine-parameter temperature law) 0.054 and 0.062, and with
the tenth, ``starter.eddy_damping`` (its split from the hysteresis torque is not determined
by these rows: the fit drives the hysteresis to its bound), 0.010.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from cranksim.errors import CranksimError, ParameterError, SimulationError
from cranksim.io.characteristic import CharacteristicData
from cranksim.io.compression_reading import CompressionReading
from cranksim.params.loader import LoadedParameters, apply_overrides
from cranksim.studies.calibrate.compression import CompressionBlock
from cranksim.studies.calibrate.data import FitSpec, TraceData, _Param, _resolve_fits
from cranksim.studies.calibrate.residuals import _CharBlock, _TraceBlock
from cranksim.studies.calibrate.result import Calibration, FittedParameter

__all__ = ["BOUND_TOLERANCE", "RANK_TOLERANCE", "ZERO_COLUMN", "calibrate"]

BOUND_TOLERANCE = 1e-6  # a parameter within this fraction of its bound range is on the bound
ZERO_COLUMN = 1e-12  # a Jacobian column this small (relative to the largest): not identifiable
RANK_TOLERANCE = 1e-5  # a singular value this small (relative to the largest): rank deficient


class _Problem:
    """The residuals of ``blocks`` as a function of the scaled parameters ``u = x / scale``."""

    def __init__(self, base, params: list[_Param], blocks, progress, diff_step: float):
        self.base, self.params, self.blocks, self.progress = base, params, blocks, progress
        self.scale = np.array([p.scale for p in params])
        self.lo = np.array([p.lo for p in params]) / self.scale
        self.hi = np.array([p.hi for p in params]) / self.scale
        self.u0 = np.array([p.x0 for p in params]) / self.scale
        self.count = 0
        self.cache: dict[bytes, np.ndarray] = {}
        self.rel = diff_step

    def loaded_at(self, u: np.ndarray) -> LoadedParameters:
        x = np.clip(u, self.lo, self.hi) * self.scale
        over = {p.path: float(v) for p, v in zip(self.params, x, strict=True)}
        return apply_overrides(self.base, over)

    def fun(self, u: np.ndarray) -> np.ndarray:
        key = u.tobytes()
        if key in self.cache:
            return self.cache[key]
        try:
            lp = self.loaded_at(u)
            r = np.concatenate([b.evaluate(lp)[0] for b in self.blocks])
        except (SimulationError, ParameterError) as exc:
            x = dict(zip([p.path for p in self.params], (u * self.scale).tolist(), strict=True))
            raise CranksimError(
                f"the model failed during the fit at {x}: {exc}; narrow the "
                "bounds (--fit section.key:lo:hi)"
            ) from None
        if not np.all(np.isfinite(r)):
            raise CranksimError(
                "the model gave non-finite residuals during the fit; narrow the bounds"
            )
        self.count += 1
        if len(self.cache) > 64:
            self.cache.clear()
        self.cache[key] = r
        if self.progress is not None:
            self.progress(self.count, 0.5 * float(r @ r))
        return r

    def jac(self, u: np.ndarray) -> np.ndarray:
        f0 = self.fun(u)
        J = np.empty((len(f0), len(self.params)))
        for j in range(len(self.params)):
            step = self.rel * max(abs(u[j]), 1.0)
            if u[j] + step > self.hi[j]:
                step = -step
            uj = u.copy()
            uj[j] += step
            J[:, j] = (self.fun(uj) - f0) / step
        return J


def _check_identifiable(problem: _Problem, J: np.ndarray) -> None:
    """ParameterError naming the parameters the data do not determine (module notes)."""
    names = [p.path for p in problem.params]
    norms = np.linalg.norm(J, axis=0)
    top = float(np.max(norms)) if len(norms) else 0.0
    zero = [n for n, c in zip(names, norms, strict=True) if c <= ZERO_COLUMN * top or c == 0]
    if zero:
        which = ", ".join(zero)
        raise ParameterError(
            f"{which}: not identifiable from these data: the residuals do not change with "
            f"{'it' if len(zero) == 1 else 'them'} (a zero column of the Jacobian at the "
            "initial values); fit parameters the data depend on",
            [f"{n}: not identifiable from these data (a zero Jacobian column)" for n in zero],
        )
    if len(names) < 2:
        return
    _, s, vt = np.linalg.svd(J / norms, full_matrices=False)  # columns of unit norm
    if s[-1] <= RANK_TOLERANCE * s[0]:
        v = np.abs(vt[-1])
        involved = [names[k] for k in np.argsort(-v) if v[k] >= 0.1 * v.max()]
        raise ParameterError(
            f"{', '.join(involved)}: not identifiable together from these data: they change "
            "the residuals in the same way (the Jacobian at the initial values is rank "
            f"deficient, singular values {s[0]:.3g} .. {s[-1]:.3g}); fit one of them, or add "
            "data that separates them",
            [f"{n}: not identifiable together with the others listed" for n in involved],
        )


def _stages(problem: _Problem, traces, diff_step: float, tolerances: dict, max_nfev):
    """Run least_squares (angle then time domain for "auto" traces); the last solution and
    the messages of the stages."""
    from scipy.optimize import least_squares

    stages = ["final"]
    if any(b.data.domain == "auto" for b in traces):
        stages = ["angle", "final"]
    u_start = problem.u0
    messages = []
    for stage in stages:
        for b in traces:
            if b.data.domain == "auto":
                b.mode = "angle" if stage == "angle" else "time"
        problem.cache.clear()
        problem.rel = 10 * diff_step if stage == "angle" else diff_step
        if stage == stages[0]:
            _check_identifiable(problem, problem.jac(u_start))  # cached: the first jac's values
        sol = least_squares(
            problem.fun,
            u_start,
            jac=problem.jac,
            bounds=(problem.lo, problem.hi),
            method="trf",
            x_scale="jac",
            max_nfev=max_nfev if max_nfev is not None else 30 + 10 * len(problem.params),
            **tolerances,
        )
        messages.append(("angle-domain stage: " if stage == "angle" else "") + str(sol.message))
        u_start = np.clip(sol.x, problem.lo, problem.hi)
    return sol, messages


def _uncertainty(J: np.ndarray, cost: float, m: int, n: int):
    """(covariance, standard uncertainties, correlation, residual variance) of the fit."""
    s2 = 2.0 * cost / (m - n)
    jtj = J.T @ J
    try:
        cov = s2 * np.linalg.inv(jtj)
        if not np.all(np.isfinite(cov)) or np.any(np.diag(cov) < 0):
            raise np.linalg.LinAlgError
    except np.linalg.LinAlgError:
        cov = np.full((n, n), np.inf)
    sigma = np.sqrt(np.abs(np.diag(cov)))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(sigma, sigma)
    return cov, sigma, corr, s2


def _fitted(params: list[_Param], x: np.ndarray, sigma: np.ndarray, active: np.ndarray):
    """The FittedParameters and the warnings of parameters on a bound or not identifiable."""
    warnings: list[str] = []
    fitted: list[FittedParameter] = []
    for k, p in enumerate(params):
        span = (p.hi - p.lo) if math.isfinite(p.hi - p.lo) else max(abs(x[k]), p.scale)
        where = None
        flag = int(active[k])  # least_squares' own verdict (trf: a tolerance)
        if x[k] - p.lo <= BOUND_TOLERANCE * span or flag < 0:
            where = "lower"
        elif p.hi - x[k] <= BOUND_TOLERANCE * span or flag > 0:
            where = "upper"
        if where:
            bound = p.lo if where == "lower" else p.hi
            unit = "" if p.unit in ("", "-") else f" {p.unit}"
            warnings.append(
                f"{p.path} ended on its {where} bound {bound:g}{unit}: the data "
                "want a value beyond it; its uncertainty is not meaningful "
                "(widen the bound or question the model)"
            )
        if not math.isfinite(sigma[k]):
            warnings.append(f"{p.path}: not identifiable from these data (singular Jacobian)")
        fitted.append(
            FittedParameter(p.path, p.unit, p.x0, float(x[k]), float(sigma[k]), p.lo, p.hi, where)
        )
    return fitted, warnings


def _blocks(base, data, force: bool) -> list:
    if not data:
        raise CranksimError("no data to fit to (--against FILE)")
    blocks: list[_CharBlock | _TraceBlock | CompressionBlock] = []
    for d in data:
        if isinstance(d, CharacteristicData):
            blocks.append(_CharBlock(d, force))
        elif isinstance(d, TraceData):
            blocks.append(_TraceBlock(d, base, force))
        elif isinstance(d, CompressionReading):
            blocks.append(CompressionBlock(d, force))
        else:
            raise TypeError(f"cannot fit to {type(d).__name__}")
    return blocks


def calibrate(
    base: LoadedParameters,
    fits: Sequence[FitSpec | str],
    data: Sequence[CharacteristicData | TraceData | CompressionReading],
    *,
    force: bool = False,
    diff_step: float = 1e-3,
    max_nfev: int | None = None,
    ftol: float = 1e-6,
    xtol: float = 1e-6,
    gtol: float = 1e-8,
    progress: Callable[[int, float], None] | None = None,
) -> Calibration:
    """Fit ``fits`` of ``base`` to ``data`` by bounded nonlinear least squares.

    Parameters
    ----------
    base : LoadedParameters
        The parameter set; its values are the initial guesses.
    fits : sequence of FitSpec or str
        Parameters to fit (``"section.key"`` or ``"section.key:lo:hi"``); the bounds default
        to the schema's and must contain the initial value.
    data : sequence of CharacteristicData, TraceData or CompressionReading
        What to fit to (see :mod:`cranksim.studies.calibrate.residuals` and
        :mod:`cranksim.studies.calibrate.compression`).
    force : bool
        Accept data at temperatures outside the model's validity range -30..+90 C.
    diff_step : float
        Forward-difference step of the Jacobian, relative to each parameter's magnitude
        (ten times this in the angle-domain stage of traces).
    max_nfev : int, optional
        Most residual evaluations of the optimiser per stage (default 30 + 10 n; each
        Jacobian costs n more).
    ftol, xtol, gtol : float
        Termination tolerances of ``scipy.optimize.least_squares``.
    progress : callable (evaluations, cost) -> None, optional
        Called after each residual evaluation (the library never prints).

    Returns
    -------
    Calibration

    Raises
    ------
    ParameterError
        Unknown path (with the closest valid one), a value that is no parameter of the model
        (``conditions.*``, ``simulation.*``), initial value outside the bounds, too few
        residuals for the number of parameters (m < n + 1), checked before any simulation; a
        parameter the data do not determine (module notes), checked on the first Jacobian.
    MeasurementError
        Data at a temperature outside -30..+90 C (unless ``force``).
    """
    specs = [FitSpec.parse(f) if isinstance(f, str) else f for f in fits]
    params = _resolve_fits(base, specs)
    blocks = _blocks(base, data, force)
    n = len(params)
    m = sum(b.size for b in blocks)
    if m < n + 1:
        raise ParameterError(
            f"too few data points: {m} residuals for {n} fitted parameters; at least n + 1 = "
            f"{n + 1} are needed (give more data or fit fewer parameters)"
        )
    for b in blocks:
        b.prepare(base)
    problem = _Problem(base, params, blocks, progress, diff_step)
    traces = [b for b in blocks if isinstance(b, _TraceBlock)]
    tolerances = {"ftol": ftol, "xtol": xtol, "gtol": gtol}
    sol, messages = _stages(problem, traces, diff_step, tolerances, max_nfev)
    u = np.clip(sol.x, problem.lo, problem.hi)
    r = problem.fun(u)
    J = problem.jac(u) / problem.scale  # d r / d x in parameter units
    cost = 0.5 * float(r @ r)
    cov, sigma, corr, s2 = _uncertainty(J, cost, m, n)
    fitted, warnings = _fitted(params, u * problem.scale, sigma, sol.active_mask)
    converged = sol.status > 0
    if not converged:
        warnings.insert(
            0,
            f"the calibration did not converge: {sol.message} (after "
            f"{problem.count} evaluations); the values written are the last iterate",
        )
    return Calibration(
        base=base,
        parameters=fitted,
        covariance=cov,
        correlation=corr,
        converged=converged,
        status=int(sol.status),
        message="; ".join(messages),
        evaluations=problem.count,
        cost=cost,
        residuals=m,
        residual_std=math.sqrt(s2),
        fitted_to="; ".join(b.data.describe() for b in blocks),
        datasets=_datasets(problem, blocks, u, r),
        warnings=warnings,
    )


def _datasets(problem: _Problem, blocks, u: np.ndarray, r: np.ndarray) -> list[dict[str, Any]]:
    """The per-point residual report of each data set at the fitted values."""
    lp = problem.loaded_at(u)
    out, offset = [], 0
    for b in blocks:
        _, extra = b.evaluate(lp)
        out.append(b.report(lp, r[offset : offset + b.size], extra))
        offset += b.size
    return out
