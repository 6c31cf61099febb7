"""The Laplace-domain engine: the one inversion loop of pdlsym.

Every time-domain response of the runtime -- stresses, displacements, reaction forces and
moments, creep, the relaxation time, the compliant wall, the public :func:`pdlsym.inversion.invert`
-- is the inverse Laplace transform of a *transfer* H(p) (the response per unit load
transform) times a load, and is evaluated here, by :func:`plan` and :func:`contract`:

    y(t) = sum_i [ J_i h_J(t - t_i) + S_i h_S(t - t_i) ],
    h_J = L^-1[H_J],  h_S = L^-1[H_S]                          (time-shift theorem)

for a load of pieces (t_i, J_i, S_i) (a jump J_i and a slope change S_i at t_i,
:meth:`pdlsym.loads.Load.pieces`); H_J and H_S are the transfer's transforms of the response
to a unit jump and a unit slope at t = 0 (for a separable transfer H_J = T(p)/p-like factors
of every order, for a coupled one the whole field at every radius: :mod:`pdlsym.timefactors`,
:mod:`pdlsym.bone`).  No delay factor e^{-p t_i} ever reaches a contour.

Contours
--------
Weideman & Trefethen (2007), *Parabolic and hyperbolic contours for computing the Bromwich
integral*, Math. Comp. 76, 1341-1356: the hyperbola z(u) = mu (1 + sin(iu - alpha)), midpoint
rule with step h on u > 0 (conjugate symmetry), N nodes designed for a window of shifted times
[s_lo, Lambda s_lo] (W&T's balance of discretisation, truncation and rounding errors;
:func:`design`).  The windows are *anchored at each evaluation time t*: window j of t covers
the shifted times s with t Lambda^(-j-1/2) < s <= t Lambda^(-j+1/2) and is centred (in log s)
on t Lambda^-j.  A time's value therefore depends only on that time and the load -- never on
the other times of the call -- and one time is the same algorithm as many (a unit contour
scaled by 1/t).  A step has one window per time, a ramp or history one per decade its kinks
span as seen from t.

Pieces
------
Kinks that are close as seen from t are summed as moments of one Taylor series
(:func:`clustered_pieces`): a ramp of rise time T << t is J R(t) - J R(t - T) = S T R'(t) + ...,
not a difference of nearly equal numbers.  The moments M_d multiply p^d on the nodes.

Plans
-----
What depends on the load's *shape* and the times but not on the transfer -- nodes, log nodes,
and per unit (jump, slope) the summed weights Q = sum_groups sum_d M_d z^d w e^{s z} of each
(time, window) row -- is a :class:`Plan`, cached per (shape, times, options) by
:func:`plan` (a step's, the unit contour scaled by 1/t, is built per call).  The response is linear in the load, so amplitudes are weights: ``Step(a)``,
``Ramp(a, T)`` and their :class:`~pdlsym.forces.Force` share the plan of amplitude 1.  A call
then evaluates the transfer on the nodes and one contraction: ``contract`` is
Im sum_u sum_n H_u(z_rn) Q_u(r, n), summed over the rows of each time, and
``contract_nodes`` the same for a transfer given per unit load transform, with the units'
1/p, 1/p^2 folded into the weights (``Plan.Qf``).

t = t_i itself is the initial-value theorem: a jump there contributes J_i lim_{p->oo} p H_J(p)
(``Plan.jump0`` times the transfer's initial value); shifted times 0 < s <= TAU_MIN t0 count as
the kink itself (their limit s -> 0+, an error of order TAU_MIN).
"""

from __future__ import annotations

import functools
import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .forces import Force
from .loads import History, Load, Ramp, Step, Superposition

__all__ = [
    "CLUSTER_ORDER",
    "CLUSTER_SPAN",
    "DEFAULT_DELTA",
    "DEFAULT_N",
    "DEFAULT_WINDOW",
    "TAU_MAX",
    "TAU_MIN",
    "Plan",
    "Points",
    "check_method",
    "check_options",
    "clustered_pieces",
    "contract",
    "contract_nodes",
    "design",
    "options",
    "plan",
    "units",
]

#: Hyperbola nodes per window: measured max relative error 6e-15 for the Rabotnov
#: relaxation transform (gamma=0.3, tau=550 s) over 1 s - 10 h (N=32 gives 4e-13).
DEFAULT_N = 40
#: window ratio Lambda = s_max/s_min of one contour (one decade) and the strip angle delta
#: kept off the negative real axis (delta = 0 loses ~3 digits on a ramp's p^(gamma-2))
DEFAULT_WINDOW = 10.0
DEFAULT_DELTA = 0.25
#: Shifted times below TAU_MIN t0 count as the kink itself; the nodes scale like 1/s and
#: overflow for smaller s.
TAU_MIN = 1e-150
#: Largest t / t0 accepted: beyond it the nodes' squares underflow.
TAU_MAX = 1e150
#: Kinks within CLUSTER_SPAN * (t - t_head) of the latest kink of their group, seen from t,
#: are summed as one Taylor series of CLUSTER_ORDER moments (truncation ~span^order relative;
#: a direct sum loses ~1e-16 t/T after a ramp of rise time T).
CLUSTER_SPAN = 1e-2
CLUSTER_ORDER = 8
_EPS = float(np.finfo(np.float64).eps)
#: plans of at most this many (row, node) pairs are cached (a few MB each)
_CACHED_NODES = 1 << 18


# --------------------------------------------------------------------------- contour design


def _wt_terms(alpha: float, window: float, delta: float) -> tuple[float, float]:
    """(d, a) of the W&T hyperbola for a given alpha."""
    d = math.pi / 2 - delta - alpha
    a = math.acosh((window * d + (alpha - d)) / ((alpha - d) * math.sin(alpha)))
    return d, a


@functools.lru_cache(maxsize=128)
def design(n: int, window: float, delta: float) -> tuple[float, float, float]:
    """Optimal (alpha, h, mu s_lo) of ``n`` nodes for shifted times in [s_lo, window s_lo].

    Minimises W&T's modelled error  e^{-2 pi d n/a} + eps e^{mu window s_lo (1 - sin alpha)}
    over alpha in (pi/4 - delta/2, pi/2 - delta), where both strip edges exist: a grid,
    then golden-section refinement (pure Python: no optimiser to import on the first call).
    """

    def log_err(alpha: float) -> float:
        d, a = _wt_terms(alpha, window, delta)
        growth = 2 * math.pi * (alpha - d) * n * (1 - math.sin(alpha)) / a
        x, y = -2 * math.pi * d * n / a, math.log(_EPS) + growth
        return max(x, y) + math.log1p(math.exp(-abs(x - y)))

    lo, hi = math.pi / 4 - delta / 2, math.pi / 2 - delta
    grid = [lo + (hi - lo) * i / 201 for i in range(1, 201)]
    k = min(range(len(grid)), key=lambda i: log_err(grid[i]))
    a, b = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
    g = (math.sqrt(5) - 1) / 2
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = log_err(c), log_err(d)
    while b - a > 1e-10:
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = log_err(c)
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = log_err(d)
    alpha = (a + b) / 2
    dd, aa = _wt_terms(alpha, window, delta)
    return alpha, aa / n, 2 * math.pi * (alpha - dd) * n / (aa * window)


@functools.lru_cache(maxsize=128)
def _unit_contour(n: int, window: float, delta: float):
    """Nodes, log nodes and quadrature weights of the contour centred (in log s) on s = 1."""
    alpha, h, mu_lo = design(n, window, delta)
    mu = mu_lo * math.sqrt(window)  # s_lo = 1/sqrt(window): s = 1 is the window's centre
    u = (np.arange(n) + 0.5) * h
    z = mu * (1.0 + np.sin(1j * u - alpha))
    w = mu * 1j * np.cos(1j * u - alpha) * (h / math.pi)
    for x in (z, w):
        x.flags.writeable = False
    logz = np.log(z)
    ew = np.exp(z) * w  # e^{s z} w at s = 1, the window's centre
    qx = _pairs(ew[None])  # ew as (Im, Re) pairs: the contraction's operand of one unit
    # the unit jump's and the unit slope's weights with their load transform 1/zu, 1/zu^2
    # folded in (a kink at 0 seen from s = 1; ``Plan.Qf``)
    qf = _pairs((ew / z)[None]), _pairs((ew / (z * z))[None])
    for x in (logz, ew, qx, *qf):
        x.flags.writeable = False
    return z, logz, w, ew, qx, qf


def _pairs(q: NDArray[np.complex128]) -> NDArray[np.float64]:
    """(R, N) complex weights as (Im, Re) pairs per row, (R, 2N, 1): the contraction's
    operand (Im(H Q) = Re H Im Q + Im H Re Q is one real dot product with H's float view)."""
    out = np.empty((*q.shape, 2))
    out[..., 0], out[..., 1] = q.imag, q.real
    return out.reshape(q.shape[0], -1, 1)


@functools.lru_cache(maxsize=128)
def _unit_powers(n: int, window: float, delta: float) -> NDArray[np.complex128]:
    """zu^d of the unit contour's nodes, d = 0 .. 2 CLUSTER_ORDER, shape (D, N), read-only:
    a row's p^d = zu^d / tau_a^d, so a group's sum_d M_d p^d is one product of its scaled
    moments M_d / tau_a^d with this table (``_rows``)."""
    zu = _unit_contour(n, window, delta)[0]
    out = np.empty((_FACTORIALS.size, n), dtype=np.complex128)
    out[0] = 1.0
    for d in range(1, out.shape[0]):
        out[d] = out[d - 1] * zu
    out.flags.writeable = False
    return out


class _RealMax(dict):
    """max Re log of the unit contour's nodes, per (N, window, delta)."""

    def __missing__(self, key):
        v = self[key] = float(_unit_contour(*key)[1].real.max())
        return v


_LOGZU_REAL_MAX = _RealMax()


def check_options(N: Any, window: Any, delta: Any) -> tuple[int, float, float]:
    """Validated contour options (``N`` None: :data:`DEFAULT_N`)."""
    if N is None:
        n = DEFAULT_N
    elif isinstance(N, bool) or not isinstance(N, int | np.integer) or N < 8:
        raise ValueError(f"N={N!r} is out of range: need an integer N >= 8")
    else:
        n = int(N)
    try:
        w, dl = float(window), float(delta)
    except (TypeError, ValueError):
        raise ValueError(f"window={window!r}, delta={delta!r}: need real numbers") from None
    if not (math.isfinite(w) and w > 1.0):
        raise ValueError(f"window={window!r} is out of range: need 1 < window < inf")
    if not (math.isfinite(dl) and 0.0 <= dl < math.pi / 2):
        raise ValueError(f"delta={delta!r} is out of range: need 0 <= delta < pi/2")
    return n, w, dl


_DEFAULT_OPTIONS: dict[str, Any] = {
    "N": DEFAULT_N,
    "window": DEFAULT_WINDOW,
    "delta": DEFAULT_DELTA,
}


def options(opts: dict[str, Any]) -> dict[str, Any]:
    """Validated contour options of the engine (``N``, ``window``, ``delta``; ``method`` may
    only be "hyperbola"): the dict every quantity passes on."""
    if not opts:
        return _DEFAULT_OPTIONS
    opts = dict(opts)
    method = opts.pop("method", "hyperbola")
    check_method(method)
    n, window, delta = check_options(
        opts.pop("N", None),
        opts.pop("window", DEFAULT_WINDOW),
        opts.pop("delta", DEFAULT_DELTA),
    )
    if opts:
        name = next(iter(opts))
        raise ValueError(
            f"{name}={opts[name]!r} is not an inversion option: need N, window or delta"
        )
    return {"N": n, "window": window, "delta": delta}


def check_method(method: Any) -> None:
    """The engine inverts on the hyperbola only (ValueError naming ``method`` otherwise)."""
    if method != "hyperbola":
        raise ValueError(
            f"method={method!r} is out of range: the evaluation core inverts on the 'hyperbola' "
            "contour (pdlsym.inversion.invert offers 'talbot' for single transforms)"
        )


# --------------------------------------------------------------------------- pieces


def _factorials(order: int) -> NDArray[np.float64]:
    return np.array([float(math.factorial(k)) for k in range(order + 1)])


_FACTORIALS = _factorials(2 * CLUSTER_ORDER)
_POWERS = np.arange(_FACTORIALS.size)[:, None]
_FACTORIALS.flags.writeable = _POWERS.flags.writeable = False


def clustered_pieces(
    load: Load | Force,
    flat: NDArray[np.float64],
    *,
    unit: float = 1.0,
    at_kink: float = 0.0,
    span: float = CLUSTER_SPAN,
    order: int = CLUSTER_ORDER,
):
    """The load's pieces as seen from each time: (jump0, idx, s, jumps, slopes).

    Every group of consecutive kinks t_i within ``span * (t - t_c)`` of its latest kink t_c is
    expanded about s = t - t_c (Taylor's theorem, d_i = t_c - t_i >= 0):

        sum_i w_i F(s + d_i) = sum_k F^(k)(s) M_k,   M_k = sum_i w_i d_i^k / k!,

    with F^(k)(s) = L^-1[p^k F(p)](s) from the same contour.  A ramp has M_0 = S - S = 0
    exactly and M_1 = S T = u0, so no digits are lost; a lone kink has M_0 = w, M_k = 0.

    Parameters
    ----------
    load : Load or Force
        The load (a Force has its load's pieces).
    flat : ndarray of float
        Flat evaluation times (s).
    unit : float
        Time unit of the moments (t0 for the dimensionless tau): M_k pairs with the k-th
        derivative with respect to t/unit.
    at_kink : float
        Shifted times 0 < t - t_i <= at_kink (s) count as t = t_i: a jump contributes its
        initial value (``jump0``), a slope nothing.
    span, order
        Kinks within ``span * (t - t_c)`` of the group's latest kink t_c are merged; the
        Taylor series has moments M_0 .. M_order.

    Returns
    -------
    jump0 : ndarray, shape (T,)
        Jumps at the kink itself (t - t_i <= at_kink), per time.
    idx, s : ndarray, shape (G,)
        For every (time, group): the index into ``flat`` and s = t - t_c > at_kink (s).
    jumps, slopes : ndarray, shape (D, G)
        The moments M_0 .. M_(D-1) of the group's jumps and slopes (D = order + 1; D = 1 for
        a load of one kink, whose only moment is M_0).
    """
    n = flat.size
    jump0 = np.zeros(n)
    pieces = _pieces(load) if _by_value(load) else load.pieces()
    empty = np.zeros((order + 1, 0))
    if len(pieces) == 1:  # one kink: one group per time after it, its moment M_0 = w only
        ti, ji, si = pieces[0]
        s = flat - ti if ti else flat
        idx = (s > at_kink).nonzero()[0]
        if ji != 0.0 and idx.size < n:
            jump0[(s >= 0.0) & (s <= at_kink)] = ji
        G = idx.size
        return jump0, idx, s[idx] if G < n else s, np.full((1, G), ji), np.full((1, G), si)
    if not pieces:
        return jump0, np.zeros(0, dtype=np.intp), np.zeros(0), empty, empty
    fact = _FACTORIALS[: order + 1] if order < _FACTORIALS.size else _factorials(order)
    head = np.empty(n)  # latest kink of the open group, per time
    head.fill(np.nan)
    mj = np.zeros((order + 1, n))
    ms = np.zeros((order + 1, n))
    out_idx, out_s, out_j, out_s_w = [], [], [], []

    def close(mask: NDArray[np.bool_] | None) -> None:
        # a time without an open group (head NaN) has zero moments already: only the open
        # groups (of the times in mask; None: all, at the end) are emitted and reset
        is_open = ~np.isnan(head)
        sel = np.flatnonzero(is_open if mask is None else mask & is_open)
        if mask is None and sel.size == n:  # the last groups, open at every time: as they are
            out_idx.append(sel)
            out_s.append(flat - head)
            out_j.append(mj)
            out_s_w.append(ms)
        elif sel.size:
            out_idx.append(sel)
            out_s.append(flat[sel] - head[sel])
            out_j.append(mj[:, sel])  # (fancy indexing copies)
            out_s_w.append(ms[:, sel])
            mj[:, sel] = 0.0
            ms[:, sel] = 0.0
            head[sel] = np.nan

    powers = _POWERS[: order + 1] if order < _FACTORIALS.size else np.arange(order + 1)[:, None]
    opened = False  # whether any group is open yet
    for ti, ji, si in reversed(pieces):
        s = flat - ti
        if ji != 0.0:
            jump0[(s >= 0.0) & (s <= at_kink)] += ji
        live = s > at_kink
        every = bool(live.all())  # every time after the kink: no gathering
        if not (every or live.any()):
            continue
        if not opened:  # the latest kink seen from the live times: each opens its group at
            opened = True  # ti, where d = 0 and the moments are (w, 0, 0, ..)
            if every:
                head.fill(ti)
            else:
                head[live] = ti
            for m, w in ((mj, ji), (ms, si)):
                if w == 0.0:  # (a moment of zero weight adds nothing)
                    continue
                if every:
                    m[0] += w
                else:
                    m[0, live] += w
            continue
        d = head - ti
        start = live & ~(d <= span * (flat - head))  # a new group (head NaN: no comparison holds)
        if start.any():
            close(start)
            head[start] = ti
        dk = np.where(start, 0.0, d / unit)[None, :] ** powers / fact[:, None]
        for m, w in ((mj, ji), (ms, si)):
            if w == 0.0:
                continue
            if every:
                m += w * dk
            else:
                m[:, live] += w * dk[:, live]
    close(None)
    if not out_idx:
        return jump0, np.zeros(0, dtype=np.intp), np.zeros(0), empty, empty
    return (
        jump0,
        np.concatenate(out_idx),
        np.concatenate(out_s),
        np.concatenate(out_j, axis=1),
        np.concatenate(out_s_w, axis=1),
    )


# --------------------------------------------------------------------------- plans


class Plan:
    """Nodes and summed weights of one load shape at a set of times (see the module doc).

    Attributes
    ----------
    n : int
        Number of times.
    units : tuple of int
        The units present, in the order of ``Q``'s first axis: 0 the jump, 1 the slope.
    rows : ndarray of int, shape (R,)
        The time of each (time, window) row, non-decreasing.
    size : int
        Number of (time, window) rows, R.
    starts, owners : ndarray of int
        First row of each time that has rows, and that time (for ``np.add.reduceat``).
    z : ndarray of complex, shape (R, N)
        Nodes in 1/tau (tau = t/t0).
    zt0, log_zt0 : ndarray of complex, shape (R, N)
        The nodes in 1/s (z/t0) and their logs (principal branch): a kernel's argument.
    Q : ndarray of complex, shape (len(units), R, N)
        sum_groups sum_d M_d z^d w e^{s z} of each row, per unit, for amplitude 1.
    Qx : ndarray of float, shape (R, len(units) 2N, 1)
        Q as (Im Q, Re Q) pairs per row: the contraction's operand.
    Qf : ndarray of float, shape (R, 2N, 1) or (1, 2N, 1)
        sum_u Q_u / z^(u+1) as (Im, Re) pairs: the weights with the unit load transforms
        1/p, 1/p^2 folded in, the operand of :func:`invert_nodes` (one row for every row
        when it does not depend on the row: a jump at 0, e^{s z} w / z = e^{zu} w / zu).
    jump0 : ndarray, shape (n,)
        Jumps at the kink itself (initial-value theorem), for amplitude 1.
    log_zt0_real_max : float
        An upper bound of ``log_zt0.real`` (lets one Rabotnov kernel skip its overflow guard).

    The node and weight arrays are made on first use where the plan was built without them
    (a call reads few of them, and a small call pays per array operation).
    """

    __slots__ = (
        "n", "units", "rows", "size", "starts", "owners", "_z", "_zt0", "_log_zt0", "_Q", "_Qx",
        "_Qf", "jump0", "any_jump0", "log_zt0_real_max", "log_row", "log_unit", "log_unit_real_max",
    )  # fmt: skip

    def __init__(self, n, units, rows, starts, owners, z, zt0, log_zt0, Q, Qx, jump0,
                 any_jump0, log_zt0_real_max, log_row=None, log_unit=None,
                 log_unit_real_max=-math.inf, Qf=None) -> None:  # fmt: skip
        # z, zt0, Q, Qx and Qf may be callables (made on first use), log_zt0, Q, Qx and Qf
        # None (derived from the others on first use)
        self.n, self.units, self.rows, self.starts, self.owners = n, units, rows, starts, owners
        self.size = int(rows.size)  # number of (time, window) rows
        self._z, self._zt0, self._log_zt0, self._Q, self._Qx, self._Qf = z, zt0, log_zt0, Q, Qx, Qf
        self.jump0, self.any_jump0, self.log_zt0_real_max = jump0, any_jump0, log_zt0_real_max
        self.log_row, self.log_unit = log_row, log_unit
        self.log_unit_real_max = log_unit_real_max  # max log_unit.real

    @property
    def z(self) -> NDArray[np.complex128]:
        """The nodes in 1/tau (R, N)."""
        if callable(self._z):
            self._z = self._z()
        return self._z

    @property
    def zt0(self) -> NDArray[np.complex128]:
        """The nodes in 1/s, z/t0 (R, N)."""
        if callable(self._zt0):
            self._zt0 = self._zt0()
        return self._zt0

    @property
    def log_zt0(self) -> NDArray[np.complex128]:
        """log(z/t0) (R, N) = ``log_row[:, None] + log_unit``: every row is the unit contour
        scaled."""
        if self._log_zt0 is None:
            self._log_zt0 = self.log_row[:, None] + self.log_unit
        return self._log_zt0

    @property
    def Q(self) -> NDArray[np.complex128]:
        """The summed weights per unit (U, R, N): ``Qx``'s (Im, Re) pairs as complex."""
        if callable(self._Q):
            self._Q = self._Q()
        elif self._Q is None:
            Qx = self.Qx
            pairs = Qx.reshape(Qx.shape[0], len(self.units), -1, 2).transpose(1, 0, 2, 3)
            self._Q = pairs[..., 1] + 1j * pairs[..., 0]
        return self._Q

    @property
    def Qx(self) -> NDArray[np.float64]:
        """``Q`` as (Im Q, Re Q) pairs per row (R, U 2N, 1): :func:`contract`'s operand."""
        if callable(self._Qx):
            self._Qx = self._Qx()
        elif self._Qx is None:
            Q = self.Q
            Qx = np.empty((Q.shape[1], Q.shape[0], Q.shape[2], 2))
            Qx[..., 0], Qx[..., 1] = Q.imag.transpose(1, 0, 2), Q.real.transpose(1, 0, 2)
            self._Qx = Qx.reshape(Q.shape[1], -1, 1)
        return self._Qx

    @property
    def Qf(self) -> NDArray[np.float64]:
        """sum_u Q_u / z^(u+1) as (Im, Re) pairs (R or 1, 2N, 1): :func:`invert_nodes`'s
        operand, the weights of a transfer given per unit load transform."""
        if callable(self._Qf):
            self._Qf = self._Qf()
        elif self._Qf is None:
            Q, zi = self.Q, 1.0 / self.z
            acc = None
            for i, u in enumerate(self.units):
                q = Q[i] * (zi if u == 0 else zi * zi)
                acc = q if acc is None else acc + q
            self._Qf = _pairs(acc) if acc is not None else np.zeros((0, 2 * self.z.shape[1], 1))
        return self._Qf

    @property
    def nbytes(self) -> int:
        return int(self.z.nbytes * 3 + self.Q.nbytes + self.Qx.nbytes)


class Points:
    """Points p of the Laplace domain (1/s) where a transfer is evaluated without an
    inversion: the frequency domain's p = i omega, a pole's neighbourhood.  A transfer reads
    the same attributes from it as from a :class:`Plan`'s nodes (``zt0``, ``log_zt0``), so
    ``transfer.k_star(cols, Points(p))`` is k*(p) by the one implementation the inversions
    use.

    Parameters
    ----------
    p : array_like of complex
        Finite, nonzero points, 1/s; evaluated as shape (1, p.size).
    """

    __slots__ = ("shape", "zt0", "log_zt0", "log_zt0_real_max")

    def __init__(self, p: Any) -> None:
        arr = np.asarray(p, dtype=complex)
        if not (np.all(np.isfinite(arr)) and np.all(arr != 0)):
            raise ValueError(f"p={p!r} is out of range: need finite, nonzero points (1/s)")
        self.shape = arr.shape
        self.zt0 = arr.reshape(1, -1)
        self.log_zt0 = np.log(self.zt0)
        self.log_zt0_real_max = float(np.max(self.log_zt0.real))


#: where a transfer is evaluated: an inversion's nodes or given points
Nodes = Plan | Points


def _shape(load: Load | Force) -> tuple[Load | Force, float]:
    """(the load of amplitude 1 with the same kinks, the amplitude): the response is linear."""
    typ = type(load)
    if typ is Step:
        a = load.u0  # type: ignore[union-attr]
        return (load, 1.0) if a == 1.0 or a == 0.0 else (_UNIT_STEP, a)
    if typ is Ramp:
        a = load.u0  # type: ignore[union-attr]
        if a == 1.0 or a == 0.0:
            return load, 1.0
        return Ramp(1.0, load.T), a  # type: ignore[union-attr]
    if typ is Force:
        inner, a = _shape(load.load)  # type: ignore[union-attr]
        return (load if inner is load.load else Force(inner)), a  # type: ignore[union-attr, arg-type]
    return load, 1.0


_UNIT_STEP = Step(1.0)
_UNIT_STEP_PIECES = _UNIT_STEP.pieces()
_M0, _NONE = np.zeros(1, dtype=np.intp), np.zeros(0, dtype=np.intp)


def _by_value(load: Load | Force) -> bool:
    """Whether equal loads are equal values (the built-in frozen loads): a user's Load
    subclass may be mutable and hash by identity, so its plans are never reused."""
    inner = load.load if isinstance(load, Force) else load
    return type(inner) in (Step, Ramp, History, Superposition)


def plan(
    load: Load | Force,
    flat: NDArray[np.float64],
    *,
    t0: float,
    N: int | None = None,
    window: float = DEFAULT_WINDOW,
    delta: float = DEFAULT_DELTA,
) -> tuple[Plan, float]:
    """The plan of ``load`` at the flat times ``flat`` (s, >= 0) and the load's amplitude.

    ``t0`` is the time unit of the nodes (p conjugate to tau = t/t0) and of the moments.
    Validated arguments only (contour options through :func:`check_options`).  Plans of
    built-in loads are cached per (shape, times, options); the returned amplitude weights
    every result (``contract``, ``Plan.jump0``)."""
    shape, amplitude = _shape(load)
    n = DEFAULT_N if N is None else N
    inner = shape.load if type(shape) is Force else shape
    # a step's plan is the unit contour scaled (a few array operations per call): built,
    # not looked up; other plans of the built-in loads are cached
    if type(inner) is not Step and _by_value(shape) and flat.size * n <= _CACHED_NODES:
        return _cached(shape, flat.tobytes(), float(t0), n, float(window), float(delta)), amplitude
    return _build(shape, flat, float(t0), n, float(window), float(delta)), amplitude


@functools.lru_cache(maxsize=64)
def _cached(load, times: bytes, t0: float, n: int, window: float, delta: float) -> Plan:
    return _build(load, np.frombuffer(times, dtype=np.float64), t0, n, window, delta)


def _build(load, flat, t0: float, n: int, window: float, delta: float) -> Plan:
    zu, logzu, wu, ewu, qxu, (qf0, qf1) = _unit_contour(n, window, delta)
    at_kink = TAU_MIN * t0
    if load is _UNIT_STEP:  # (every Step's shape)
        pieces = _UNIT_STEP_PIECES
    else:
        pieces = _pieces(load) if _by_value(load) else load.pieces()
    size = flat.size
    lo = (float(flat[0]) if size == 1 else float(flat.min())) if size else 0.0
    if len(pieces) == 1 and pieces[0][0] == 0.0 and size and lo > at_kink:
        # one kink at t = 0 seen from every time: one row per time, s = t at the centre of
        # its window 0, so e^{s z} w = e^{zu} w / tau exactly (the unit contour scaled by 1/t)
        # and, with the jump's load transform 1/z folded in, e^{zu} w / zu for every row
        _, ji, si = pieces[0]
        units = (0, 1) if ji != 0.0 and si != 0.0 else (0,) if ji != 0.0 else (1,) if si else ()
        if not units:
            return _empty(flat, n)

        def inv_tau() -> NDArray[np.float64]:
            return t0 / flat  # 1/tau

        def Qx() -> NDArray[np.float64]:
            i = inv_tau()
            if len(units) == 1:
                return ((ji if units[0] == 0 else si * t0) * i)[:, None, None] * qxu
            return np.concatenate([((ji * i)[:, None, None] * qxu),
                                   ((si * t0) * i)[:, None, None] * qxu], axis=1)  # fmt: skip

        # Q_0 / z = J e^{zu} w / zu, Q_1 / z^2 = S t0 tau e^{zu} w / zu^2 = S t e^{zu} w / zu^2
        Qf = (qf0 if ji == 1.0 else ji * qf0) if ji != 0.0 else None
        if si != 0.0:
            slope = (si * flat)[:, None, None] * qf1
            Qf = slope if Qf is None else Qf + slope
        log_row = -np.log(flat)  # log(z/t0) = log_row + log(zu)
        rows = np.arange(size)
        umax = _LOGZU_REAL_MAX[n, window, delta]
        bound = umax - math.log(lo)
        return Plan(size, units, rows, rows, rows, lambda: inv_tau()[:, None] * zu,
                    lambda: zu / flat[:, None], None, None, Qx, np.zeros(size), False, bound,
                    log_row, logzu, umax, Qf)  # fmt: skip
    jump0, idx, s, units, Qs, rows, inv, log_inv = _rows(
        pieces, load, flat, t0, at_kink, window, zu, wu, (n, window, delta)
    )
    if not idx.size or not units:
        return _empty(flat, n, jump0)
    if rows.size > 1:
        starts_mask = np.empty(rows.size, dtype=bool)
        starts_mask[0] = True
        np.not_equal(rows[1:], rows[:-1], out=starts_mask[1:])
        starts = np.flatnonzero(starts_mask)
    else:
        starts = np.zeros(1, dtype=np.intp)
    z = inv[:, None] * zu  # (R, N): the unit contour scaled by 1/tau_a
    log_row = log_inv - math.log(t0)  # log(z/t0) = log_row + log(zu)
    Q = Qs[0][None] if len(Qs) == 1 else np.stack(Qs)
    umax = _LOGZU_REAL_MAX[n, window, delta]
    bound = float(np.max(log_inv)) - math.log(t0) + umax
    # Qx (Q's pairs, for contract) and Qf (for invert_nodes) on first use
    return Plan(flat.size, units, rows, starts, rows[starts], z, lambda: z * (1.0 / t0), None,
                Q, None, jump0, bool(jump0.any()), bound, log_row, logzu, umax)  # fmt: skip


def units(load: Load | Force) -> tuple[int, ...]:
    """The units of a load's pieces: 0 if it jumps, 1 if its slope changes (a plan holds those
    seen from its times, a subset)."""
    typ = type(load)
    if typ is Step:  # (its pieces: a jump u0 at 0, none if u0 = 0)
        return (0,) if load.u0 != 0.0 else ()  # type: ignore[union-attr]
    if typ is Ramp:  # (a slope u0/T at 0 and its end at T)
        return (1,) if load.u0 / load.T != 0.0 else ()  # type: ignore[union-attr]
    if _by_value(load):  # the shape's: its pieces are the plan's (one pieces() per shape)
        return _units(_shape(load)[0])
    return tuple(u for u in (0, 1) if any(p[1 + u] != 0.0 for p in load.pieces()))


@functools.lru_cache(maxsize=256)
def _units(load) -> tuple[int, ...]:
    return tuple(u for u in (0, 1) if any(p[1 + u] != 0.0 for p in _pieces(load)))


@functools.lru_cache(maxsize=256)
def _pieces(load) -> tuple:
    """The pieces of a built-in (frozen, by-value) load."""
    return load.pieces()


def _empty(flat, n: int, jump0=None) -> Plan:
    """A plan with nothing to invert (no piece before any time, or a zero load)."""
    e = np.zeros((0, n), dtype=np.complex128)
    none = np.zeros(0, dtype=np.intp)
    j = np.zeros(flat.size) if jump0 is None else jump0
    return Plan(flat.size, (), none, none, none, e, e, e, np.zeros((0, 0, n), complex),
                np.zeros((0, 0, 1)), j, bool(j.any()), -math.inf)  # fmt: skip


def _rows(pieces, load, flat, t0, at_kink, window, zu, wu, contour):
    """The (time, window) rows of a load of several kinks (or a kink after 0): the groups of
    :func:`clustered_pieces`, each in the window of its time centred nearest to it, their
    weights summed per row.  A group's sum_d M_d z^d e^{sz} w is (sum_d (M_d / tau_a^d)
    zu^d) e^{sz} w: one product of its scaled moments with the unit contour's powers
    (``contour`` = (N, window, delta) keys them), whatever the number of moments."""
    jump0, idx, s, jumps, slopes = clustered_pieces(load, flat, unit=t0, at_kink=at_kink)
    moments = []  # per unit: its moments (a slope per unit tau is t0 m/s) and the nonzero ones
    for u, w in ((0, jumps), (1, slopes)):
        if w.shape[0] == 1:  # one kink: its moment M_0 only
            nz = _M0 if w.size and w.any() else _NONE
        else:
            nz = np.flatnonzero(w.any(axis=1)) if w.size else _NONE
        if len(nz):
            moments.append((u, w * t0 if u else w, nz))
    if not idx.size or not moments:
        return jump0, idx, s, (), [], idx, None, None
    lw = math.log(window)
    # window j of time t: centred on t window^-j, j = round(log(t/s)/log(window)) >= 0
    j = np.maximum(np.rint(np.log(flat[idx] / s) * (1.0 / lw)), 0.0)
    if idx.size > 1:
        key = idx * 4096.0 + j  # rows sorted by (time, window)
        order = np.argsort(key, kind="stable")
        key, idx, j, s = key[order], idx[order], j[order], s[order]
        moments = [(u, w[:, order], nz) for u, w, nz in moments]
        first = np.empty(key.size, dtype=bool)
        first[0] = True
        np.not_equal(key[1:], key[:-1], out=first[1:])
        head = np.flatnonzero(first)
        grp = np.cumsum(first) - 1 if head.size < idx.size else None
    else:
        head, grp = np.zeros(1, dtype=np.intp), None
    rows = idx[head] if grp is not None else idx
    jr = j[head] if grp is not None else j
    # the anchor of each row, tau_a = (t / t0) window^-j, and its nodes zu / tau_a
    log_inv = jr * lw - np.log(flat[rows] * (1.0 / t0))
    inv = np.exp(log_inv)
    w = inv[:, None] * wu
    wg, invg = (w, inv) if grp is None else (w[grp], inv[grp])
    ew = np.exp(((s * (1.0 / t0)) * invg)[:, None] * zu) * wg  # w e^{s z} = w e^{(s/tau_a) zu}
    Qs = []
    for _, mom, nz in moments:
        if nz[-1] == 0:  # M_0 only (one kink per group)
            q = mom[0][:, None] * ew
        else:
            D = int(nz[-1]) + 1
            with np.errstate(over="ignore", invalid="ignore"):  # 1/tau_a^d only where M_d != 0
                c = mom[:D].T * invg[:, None] ** _POWERS[:D, 0]  # (G, D): M_d / tau_a^d
            if not np.isfinite(c).all():
                c = np.where(mom[:D].T != 0.0, c, 0.0)
            q = (c @ _unit_powers(*contour)[:D]) * ew
        Qs.append(q if grp is None else np.add.reduceat(q, head, axis=0))
    return jump0, idx, s, tuple(u for u, _, _ in moments), Qs, rows, inv, log_inv


# --------------------------------------------------------------------------- the loop


def contract(plan: Plan, H: NDArray[np.complex128]) -> NDArray[np.float64]:
    """The inversion: Im sum_u sum_n H[..., u, r, n] Q[u, r, n] summed over each time's rows.

    Parameters
    ----------
    plan : Plan
    H : ndarray of complex, shape (..., len(plan.units), R, N)
        The transfer's transforms of the unit jump / slope response at ``plan.z``, per unit
        (in the order of ``plan.units``).

    Returns
    -------
    ndarray of float, shape (..., plan.n)
        The inverse at every time, for amplitude 1 (multiply by the plan's amplitude); the
        kink's initial value (``plan.jump0``) is not included.
    """
    lead = H.shape[:-3]
    if not plan.size:
        return np.zeros((*lead, plan.n))
    # Im(H Q) = Re H Im Q + Im H Re Q: one real dot product per row of H's (re, im) pairs
    # with the plan's (Im Q, Re Q) pairs over units and nodes (np.matmul treats each row on
    # its own: a row's value does not depend on the others in the call)
    U, R, N = H.shape[-3:]
    Hf = np.ascontiguousarray(H).reshape(-1, U, R, N).view(np.float64)  # (B, U, R, 2N)
    if U > 1:
        Hf = Hf.transpose(0, 2, 1, 3)
    per_row = np.matmul(Hf.reshape(-1, R, 1, U * 2 * N), plan.Qx)[..., 0, 0]  # (B, R)
    return _per_time(plan, per_row, lead)


def _per_time(plan: Plan, per_row: NDArray[np.float64], lead: tuple) -> NDArray[np.float64]:
    """The rows' values (B, R) summed per time: (*lead, plan.n)."""
    if plan.size == plan.n and plan.starts is plan.rows:  # row i is time i (a kink at 0)
        return per_row.reshape(*lead, plan.n)
    out = np.zeros((*lead, plan.n))
    if plan.starts.size == plan.size:  # one row per time
        out.reshape(-1, plan.n)[:, plan.rows] = per_row
    else:
        out.reshape(-1, plan.n)[:, plan.owners] = np.add.reduceat(per_row, plan.starts, axis=1)
    return out


def contract_nodes(plan: Plan, phi: NDArray[np.complex128]) -> NDArray[np.float64]:
    """The inversion of a transfer given per unit load transform: Im sum_n phi[..., r, n]
    Qf(r, n) summed over each time's rows, Qf = sum_u Q_u / z^(u+1) (``Plan.Qf``: the unit
    jump's 1/p and the unit slope's 1/p^2 are in the weights, so one product serves every
    unit).

    Parameters
    ----------
    plan : Plan
    phi : ndarray of complex, shape (..., R, N)
        The transfer at ``plan.z`` (the load's 1/z or 1/z^2 not included).

    Returns
    -------
    ndarray of float, shape (..., plan.n)
        For amplitude 1; the kink's initial value (``plan.jump0``) is not included.
    """
    lead = phi.shape[:-2]
    if not plan.size:
        return np.zeros((*lead, plan.n))
    R, N = phi.shape[-2:]
    Pf = np.ascontiguousarray(phi, dtype=np.complex128).view(np.float64)  # (re, im) pairs
    per_row = np.matmul(Pf.reshape(-1, R, 1, 2 * N), plan.Qf)[..., 0, 0]  # (B, R)
    return _per_time(plan, per_row, lead)


def invert_nodes(
    plan: Plan, amplitude: float, phi: NDArray[np.complex128] | None, phi0: NDArray[Any] | None
) -> NDArray[np.float64]:
    """The inverse of a transfer given by its values: ``phi`` (..., R, N) at ``plan.z`` (per
    unit load transform, the load's 1/z or 1/z^2 not included) and ``phi0`` (...), its
    initial value (the limit p -> inf, for a kink at a time itself; None if the plan has
    none).  Returns (..., plan.n) for the load's amplitude: the one place where a coupled
    transfer meets the contraction."""
    part: Any = 0.0
    if plan.any_jump0:  # t = t_i: the initial-value theorem
        part = np.asarray(phi0)[..., None] * (plan.jump0 * amplitude)
    if plan.size and phi is not None:
        part = part + contract_nodes(plan, phi) * amplitude
    return np.asarray(part, dtype=float)
