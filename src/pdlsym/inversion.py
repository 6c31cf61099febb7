"""Fast numerical inverse Laplace transforms and the hereditary response g(t).

Two double-precision, vectorised contour methods (measured accuracy and pitfalls: ``docs/numerics.md``):

``"hyperbola"`` (default)
    Weideman & Trefethen (2007), *Parabolic and hyperbolic contours for computing the
    Bromwich integral*, Math. Comp. 76, 1341-1356. Contour
    :math:`z(u) = \\mu(1 + \\sin(iu - \\alpha))`, midpoint rule with step ``h`` on
    ``u > 0`` (conjugate symmetry halves the work), ``N`` nodes per time, designed for a
    window :math:`[t_0, \\Lambda t_0]` centred on the time (the engine's contours,
    :mod:`pdlsym.engine`: a time's value does not depend on the other times).
    With the analyticity strip's left edge kept an angle ``delta`` off the negative real
    axis, W&T's balance of the discretisation and truncation errors gives

    .. math:: d = \\pi/2 - \\delta - \\alpha,\\quad
              a = \\operatorname{arccosh}\\frac{\\Lambda d + (\\alpha - d)}{(\\alpha - d)\\sin\\alpha},
              \\quad h = a/N,\\quad \\mu = \\frac{2\\pi(\\alpha - d)N}{a\\Lambda t_0},

    error :math:`\\approx e^{-2\\pi d N/a}`; ``alpha`` is chosen to minimise that plus the
    rounding error :math:`\\epsilon\\,e^{\\mu\\Lambda t_0(1-\\sin\\alpha)}`.
    ``delta = 0.25`` keeps the strip away from ``p = 0``, where the transforms of
    interest behave like :math:`p^{\\gamma-1}` and :math:`p^{\\gamma-2}` (with
    ``delta = 0`` the ramp transform loses ~3 digits).

``"talbot"``
    Fixed Talbot (Abate & Valkó 2004), ``M`` nodes per time point, nodes depend on ``t``.

Neither method may see a delay factor :math:`e^{-pT}`: the engine splits loads into
delayed steps and ramps and shifts time instead (:func:`response`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _validate as _v
from . import engine
from .engine import DEFAULT_DELTA, DEFAULT_N, DEFAULT_WINDOW
from .kernels import Kernel, one_minus_K_star_nodes
from .loads import Load, Step

__all__ = [
    "DEFAULT_DELTA",
    "DEFAULT_M",
    "DEFAULT_N",
    "DEFAULT_WINDOW",
    "invert",
    "invert_mpmath",
    "response",
]

ComplexFn = Callable[[NDArray[np.complex128]], Any]

#: Fixed-Talbot nodes: M ~ 20 is the double-precision optimum (rounding grows ~e^{0.4M}).
DEFAULT_M = 20
_EPS = float(np.finfo(np.float64).eps)
# Coarser rule used for the a-posteriori error estimate.
_COARSER_BY = 4


def _positive_times(t: ArrayLike) -> NDArray[np.float64]:
    return _v.times(
        t, strict=True, hint=" (contour methods fail at t = 0; use the initial-value theorem)"
    )


def _int_param(name: str, value: Any, lo: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < lo:
        raise ValueError(f"{name}={value!r} is out of range: need an integer {name} >= {lo}")
    return int(value)


def _evaluate(F: ComplexFn, z: NDArray[np.complex128]) -> NDArray[np.complex128]:
    out = np.asarray(F(z), dtype=np.complex128)
    if out.shape != z.shape:
        raise ValueError(f"F returned shape {out.shape} for input shape {z.shape}: need equal")
    return out


def _hyperbola(
    F: ComplexFn, t: NDArray[np.float64], n: int, window: float, delta: float, want_abs: bool
) -> tuple[NDArray[np.float64], NDArray[np.float64] | None]:
    """F inverted at the flat times t (> 0) by the engine: the plan of a unit step at t has
    the weights w e^{t z} of each time's contour (its jump's response is L^-1[F])."""
    plan, _ = engine.plan(Step(1.0), t, t0=1.0, N=n, window=window, delta=delta)
    Fz = _evaluate(F, plan.z)[None]
    f = engine.contract(plan, Fz)
    absum = None
    if want_abs:
        absum = np.zeros(t.size)
        absum[plan.rows] = np.abs(Fz[0] * plan.Q[0]).sum(axis=1)
    return f, absum


# --------------------------------------------------------------------------- Talbot


def _talbot(
    Fs: Sequence[ComplexFn], t: NDArray[np.float64], m: int, want_abs: bool = False
) -> tuple[list[NDArray[np.float64]], NDArray[np.float64] | None]:
    """Fixed Talbot (Abate & Valkó 2004) at flat times ``t`` (> 0)."""
    theta = np.arange(1, m) * (math.pi / m)
    cot = 1.0 / np.tan(theta)
    sigma = theta + (theta * cot - 1.0) * cot
    r = 2.0 * m / (5.0 * t)
    nodes = np.empty((t.size, m), dtype=np.complex128)
    nodes[:, 0] = r
    nodes[:, 1:] = r[:, None] * (theta * (cot + 1j))
    weights = np.empty_like(nodes)
    weights[:, 0] = 0.5 * np.exp(r * t)
    weights[:, 1:] = np.exp(t[:, None] * nodes[:, 1:]) * (1.0 + 1j * sigma)
    scale = r / m
    res = [scale * (weights * _evaluate(F, nodes)).real.sum(axis=1) for F in Fs]
    absum = None
    if want_abs:
        absum = scale * np.abs(weights * _evaluate(Fs[0], nodes)).sum(axis=1)
    return res, absum


# --------------------------------------------------------------------------- public API


def invert(
    F: ComplexFn,
    t: ArrayLike,
    *,
    method: str = "hyperbola",
    N: int | None = None,
    M: int | None = None,
    window: float = DEFAULT_WINDOW,
    delta: float = DEFAULT_DELTA,
    return_error: bool = False,
) -> Any:
    """Numerical inverse Laplace transform :math:`f(t) = \\mathcal L^{-1}[F](t)`, t > 0.

    ``f`` is assumed real (``F(conj p) = conj F(p)``), and ``F`` analytic off the negative
    real axis (poles and branch cuts on it are fine; principal branches).

    Parameters
    ----------
    F : callable
        Vectorised transform: complex ndarray (any shape) in, complex ndarray of the same
        shape out. It is called once (all nodes of all windows in one array).
    t : array_like of float
        Times, any shape, finite and ``> 0``. (At ``t = 0`` use the initial-value theorem
        :math:`f(0^+) = \\lim_{p\\to\\infty} pF(p)`.)
    method : {"hyperbola", "talbot"}
        Weideman–Trefethen hyperbola, the engine's contour of each time (default), or fixed
        Talbot (Abate–Valkó).
    N : int, optional
        Hyperbola nodes per window (default :data:`DEFAULT_N` = 40, ``N >= 8``).
    M : int, optional
        Talbot nodes per time (default :data:`DEFAULT_M` = 20, ``M >= 8``).
    window : float
        Hyperbola window ratio :math:`\\Lambda = t_{max}/t_{min}` the contour is designed for
        (default 10: one decade, centred on each time).
    delta : float
        Hyperbola: angle (rad) kept between the strip of analyticity and the negative real
        axis, ``0 <= delta < pi/2`` (default 0.25).
    return_error : bool
        Also return an absolute error estimate (see Returns).

    Returns
    -------
    f : ndarray of float
        Shape of ``t`` (a NumPy scalar for scalar ``t``).
    err : ndarray of float, only if ``return_error``
        :math:`|f_N - f_{N-4}| + \\sqrt{N}\\,\\epsilon\\sum_k|\\text{term}_k|` (absolute,
        per time point; an estimate, not a bound). The first part is the difference from
        the same method with 4 fewer nodes (``N - 4`` resp. ``M - 4``, its own optimal
        contour): it estimates the error of the *coarser* rule and so normally
        over-estimates the truncation error of ``f`` (by ~5x at N = 40); the second is the
        rounding-error scale of the quadrature sum, which dominates near the optimal N.
        It costs a second inversion.

    Raises
    ------
    ValueError
        On non-finite or non-positive ``t``, bad options, or if ``F`` changes the shape.
    """
    x = _positive_times(t)
    n, w, dl = engine.check_options(N, window, delta)
    flat = x.ravel()
    if method == "hyperbola":
        f, absum = _hyperbola(F, flat, n, w, dl, return_error)
        if return_error:
            fc, _ = _hyperbola(F, flat, n - _COARSER_BY, w, dl, False)
    elif method == "talbot":
        m = DEFAULT_M if M is None else _int_param("M", M, 8)
        if not return_error:
            f = _talbot([F], flat, m)[0][0]
        else:
            (f,), absum = _talbot([F], flat, m, want_abs=True)
            (fc,), _ = _talbot([F], flat, m - _COARSER_BY)
    else:
        raise ValueError(f"method={method!r} is out of range: need 'hyperbola' or 'talbot'")
    f = f.reshape(x.shape)
    if not return_error:
        return f[()] if f.ndim == 0 else f
    assert absum is not None
    nodes = n if method == "hyperbola" else m
    # sqrt(nodes): rounding errors of the node terms add up like a random walk.
    err = (np.abs(f.ravel() - fc) + math.sqrt(nodes) * _EPS * absum).reshape(x.shape)
    if f.ndim == 0:
        return f[()], err[()]
    return f, err


def response(
    kernel: Kernel,
    load: Load,
    t: ArrayLike,
    *,
    method: str = "hyperbola",
    N: int | None = None,
    window: float = DEFAULT_WINDOW,
    delta: float = DEFAULT_DELTA,
) -> Any:
    """Hereditary response :math:`g(t) = \\mathcal L^{-1}[(1 - K^*(p))\\,\\hat u_0(p)](t)`.

    Equivalently :math:`g(t) = \\int_0^t R(t-s)\\,du_0(s)`. With the load's pieces
    :math:`(t_i, J_i, S_i)`,

    .. math:: g(t) = \\sum_i J_i\\,R(t - t_i) + S_i \\int_0^{t - t_i} R,

    where :math:`R` and :math:`\\int R` come from inverting :math:`(1-K^*)/p` and
    :math:`(1-K^*)/p^2` at the shifted times (all shifted times of all pieces share one
    set of contours). Terms with :math:`t < t_i` vanish; at :math:`t = t_i` the jump gives
    ``J_i * kernel.initial`` (initial-value theorem) and the ramp 0, so ``t = 0`` gives the
    instantaneous elastic response.

    Parameters
    ----------
    kernel : Kernel
    load : Load
        Displacement in m; ``g`` is in m (multiply by the elastic field S to get stress).
    t : array_like of float
        Times in s, any shape, finite and ``>= 0``.
    method : {"hyperbola", "closed"}
        The engine's contour inversion or ``"closed"``: ``kernel.relaxation`` and
        ``kernel.relaxation_integral`` (closed forms; the base-class integral falls back to
        quadrature), for tests and benchmarks.
    N, window, delta
        Contour options (see :func:`invert`).

    Returns
    -------
    ndarray of float
        ``g`` with the shape of ``t`` (a NumPy scalar for scalar ``t``).

    Notes
    -----
    After a ramp, :math:`S(\\int_0^{t} R - \\int_0^{t-T} R)` is a difference of two
    growing terms, so the relative accuracy for ``t >> T`` degrades by about
    :math:`\\int_0^t R / (T R(t))`: ~3e-12 relative for T = 10 s at t = 10 h (Rabotnov
    gamma = 0.3, tau = 550 s), whatever the inversion method.
    """
    if not isinstance(kernel, Kernel):
        raise ValueError(f"kernel={kernel!r} is out of range: need a pdlsym.kernels.Kernel")
    if not isinstance(load, Load):
        raise ValueError(f"load={load!r} is out of range: need a pdlsym.loads.Load")
    x = _v.times(t)
    n, w, dl = engine.check_options(N, window, delta)
    if method not in ("hyperbola", "closed"):
        raise ValueError(f"method={method!r} is out of range: need 'hyperbola' or 'closed'")
    flat = x.ravel()
    if method == "closed":
        g = np.zeros(flat.size)
        for ti, ji, si in load.pieces():
            s = flat - ti
            pos = s > 0.0
            g[s == 0.0] += ji * kernel.initial
            if ji != 0.0 and pos.any():
                g[pos] += ji * np.asarray(kernel.relaxation(s[pos]))
            if si != 0.0 and pos.any():
                g[pos] += si * np.asarray(kernel.relaxation_integral(s[pos]))
    else:
        plan, amplitude = engine.plan(load, flat, t0=1.0, N=n, window=w, delta=dl)
        g = plan.jump0 * (kernel.initial * amplitude)
        if plan.size:
            omk = one_minus_K_star_nodes((kernel,), plan)[0]  # per unit load transform
            g = g + engine.contract_nodes(plan, omk) * amplitude
    out = g.reshape(x.shape)
    return out[()] if out.ndim == 0 else out


def invert_mpmath(F_mp: Callable[[Any], Any], t: ArrayLike, dps: int = 30) -> Any:
    """Reference inverse Laplace transform with ``mpmath.invertlaplace`` (Talbot).

    Slow (milliseconds per point): for tests only.

    Parameters
    ----------
    F_mp : callable
        Transform taking and returning mpmath numbers.
    t : array_like of float
        Times, finite and ``> 0``.
    dps : int
        Working decimal digits (``dps >= 15``); mpmath raises precision internally.

    Returns
    -------
    ndarray of float
        Shape of ``t``, rounded to double.
    """
    import mpmath

    x = _positive_times(t)
    d = _int_param("dps", dps, 15)
    out = np.empty(x.shape)
    with mpmath.workdps(d):
        for i, ti in np.ndenumerate(x):
            out[i] = float(mpmath.invertlaplace(F_mp, mpmath.mpf(float(ti)), method="talbot"))
    return out[()] if out.ndim == 0 else out
