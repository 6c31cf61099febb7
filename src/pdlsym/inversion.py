"""Fast numerical inverse Laplace transforms and the hereditary response g(t).

Two double-precision, vectorised contour methods (measured accuracy and pitfalls: ``docs/numerics.md``):

``"hyperbola"`` (default)
    Weideman & Trefethen (2007), *Parabolic and hyperbolic contours for computing the
    Bromwich integral*, Math. Comp. 76, 1341-1356. Contour
    :math:`z(u) = \\mu(1 + \\sin(iu - \\alpha))`, midpoint rule with step ``h`` on
    ``u > 0`` (conjugate symmetry halves the work), one contour per window
    :math:`[t_0, \\Lambda t_0]` whose ``N`` nodes are shared by every ``t`` in the window.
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

Neither method may see a delay factor :math:`e^{-pT}`: :func:`response` splits loads into
delayed steps and ramps and shifts time instead.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _validate as _v
from .kernels import Kernel
from .loads import Load

if TYPE_CHECKING:  # forces imports loads, as this module does: no import cycle at run time
    from .forces import Force

__all__ = [
    "Contour",
    "DEFAULT_DELTA",
    "DEFAULT_M",
    "DEFAULT_N",
    "DEFAULT_WINDOW",
    "invert",
    "invert_mpmath",
    "response",
    "clustered_pieces",
    "shifted_pieces",
]

ComplexFn = Callable[[NDArray[np.complex128]], Any]

#: Hyperbola nodes per window: measured max relative error 6e-15 for the Rabotnov
#: relaxation transform (gamma=0.3, tau=550 s) over 1 s - 10 h (N=32 gives 4e-13).
DEFAULT_N = 40
#: Fixed-Talbot nodes: M ~ 20 is the double-precision optimum (rounding grows ~e^{0.4M}).
DEFAULT_M = 20
#: hyperbola window ratio t_max/t_min (one decade) and strip angle off the negative axis
DEFAULT_WINDOW = 10.0
DEFAULT_DELTA = 0.25
_EPS = float(np.finfo(np.float64).eps)
# Coarser rule used for the a-posteriori error estimate.
_COARSER_BY = 4


# --------------------------------------------------------------------------- validation


def _positive_times(t: ArrayLike) -> NDArray[np.float64]:
    return _v.times(
        t, strict=True, hint=" (contour methods fail at t = 0; use the initial-value theorem)"
    )


_nonneg_times = _v.times


def _int_param(name: str, value: Any, lo: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < lo:
        raise ValueError(f"{name}={value!r} is out of range: need an integer {name} >= {lo}")
    return int(value)


def _evaluate(F: ComplexFn, z: NDArray[np.complex128]) -> NDArray[np.complex128]:
    out = np.asarray(F(z), dtype=np.complex128)
    if out.shape != z.shape:
        raise ValueError(f"F returned shape {out.shape} for input shape {z.shape}: need equal")
    return out


# --------------------------------------------------------------------------- hyperbola


def _wt_terms(alpha: float, window: float, delta: float) -> tuple[float, float]:
    """Return (d, a) of the W&T hyperbola for a given alpha."""
    d = math.pi / 2 - delta - alpha
    a = math.acosh((window * d + (alpha - d)) / ((alpha - d) * math.sin(alpha)))
    return d, a


@functools.lru_cache(maxsize=128)
def _hyperbola_design(n: int, window: float, delta: float) -> tuple[float, float, float]:
    """Optimal (alpha, h, mu*t0) for ``n`` nodes on the window ``[t0, window*t0]``.

    Minimises the modelled error  e^{-2 pi d n/a} + eps e^{mu window t0 (1 - sin alpha)}
    over alpha in (pi/4 - delta/2, pi/2 - delta) (the range where both strip edges exist).
    """
    from scipy.optimize import minimize_scalar

    def log_err(alpha: float) -> float:
        d, a = _wt_terms(alpha, window, delta)
        growth = 2 * math.pi * (alpha - d) * n * (1 - math.sin(alpha)) / a
        return float(np.logaddexp(-2 * math.pi * d * n / a, math.log(_EPS) + growth))

    lo, hi = math.pi / 4 - delta / 2, math.pi / 2 - delta
    grid = np.linspace(lo, hi, 202)[1:-1]
    k = int(np.argmin([log_err(x) for x in grid]))  # global search, then local polish
    res = minimize_scalar(
        log_err,
        bounds=(grid[max(k - 1, 0)], grid[min(k + 1, grid.size - 1)]),
        method="bounded",
        options={"xatol": 1e-10},
    )
    alpha = float(res.x)
    d, a = _wt_terms(alpha, window, delta)
    return alpha, a / n, 2 * math.pi * (alpha - d) * n / (a * window)


def _windows(ts: NDArray[np.float64], window: float) -> list[tuple[int, int]]:
    """Greedy split of sorted times into groups with t_max <= window * t_min."""
    bounds = []
    i, n = 0, ts.size
    while i < n:
        j = int(np.searchsorted(ts, ts[i] * window, side="right"))
        bounds.append((i, j))
        i = j
    return bounds


#: above this many (time, node) pairs the per-window loop is faster than one big exp
_VECTOR_LIMIT = 16384
#: exps of the per-window path are kept for reuse up to this many (time, node) pairs
_CACHE_LIMIT = 1 << 22


class Contour:
    """Weideman-Trefethen hyperbola nodes for a set of times: the batched inversion API.

    ``Contour(t)`` designs one hyperbola per window of the sorted times (``N`` nodes each,
    shared by every time in the window).  Evaluate a transform at :attr:`nodes` -- any number
    of transforms and parameter sets at once, as leading axes -- and :meth:`apply` returns the
    inverse at every time.  The exps ``e^{t z}`` are computed once and reused by every call of
    :meth:`apply`, so inverting ``K`` kernels costs one set of exps plus a matrix product.

    Parameters
    ----------
    t : array_like of float
        Times (any unit; the nodes are in the reciprocal unit), finite and ``> 0``; flattened.
    N, window, delta
        As in :func:`invert`.

    Attributes
    ----------
    nodes : ndarray of complex, shape (W, N)
        Node ``j`` of the contour of window ``w`` (upper half plane only: conjugate symmetry).
    t : ndarray of float, shape (T,)
        The flattened times, in the order given.
    """

    def __init__(
        self,
        t: ArrayLike,
        *,
        N: int | None = None,
        window: float = DEFAULT_WINDOW,
        delta: float = DEFAULT_DELTA,
    ) -> None:
        x = _positive_times(t).ravel()
        w, dl = _check_contour_options(window, delta)
        n = DEFAULT_N if N is None else _int_param("N", N, 8)
        alpha, h, mu_t0 = _hyperbola_design(n, w, dl)
        self.t = x
        self.N = n
        self._order = np.argsort(x, kind="stable")
        ts = x[self._order]
        self._ts = ts
        self._bounds = _windows(ts, w)
        u = (np.arange(n) + 0.5) * h  # midpoint rule on u > 0 only (conjugate symmetry)
        z_unit = 1.0 + np.sin(1j * u - alpha)
        dz_unit = 1j * np.cos(1j * u - alpha)
        mu = mu_t0 / ts[[i for i, _ in self._bounds]] if ts.size else np.zeros(0)
        self.nodes = mu[:, None] * z_unit  # (windows, n)
        self._weights = mu[:, None] * dz_unit * (h / math.pi)
        self._win = np.repeat(np.arange(len(self._bounds)), [j - i for i, j in self._bounds])
        self._small = ts.size * n <= _VECTOR_LIMIT
        self._exps: Any = None
        self._small_exps: Any = None

    def _exp_small(self) -> NDArray[np.complex128]:
        if self._small_exps is None:
            self._small_exps = np.exp(self._ts[:, None] * self.nodes[self._win])
        return self._small_exps

    def _exp_window(self, w: int) -> NDArray[np.complex128]:
        i, j = self._bounds[w]
        if not isinstance(self._exps, dict):
            self._exps = {}
        e = self._exps.get(w)
        if e is None:
            e = np.exp(np.outer(self._ts[i:j], self.nodes[w]))
            if self._ts.size * self.N <= _CACHE_LIMIT:
                self._exps[w] = e
        return e

    def _per_time(self, a: NDArray[Any]) -> NDArray[Any]:
        out = np.empty((self._ts.size, self.N), dtype=a.dtype)
        out[self._order] = a[self._win]
        return out

    def nodes_per_time(self) -> NDArray[np.complex128]:
        """The nodes of each time's window, shape (T, N), in the order of :attr:`t`."""
        return self._per_time(self.nodes)

    def apply_per_time(self, Fz: ArrayLike) -> NDArray[np.float64]:
        """Inverse at each time from its own transform: ``Fz[i]`` at :meth:`nodes_per_time`
        ``[i]`` (shape (T, N)), e.g. a different kernel for every time.  Returns shape (T,).

        Parameters
        ----------
        Fz : array_like of complex, shape (T, N)
            Row ``i``: the transform at the nodes of time ``i``.

        Returns
        -------
        ndarray of float, shape (T,)
        """
        F = np.asarray(Fz, dtype=np.complex128)
        if F.shape != (self._ts.size, self.N):
            raise ValueError(f"Fz has shape {F.shape}: need ({self._ts.size}, {self.N})")
        e = np.exp(self.t[:, None] * self.nodes_per_time())
        return np.einsum("tn,tn->t", e, F * self._per_time(self._weights)).imag

    def apply(self, Fz: ArrayLike, *, want_abs: bool = False) -> Any:
        """Inverse transform at :attr:`t` from values ``Fz`` on the nodes.

        Parameters
        ----------
        Fz : array_like of complex, shape (..., W, N)
            Transform values at :attr:`nodes`; leading axes (kernels, orders, pieces) are kept.
        want_abs : bool
            Also return ``(h/pi) sum |term|`` per time (the scale of the rounding error).

        Returns
        -------
        ndarray of float, shape (..., T)
            (and the absolute sums of the same shape if ``want_abs``).
        """
        F = np.asarray(Fz, dtype=np.complex128)
        if F.shape[-2:] != self.nodes.shape:
            raise ValueError(
                f"Fz has shape {F.shape}: need (..., {self.nodes.shape[0]}, {self.nodes.shape[1]})"
                " (values at Contour.nodes)"
            )
        lead = F.shape[:-2]
        if self._ts.size == 0:  # no times: nothing to invert
            empty = np.zeros((*lead, 0))
            return (empty, empty.copy()) if want_abs else empty
        wt = (F * self._weights).reshape(-1, *self.nodes.shape)  # (B, W, N)
        B, T = wt.shape[0], self._ts.size
        out = np.empty((B, T))
        absum = np.empty((B, T)) if want_abs else None
        # Im(e . wt), by einsum for every row (see below)
        if self._small:
            # few times: one exp over (times, nodes), every time with the nodes of its window
            # -- no per-window Python overhead.  The same einsum for every row, in row blocks
            # that bound the gathered weights: a row's value does not depend on the batch.
            e = self._exp_small()
            rows = max(1, _VECTOR_LIMIT * 64 // max(1, T * self.N))
            for b0 in range(0, B, rows):
                ww = wt[b0 : b0 + rows, self._win]  # (rows, T, N)
                out[b0 : b0 + rows] = np.einsum("btn,tn->bt", ww.imag, e.real) + np.einsum(
                    "btn,tn->bt", ww.real, e.imag
                )
                if absum is not None:
                    absum[b0 : b0 + rows] = np.einsum("btn,tn->bt", np.abs(ww), np.abs(e))
        else:
            # many times: per window, without copying the weights for every time.  einsum,
            # not BLAS: a threaded matrix product between big exps costs milliseconds of
            # thread wake-up on a busy machine, and BLAS rounds a row differently depending on
            # the batch around it
            for w, (i, j) in enumerate(self._bounds):
                e = self._exp_window(w)
                ww = wt[:, w]  # (B, N)
                out[:, i:j] = np.einsum("bn,tn->bt", ww.imag, e.real) + np.einsum(
                    "bn,tn->bt", ww.real, e.imag
                )
                if absum is not None:
                    absum[:, i:j] = np.einsum("bn,tn->bt", np.abs(ww), np.abs(e))
        res = np.empty_like(out)
        res[:, self._order] = out
        res = res.reshape(*lead, T)
        if absum is None:
            return res
        a = np.empty_like(absum)
        a[:, self._order] = absum
        return res, a.reshape(*lead, T)


def _hyperbola(
    Fs: Sequence[ComplexFn],
    t: NDArray[np.float64],
    n: int,
    window: float,
    delta: float,
    want_abs: bool = False,
) -> tuple[list[NDArray[np.float64]], NDArray[np.float64] | None]:
    """Invert several transforms at the flat times ``t`` (> 0) sharing contours and exps.

    Returns the list of results and, if ``want_abs``, ``(h/pi) sum |term|`` for the first
    transform (the scale of the rounding error).
    """
    c = Contour(t, N=n, window=window, delta=delta)
    z = c.nodes  # (windows, n): all nodes in one call of each F
    vals = np.stack([_evaluate(F, z) for F in Fs])
    if want_abs:
        res, absum = c.apply(vals, want_abs=True)
        return list(res), absum[0]
    return list(c.apply(vals)), None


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


def _invert_many(
    Fs: Sequence[ComplexFn],
    t: NDArray[np.float64],
    method: str,
    N: int | None,
    M: int | None,
    window: float,
    delta: float,
) -> list[NDArray[np.float64]]:
    """Invert several transforms at flat positive times with one shared set of exps."""
    if method == "hyperbola":
        n = DEFAULT_N if N is None else _int_param("N", N, 8)
        return _hyperbola(Fs, t, n, window, delta)[0]
    if method == "talbot":
        m = DEFAULT_M if M is None else _int_param("M", M, 8)
        return _talbot(Fs, t, m)[0]
    raise ValueError(f"method={method!r} is out of range: need 'hyperbola' or 'talbot'")


def _check_contour_options(window: Any, delta: Any) -> tuple[float, float]:
    try:
        w, dl = float(window), float(delta)
    except (TypeError, ValueError):
        raise ValueError(f"window={window!r}, delta={delta!r}: need real numbers") from None
    if not (math.isfinite(w) and w > 1.0):
        raise ValueError(f"window={window!r} is out of range: need 1 < window < inf")
    if not (math.isfinite(dl) and 0.0 <= dl < math.pi / 2):
        raise ValueError(f"delta={delta!r} is out of range: need 0 <= delta < pi/2")
    return w, dl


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
        Weideman–Trefethen hyperbola with shared nodes per window (default) or fixed
        Talbot (Abate–Valkó).
    N : int, optional
        Hyperbola nodes per window (default :data:`DEFAULT_N` = 40, ``N >= 8``).
    M : int, optional
        Talbot nodes per time (default :data:`DEFAULT_M` = 20, ``M >= 8``).
    window : float
        Hyperbola window ratio :math:`\\Lambda = t_{max}/t_{min}` (default 10: one decade).
        ``t`` is split greedily into windows automatically.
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
    w, dl = _check_contour_options(window, delta)
    flat = x.ravel()
    if method == "hyperbola":
        n = DEFAULT_N if N is None else _int_param("N", N, 8)
        if not return_error:
            f = _hyperbola([F], flat, n, w, dl)[0][0]
        else:
            (f,), absum = _hyperbola([F], flat, n, w, dl, want_abs=True)
            (fc,), _ = _hyperbola([F], flat, n - _COARSER_BY, w, dl)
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


def shifted_pieces(load: Load, flat: NDArray[np.float64]):
    """Split a load into delayed steps and ramps at the flat times ``flat``.

    Returns ``(jump0, idx, s, jumps, slopes)``: ``jump0[i]`` sums the jumps that start exactly
    at ``flat[i]`` (they contribute ``R(0+)``), and for every piece and every time after its
    start, ``idx`` (index into ``flat``), the shifted time ``s > 0`` and the piece's jump and
    slope -- so one inversion at all shifted times serves every piece, and no delay factor
    e^{-pT} ever reaches a contour.

    Parameters
    ----------
    load : Load or Force
        The load.
    flat : ndarray of float
        Flat evaluation times, s.

    Returns
    -------
    tuple of ndarray
        ``(jump0, idx, s, jumps, slopes)`` as above.
    """
    jump0 = np.zeros(flat.size)
    idx_parts, s_parts, j_parts, sl_parts = [], [], [], []
    for ti, ji, si in load.pieces():
        s = flat - ti
        if ji != 0.0:
            jump0[s == 0.0] += ji
        pos = np.nonzero(s > 0.0)[0]
        if pos.size:
            idx_parts.append(pos)
            s_parts.append(s[pos])
            j_parts.append(np.full(pos.size, ji))
            sl_parts.append(np.full(pos.size, si))
    if not idx_parts:
        empty = np.zeros(0)
        return jump0, np.zeros(0, dtype=np.intp), empty, empty, empty
    return (
        jump0,
        np.concatenate(idx_parts),
        np.concatenate(s_parts),
        np.concatenate(j_parts),
        np.concatenate(sl_parts),
    )


#: Pieces whose kinks lie within CLUSTER_SPAN * (t - t_head) of each other, seen from time t
#: (t_head: the cluster's latest kink), are summed as one Taylor series in the moments of the
#: cluster, not as a difference of large responses (see :func:`clustered_pieces`).
CLUSTER_SPAN = 1e-2
#: Derivatives in that series: the truncation is ~CLUSTER_SPAN**CLUSTER_ORDER relative to the
#: result, while a direct sum loses ~1e-16 t / T (measured against a Prony closed form: at
#: most 7e-16 relative for T / t <= 1e-2, where the direct sum lost up to 176 %).
CLUSTER_ORDER = 8


def clustered_pieces(
    load: Load | Force,
    flat: NDArray[np.float64],
    *,
    unit: float = 1.0,
    at_kink: float = 0.0,
    span: float = CLUSTER_SPAN,
    order: int = CLUSTER_ORDER,
):
    """Like :func:`shifted_pieces`, with kinks that are close (seen from t) merged into moments.

    A ramp of rise time T contributes S [F(t) - F(t - T)] with S = u0/T: for T << t this is a
    difference of two nearly equal numbers, and a 1e-16 relative error of F becomes
    1e-16 t/T of the result (+24 % for T = 1e-14 s at t = 10 s).  Instead, every group of
    consecutive kinks t_i within ``span * (t - t_c)`` of its latest kink t_c is expanded about
    s = t - t_c (Taylor's theorem, d_i = t_c - t_i >= 0):

        sum_i w_i F(s + d_i) = sum_k F^(k)(s) M_k,   M_k = sum_i w_i d_i^k / k!,

    and the derivatives F^(k)(s) = L^-1[p^k F^(p)](s) (s > 0) come from the same contour.  A
    ramp has M_0 = S - S = 0 exactly and M_1 = S T = u0, so no digits are lost; the truncation
    is ~span^order relative.  A lone kink has M_0 = w and M_k = 0 for k >= 1.

    Parameters
    ----------
    load, flat
        The load and the flat evaluation times (s).
    unit : float
        Time unit of the moments: d_i is measured in ``unit`` (t0 for the dimensionless tau),
        so M_k pairs with the k-th derivative with respect to t/unit.
    at_kink : float
        Shifted times 0 < t - t_i <= at_kink (s) count as t = t_i: a jump contributes its
        initial value (``jump0``), a slope nothing -- the limit s -> 0+, whose error is of
        the order of at_kink (the contour cannot resolve such s: its nodes scale like 1/s).
    span : float
        Kinks within ``span * (t - t_c)`` of the group's latest kink t_c are merged.
    order : int
        Highest moment M_k of the Taylor expansion (truncation ~span^order relative).

    Returns
    -------
    jump0, idx, s, jumps, slopes
        ``jump0`` as in :func:`shifted_pieces`; for every (time, group) the index ``idx``
        into ``flat``, ``s = t - t_c > 0`` and the moments ``jumps[k]``, ``slopes[k]``
        (shape ``(order + 1, len(idx))``) of the group's jumps and slopes.
    """
    n = flat.size
    jump0 = np.zeros(n)
    pieces = load.pieces()
    empty = np.zeros((order + 1, 0))
    if not pieces:
        return jump0, np.zeros(0, dtype=np.intp), np.zeros(0), empty, empty
    fact = np.array([float(math.factorial(k)) for k in range(order + 1)])
    head = np.full(n, np.nan)  # latest kink of the open group, per time
    mj = np.zeros((order + 1, n))
    ms = np.zeros((order + 1, n))
    out_idx, out_s, out_j, out_s_w = [], [], [], []

    def close(mask: NDArray[np.bool_]) -> None:
        sel = np.nonzero(mask & ~np.isnan(head))[0]
        if sel.size:
            out_idx.append(sel)
            out_s.append(flat[sel] - head[sel])
            out_j.append(mj[:, sel].copy())
            out_s_w.append(ms[:, sel].copy())
        mj[:, mask] = 0.0
        ms[:, mask] = 0.0
        head[mask] = np.nan

    for ti, ji, si in reversed(pieces):
        s = flat - ti
        if ji != 0.0:
            jump0[(s >= 0.0) & (s <= at_kink)] += ji
        live = s > at_kink
        if not np.any(live):
            continue
        # join the open group if this kink is within span * (t - t_head) of its head
        d = head - ti
        join = live & (d <= span * (flat - head))  # False where head is NaN
        close(live & ~join)
        start = live & ~join
        head[start] = ti
        dk = (
            np.where(start, 0.0, d / unit)[None, :] ** np.arange(order + 1)[:, None] / fact[:, None]
        )
        mj[:, live] += ji * dk[:, live]
        ms[:, live] += si * dk[:, live]
    close(np.ones(n, dtype=bool))
    if not out_idx:
        return jump0, np.zeros(0, dtype=np.intp), np.zeros(0), empty, empty
    return (
        jump0,
        np.concatenate(out_idx),
        np.concatenate(out_s),
        np.concatenate(out_j, axis=1),
        np.concatenate(out_s_w, axis=1),
    )


def response(
    kernel: Kernel,
    load: Load,
    t: ArrayLike,
    *,
    method: str = "hyperbola",
    N: int | None = None,
    M: int | None = None,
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
    method : {"hyperbola", "talbot", "closed"}
        Contour inversion (see :func:`invert`) or ``"closed"``: ``kernel.relaxation`` and
        ``kernel.relaxation_integral`` (closed forms; the base-class integral falls back to
        quadrature), for tests and benchmarks.
    N, M, window, delta
        Passed to the contour method (see :func:`invert`).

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
    x = _nonneg_times(t)
    w, dl = _check_contour_options(window, delta)
    if method not in ("hyperbola", "talbot", "closed"):
        raise ValueError(
            f"method={method!r} is out of range: need 'hyperbola', 'talbot' or 'closed'"
        )
    flat = x.ravel()
    g = np.zeros(flat.size)
    jump0, idx, s, jumps, slopes = shifted_pieces(load, flat)
    g += jump0 * kernel.initial  # R(0+) by the initial-value theorem
    if idx.size:
        need_r, need_i = bool(np.any(jumps != 0.0)), bool(np.any(slopes != 0.0))
        if method == "closed":
            rel = np.asarray(kernel.relaxation(s)) if need_r else np.zeros(s.size)
            integ = np.asarray(kernel.relaxation_integral(s)) if need_i else np.zeros(s.size)
        else:

            def r_hat(p: NDArray[np.complex128]) -> NDArray[np.complex128]:
                return kernel.relaxation_transform(p)

            def i_hat(p: NDArray[np.complex128]) -> NDArray[np.complex128]:
                return kernel.relaxation_transform(p) / p

            Fs = [f for f, need in ((r_hat, need_r), (i_hat, need_i)) if need]
            outs = iter(_invert_many(Fs, s, method, N, M, w, dl))
            rel = next(outs) if need_r else np.zeros(s.size)
            integ = next(outs) if need_i else np.zeros(s.size)
        g += np.bincount(idx, weights=jumps * rel + slopes * integ, minlength=flat.size)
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
