"""Identify a relaxation kernel from a measured curve, with standard errors and intervals.

``fit_kernel(t, y, kind=..., kernel=...)`` fits the parameters of a Rabotnov kernel (paper,
(2.1): K*(p) = kappa/(1 + (tau p)^gamma), kappa = 1 - relaxed_ratio) or of a Prony series to

* ``"relaxation"`` -- the material's relaxation function, y = E0 R(t) (``kernel.relaxation``;
  E0 is fitted when y is in Pa, y = R(t) with R(0+) = 1 when y is dimensionless);
* ``"creep"`` -- the material's creep compliance, y = J(t) = c(t)/E0 with
  c = L^-1[1/(p (1 - K*(p)))] from the core's force control (:mod:`pdlsym.timefactors`)
  (y = c(t) when dimensionless, E0 J);
* ``"force-relaxation"`` -- the force a root displaced by a prescribed u0(t) needs, through the
  ligament model: y = -F_x(t) of :meth:`pdlsym.Model.reaction_force` (N/m per unit root height,
  or N = per unit height x h, the convention of the report's 1 N load), evaluated by the core
  (:func:`pdlsym.timefactors.time_factors`, all kernels of a Jacobian or a start grid in one
  call), so the geometry (b, b1, nu, h) is part of the fit and E0 is a fitted parameter;
* ``"tooth-creep"`` -- the horizontal displacement at a depth of a whole tooth
  (:class:`pdlsym.Tooth`) under a crown force (:class:`pdlsym.CrownForce`): the tooth's
  creeping motion (:meth:`pdlsym.Tooth.motion`), scaled by E0(tooth)/E0;
* ``"storage-modulus"``, ``"loss-modulus"``, ``"loss-factor"`` -- dynamic mechanical analysis:
  E'(omega), E''(omega) of the complex modulus E0 (1 - K*(i omega)) (Pa, or over E0 when
  dimensionless) or tan(delta) = E''/E' (dimensionless, no E0) at angular frequencies omega
  (rad/s), passed as ``t`` (:mod:`pdlsym.frequency`); with a model with a ``bulk_kernel`` the
  uniaxial E*(i omega) of the derived law.

With separate shear and bulk relaxation (a model with a ``bulk_kernel``, docs/constitutive.md)
the fitted kernel is the shear kernel: force-relaxation and tooth-creep take the bulk kernel
from their model or tooth; relaxation and creep take ``model=Model(nu=nu0,
bulk_kernel=...)`` and then mean the uniaxial relaxation modulus E(t) = L^-1[E*(p)/p] and
creep compliance J(t) = L^-1[1/(p E*(p))] of the material.

The fit is :func:`scipy.optimize.least_squares` (trust-region reflective, box bounds) from the
best few points of a log grid of starting values, with an optional robust loss.  Standard
errors and correlations come from the Jacobian at the optimum (cov = s^2 (J^T J)^-1,
s^2 = SSR/(n - p)); intervals are Wald (in log tau and log E0, so they stay positive),
profile likelihood (SSR_prof/SSR_min = 1 + F(1, n-p)/(n-p), exact for a linear model) or a
residual bootstrap.  Identifiability problems (strong correlations, a relaxed plateau the
data do not reach, a parameter on its bound, a singular Jacobian, a start stopped at
``max_nfev``, an E0 extrapolated to t = 0+ before the first data time) are warned about
(:class:`IdentifiabilityWarning`) and listed in ``result.warnings``.  The result speaks
lmfit's vocabulary (``success``, ``chisqr``, ``redchi``, ``aic``, ``bic``, ``rsquared``,
``eval``, ``eval_uncertainty``, ``save``/``load``); its curves stay in the unit of the data.

:func:`fit_curves` fits one kernel to several curves (levels, loads, units, kinds) with
shared and per-curve parameters and tests whether one kernel explains them all
(:class:`LinearityTest`, the extra-sum-of-squares F test).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _validate as _v
from . import quantities, transfer
from ._atomic import save_figure
from ._plotting import PALETTE, new_figure
from .cli import units as _units
from .creep import creep_response
from .inversion import invert
from .kernels import Kernel, Prony, Rabotnov, one_minus_K_star
from .loads import Load, Step
from .solution import bind

__all__ = [
    "AVAILABLE_KINDS",
    "INTERVALS",
    "KERNELS",
    "FREQUENCY_KINDS",
    "KINDS",
    "FitResult",
    "GlobalFitResult",
    "IdentifiabilityWarning",
    "LinearityTest",
    "fit_curves",
    "fit_kernel",
    "forward",
]

KINDS = (
    "relaxation", "creep", "force-relaxation", "tooth-creep",
    "storage-modulus", "loss-modulus", "loss-factor",
)  # fmt: skip
#: kinds measured against angular frequency omega (rad/s; ``t`` holds omega): DMA data
FREQUENCY_KINDS = ("storage-modulus", "loss-modulus", "loss-factor")
#: kinds whose curve is proportional to 1/E0 (compliances and displacements under a force)
INVERSE_SCALE = ("creep", "tooth-creep")
#: kinds this version can fit
AVAILABLE_KINDS = KINDS
KERNELS = ("rabotnov", "prony")
INTERVALS = ("wald", "profile", "bootstrap")
LOSSES = ("linear", "soft_l1", "huber", "cauchy", "arctan")

#: units of y per kind -> factor to SI; "1" is dimensionless (no E0 in the fit).  Built
#: from the one unit table of the package (:data:`pdlsym.cli.units.UNITS`, which the command
#: line and the CSV headers of :mod:`pdlsym.measured` read too)
UNITS = _units.value_units()

#: ftol, xtol and gtol of :func:`scipy.optimize.least_squares`
TOLERANCE = 1e-12
#: their tolerance in the refits of a profile (an SSR to ~1e-8 is enough for an interval end)
REFIT_TOLERANCE = 1e-8
#: |correlation| above which a pair of parameters is reported as not separately identified
CORRELATION_LIMIT = 0.95
#: fraction of the relaxing part still present at the last time above which the relaxed
#: plateau counts as not reached (relaxed_ratio is then an extrapolation)
PLATEAU_LIMIT = 0.05


class IdentifiabilityWarning(UserWarning):
    """The data do not determine some parameters well (see ``FitResult.warnings``)."""


# --------------------------------------------------------------------------- parameters


@dataclass(frozen=True)
class _Space:
    """Free parameters of a kernel family: internal coordinates theta (what the optimiser
    moves, with box bounds) and the map to the natural, named parameters."""

    names: tuple[str, ...]  # natural names, in order
    free: tuple[str, ...]  # the fitted ones
    fixed: dict[str, float]
    log: frozenset[str]  # natural parameters fitted in log (tau*, E0)
    lower: dict[str, float]
    upper: dict[str, float]
    family: str
    terms: int

    def theta_bounds(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        lo = [self._to_theta1(n, self.lower[n]) for n in self.free]
        hi = [self._to_theta1(n, self.upper[n]) for n in self.free]
        return np.array(lo), np.array(hi)

    def _to_theta1(self, name: str, value: float) -> float:
        return math.log(value) if name in self.log else value

    def to_theta(self, natural: dict[str, float]) -> NDArray[np.float64]:
        return np.array([self._to_theta1(n, natural[n]) for n in self.free])

    def natural(self, theta: NDArray[np.float64]) -> NDArray[np.float64]:
        """Natural parameters (all names, fixed included) for theta of shape (B, P)."""
        th = np.atleast_2d(theta)
        out = np.empty((th.shape[0], len(self.names)))
        for j, n in enumerate(self.names):
            if n in self.fixed:
                out[:, j] = self.fixed[n]
            else:
                x = th[:, self.free.index(n)]
                out[:, j] = np.exp(x) if n in self.log else x
        return out

    def kernel(self, row: NDArray[np.float64]) -> Kernel:
        p = dict(zip(self.names, row, strict=True))
        if self.family == "rabotnov":
            return Rabotnov(
                gamma=min(p["gamma"], 1.0), tau=p["tau"], relaxed_ratio=p["relaxed_ratio"]
            )
        g = np.array([p[f"g{i + 1}"] for i in range(self.terms)])
        s = g.sum()
        if s > 1.0:  # the optimiser may step outside the simplex: project back onto it
            g = g / s
        return Prony(tuple(g), tuple(p[f"tau{i + 1}"] for i in range(self.terms)))

    def scale(self, row: NDArray[np.float64]) -> float:
        return float(row[self.names.index("E0")]) if "E0" in self.names else 1.0


def _space(
    family: str, terms: int, has_scale: bool, fixed: dict[str, Any], t: NDArray[np.float64]
) -> _Space:
    tpos = t[t > 0]
    t_lo, t_hi = float(tpos.min()), float(t.max())
    if family == "rabotnov":
        names = ["gamma", "tau", "relaxed_ratio"]
        lower = {"gamma": 0.02, "tau": t_lo * 1e-3, "relaxed_ratio": 0.0}
        upper = {"gamma": 1.0, "tau": t_hi * 1e3, "relaxed_ratio": 0.999}
        log = {"tau"}
    else:
        names = [f"g{i + 1}" for i in range(terms)] + [f"tau{i + 1}" for i in range(terms)]
        lower = {n: 0.0 for n in names[:terms]} | {n: t_lo * 1e-2 for n in names[terms:]}
        upper = {n: 1.0 for n in names[:terms]} | {n: t_hi * 1e2 for n in names[terms:]}
        log = set(names[terms:])
    if has_scale:
        names.append("E0")
        lower["E0"], upper["E0"] = 1e-3, 1e12  # Pa
        log.add("E0")
    fx: dict[str, float] = {}
    for k, v in fixed.items():
        if k not in names:
            raise ValueError(
                f"{k}={v!r} is not a parameter of the {family} fit: need one of {', '.join(names)}"
            )
        fx[k] = _v.real(k, v)
    free = tuple(n for n in names if n not in fx)
    if not free:
        raise ValueError(f"fixed={sorted(fx)!r} leaves nothing to fit: free at least one parameter")
    sp = _Space(tuple(names), free, fx, frozenset(log), lower, upper, family, terms)
    # validate the fixed values through the kernel itself (ValueError names the parameter)
    probe = {n: _mid(lower[n], upper[n], n in log) for n in names} | fx
    row = np.array([probe[n] for n in names])
    if family == "rabotnov":
        Rabotnov(gamma=row[0], tau=row[1], relaxed_ratio=row[2])
    if "E0" in fx and not fx["E0"] > 0:
        raise ValueError(f"E0={fx['E0']!r} is out of range: need E0 > 0 (Pa)")
    return sp


def _mid(lo: float, hi: float, log: bool) -> float:
    return math.sqrt(lo * hi) if log else 0.5 * (lo + hi)


# --------------------------------------------------------------------------- forward models


def forward(
    kind: str,
    kernels: Sequence[Kernel],
    scales: ArrayLike,
    t: ArrayLike,
    *,
    model: Any = None,
    load: Load | None = None,
    per_height: bool = False,
    tooth: Any = None,
    force: Any = None,
    depth: float = 0.0,
) -> NDArray[np.float64]:
    """Model curves y(t) of ``kind`` for several kernels at once, shape (len(kernels), n).

    ``scales`` are E0 (Pa) per kernel (1 for dimensionless relaxation/creep curves).  For
    ``"force-relaxation"``: -F_x(t) of ``model`` (a :class:`pdlsym.Model`) under ``load``, in
    N/m if ``per_height`` else in N (x h).

    Parameters
    ----------
    kind : str
        As in :func:`fit_kernel`.
    kernels : sequence of Kernel
        The kernels, one curve each.
    scales : array_like of float
        E0 per kernel (Pa), or 1.
    t : array_like of float
        Times, s.
    model, load, per_height
        force-relaxation: the ligament, the root displacement and the unit (N/m or N).
    model
        relaxation, creep: a model with a ``bulk_kernel`` (the kernels relax the shear
        modulus; its nu is the instantaneous nu0): the uniaxial E(t), J(t); None: one
        kernel, E0 R(t) and J(t).
    tooth, force, depth
        tooth-creep: the tooth, the crown force and the depth (m below the crest) of the
        measured displacement.

    Returns
    -------
    ndarray, shape (len(kernels), len(t))
    """
    T = np.asarray(t, dtype=float)
    E = np.asarray(scales, dtype=float).reshape(-1, 1)
    if kind in FREQUENCY_KINDS:  # t holds omega: the complex modulus at p = i omega
        from .frequency import modulus_ratio, omega_points

        bulk = None if model is None else model.bulk_kernel
        g = modulus_ratio(
            kernels, omega_points(T)[1], solution=None if bulk is None else model.solution,
            nu=0.0 if model is None else model.nu, bulk=bulk,
        )  # fmt: skip
        if kind == "loss-factor":
            return g.imag / g.real
        return E * (g.real if kind == "storage-modulus" else g.imag)
    if kind in ("relaxation", "creep") and model is not None and model.bulk_kernel is not None:
        curve = _uniaxial(kind, kernels, model, T)
        return E * curve if kind == "relaxation" else curve / E
    if kind == "relaxation":
        return E * np.array([np.asarray(k.relaxation(T), dtype=float) for k in kernels])
    if kind == "creep":
        # the creep compliance E0 J(t) of every kernel: the response to a unit force step
        sol = model.solution if model is not None else bind("paper")
        return creep_response(sol, list(kernels), Step(1.0), T) / E
    if kind == "force-relaxation":
        if load is None:
            raise ValueError("load=None is invalid for kind='force-relaxation': need the load")
        K = len(kernels)
        one = np.ones(K)
        E0 = np.broadcast_to(E.ravel(), (K,)).astype(float)
        cols = transfer.Columns(
            E0=E0, nu=model.nu * one, h=model.h * one, b=model.b * one, b1=model.b1 * one,
            eps=quantities.eps(model.rho, model.h, model.nu, E0, model.t0),
            kernels=tuple(kernels), kernel_index=np.arange(K), amplitude=one, t0=model.t0,
            bulk=None if model.bulk_kernel is None else (model.bulk_kernel,) * K,
            **transfer.layer_columns(model, model.b1 * one),
        )  # fmt: skip
        fx = quantities.evaluate(
            "reaction_force", model.solution, cols, load, T, orders=model.orders
        )  # the ligament's force on the root, (K, n)
        return -fx * (1.0 if per_height else model.h)
    if kind == "tooth-creep":
        # the displacement at the measured depth of the tooth's creeping motion with each
        # kernel (Tooth.motion: K*(p) solved at the engine's nodes), scaled by E0(tooth)/E0
        # (quasi-static: every slice force is proportional to E0).  A bone wall is in series
        # with the ligament and does not scale: the tooth is evaluated at each E0 itself
        # (Tooth.with_modulus; the 3-D tooth's operators are modulus-free, the slices' columns
        # are rebuilt)
        bone = getattr(tooth.model, "outer", None) == "bone"
        out = np.empty((len(kernels), T.size))
        for i, k in enumerate(kernels):
            tk = tooth.with_kernel(k)
            if bone:
                tk = tk.with_modulus(float(E[min(i, E.shape[0] - 1), 0]))
            mo = tk.motion(T, force)
            out[i] = mo.u + mo.theta * (depth - tooth.z_ref)
        return out if bone else (tooth.model.E0 / E) * out
    raise ValueError(f"kind={kind!r} is invalid: need one of {', '.join(AVAILABLE_KINDS)}")


def _uniaxial(kind: str, kernels: Sequence[Kernel], model: Any, T) -> NDArray[np.float64]:
    """E(t)/E0 (relaxation) or E0 J(t) (creep) in uniaxial stress of a material whose shear
    modulus relaxes with each kernel and its bulk modulus with ``model.bulk_kernel``:
    L^-1[E*(p)/(E0 p)] or L^-1[E0/(p E*(p))], E* from the model's generated ``moduli_hat``.
    At t = 0 the initial value (the kernels' R(0+))."""
    moduli = model.solution.module.moduli_hat
    bulk = model.bulk_kernel
    out = np.empty((len(kernels), T.size))
    pos = T > 0
    for i, k in enumerate(kernels):

        def F(p, k=k):
            gs, gb = (np.reshape(one_minus_K_star(x, p), np.shape(p)) for x in (k, bulk))
            E_ratio, _ = moduli(model.nu, gs, gb)
            return E_ratio / p if kind == "relaxation" else 1.0 / (p * E_ratio)

        if pos.any():
            out[i, pos] = invert(F, T[pos])
        E0 = np.real(moduli(model.nu, k.initial, bulk.initial)[0])
        out[i, ~pos] = E0 if kind == "relaxation" else 1.0 / E0
    return out


# --------------------------------------------------------------------------- result


@dataclass
class FitResult:
    """Estimates, uncertainties and diagnostics of :func:`fit_kernel` (parameters in SI units,
    curves in the unit of the data).

    Attributes
    ----------
    kind, family, unit : str
        What was fitted (:func:`fit_kernel`'s ``kind``), the kernel family and the unit of y
        as given (``"um"``, ``"kPa"``, ...): ``y``, ``fitted``, ``residuals`` and ``rms`` are
        in it; the parameters are in SI units (tau in s, E0 in Pa).
    unit_factor : float
        ``unit`` in SI units (y x unit_factor is in m, Pa, 1/Pa, N or N/m).
    names : tuple of str
        The fitted parameters, in the order of ``covariance``.
    level : float
        Coverage of ``intervals``.
    interval : str
        Their method.
    covariance : ndarray (P, P)
        Covariance of the fitted parameters.
    t, y, fitted : ndarray
        Times (s; angular frequencies in rad/s for the frequency kinds), data and the fitted
        curve (units of y).
    rms : float
        Root-mean-square residual.
    dof : int
        Degrees of freedom (points - fitted parameters).
    nfev, starts : int
        Function evaluations and optimiser starts.
    loss : str
        The loss of :func:`scipy.optimize.least_squares`.
    kernel : Kernel or None
        The fitted kernel.
    bulk : str or None
        With separate shear and bulk relaxation (a model with a ``bulk_kernel``): the bulk
        kernel and nu0, and ``kernel`` is the shear kernel; None for one kernel.
    params, stderr : dict
        Estimate and standard error of every fitted parameter (``gamma``, ``tau`` [s],
        ``relaxed_ratio``, ``E0`` [Pa]; Prony ``g1..gN``, ``tau1..tauN`` [s], sorted by time).
    fixed : dict
        Parameters held at given values.
    intervals : dict
        ``name -> (low, high)`` at ``level`` by ``interval`` ("wald", "profile", "bootstrap").
    correlation : ndarray (P, P)
        Correlation matrix of the fitted parameters, in the order of ``names``.
    residuals : ndarray
        y - fit at every time (units of y).
    warnings : list of str
        Identifiability warnings (also issued as :class:`IdentifiabilityWarning`).
    success, message : bool, str
        Whether the best start converged (``least_squares`` status > 0, not stopped by
        ``max_nfev``) and the optimiser's message.
    chisqr, redchi : float
        Chi-square, sum((residual/sigma)^2) with ``sigma`` given, else sum(residual^2) in
        the square of ``unit``, and chi-square / dof (lmfit's definitions).
    aic, bic : float
        n ln(chisqr/n) + 2 nvarys and n ln(chisqr/n) + ln(n) nvarys.
    rsquared : float
        1 - chisqr / sum(w^2 (y - mean y)^2), w = 1/sigma or 1.
    weighted : bool
        Whether ``sigma`` was given.
    space, theta, cov_theta, options
        The fit's internal coordinates (log tau, log E0), their covariance and the forward
        model's options: what :meth:`eval`, :meth:`eval_uncertainty` and :meth:`save` use.
    """

    kind: str
    family: str
    unit: str
    names: tuple[str, ...]
    params: dict[str, float]
    stderr: dict[str, float]
    fixed: dict[str, float]
    intervals: dict[str, tuple[float, float]]
    level: float
    interval: str
    covariance: NDArray[np.float64]
    correlation: NDArray[np.float64]
    t: NDArray[np.float64]
    y: NDArray[np.float64]
    fitted: NDArray[np.float64]
    residuals: NDArray[np.float64]
    rms: float
    dof: int
    nfev: int
    starts: int
    loss: str
    warnings: list[str] = field(default_factory=list)
    kernel: Kernel | None = None
    bulk: str | None = None
    unit_factor: float = 1.0
    success: bool = True
    message: str = ""
    chisqr: float = math.nan
    redchi: float = math.nan
    aic: float = math.nan
    bic: float = math.nan
    rsquared: float = math.nan
    weighted: bool = False
    # the fit's internal coordinates, for eval/eval_uncertainty/save (not part of the API)
    space: _Space | None = field(default=None, repr=False, compare=False)
    theta: NDArray[np.float64] | None = field(default=None, repr=False, compare=False)
    cov_theta: NDArray[np.float64] | None = field(default=None, repr=False, compare=False)
    options: dict[str, Any] = field(default_factory=dict, repr=False, compare=False)

    @property
    def ndata(self) -> int:
        """Number of data points."""
        return int(self.y.size)

    @property
    def nvarys(self) -> int:
        """Number of fitted parameters."""
        return len(self.names)

    @property
    def best_values(self) -> dict[str, float]:
        """Every parameter, fitted and fixed (lmfit's name)."""
        return {**self.params, **self.fixed}

    def _coordinates(self) -> tuple[_Space, NDArray[np.float64]]:
        if self.space is None or self.theta is None:
            raise ValueError(
                "this FitResult has no fit coordinates (built by hand): eval needs one from "
                "fit_kernel or FitResult.load"
            )
        return self.space, self.theta

    def _forward_options(self, given: dict[str, Any]) -> dict[str, Any]:
        opts = {**self.options, **given}
        need = {"force-relaxation": ("model", "load"), "tooth-creep": ("tooth", "force")}
        missing = [k for k in need.get(self.kind, ()) if opts.get(k) is None]
        if self.bulk is not None and self.kind not in need and opts.get("model") is None:
            missing.append("model")
        if missing:
            raise ValueError(
                f"eval of a {self.kind} fit needs {', '.join(f'{k}=' for k in missing)} "
                "(a loaded fit does not keep the model, load, tooth or force): pass them"
            )
        return opts

    def _curves(self, thetas, T, opts) -> NDArray[np.float64]:
        sp = self._coordinates()[0]
        nat = sp.natural(thetas)
        ks = [sp.kernel(row) for row in nat]
        return forward(self.kind, ks, [sp.scale(row) for row in nat], T, **opts)

    def _times(self, t: ArrayLike) -> NDArray[np.float64]:
        freq = self.kind in FREQUENCY_KINDS
        name = "omega" if freq else "t"
        x = _v.array(name, t, lower=0.0, strict=freq, si="rad/s" if freq else "s")
        return np.atleast_1d(x).astype(float)

    def eval(self, t: ArrayLike, **options: Any) -> NDArray[np.float64]:
        """The fitted curve at new times (angular frequencies for the frequency kinds), in
        ``unit`` (like lmfit's ``ModelResult.eval``).

        Parameters
        ----------
        t : array_like of float
            Times in s (>= 0), or omega in rad/s (> 0); a pint quantity is converted.
        **options
            ``model``, ``load``, ``tooth``, ``force``, ``depth`` of the fit, replacing the
            stored ones (a fit read by :meth:`load` needs them for force-relaxation,
            tooth-creep and a model with a bulk kernel).

        Returns
        -------
        ndarray
            The curve, the shape of ``np.atleast_1d(t)``, in ``unit``.
        """
        sp, th = self._coordinates()
        T = self._times(t)
        return self._curves(th[None, :], T, self._forward_options(options))[0] / self.unit_factor

    def eval_uncertainty(
        self, t: ArrayLike, sigma: float = 1.0, **options: Any
    ) -> NDArray[np.float64]:
        """Standard error of the fitted curve at new times, times ``sigma``, in ``unit``:
        the delta method sqrt(g^T C g) with g the gradient of the curve in the fit's
        coordinates (log tau, log E0) by central differences and C their covariance
        (lmfit's ``eval_uncertainty``; a band ``eval(t) +- eval_uncertainty(t, 1.96)`` is a
        pointwise ~95 % band for large samples).

        Parameters
        ----------
        t : array_like of float
            As in :meth:`eval`.
        sigma : float
            Multiple of the standard error, > 0.
        **options
            As in :meth:`eval`.

        Returns
        -------
        ndarray
            The band's half-width, in ``unit``; inf where the covariance is singular.
        """
        sp, th = self._coordinates()
        sigma = _v.real("sigma", sigma)
        if not sigma > 0:
            raise ValueError(f"sigma={sigma!r} is out of range: need sigma > 0")
        T = self._times(t)
        opts = self._forward_options(options)
        lo, hi = sp.theta_bounds()
        h = 1e-6 * np.maximum(1.0, np.abs(th))
        up, dn = np.minimum(th + h, hi), np.maximum(th - h, lo)
        P = th.size
        pts = np.repeat(th[None, :], 2 * P, axis=0)
        pts[2 * np.arange(P), np.arange(P)] = up
        pts[2 * np.arange(P) + 1, np.arange(P)] = dn
        vals = self._curves(pts, T, opts) / self.unit_factor
        g = (vals[0::2] - vals[1::2]) / (up - dn)[:, None]  # (P, n)
        C = np.asarray(self.cov_theta, dtype=float)
        with np.errstate(invalid="ignore"):
            var = np.einsum("in,ij,jn->n", g, np.where(np.isfinite(C), C, 0.0), g)
            bad = ~np.all(np.isfinite(C)) & np.any(np.abs(g) > 0, axis=0)
        return sigma * np.where(bad, np.inf, np.sqrt(np.maximum(var, 0.0)))

    def time_range(self) -> tuple[float, float]:
        """The times the data cover, s: (first t > 0, last t), or (1/omega_max, 1/omega_min)
        for the frequency kinds."""
        if self.kind in FREQUENCY_KINDS:
            return float(1.0 / self.t.max()), float(1.0 / self.t.min())
        return float(self.t[self.t > 0].min()), float(self.t.max())

    def prony(
        self,
        terms: int = 6,
        t_range: tuple[float, float] | None = None,
        *,
        points: int = 400,
        ramp_weight: float | None = None,
    ) -> Any:
        """A Prony series of the fitted kernel for FE codes (:func:`pdlsym.prony`), on the
        data's time range unless given; write it with the fitted E0, e.g.
        ``res.prony(6).to_febio(E0=res.E0, nu=0.45)``, and compare it with the fit by
        :meth:`check_prony`.  The series matches the relaxation and its ramp integral on
        the range, so the creep it predicts follows the fit's even when the data start
        after much of the relaxation (docs/fitting.md, "The export's check").

        Parameters
        ----------
        terms : int
            Number of exponentials (FEBio takes at most 6).
        t_range : (t_min, t_max), optional
            Range in s (default :meth:`time_range`).
        points : int
            Times on which the series' error is measured.
        ramp_weight : float, optional
            Weight of the ramp integral's relative error
            (default :data:`pdlsym.prony_export.RAMP_WEIGHT`; 0: the relaxation alone).

        Returns
        -------
        pdlsym.prony_export.PronySeries
        """
        from .prony_export import RAMP_WEIGHT, prony

        if self.kernel is None:
            raise ValueError("this FitResult has no kernel: nothing to export")
        w = RAMP_WEIGHT if ramp_weight is None else ramp_weight
        return prony(self.kernel, terms, self.time_range() if t_range is None else t_range,
                     points=points, ramp_weight=w)  # fmt: skip

    def check_prony(self, series: Any) -> dict[str, float]:
        """How far an exported Prony series is from the fitted kernel, on the series' check
        times: the relaxation, max abs(R - R_Prony) (its ``max_error``), and the creep it
        predicts, max abs(J_Prony/J - 1) for the compliance of one kernel (what an FE model
        under a held force would show).

        Parameters
        ----------
        series : pdlsym.prony_export.PronySeries
            From :meth:`prony` or :func:`pdlsym.prony`.

        Returns
        -------
        dict
            ``{"relaxation": ..., "creep": ...}``.
        """
        if self.kernel is None:
            raise ValueError("this FitResult has no kernel to check against")
        t = np.asarray(series.t_check, dtype=float)
        R = np.asarray(self.kernel.relaxation(t), dtype=float)
        Rp = np.asarray(series.relaxation(t), dtype=float)
        J = forward("creep", [self.kernel, series.kernel()], [1.0, 1.0], t)
        return {
            "relaxation": float(np.max(np.abs(R - Rp))),
            "creep": float(np.max(np.abs(J[1] / J[0] - 1.0))),
        }

    def save(self, path: str | Any) -> Any:
        """Write the result to ``path`` as JSON, atomically (a temporary file renamed over
        the target); :meth:`load` reads it back.  Non-finite numbers are written as the
        strings "inf", "-inf", "nan".  The model, load, tooth or force of a fit are not
        stored (pass them to :meth:`eval` after loading).

        Parameters
        ----------
        path : str or os.PathLike
            The JSON file to write (its directory must exist).

        Returns
        -------
        pathlib.Path
        """
        import json

        from ._atomic import write_text

        sp, th = self._coordinates()
        d = self.to_dict() | {
            "format": "pdlsym.FitResult",
            "version": 1,
            "t": self.t,
            "y": self.y,
            "fitted": self.fitted,
            "residuals": self.residuals,
            "covariance": self.covariance,
            "success": self.success,
            "message": self.message,
            "starts": self.starts,
            "weighted": self.weighted,
            "space": {
                "names": list(sp.names),
                "free": list(sp.free),
                "fixed": sp.fixed,
                "log": sorted(sp.log),
                "lower": sp.lower,
                "upper": sp.upper,
                "family": sp.family,
                "terms": sp.terms,
            },  # fmt: skip
            "theta": th,
            "cov_theta": self.cov_theta,
            # the plain options of the forward model (the objects are not stored)
            "options": {k: v for k, v in self.options.items() if k in ("depth", "per_height")},
        }
        return write_text(path, json.dumps(_encode(d), indent=1) + "\n")

    @classmethod
    def load(cls, path: str | Any) -> FitResult:
        """Read a result written by :meth:`save`.

        Parameters
        ----------
        path : str or os.PathLike
            A file written by :meth:`save`.

        Returns
        -------
        FitResult

        Raises
        ------
        ValueError
            The file is not a saved FitResult (the message names the path).
        """
        import json
        from pathlib import Path

        p = Path(path)
        try:
            d = _decode(json.loads(p.read_text(encoding="utf-8")))
        except (OSError, ValueError) as exc:
            raise ValueError(f"path={str(p)!r} is not a readable FitResult JSON: {exc}") from None
        if not isinstance(d, dict) or d.get("format") != "pdlsym.FitResult":
            raise ValueError(f"path={str(p)!r} is not a saved FitResult (no format tag)")
        q = d["space"]
        sp = _Space(
            tuple(q["names"]), tuple(q["free"]), dict(q["fixed"]), frozenset(q["log"]),
            dict(q["lower"]), dict(q["upper"]), q["family"], int(q["terms"]),
        )  # fmt: skip
        th = np.asarray(d["theta"], dtype=float)
        arr = {k: np.asarray(d[k], dtype=float) for k in ("t", "y", "fitted", "residuals")}
        st = d["statistics"]
        return cls(
            kind=d["kind"], family=d["kernel"], unit=d["unit"], names=tuple(d["correlation"]["names"]),
            params=d["params"], stderr=d["stderr"], fixed=d["fixed"],
            intervals={k: (v[0], v[1]) for k, v in d["intervals"].items()},
            level=d["level"], interval=d["interval"],
            covariance=np.asarray(d["covariance"], dtype=float).reshape(len(th), len(th)),
            correlation=np.asarray(d["correlation"]["matrix"], dtype=float).reshape(len(th), len(th)),
            rms=d["rms_residual"], dof=d["dof"], nfev=d["nfev"], starts=d["starts"],
            loss=d["loss"], warnings=list(d["warnings"]), kernel=sp.kernel(sp.natural(th)[0]),
            bulk=d["bulk"], unit_factor=d["unit_factor"], success=d["success"],
            message=d["message"], chisqr=st["chisqr"], redchi=st["redchi"], aic=st["aic"],
            bic=st["bic"], rsquared=st["rsquared"], weighted=d["weighted"], space=sp, theta=th,
            cov_theta=np.asarray(d["cov_theta"], dtype=float).reshape(len(th), len(th)),
            options=dict(d.get("options", {})), **arr,
        )  # fmt: skip

    @property
    def E0(self) -> float | None:
        """Fitted or fixed E0 in Pa (None for a dimensionless curve)."""
        return self.params.get("E0", self.fixed.get("E0"))

    def summary(self, min_correl: float = 0.1) -> str:
        """Human-readable report: the parameter table (estimate, standard error, interval,
        with units), the correlations above ``min_correl`` in magnitude, the fit statistics
        and the warnings.

        Parameters
        ----------
        min_correl : float
            Correlations of at most this magnitude are not listed (lmfit's default 0.1).

        Returns
        -------
        str
        """
        lines = [
            f"pdlsym fit: {self.family} kernel to a {self.kind} curve ({self.y.size} points, "
            f"y in {self.unit}); rms residual {self.rms:.4g} {self.unit}, loss {self.loss}"
            + (f"\nthe kernel relaxes the shear modulus; {self.bulk}" if self.bulk else ""),
            f"{'parameter':<14}{'estimate':>14}{'std. error':>14}   "
            f"{int(round(self.level * 100))} % interval ({self.interval})",
        ]
        lines += _parameter_rows(
            self.names, self.params, self.stderr, self.intervals, self.fixed, 14
        )
        pairs = [
            f"{a} - {b}: {self.correlation[i, j]:+.3f}"
            for i, a in enumerate(self.names)
            for j, b in enumerate(self.names)
            if j > i and abs(self.correlation[i, j]) > min_correl
        ]
        if pairs:
            lines.append(f"correlations above {min_correl:g}: " + "; ".join(pairs))
        chi = "weighted by 1/sigma" if self.weighted else f"in {self.unit}^2"
        lines.append(
            f"fit statistics: success {self.success} ({self.message}); {self.nfev} function "
            f"evaluations from {self.starts} start(s); {self.ndata} points, {self.nvarys} "
            f"parameters; chi-square {self.chisqr:.6g} ({chi}), reduced {self.redchi:.6g}; "
            f"AIC {self.aic:.6g}, BIC {self.bic:.6g}; R^2 {self.rsquared:.8g}"
        )
        lines += [f"warning: {w}" for w in self.warnings]
        return "\n".join(lines)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (floats and lists only)."""
        return {
            "kind": self.kind,
            "kernel": self.family,
            "bulk": self.bulk,
            "unit": self.unit,
            "unit_factor": self.unit_factor,
            "params": self.params,
            "stderr": self.stderr,
            "fixed": self.fixed,
            "intervals": {k: list(v) for k, v in self.intervals.items()},
            "level": self.level,
            "interval": self.interval,
            "correlation": {"names": list(self.names), "matrix": self.correlation.tolist()},
            "rms_residual": self.rms,
            "dof": self.dof,
            "nfev": self.nfev,
            "loss": self.loss,
            "warnings": self.warnings,
            "success": self.success,
            "message": self.message,
            "statistics": {
                "ndata": self.ndata,
                "nvarys": self.nvarys,
                "chisqr": self.chisqr,
                "redchi": self.redchi,
                "aic": self.aic,
                "bic": self.bic,
                "rsquared": self.rsquared,
                "weighted": self.weighted,
            },  # fmt: skip
        }

    def plot(self, path: str | None = None, ax=None):
        """Data, fit and residuals against log time; saved to ``path`` (atomically) if given.

        Parameters
        ----------
        path : str, optional
            File to save (format from the suffix); without it a pyplot figure is made.
        ax : pair of matplotlib Axes, optional
            The data and residual axes to draw into.

        Returns
        -------
        matplotlib.figure.Figure
        """
        if ax is None:
            fig = new_figure(figsize=(6.4, 5.2), pyplot=path is None)
            a1, a2 = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [3, 1]})
        else:
            a1, a2 = ax
            fig = a1.figure
        pos = self.t > 0
        a1.semilogx(self.t[pos], self.y[pos], "o", ms=3, color=PALETTE[0], label="data")
        a1.semilogx(
            self.t[pos], self.fitted[pos], "-", color=PALETTE[1], label=f"{self.family} fit"
        )
        a1.set_ylabel(f"{self.kind} ({self.unit})")
        txt = ", ".join(f"{n} = {self.params[n]:.3g}" for n in self.names[:4])
        a1.set_title(txt, fontsize=9)
        a1.legend()
        a2.semilogx(self.t[pos], self.residuals[pos], ".", ms=3, color=PALETTE[0])
        a2.axhline(0.0, color="k", lw=0.5)
        a2.set_xlabel("angular frequency ω (rad/s)" if self.kind in FREQUENCY_KINDS else "t (s)")
        a2.set_ylabel(f"residual ({self.unit})")
        fig.tight_layout()
        if path is not None:
            save_figure(fig, path)
        return fig


def _encode(obj: Any) -> Any:
    """JSON-ready ``obj``: arrays as lists, non-finite floats as "inf", "-inf", "nan"."""
    if isinstance(obj, bool | np.bool_):
        return bool(obj)
    if isinstance(obj, float | np.floating):
        x = float(obj)
        return x if math.isfinite(x) else ("nan" if math.isnan(x) else ("inf" if x > 0 else "-inf"))
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.ndarray):
        return _encode(obj.tolist())
    if isinstance(obj, dict):
        return {str(k): _encode(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_encode(v) for v in obj]
    return obj


def _decode(obj: Any) -> Any:
    """Inverse of :func:`_encode` for the non-finite floats."""
    if isinstance(obj, str) and obj in ("inf", "-inf", "nan"):
        return float(obj)
    if isinstance(obj, dict):
        return {k: _decode(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_decode(v) for v in obj]
    return obj


def _parameter_rows(names, params, stderr, intervals, fixed, width: int) -> list[str]:
    """The summaries' parameter table: name [unit], estimate, standard error, interval; the
    fixed ones after ("E0[1]": a per-curve parameter of a global fit, the unit of E0)."""
    unit = {"tau": "s", "E0": "Pa"}
    rows = []
    for n in names:
        base = n.split("[")[0]
        u = unit.get(base, unit.get(base.rstrip("0123456789"), ""))
        lo, hi = intervals[n]
        rows.append(
            f"{n + (f' [{u}]' if u else ''):<{width}}{params[n]:>14.6g}{stderr[n]:>14.3g}"
            f"   [{lo:.6g}, {hi:.6g}]"
        )
    rows += [f"{n:<{width}}{v:>14.6g}{'(fixed)':>14}" for n, v in fixed.items()]
    return rows


# --------------------------------------------------------------------------- data checks


def _check_curve(
    t: ArrayLike, y: ArrayLike, n_free: int, xname: str = "t"
) -> tuple[np.ndarray, np.ndarray]:
    """(t, y) checked: 1-D, finite, equal lengths, enough points, t >= 0 strictly increasing;
    ``xname="omega"``: angular frequencies (rad/s, > 0) passed as ``t``."""
    if xname == "omega":
        w = _v.real_array("omega", t)
        if w.ndim == 1 and w.size and np.all(np.isfinite(w)) and not np.all(w > 0):
            i = int(np.nonzero(~(w > 0))[0][0])
            raise ValueError(f"omega[{i}]={float(w[i])!r} rad/s is out of range: need omega > 0")
    out = []
    for name, v in ((xname, t), ("y", y)):
        a = _v.real_array(name, v)  # None, strings, bools, complex, dates: refused by name
        if a.ndim != 1:
            raise ValueError(f"{name} has shape {a.shape}: need a 1-D sequence")
        bad = np.nonzero(~np.isfinite(a))[0]
        if bad.size:
            raise ValueError(
                f"{name}[{bad[0]}]={float(a[bad[0]])!r} is out of range: need finite values (NaN or inf "
                f"at {bad.size} point(s))"
            )
        out.append(a)
    T, Y = out
    x, u = xname, "rad/s" if xname == "omega" else "s"
    if T.size != Y.size:
        raise ValueError(f"{x} has {T.size} points but y has {Y.size}: need equal lengths")
    need = n_free + 2
    if T.size < need:
        raise ValueError(
            f"len({x})={T.size} is too few points: need at least {need} for {n_free} free "
            "parameters (n - p >= 2 degrees of freedom)"
        )
    if T[0] < 0:
        raise ValueError(f"{x}[0]={float(T[0])!r} {u} is out of range: need {x} >= 0")
    d = np.nonzero(np.diff(T) <= 0)[0]
    if d.size:
        i = int(d[0]) + 1
        raise ValueError(
            f"{x}[{i}]={float(T[i])!r} {u} is not after {x}[{i - 1}]={float(T[i - 1])!r} {u}: "
            "need strictly increasing values"
        )
    if not np.any(T > 0):
        raise ValueError(f"{x} has no value > 0: need a curve over time")
    return T, Y


# --------------------------------------------------------------------------- the fit

#: pint's spelling of the units of :data:`UNITS` where it differs
_PINT = {"1": "dimensionless", "\u00b5m": "um", "\u03bcm": "um"}


def _quantity_unit(kind: str, y: Any) -> str:
    """The SI unit of :data:`UNITS` [kind] that the quantity ``y`` converts to."""
    si = [u for u in UNITS[kind] if UNITS[kind][u] == 1.0]
    for u in si:
        try:
            y.to(_PINT.get(u, u))
        except Exception:  # pint's DimensionalityError, or a duck type's error
            continue
        return u
    raise _v.ParameterError(
        f"y={_v._show(y)} has units {y.units} that do not fit kind={kind!r}: need a quantity "
        f"in one of {', '.join(UNITS[kind])}"
    )


def fit_kernel(
    t: ArrayLike,
    y: ArrayLike,
    kind: str = "relaxation",
    kernel: str = "rabotnov",
    *,
    unit: str | None = None,
    terms: int = 3,
    model: Any = None,
    load: Load | None = None,
    tooth: Any = None,
    force: Any = None,
    depth: float = 0.0,
    sigma: ArrayLike | None = None,
    loss: str = "linear",
    f_scale: float | None = None,
    starts: int = 3,
    interval: str = "wald",
    level: float = 0.95,
    n_boot: int = 200,
    seed: int = 0,
    warn: bool = True,
    max_nfev: int = 200,
    **fixed: float,
) -> FitResult:
    """Least-squares fit of kernel parameters to a measured curve, with uncertainties.

    Parameters
    ----------
    t, y : array_like
        Times in s (strictly increasing, >= 0) and the measured values in ``unit``.
    kind : {"relaxation", "creep", "force-relaxation", "tooth-creep", "storage-modulus", \
"loss-modulus", "loss-factor"}
        What y is (see the module docstring); for the frequency kinds ``t`` holds the angular
        frequencies omega (rad/s, > 0, increasing).  ``"tooth-creep"``: the horizontal displacement
        (m, mm or um) at ``depth`` (m below the crest) of a whole tooth (``tooth``, a
        :class:`pdlsym.Tooth`) under ``force`` (a :class:`pdlsym.CrownForce`); E0 is fitted
        with the kernel, the geometry is the tooth's.
    kernel : {"rabotnov", "prony"}
        Rabotnov: ``gamma``, ``tau`` (s), ``relaxed_ratio``; Prony: ``g1..gN``, ``tau1..tauN``
        (``terms`` = N).  ``E0`` (Pa) is fitted too when y has units (Pa, 1/Pa, N, N/m).
    unit : str, optional
        relaxation, storage-modulus, loss-modulus: "1" (over E0, default), "Pa", "kPa", "MPa";
        loss-factor: "1"; creep: "1" (E0 J(t), default),
        "1/Pa", "1/kPa", "1/MPa"; force-relaxation (required): "N" (per unit height x h) or
        "N/m" (per unit height, as :meth:`pdlsym.Model.reaction_force`); tooth-creep: "m" (default), "mm", "um".  The parameters come out in SI units
        (tau in s, E0 in Pa); the curves of the result (``y``, ``fitted``, ``residuals``,
        ``rms``) stay in ``unit``, the unit they are labelled with.
    terms : int
        Prony terms N, 1 <= terms <= 12.
    model, load
        force-relaxation: the ligament (:class:`pdlsym.Model`, default ``Model.paper()``;
        its kernel and E0 are replaced by the fitted ones) and the prescribed root
        displacement u0(t) (a :class:`pdlsym.Load`, required).  relaxation, creep and the
        frequency kinds: a model with a ``bulk_kernel`` for a shear kernel's fit (module
        docstring).
    tooth, force, depth
        tooth-creep only: the :class:`pdlsym.Tooth`, the :class:`pdlsym.CrownForce` and the
        depth (m below the crest) where the displacement was measured.
    sigma : array_like or float, optional
        Standard deviation of each point (weights 1/sigma); the covariance is scaled by the
        residual variance anyway (like ``curve_fit(absolute_sigma=False)``).
    loss, f_scale
        :func:`scipy.optimize.least_squares` loss ("linear", "soft_l1", "huber", "cauchy",
        "arctan"); for a robust loss ``f_scale`` defaults to 1.4826 x the median absolute
        residual of a first linear fit.  The covariance is then the Gauss-Newton one at the
        robust optimum (approximate).
    starts : int
        Number of best points of the log start grid from which the optimiser runs.
    interval : {"wald", "profile", "bootstrap"}
        Interval method.
    level : float
        Coverage of the intervals, 0 < level < 1 (default 0.95).
    n_boot, seed : int
        Bootstrap resamples and their seed (``interval="bootstrap"``).
    warn : bool
        Issue :class:`IdentifiabilityWarning` (they are listed in ``.warnings`` anyway).
    max_nfev : int
        Function evaluations allowed per optimiser start (a start that stops there is
        warned about and makes ``success`` False when it is the best).
    **fixed
        Parameters held at given values, e.g. ``relaxed_ratio=0.0`` or ``E0=680e3``.

    Returns
    -------
    FitResult

    Raises
    ------
    ValueError
        An invalid option or curve (named, with its value and the valid choices or range).

    Examples
    --------
    >>> import numpy as np
    >>> from pdlsym import Rabotnov, fit_kernel
    >>> t = np.geomspace(1.0, 5 * 3600.0, 40)
    >>> res = fit_kernel(t, Rabotnov(0.3, 550.0).relaxation(t), relaxed_ratio=0.0)
    >>> round(res.params["gamma"], 3), round(res.params["tau"])
    (0.3, 550)
    """
    if kind not in KINDS:
        raise ValueError(f"kind={kind!r} is invalid: need one of {', '.join(KINDS)}")
    if kernel not in KERNELS:
        raise ValueError(f"kernel={kernel!r} is invalid: need one of {', '.join(KERNELS)}")
    if loss not in LOSSES:
        raise ValueError(f"loss={loss!r} is invalid: need one of {', '.join(LOSSES)}")
    if interval not in INTERVALS:
        raise ValueError(f"interval={interval!r} is invalid: need one of {', '.join(INTERVALS)}")
    level = _v.real("level", level)
    if not 0.0 < level < 1.0:
        raise ValueError(f"level={level!r} is out of range: need 0 < level < 1")
    if isinstance(terms, bool) or not isinstance(terms, int | np.integer) or not 1 <= terms <= 12:
        raise ValueError(f"terms={terms!r} is out of range: need an integer 1 <= terms <= 12")
    if isinstance(starts, bool) or not isinstance(starts, int | np.integer) or starts < 1:
        raise ValueError(f"starts={starts!r} is out of range: need an integer >= 1")
    if isinstance(max_nfev, bool) or not isinstance(max_nfev, int | np.integer) or max_nfev < 1:
        raise ValueError(f"max_nfev={max_nfev!r} is out of range: need an integer >= 1")
    units = UNITS[kind]
    unit_in = None if unit is None and not _v.is_quantity(y) else unit
    freq = kind in FREQUENCY_KINDS
    # numbers with units (pint): converted here, never stripped by np.asarray
    t = _v.magnitude("omega" if freq else "t", t, "rad/s" if freq else "s")
    if _v.is_quantity(y):
        unit = _quantity_unit(kind, y) if unit is None else unit
        if unit in units:
            y = _v.magnitude("y", y, _PINT.get(unit, unit))
            if sigma is not None:
                sigma = _v.magnitude("sigma", sigma, _PINT.get(unit, unit))
    unit = next(iter(units)) if unit is None else unit
    if unit not in units:
        raise ValueError(
            f"unit={unit!r} is invalid for kind={kind!r}: need one of {', '.join(units)}"
        )
    has_scale = unit != "1"
    opts: dict[str, Any] = {}
    if kind == "force-relaxation":
        from .model import Model

        model = Model.paper() if model is None else model
        if not isinstance(model, Model):
            raise ValueError(f"model={model!r} is invalid: need a pdlsym.Model")
        if not isinstance(load, Load):
            raise ValueError(
                f"load={load!r} is invalid: force-relaxation needs the prescribed root "
                "displacement u0(t) in m, e.g. load=pdlsym.Step(2.4e-7)"
            )
        if unit_in is None and not _v.is_quantity(y):
            raise ValueError(
                "unit=None is ambiguous for kind='force-relaxation': need unit='N/m' (per "
                "unit root height, what Model.reaction_force returns) or unit='N' (per unit "
                "height x h, the report's 1 N load); the two differ by the factor h in E0"
            )
        opts = {
            "model": model,
            "load": load,
            "per_height": unit in _units.UNITS["force per length"],
        }
    elif kind == "tooth-creep":
        from .tooth import CrownForce, Tooth

        if not isinstance(tooth, Tooth):
            raise ValueError(f"tooth={tooth!r} is invalid: tooth-creep needs a pdlsym.Tooth")
        if not isinstance(force, CrownForce):
            raise ValueError(
                f"force={force!r} is invalid: tooth-creep needs a pdlsym.CrownForce (N)"
            )
        depth = _v.real("depth", depth)
        opts = {"tooth": tooth, "force": force, "depth": depth}
    elif model is not None and kind in ("relaxation", "creep", *FREQUENCY_KINDS):
        from .model import Model

        if not isinstance(model, Model) or model.bulk_kernel is None:
            raise ValueError(
                f"model={model!r} is invalid for kind={kind!r}: a material curve takes a model "
                "only for its bulk response, Model(nu=nu0, bulk_kernel=...) (its kernel is "
                "the fitted shear kernel)"
            )
        opts = {"model": model}
    if kind != "force-relaxation" and load is not None:
        raise ValueError(f"load is given for kind={kind!r}: it is for force-relaxation")
    if kind == "tooth-creep" and model is not None:
        raise ValueError("model is given for kind='tooth-creep': the tooth's model is used")
    if kind != "tooth-creep" and (tooth is not None or force is not None):
        raise ValueError(f"tooth/force are given for kind={kind!r}: they are for tooth-creep")

    T0, _ = _check_curve(t, y, 1, "omega" if freq else "t")
    # the kernel's time scales: the times, or 1/omega of a frequency curve
    scale_t = np.sort(1.0 / T0) if freq else T0
    space = _space(kernel, int(terms), has_scale, fixed, scale_t)
    T, Y = _check_curve(t, y, len(space.free), "omega" if freq else "t")
    Y = Y * units[unit]
    if sigma is None:
        # equal weights, scaled by the data: a compliance in 1/Pa or a displacement in m is
        # ~1e-6, and unscaled residuals would meet the optimiser's tolerances at the start
        # (a constant weight changes neither the estimates nor the covariance)
        W = np.full_like(Y, 1.0 / max(float(np.max(np.abs(Y))), 1e-300))
    else:
        s = _v.real_array("sigma", sigma)
        if s.ndim > 1 or (s.ndim == 1 and s.shape != Y.shape):
            raise ValueError(
                f"sigma has shape {s.shape}: need a number or shape {Y.shape} (one standard "
                f"deviation per point of y)"
            )
        s = np.broadcast_to(s, Y.shape)
        if not np.all(np.isfinite(s)) or np.any(s <= 0):
            raise ValueError("sigma is out of range: need finite standard deviations > 0")
        W = 1.0 / (s * units[unit])

    lo, hi = space.theta_bounds()

    def predict(theta: NDArray[np.float64]) -> NDArray[np.float64]:
        nat = space.natural(theta)
        ks = [space.kernel(row) for row in nat]
        return forward(kind, ks, [space.scale(row) for row in nat], T, **opts)

    fitter = _Fitter(predict, Y, W, lo, hi)
    theta0s = _starts(
        space, scale_t, Y, W, predict, int(starts), inverse=kind in INVERSE_SCALE, kind=kind
    )
    if loss != "linear" and f_scale is None:
        first = fitter.solve(theta0s[0], "linear", 1.0)
        r = first.fun
        f_scale = max(
            1.4826 * float(np.median(np.abs(r - np.median(r)))), 1e-12 * np.max(np.abs(Y * W))
        )
    fs = 1.0 if f_scale is None else _v.real("f_scale", f_scale)
    best = None
    nfev = 0
    stopped: list[str] = []
    for k, th0 in enumerate(theta0s):
        res = fitter.solve(th0, loss, fs, max_nfev=max_nfev)
        nfev += res.nfev
        if res.status == 0:
            stopped.append(
                f"start {k + 1} of {len(theta0s)} stopped at max_nfev={max_nfev} function "
                f"evaluations before converging (cost {res.cost:.4g}): raise max_nfev"
            )
        if best is None or res.cost < best.cost:
            best = res
    if best is None:  # pragma: no cover - _starts gives at least one start
        raise RuntimeError("fit_kernel: no starting point")
    theta = best.x
    res = _result(
        space,
        fitter,
        theta,
        kind,
        unit,
        units[unit],
        T,
        Y,
        W,
        loss,
        fs,
        interval,
        level,
        n_boot,
        seed,
        warn,
        nfev,
        len(theta0s),
        best=best,
        stopped=stopped,
        weighted=sigma is not None,
        options=opts,
    )
    res.bulk = _bulk_text(kind, opts)
    return res


class _Fitter:
    """Residuals (model - y)/sigma and their Jacobian by central differences, every
    perturbed parameter set evaluated in one batch (one call of the core for all kernels)."""

    def __init__(self, predict, Y, W, lo, hi) -> None:
        self.predict, self.Y, self.W, self.lo, self.hi = predict, Y, W, lo, hi

    def fun(self, theta, mask=None, base=None):
        th = self._full(theta, mask, base)
        return (self.predict(th[None, :])[0] - self.Y) * self.W

    def _full(self, theta, mask, base):
        if mask is None:
            return np.asarray(theta, dtype=float)
        th = base.copy()
        th[mask] = theta
        return th

    def jac(self, theta, mask=None, base=None):
        th = self._full(theta, mask, base)
        idx = np.arange(th.size) if mask is None else np.nonzero(mask)[0]
        h = 1e-5 * np.maximum(1.0, np.abs(th[idx]))
        pts = np.repeat(th[None, :], 2 * idx.size, axis=0)
        up = np.minimum(th[idx] + h, self.hi[idx])
        dn = np.maximum(th[idx] - h, self.lo[idx])
        k = np.arange(idx.size)
        pts[2 * k, idx] = up
        pts[2 * k + 1, idx] = dn
        vals = self.predict(pts) * self.W
        return ((vals[0::2] - vals[1::2]) / (up - dn)[:, None]).T

    def solve(self, theta0, loss, f_scale, mask=None, base=None, tol=None, max_nfev=200):
        from scipy import optimize  # imported when used: `pdlsym fit --help` stays fast

        lo = self.lo if mask is None else self.lo[mask]
        hi = self.hi if mask is None else self.hi[mask]
        x0 = np.clip(theta0 if mask is None else theta0[mask], lo, hi)
        return optimize.least_squares(
            self.fun,
            x0,
            jac=self.jac,
            bounds=(lo, hi),
            loss=loss,
            f_scale=f_scale,
            x_scale="jac",
            kwargs={"mask": mask, "base": base},
            max_nfev=max_nfev,
            # tight tolerances: a noise-free curve gives its parameters back to ~1e-7 even
            # with one on its bound (relaxed_ratio = 0); 1e-8 stopped at ~1e-5
            ftol=tol or TOLERANCE,
            xtol=tol or TOLERANCE,
            gtol=tol or TOLERANCE,
        )


def _sign_message(kind: str, Y) -> str:
    """Why a curve of the opposite sign to every model curve is refused."""
    where = f"y has the opposite sign of every {kind} curve of the model (mean {np.mean(Y):.4g})"
    if kind == "force-relaxation":
        return (
            f"{where}: fit_kernel fits the force applied to the root, -F_x; "
            "Model.reaction_force is the ligament's force on the root (F_x < 0 for a root "
            "pushed in +x): pass y = -model.reaction_force(t, load) with unit='N/m' (or x h "
            "with unit='N')"
        )
    if kind == "tooth-creep":
        return f"{where}: the displacement must be along the crown force (check the force's sign)"
    return f"{where}: need the measured {kind} curve with its physical sign (positive)"


def _starts(
    space: _Space, T, Y, W, predict, n: int, inverse: bool = False, kind: str = ""
) -> list[NDArray[np.float64]]:
    """The n best points of a log grid of starting values (scale set by linear least squares)."""
    tpos = T[T > 0]
    t_lo, t_hi = float(tpos.min()), float(T.max())
    grids: dict[str, list[float]] = {}
    if space.family == "rabotnov":
        grids = {
            "gamma": [0.2, 0.4, 0.7, 1.0],
            "tau": list(np.geomspace(t_lo, t_hi, 7)),
            "relaxed_ratio": [0.02, 0.3, 0.6],
        }
        free = [nm for nm in space.free if nm != "E0"]
        rows: list[list[float]] = [[]]
        for nm in free:
            rows = [r + [v] for r in rows for v in grids[nm]]
        cands = [dict(zip(free, r, strict=True)) for r in rows]
    else:
        N = space.terms
        cands = []
        for shift in np.linspace(-0.5, 0.5, 5):
            taus = np.geomspace(t_lo, t_hi, N) * 10.0 ** (
                shift * math.log10(t_hi / t_lo) / max(N, 2)
            )
            for gsum in (0.5, 0.9):
                c = {f"tau{i + 1}": float(taus[i]) for i in range(N)}
                c |= {f"g{i + 1}": gsum / N for i in range(N)}
                cands.append({k: v for k, v in c.items() if k in space.free})
    scale_free = "E0" in space.free
    thetas = []
    for c in cands:
        nat = dict(c)
        if scale_free:
            nat["E0"] = 1.0
        thetas.append(space.to_theta({**{k: space.fixed.get(k, 1.0) for k in space.names}, **nat}))
    TH = np.array(thetas)
    lo, hi = space.theta_bounds()
    TH = np.clip(TH, lo, hi)
    M = predict(TH) * W  # (C, n)
    yw = Y * W
    proj = M @ yw
    if not np.any(proj[np.isfinite(proj)] > 0):
        raise ValueError(_sign_message(kind, Y))
    if scale_free:
        j = space.free.index("E0")
        a = (M @ yw) / np.maximum(np.einsum("ij,ij->i", M, M), 1e-300)
        a = np.where(a > 0, a, 1.0)
        # y is proportional to E0 (relaxation, force) or to 1/E0 (creep): the best factor a
        # of the curve at E0 = 1 gives E0 = a resp. 1/a
        TH[:, j] = np.clip(-np.log(a) if inverse else np.log(a), lo[j], hi[j])
        M = M * a[:, None]
    ssr = np.einsum("ij,ij->i", M - yw, M - yw)
    order = np.argsort(np.where(np.isfinite(ssr), ssr, np.inf))
    return [TH[i] for i in order[:n]]


def _result(
    space,
    fitter,
    theta,
    kind,
    unit,
    factor,
    T,
    Y,
    W,
    loss,
    fs,
    interval,
    level,
    n_boot,
    seed,
    warn,
    nfev,
    nstarts,
    *,
    best=None,
    stopped=(),
    weighted=False,
    options=None,
) -> FitResult:
    from scipy import stats

    r = fitter.fun(theta)
    n, P = Y.size, theta.size
    dof = n - P
    ssr = float(r @ r)
    s2 = ssr / dof
    J = fitter.jac(theta)
    _, S, Vt = np.linalg.svd(J, full_matrices=False)
    notes: list[str] = []
    tol = S[0] * max(J.shape) * np.finfo(float).eps * 1e3 if S.size else 0.0
    if S.size and S[-1] <= tol:
        notes.append(
            "the Jacobian is singular: some parameter combination does not change the curve "
            f"(singular values {S[0]:.3g} ... {S[-1]:.3g}); fix a parameter"
        )
        Sinv = np.where(S > tol, 1.0 / np.where(S > tol, S, 1.0) ** 2, np.inf)
    else:
        Sinv = 1.0 / S**2
    with np.errstate(invalid="ignore"):
        cov_th = (Vt.T * Sinv) @ Vt * s2
    nat = space.natural(theta)[0]
    natd = dict(zip(space.names, nat, strict=True))
    d = np.array([natd[nm] if nm in space.log else 1.0 for nm in space.free])
    cov = cov_th * np.outer(d, d)
    se_th = np.sqrt(np.abs(np.diag(cov_th)))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.sqrt(np.outer(np.diag(cov), np.diag(cov)))
    free = list(space.free)
    params = {nm: float(natd[nm]) for nm in free}
    stderr = {nm: float(math.sqrt(abs(cov[i, i]))) for i, nm in enumerate(free)}

    if interval == "wald":
        q = float(stats.t.ppf(0.5 + level / 2, dof))
        ivs = {}
        for i, nm in enumerate(free):
            a, b = theta[i] - q * se_th[i], theta[i] + q * se_th[i]
            a, b = max(a, fitter.lo[i]), min(b, fitter.hi[i])
            ivs[nm] = (math.exp(a), math.exp(b)) if nm in space.log else (a, b)
    elif interval == "profile":
        ivs, failed = _profile(space, fitter, theta, ssr, dof, level, se_th, loss, fs)
        notes += failed
    else:
        ivs = _bootstrap(space, fitter, theta, r, W, n_boot, seed, level, loss, fs)

    ks = space.kernel(nat)
    fitted = fitter.predict(theta[None, :])[0]
    notes += _identifiability(space, theta, natd, free, corr, stderr, fitter, T, kind)
    notes += list(stopped)
    notes += _extrapolated_E0(space, ks, natd, T, kind)
    # lmfit's statistics: chi-square of the weighted residuals (1/sigma), or of the
    # residuals in the unit of y without sigma
    res_u = (Y - fitted) / factor
    w_u = W * factor if weighted else np.ones_like(Y)
    chisqr = float(np.sum((res_u * w_u) ** 2))
    yu = Y / factor
    sst = float(np.sum((w_u * (yu - np.mean(yu))) ** 2))
    with np.errstate(divide="ignore"):
        nll = n * math.log(chisqr / n) if chisqr > 0 else -math.inf
    success = bool(best.success) and best.status != 0 if best is not None else True
    # Prony: report the terms sorted by relaxation time (the labels are arbitrary)
    if space.family == "prony":
        params, stderr, ivs, corr, cov, free = _sort_prony(space, params, stderr, ivs, corr, cov)
    if warn:
        for msg in notes:
            warnings.warn(msg, IdentifiabilityWarning, stacklevel=3)
    return FitResult(
        kind=kind,
        family=space.family,
        unit=unit,
        unit_factor=factor,
        names=tuple(free),
        params=params,
        stderr=stderr,
        fixed=dict(space.fixed),
        intervals={k: (float(a), float(b)) for k, (a, b) in ivs.items()},
        level=level,
        interval=interval,
        covariance=cov,
        correlation=corr,
        t=T,
        y=Y / factor,  # in the unit the data were given in (the fit itself runs in SI)
        fitted=fitted / factor,
        residuals=(Y - fitted) / factor,
        rms=float(np.sqrt(np.mean((Y - fitted) ** 2))) / factor,
        dof=dof,
        nfev=nfev,
        starts=nstarts,
        loss=loss,
        warnings=notes,
        kernel=ks,
        success=success,
        message="" if best is None else str(best.message),
        chisqr=chisqr,
        redchi=chisqr / dof,
        aic=nll + 2 * P,
        bic=nll + math.log(n) * P,
        rsquared=1.0 - chisqr / sst if sst > 0 else math.nan,
        weighted=weighted,
        space=space,
        theta=np.array(theta, dtype=float),
        cov_theta=cov_th,
        options=dict(options or {}),
    )


#: fraction of the relaxation before the first data time above which E0 (the instantaneous,
#: t = 0+ modulus) is reported as an extrapolation
EXTRAPOLATION_LIMIT = 0.05


def _extrapolated_E0(space, kernel, natd, T, kind) -> list[str]:
    """A note when E0 is the fitted kernel's extrapolation to t = 0+ (omega -> inf) beyond
    the data: the kernel has relaxed more than EXTRAPOLATION_LIMIT by the first time."""
    if "E0" not in space.free:
        return []
    if kind in FREQUENCY_KINDS:
        w = float(T.max())
        left = 1.0 - float(forward("storage-modulus", [kernel], [1.0], np.array([w]))[0, 0])
        where = f"the highest frequency omega = {w:.4g} rad/s"
    else:
        if T[0] == 0.0:
            return []
        t1 = float(T[0])
        left = 1.0 - float(np.asarray(kernel.relaxation(t1)))
        where = f"the first time t = {t1:.4g} s"
    if left <= EXTRAPOLATION_LIMIT:
        return []
    return [
        f"E0={natd['E0']:.6g} Pa is an extrapolation to t = 0+: the fitted kernel has relaxed "
        f"{left:.0%} by {where}, so E0 and its interval rest on the kernel's form before "
        "the data (earlier data, or fix E0)"
    ]


def _bulk_text(kind: str, opts: dict[str, Any]) -> str | None:
    """How the bulk modulus relaxes in the fitted model (None: one kernel)."""
    m = opts["tooth"].model if kind == "tooth-creep" else opts.get("model")
    if m is None or m.bulk_kernel is None:
        return None
    return f"the bulk modulus relaxes with {m.bulk_kernel!r} (nu0 = {m.nu:g}, instantaneous)"


def _profile(space, fitter, theta, ssr, dof, level, se_th, loss, fs, only=None):
    """Profile-likelihood interval of every parameter: the theta_i where the SSR with the
    others refitted reaches SSR_min (1 + F_{level}(1, n-p)/(n-p)).

    An end that cannot be bracketed is reported, not raised: where the profile stays below
    the level up to the search box, 0 or inf for a positive scale (tau, E0) and the domain's
    limit for gamma, relaxed_ratio and g_i; nan where the root search fails (the refits land in different minima); the notes name the
    parameter and the reason."""
    from scipy import stats

    target = ssr * (1.0 + float(stats.f.ppf(level, 1, dof)) / dof)
    out = {}
    notes: list[str] = []
    P = theta.size
    for i, nm in enumerate(space.free):
        if only is not None and nm not in only:
            continue
        mask = np.ones(P, dtype=bool)
        mask[i] = False
        warm = {"th": theta.copy()}

        def excess(v, i=i, mask=mask, warm=warm):
            base = warm["th"].copy()
            base[i] = v
            if P == 1:
                rr = fitter.fun(base)
            else:
                res = fitter.solve(base, "linear", fs, mask=mask, base=base, tol=REFIT_TOLERANCE)
                base[mask] = res.x
                rr = res.fun
                warm["th"] = base
            return float(rr @ rr) - target

        ends = []
        for sgn in (-1.0, 1.0):
            bound = fitter.lo[i] if sgn < 0 else fitter.hi[i]
            step = se_th[i] if np.isfinite(se_th[i]) and se_th[i] > 0 else 0.1
            a, end, why = theta[i], None, ""
            warm["th"] = theta.copy()
            for _ in range(12):
                b = theta[i] + sgn * step
                if (b - bound) * sgn >= 0:
                    b = bound
                fb = excess(b)
                if not math.isfinite(fb):
                    why = f"the refit at {nm} = {_natural1(space, nm, b):.6g} is not finite"
                    end = math.nan
                    break
                if fb > 0:
                    end = _root(excess, a, b, theta[i], warm, theta)
                    if end is None:  # the refits moved (another local minimum)
                        why = (
                            f"no sign change of the profile between {nm} = "
                            f"{_natural1(space, nm, a):.6g} and {_natural1(space, nm, b):.6g} "
                            "on a second look, also from the optimum: the refits reach different minima"
                        )
                        end = math.nan
                    break
                if b == bound:
                    why = (
                        f"the profile stays below the {level:.0%} level up to the bound "
                        f"{nm} = {_natural1(space, nm, bound):.6g}: the data do not bound it"
                    )
                    # a search box of a positive scale (tau, E0): unbounded; the domain's
                    # own limit (gamma <= 1, relaxed_ratio >= 0, g_i): that limit
                    end = (-math.inf if sgn < 0 else math.inf) if nm in space.log else bound
                    break
                a, step = b, step * 2.0
            if end is None:  # 12 doublings without reaching the level or the bound
                why = f"the profile does not reach the {level:.0%} level within 4096 std. errors"
                end = -math.inf if sgn < 0 else math.inf
            if why:
                side = "lower" if sgn < 0 else "upper"
                shown = f"{_natural1(space, nm, end) if math.isfinite(end) else _exp(end):.6g}"
                notes.append(f"profile interval of {nm}: its {side} end is {shown}: {why}")
            ends.append(end)
        lo_, hi_ = ends
        out[nm] = (_exp(lo_), _exp(hi_)) if nm in space.log else (lo_, hi_)
    return out, notes


def _root(excess, a: float, b: float, t0: float, warm: dict, theta) -> float | None:
    """The root of ``excess`` in [a, b] (brentq), else in [t0, b] with the refits started
    afresh from the optimum ``theta``; None if neither interval has a sign change."""
    from scipy import optimize

    for lo in (a, t0):
        try:
            return float(optimize.brentq(excess, lo, b, xtol=1e-6 * max(1.0, abs(b))))
        except ValueError:  # f(lo) and f(b) of one sign: the warm-started refits moved
            warm["th"] = theta.copy()
    return None


def _exp(x: float) -> float:
    """exp that maps -inf to 0, inf to inf and nan to nan."""
    return math.exp(x) if math.isfinite(x) else (0.0 if x == -math.inf else x)


def _natural1(space: _Space, name: str, x: float) -> float:
    return math.exp(x) if name in space.log else x


def _bootstrap(space, fitter, theta, r, W, n_boot, seed, level, loss, fs):
    """Residual bootstrap (percentile intervals): refit fitted + resampled residuals."""
    if isinstance(n_boot, bool) or not isinstance(n_boot, int | np.integer) or n_boot < 20:
        raise ValueError(f"n_boot={n_boot!r} is out of range: need an integer >= 20")
    rng = np.random.default_rng(seed)
    fit0 = fitter.predict(theta[None, :])[0]
    res_w = r - r.mean()
    Y0 = fitter.Y
    draws = []
    try:
        for _ in range(int(n_boot)):
            fitter.Y = fit0 + rng.choice(res_w, size=res_w.size, replace=True) / W
            draws.append(fitter.solve(theta, loss, fs).x)
    finally:
        fitter.Y = Y0
    nat = space.natural(np.array(draws))
    a = (1 - level) / 2
    out = {}
    for nm in space.free:
        col = nat[:, space.names.index(nm)]
        out[nm] = (float(np.quantile(col, a)), float(np.quantile(col, 1 - a)))
    return out


def _identifiability(space, theta, natd, free, corr, stderr, fitter, T, kind) -> list[str]:
    notes = []
    P = len(free)
    for i in range(P):
        for j in range(i + 1, P):
            c = corr[i, j]
            if np.isfinite(c) and abs(c) > CORRELATION_LIMIT:
                notes.append(
                    f"{free[i]} and {free[j]} are strongly correlated (r = {c:+.3f}): the data "
                    "determine a combination of them, not each one; consider fixing one"
                )
    for i, nm in enumerate(free):
        span = fitter.hi[i] - fitter.lo[i]
        if min(theta[i] - fitter.lo[i], fitter.hi[i] - theta[i]) <= 1e-6 * span:
            lo_ = math.exp(fitter.lo[i]) if nm in space.log else fitter.lo[i]
            hi_ = math.exp(fitter.hi[i]) if nm in space.log else fitter.hi[i]
            notes.append(
                f"{nm}={natd[nm]:.6g} is on its bound ({lo_:.3g} <= {nm} <= {hi_:.3g}): its "
                "standard error and Wald interval are not meaningful"
            )
        elif natd[nm] != 0 and stderr[nm] > 0.5 * abs(natd[nm]):
            notes.append(
                f"{nm}={natd[nm]:.4g} has a relative standard error of "
                f"{stderr[nm] / abs(natd[nm]):.0%}: poorly determined by these data"
            )
    if space.family == "rabotnov" and "relaxed_ratio" in free:
        g, tau, rr = natd["gamma"], natd["tau"], natd["relaxed_ratio"]
        if kind == "creep" and rr > 0:
            tau = tau * rr ** (-1.0 / g)  # the creep (retardation) time of the Rabotnov solid
        freq = kind in FREQUENCY_KINDS
        t_long = 1.0 / float(T.min()) if freq else float(T.max())  # omega ~ 1/t
        left = float(Rabotnov(gamma=min(g, 1.0), tau=tau).relaxation(t_long))
        if left > PLATEAU_LIMIT:
            where = f"omega = {T.min():.4g} rad/s (t ~ 1/omega)" if freq else f"t = {t_long:.4g} s"
            notes.append(
                f"the data do not reach the relaxed plateau: {left:.0%} of the relaxing part "
                f"remains at {where}, so relaxed_ratio is an extrapolation "
                "(longer data, or fix relaxed_ratio)"
            )
    return notes


def _sort_prony(space, params, stderr, ivs, corr, cov):
    N = space.terms
    tau = [params.get(f"tau{i + 1}", space.fixed.get(f"tau{i + 1}")) for i in range(N)]
    order = np.argsort(tau, kind="stable")
    ren = {}
    for new, old in enumerate(order):
        ren[f"g{old + 1}"] = f"g{new + 1}"
        ren[f"tau{old + 1}"] = f"tau{new + 1}"
    free = [nm for nm in space.free]
    names_new = [ren.get(nm, nm) for nm in free]
    perm = sorted(range(len(free)), key=lambda k: space.names.index(names_new[k]))
    f2 = [names_new[k] for k in perm]
    return (
        {names_new[k]: params[free[k]] for k in perm},
        {names_new[k]: stderr[free[k]] for k in perm},
        {names_new[k]: ivs[free[k]] for k in perm},
        corr[np.ix_(perm, perm)],
        cov[np.ix_(perm, perm)],
        f2,
    )


# --------------------------------------------------------------------------- global fits

#: rms weighted residual (relative to each curve's scale without sigma) below which a fit
#: counts as exact: the linearity test is then not defined (0/0)
NOISE_FLOOR = 1e-9
#: the keys of one curve of :func:`fit_curves`
CURVE_KEYS = ("t", "y", "kind", "unit", "model", "load", "tooth", "force", "depth", "sigma")


@dataclass
class LinearityTest:
    """Extra-sum-of-squares F test of "one kernel explains all curves" (the global fit, H0)
    against a kernel of its own for every curve (the separate fits): the least-squares
    likelihood-ratio test for Gaussian errors of equal variance (in the weighted residuals).

    Attributes
    ----------
    F, p_value : float
        F = ((SSR_shared - SSR_separate)/df1) / (SSR_separate/df2) and P(F(df1, df2) > F).
    df1, df2 : int
        Parameters the separate fits add, and points minus the separate fits' parameters.
    ssr_shared, ssr_separate : float
        Weighted sums of squared residuals of the two models.
    alpha : float
        The level of the test.
    """

    F: float
    p_value: float
    df1: int
    df2: int
    ssr_shared: float
    ssr_separate: float
    alpha: float

    @property
    def rejected(self) -> bool:
        """Whether one kernel for all curves is rejected at ``alpha`` (False for p = nan)."""
        return bool(self.p_value < self.alpha)

    def __str__(self) -> str:
        verdict = "rejected" if self.rejected else "not rejected"
        return (
            f"linearity (one kernel for all curves vs one per curve): F({self.df1}, {self.df2}) "
            f"= {self.F:.4g}, p = {self.p_value:.3g}: {verdict} at {self.alpha:g}"
        )


@dataclass
class GlobalFitResult:
    """A kernel fitted to several curves at once (:func:`fit_curves`).

    Attributes
    ----------
    names : tuple of str
        The fitted parameters: a shared one by its name (``"tau"``), a per-curve one with
        the curve's index (``"E0[2]"``), in the order of ``covariance``.
    params, stderr, intervals : dict
        Estimates, standard errors and intervals at ``level``: Wald (in log tau and log E0)
        or, with ``interval="profile"``, profile likelihood for the shared parameters.
    level : float
        Coverage of ``intervals``.
    interval : str
        Their method, "wald" or "profile".
    covariance, correlation : ndarray (P, P)
        Of the fitted parameters.
    shared : tuple of str
        The parameters shared by all curves that have them.
    fixed : dict
        Parameters held at given values.
    curves : list of FitResult
        Every curve with the global estimates: its fitted curve and residuals (in its unit),
        its parameters with their standard errors from the global covariance; ``eval`` and
        ``eval_uncertainty`` work as for one fit.
    separate : list of FitResult
        Every curve fitted alone (the alternative of the linearity test).
    linearity : LinearityTest or None
        The test of one kernel for all curves (None if the separate fits add no parameter).
    chisqr, redchi, aic, bic : float
        Of the weighted residuals (1/sigma, or 1/max|y| of each curve without sigma).
    ndata, nvarys, dof, nfev : int
        Points, fitted parameters, ndata - nvarys, function evaluations.
    success, message : bool, str
        Of the best start of the global fit.
    warnings : list of str
        Identifiability warnings of the global fit.
    """

    names: tuple[str, ...]
    params: dict[str, float]
    stderr: dict[str, float]
    intervals: dict[str, tuple[float, float]]
    level: float
    interval: str
    covariance: NDArray[np.float64]
    correlation: NDArray[np.float64]
    shared: tuple[str, ...]
    fixed: dict[str, float]
    curves: list[FitResult]
    separate: list[FitResult]
    linearity: LinearityTest | None
    chisqr: float
    redchi: float
    aic: float
    bic: float
    ndata: int
    nvarys: int
    dof: int
    nfev: int
    success: bool
    message: str
    warnings: list[str] = field(default_factory=list)

    def summary(self) -> str:
        """Human-readable report: the parameter table, the curves, the linearity test."""
        lines = [
            f"pdlsym global fit: {len(self.curves)} curves ({self.ndata} points), shared: "
            f"{', '.join(self.shared) or 'none'}",
            f"{'parameter':<16}{'estimate':>14}{'std. error':>14}   "
            f"{int(round(self.level * 100))} % interval ({self.interval})",
        ]
        lines += _parameter_rows(
            self.names, self.params, self.stderr, self.intervals, self.fixed, 16
        )
        for i, c in enumerate(self.curves):
            lines.append(
                f"curve {i}: {c.kind}, {c.ndata} points, rms residual {c.rms:.4g} {c.unit}"
            )
        lines.append(
            f"fit statistics: success {self.success} ({self.message}); {self.nfev} function "
            f"evaluations; chi-square {self.chisqr:.6g} (weighted), reduced {self.redchi:.6g}; "
            f"AIC {self.aic:.6g}, BIC {self.bic:.6g}"
        )
        if self.linearity is not None:
            lines.append(str(self.linearity))
        lines += [f"warning: {w}" for w in self.warnings]
        return "\n".join(lines)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (floats and lists only; non-finite values as floats)."""
        lin = self.linearity
        return {
            "shared": list(self.shared),
            "params": self.params,
            "stderr": self.stderr,
            "fixed": self.fixed,
            "intervals": {k: list(v) for k, v in self.intervals.items()},
            "level": self.level,
            "correlation": {"names": list(self.names), "matrix": self.correlation.tolist()},
            "statistics": {
                "ndata": self.ndata,
                "nvarys": self.nvarys,
                "dof": self.dof,
                "chisqr": self.chisqr,
                "redchi": self.redchi,
                "aic": self.aic,
                "bic": self.bic,
                "nfev": self.nfev,
            },  # fmt: skip
            "success": self.success,
            "message": self.message,
            "curves": [
                {"kind": c.kind, "unit": c.unit, "params": c.params, "rms_residual": c.rms}
                for c in self.curves
            ],
            "linearity": None
            if lin is None
            else {
                "F": lin.F,
                "p_value": lin.p_value,
                "df1": lin.df1,
                "df2": lin.df2,
                "ssr_shared": lin.ssr_shared,
                "ssr_separate": lin.ssr_separate,
                "alpha": lin.alpha,
                "rejected": lin.rejected,
            },  # fmt: skip
            "warnings": self.warnings,
        }


def _weights(res: FitResult, sigma: Any) -> NDArray[np.float64]:
    """The weights fit_kernel used for the curve of ``res`` (SI): 1/sigma or 1/max|y|."""
    Y = res.y * res.unit_factor
    if sigma is None:
        return np.full_like(Y, 1.0 / max(float(np.max(np.abs(Y))), 1e-300))
    s = _v.magnitude("sigma", sigma, _PINT.get(res.unit, res.unit))
    return np.broadcast_to(1.0 / (np.asarray(s, dtype=float) * res.unit_factor), Y.shape).copy()


def fit_curves(
    curves: Sequence[dict[str, Any]],
    kernel: str = "rabotnov",
    *,
    shared: Sequence[str] | None = None,
    terms: int = 3,
    starts: int = 3,
    level: float = 0.95,
    interval: str = "wald",
    alpha: float = 0.05,
    warn: bool = True,
    max_nfev: int = 400,
    **fixed: float,
) -> GlobalFitResult:
    """Fit one kernel to several curves at once: shared parameters, per-curve ones where
    asked, and a test of whether one kernel explains all curves.

    Every curve is a dict of :func:`fit_kernel`'s arguments for one curve -- ``t``, ``y``
    and optionally ``kind`` (default "relaxation"), ``unit``, ``model``, ``load`` (its own
    load history, ramp-up included), ``tooth``, ``force``, ``depth``, ``sigma`` -- so
    different amplitudes, loads and kinds (the frequency kinds with time-domain curves
    too) fit together.  Each curve is first fitted alone (:func:`fit_kernel`, the
    alternative of the test and the starting points); the global least squares then runs on
    all weighted residuals at once (1/sigma, or 1/max|y| of each curve: noise proportional to
    each curve's scale).

    Parameters
    ----------
    curves : sequence of dict
        At least two curves (keys :data:`CURVE_KEYS`).
    kernel : {"rabotnov", "prony"}
        The kernel family of all curves.
    shared : sequence of str, optional
        The parameters common to all curves that have them (default: all, e.g. gamma, tau,
        relaxed_ratio, E0); every other parameter is fitted per curve (``"E0[1]"``).
    terms : int
        Prony terms.
    starts : int
        Optimiser starts (from the separate fits' estimates and their median), and the
        starts of each separate fit.
    level : float
        Coverage of the intervals, 0 < level < 1.
    interval : {"wald", "profile"}
        Wald intervals (in log tau, log E0), or profile-likelihood intervals for the shared
        parameters (the per-curve ones stay Wald; slower: every end is a root search over
        refits of all curves).
    alpha : float
        Level of the linearity test, 0 < alpha < 1.
    warn : bool
        Issue :class:`IdentifiabilityWarning` for the global fit.
    max_nfev : int
        Function evaluations per start of the global fit.
    **fixed
        Parameters held at given values for all curves.

    Returns
    -------
    GlobalFitResult

    Raises
    ------
    ValueError
        Fewer than two curves, an unknown key, a ``shared`` name no curve has, or a curve
        :func:`fit_kernel` refuses (the message names ``curves[i]``).
    """
    from scipy import stats

    if isinstance(curves, dict) or not isinstance(curves, Sequence) or len(curves) < 2:
        raise ValueError(
            f"curves={_v._show(curves)} is invalid: need a sequence of at least two curves, "
            "each a dict with t, y and optionally kind, unit, model, load, sigma, ..."
        )
    level = _v.real("level", level)
    alpha = _v.real("alpha", alpha)
    if interval not in ("wald", "profile"):
        raise ValueError(f"interval={interval!r} is invalid: need 'wald' or 'profile'")
    for name, v in (("level", level), ("alpha", alpha)):
        if not 0.0 < v < 1.0:
            raise ValueError(f"{name}={v!r} is out of range: need 0 < {name} < 1")
    fits: list[FitResult] = []
    sigmas = []
    for i, c in enumerate(curves):
        if not isinstance(c, dict) or "t" not in c or "y" not in c:
            raise ValueError(f"curves[{i}]={_v._show(c)} is invalid: need a dict with t and y")
        bad = sorted(set(c) - set(CURVE_KEYS))
        if bad:
            raise ValueError(
                f"curves[{i}] has unknown key(s) {', '.join(bad)}: need some of "
                f"{', '.join(CURVE_KEYS)}"
            )
        kw: dict[str, Any] = {k: v for k, v in c.items() if k not in ("t", "y")}
        try:
            fits.append(
                fit_kernel(
                    c["t"],
                    c["y"],
                    kernel=kernel,
                    terms=terms,
                    starts=starts,
                    warn=False,
                    max_nfev=max_nfev,
                    **{**kw, **fixed},
                )
            )
        except ValueError as exc:
            raise type(exc)(f"curves[{i}]: {exc}") from None
        sigmas.append(c.get("sigma"))
    spaces: list[_Space] = []
    for f in fits:
        if f.space is None:  # pragma: no cover - fit_kernel always sets it
            raise RuntimeError("fit_curves: a separate fit has no coordinates")
        spaces.append(f.space)
    order = list(dict.fromkeys(n for sp in spaces for n in sp.names))
    free_any = [n for n in order if any(n in sp.free for sp in spaces)]
    if shared is None:
        share = set(free_any)
    else:
        if isinstance(shared, str):
            shared = (shared,)
        share = set(shared)
        unknown = sorted(share - set(free_any))
        if unknown:
            raise ValueError(
                f"shared={list(shared)!r} names {', '.join(unknown)}, which no curve fits: need "
                f"some of {', '.join(free_any)}"
            )
    gnames = [n for n in free_any if n in share]
    for i, sp in enumerate(spaces):
        gnames += [f"{n}[{i}]" for n in sp.free if n not in share]
    idx = [
        np.array([gnames.index(n if n in share else f"{n}[{i}]") for n in sp.free])
        for i, sp in enumerate(spaces)
    ]
    P = len(gnames)
    lo = np.full(P, np.inf)
    hi = np.full(P, -np.inf)
    for sp, ix in zip(spaces, idx, strict=True):
        a, b = sp.theta_bounds()
        lo[ix] = np.minimum(lo[ix], a)
        hi[ix] = np.maximum(hi[ix], b)
    logs = {g for g in gnames if any(g.split("[")[0] in sp.log for sp in spaces)}
    Y = np.concatenate([f.y * f.unit_factor for f in fits])
    W = np.concatenate([_weights(f, s) for f, s in zip(fits, sigmas, strict=True)])
    cuts = np.cumsum([0] + [f.t.size for f in fits])

    def predict(TH: NDArray[np.float64]) -> NDArray[np.float64]:
        TH = np.atleast_2d(TH)
        out = []
        for f, sp, ix in zip(fits, spaces, idx, strict=True):
            nat = sp.natural(TH[:, ix])
            ks = [sp.kernel(row) for row in nat]
            sc = [sp.scale(row) for row in nat]
            out.append(forward(f.kind, ks, sc, f.t, **f.options))
        return np.hstack(out)

    # starting points: every separate fit's estimates for the shared parameters (and each
    # curve's own for the rest), and their median
    own = []
    for f, sp in zip(fits, spaces, strict=True):
        own.append(sp.to_theta({**f.params, **f.fixed}))
    cands = []
    for j in range(len(fits) + 1):
        th = np.empty(P)
        for g, name in enumerate(gnames):
            if name in share:
                vals = [
                    o[list(sp.free).index(name)]
                    for o, sp in zip(own, spaces, strict=True)
                    if name in sp.free
                ]
                src = [k for k, sp in enumerate(spaces) if name in sp.free]
                th[g] = (
                    float(np.median(vals)) if j == len(fits) or j not in src else vals[src.index(j)]
                )
            else:
                i = int(name.split("[")[1].rstrip("]"))
                th[g] = own[i][list(spaces[i].free).index(name.split("[")[0])]
        cands.append(np.clip(th, lo, hi))
    fitter = _Fitter(predict, Y, W, lo, hi)
    M = (predict(np.array(cands)) - Y) * W
    ssr0 = np.einsum("ij,ij->i", M, M)
    best = None
    nfev = 0
    for k in np.argsort(np.where(np.isfinite(ssr0), ssr0, np.inf))[: int(starts)]:
        res = fitter.solve(cands[k], "linear", 1.0, max_nfev=max_nfev)
        nfev += res.nfev
        if best is None or res.cost < best.cost:
            best = res
    assert best is not None
    theta = best.x
    r = fitter.fun(theta)
    N = Y.size
    dof = N - P
    ssr = float(r @ r)
    J = fitter.jac(theta)
    _, S, Vt = np.linalg.svd(J, full_matrices=False)
    notes: list[str] = []
    tol = S[0] * max(J.shape) * np.finfo(float).eps * 1e3
    if S[-1] <= tol:
        notes.append(
            "the Jacobian of the global fit is singular: some parameter combination does not "
            f"change the curves (singular values {S[0]:.3g} ... {S[-1]:.3g}); fix a parameter"
        )
    Sinv = np.where(S > tol, 1.0 / np.where(S > tol, S, 1.0) ** 2, np.inf)
    with np.errstate(invalid="ignore"):
        cov_th = (Vt.T * Sinv) @ Vt * (ssr / dof)
    nat = np.array([math.exp(x) if g in logs else x for g, x in zip(gnames, theta, strict=True)])
    d = np.array([v if g in logs else 1.0 for g, v in zip(gnames, nat, strict=True)])
    cov = cov_th * np.outer(d, d)
    se_th = np.sqrt(np.abs(np.diag(cov_th)))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.sqrt(np.outer(np.diag(cov), np.diag(cov)))
    q = float(stats.t.ppf(0.5 + level / 2, dof))
    params, stderr, ivs = {}, {}, {}
    for g, name in enumerate(gnames):
        params[name] = float(nat[g])
        stderr[name] = float(math.sqrt(abs(cov[g, g])))
        a, b = max(theta[g] - q * se_th[g], lo[g]), min(theta[g] + q * se_th[g], hi[g])
        ivs[name] = (math.exp(a), math.exp(b)) if name in logs else (float(a), float(b))
        span = hi[g] - lo[g]
        if min(theta[g] - lo[g], hi[g] - theta[g]) <= 1e-6 * span:
            notes.append(f"{name}={nat[g]:.6g} is on its bound: its interval is not meaningful")
        for h in range(g + 1, P):
            if np.isfinite(corr[g, h]) and abs(corr[g, h]) > CORRELATION_LIMIT:
                notes.append(
                    f"{name} and {gnames[h]} are strongly correlated (r = {corr[g, h]:+.3f})"
                )
    if interval == "profile":  # of the shared parameters: the per-curve ones stay Wald
        gspace = _Space(
            tuple(gnames), tuple(gnames), {}, frozenset(logs), {}, {}, kernel, int(terms)
        )
        prof, failed = _profile(
            gspace, fitter, theta, ssr, dof, level, se_th, "linear", 1.0, only=share
        )
        ivs.update(prof)
        notes += failed
    # every curve with the global estimates
    fitted = fitter.predict(theta[None, :])[0]
    views = []
    for i, (f, sp, ix) in enumerate(zip(fits, spaces, idx, strict=True)):
        sl = slice(cuts[i], cuts[i + 1])
        fac = f.unit_factor
        th_i = theta[ix]
        nat_i = sp.natural(th_i)[0]
        natd = dict(zip(sp.names, nat_i, strict=True))
        free_i = list(sp.free)
        res_u = (Y[sl] - fitted[sl]) / fac
        views.append(
            FitResult(
                kind=f.kind,
                family=f.family,
                unit=f.unit,
                names=tuple(free_i),
                params={n: float(natd[n]) for n in free_i},
                stderr={n: stderr[gnames[g]] for n, g in zip(free_i, ix, strict=True)},
                fixed=dict(f.fixed),
                intervals={n: ivs[gnames[g]] for n, g in zip(free_i, ix, strict=True)},
                level=level,
                interval=interval,
                covariance=cov[np.ix_(ix, ix)],
                correlation=corr[np.ix_(ix, ix)],
                t=f.t,
                y=f.y,
                fitted=fitted[sl] / fac,
                residuals=res_u,
                rms=float(np.sqrt(np.mean(res_u**2))),
                dof=dof,
                nfev=nfev,
                starts=int(starts),
                loss="linear",
                kernel=sp.kernel(nat_i),
                bulk=f.bulk,
                unit_factor=fac,
                success=bool(best.success),
                message=str(best.message),
                weighted=f.weighted,
                space=sp,
                theta=th_i.copy(),
                cov_theta=cov_th[np.ix_(ix, ix)],
                options=dict(f.options),
            )  # fmt: skip
        )
    # the linearity test: the separate fits (each no worse than the global estimates on
    # its curve, which the separate model contains) against the global fit
    P_sep = sum(len(sp.free) for sp in spaces)
    df1, df2 = P_sep - P, N - P_sep
    lin = None
    if df1 > 0 and df2 > 0:
        ssr_sep = 0.0
        for i, f in enumerate(fits):
            sl = slice(cuts[i], cuts[i + 1])
            alone = float(np.sum((f.residuals * f.unit_factor * W[sl]) ** 2))
            ssr_sep += min(alone, float(r[sl] @ r[sl]))
        if math.sqrt(ssr_sep / N) < NOISE_FLOOR:
            # fitted to round-off: no noise to measure the extra sum of squares against
            notes.append(
                "the separate fits reproduce the curves to round-off (rms weighted residual "
                f"{math.sqrt(ssr_sep / N):.2g}): the linearity test needs noisy data (F = nan)"
            )
            F, p = math.nan, math.nan
        else:
            F = (max(ssr - ssr_sep, 0.0) / df1) / (ssr_sep / df2)
            p = float(stats.f.sf(F, df1, df2))
        lin = LinearityTest(float(F), p, df1, df2, ssr, ssr_sep, alpha)
    with np.errstate(divide="ignore"):
        nll = N * math.log(ssr / N) if ssr > 0 else -math.inf
    if warn:
        for msg in notes:
            warnings.warn(msg, IdentifiabilityWarning, stacklevel=2)
    return GlobalFitResult(
        names=tuple(gnames), params=params, stderr=stderr, intervals=ivs, level=level,
        interval=interval,
        covariance=cov, correlation=corr,
        shared=tuple(n for n in free_any if n in share), fixed={k: float(v) for k, v in fixed.items()},
        curves=views, separate=fits, linearity=lin, chisqr=ssr, redchi=ssr / dof,
        aic=nll + 2 * P, bic=nll + math.log(N) * P, ndata=N, nvarys=P, dof=dof, nfev=nfev,
        success=bool(best.success) and best.status != 0, message=str(best.message),
        warnings=notes,
    )  # fmt: skip
