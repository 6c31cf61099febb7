"""Time-domain factors T_k(t), G_k(t) of the separated solution, from the generated ``time_factors``.

The generated module gives the Laplace-domain factors (paper, (2.9)-(2.11); p conjugate to
the dimensionless time tau = t/t0, f(p) = -1 + K*(p/t0))::

    T_1 = u0hat,   T_2 = -(p^2 u0hat - p u0(0+))/f,   T_(k+1) = -p^2 T_k/f,   G_k = -f T_k,

displacement u = h sum_k eps^(k-1) T_k(tau) W_k(r), stress sigma = E0 sum_k eps^(k-1) G_k(tau) S_k(r).

What is evaluated
-----------------
A load is a sum of pieces (t_i, J_i, S_i): a jump J_i and a slope change S_i at t_i
(:meth:`pdlsym.loads.Load.pieces`).  For a piece at t_i = 0 the transforms are
u0hat = J/p + S/p^2, u0(0+) = J; a delayed piece is the same function of t - t_i (time-shift
theorem: no delay factor e^{-p t_i} ever reaches a contour).  For every order k the runtime
inverts the generated T_k and G_k of the unit jump (u0hat = 1/p, u0(0+) = 1) and of the unit
slope (u0hat = 1/p^2, u0(0+) = 0) on a hyperbola contour at all shifted times t - t_i > 0 and
sums the pieces.

* **Order 1** is a function: G_1 = (1 - K*) u0hat is the hereditary response
  int_0^t R(t - s) du0(s) and T_1 = u0hat is u0(t) itself -- when the generated T_1 equals
  u0hat on the contour nodes exactly, u0(t) is used as is (no inversion).  At t = t_i the
  jump contributes J_i R(0+) (initial-value theorem) to G_1 and J_i to T_1.
* **Orders k >= 2** carry distributions at the kinks: T_k and G_k contain polynomials in p
  (Dirac impulses and their derivatives at t_i) plus a part that decays like K*(p).  A
  contour integral of a polynomial times e^{pt} is zero for t > 0, so inverting the whole
  T_k on the contour gives exactly the **regular part for t > t_i**; the impulses at the
  kinks are not represented, and at t = t_i itself the piece contributes 0 (the regular part
  may be singular there, e.g. like (t - t_i)^(gamma-1) for a ramp and a Rabotnov kernel).
  Factors without a regular part -- identically zero, or a constant (an impulse at the kink)
  -- are recognised on exact probes and skipped: for a step T_k = G_k = 0 for k >= 2, and for
  ramps and histories G_2 = L[t0^2 u0''] is a sum of impulses, so the order-eps stress
  correction is exactly zero between kinks, while the order-eps displacement is not.

Force control
-------------
For a :class:`pdlsym.forces.Force` (force per unit root height F(t), N/m) the root motion is
u0*(p) = F*(p)/k*(p), k*(p) = k_el (1 - K*(p)) (:mod:`pdlsym.forces`): the same pieces, with
the unit jump and slope of the *force* giving u0hat = 1/(p (1 - K*)) and 1/(p^2 (1 - K*)),
u0(0+) = 1/R(0+) and 0, and weights J_i/(h k_el), S_i t0/(h k_el).  The generated T_k, G_k
are evaluated with that u0hat -- one inversion, the one above.  Order 1 is then inverted for
the displacement too (T_1 = u0(t) is the creep response, not known in advance), and
G_1 = (1 - K*) u0hat = F*/(h k_el) is the applied force itself (the creep compliance
convolved with the relaxation function is the identity).  Orders k >= 2 are the ligament's
eps-corrections for that root motion, regular part for t > t_i as above; they are not zero
for a step force (G_2 = L[t0^2 u0''] and the creep has curvature), and the root's own
equilibrium is kept at order 0 (k* has no eps-term), so the reaction force is -F plus the
order-eps inertia of the ligament.

Everything is vectorised over kernels: ``kernels`` may hold many kernels (a parameter study),
evaluated together on one set of contour nodes (:func:`pdlsym.kernels.one_minus_K_star`).
"""

from __future__ import annotations

import functools
import itertools
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _validate as _v
from .forces import Force, check_displacement
from .inversion import (
    DEFAULT_DELTA,
    DEFAULT_WINDOW,
    Contour,
    _check_contour_options,
    _int_param,
    clustered_pieces,
)
from .kernels import Kernel, one_minus_K_star_rows, one_minus_K_star_unchecked
from .loads import History, Load, Ramp, Step, Superposition
from .solution import Solution

__all__ = ["KINDS", "Point", "at_own_times", "evaluate", "point", "time_factors", "trim"]

#: "stress": G_k; "displacement": T_k
KINDS = ("stress", "displacement")


def _kernels(kernels: Kernel | Sequence[Kernel]) -> tuple[Kernel, ...]:
    ks = (kernels,) if isinstance(kernels, Kernel) else tuple(kernels)
    if not ks:
        raise ValueError("kernels is empty: need at least one pdlsym Kernel")
    for i, k in enumerate(ks):
        if not isinstance(k, Kernel):
            raise ValueError(
                f"kernel={k!r} is invalid: need a pdlsym Kernel (Rabotnov, Prony, Elastic)"
            )
        del i
    return ks


def _check_method(method: str) -> None:
    if method != "hyperbola":
        raise ValueError(
            f"method={method!r} is out of range: the evaluation core inverts on the 'hyperbola' "
            "contour (pdlsym.inversion.invert offers 'talbot' for single transforms)"
        )


def time_factors(
    solution: Solution,
    kernels: Kernel | Sequence[Kernel],
    load: Load | Force,
    t: ArrayLike,
    *,
    t0: float,
    h: float,
    kind: str = "stress",
    orders: int | None = None,
    stiffness: float | None = None,
    method: str = "hyperbola",
    N: int | None = None,
    window: float = DEFAULT_WINDOW,
    delta: float = DEFAULT_DELTA,
) -> NDArray[np.float64]:
    """G_k(t) (``kind="stress"``) or T_k(t) (``kind="displacement"``), dimensionless.

    Parameters
    ----------
    solution : Solution
        The bound generated module (:func:`pdlsym.solution.bind`).
    kernels : Kernel or sequence of Kernel
        One or many kernels (K); all are evaluated on the same contour nodes.
    load : Load or Force
        Root displacement u0(t) in m, or a :class:`~pdlsym.forces.Force` F(t) in N/m.
    t : array_like
        Times in s, ``>= 0``, any shape.
    t0, h : float
        Characteristic time (s) and root height (m): tau = t/t0, loads divided by h.
    kind : {"stress", "displacement"}
    orders : int, optional
        Number of eps-terms (default: all of the module's).
    stiffness : float, optional
        k_el in N/m^2 (:func:`pdlsym.quantities.elastic_stiffness`), needed for a Force
        (``u0*/h = F*/(h k_el (1 - K*))``); ignored for a displacement load.
    method, N, window, delta
        Contour options (see :func:`pdlsym.inversion.invert`); only the hyperbola.

    Returns
    -------
    ndarray, shape ``(orders, K, *t.shape)``
        The factor of order k for kernel j at every time (multiply by eps^(k-1) and by the
        unit field of order k).
    """
    if kind not in KINDS:
        raise ValueError(f"kind={kind!r} is invalid: need 'stress' or 'displacement'")
    _check_method(method)
    force = isinstance(load, Force)
    if not force and not isinstance(load, Load):
        raise ValueError(
            f"load={load!r} is invalid: need a pdlsym load (Step, Ramp, History) or a Force"
        )
    scale = h * _stiffness(stiffness) if force else h
    ks = _kernels(kernels)
    nk = solution.orders if orders is None else int(orders)
    if not 1 <= nk <= solution.orders:
        raise ValueError(
            f"orders={orders!r} is out of range: need 1 <= orders <= {solution.orders} "
            f"(the eps-terms of spec {solution.name!r})"
        )
    if N is not None:
        N = _int_param("N", N, 8)
    window, delta = _check_contour_options(window, delta)
    return evaluate(
        solution, ks, load, _v.times(t), t0=float(t0), h=float(h), scale=float(scale),
        kind=kind, orders=nk, N=N, window=window, delta=delta,
    )  # fmt: skip


class _Plan:
    """Everything of one evaluation that depends on the load and the times but not on the
    kernels: the clustered pieces, the (unit, order, derivative) triples to invert, the
    contour (its exps are computed on first use and kept) and the unit transforms on its
    nodes.  Cached by :func:`_plan`, so that a loop over kernels (a fit, an optimiser, Monte
    Carlo over kernel parameters) pays for none of it twice."""

    __slots__ = (
        "n", "jump0", "idx", "units", "todo", "exact_T1", "t1_is_u0hat", "T1", "contour",
        "z", "zt0", "log_zt0", "pre", "higher", "zero_w", "weights", "nbytes", "fused",
        "live_orders", "any_jump0", "point",
    )  # fmt: skip
    # set in __init__; None when there is nothing to invert
    contour: Any
    z: Any
    zt0: Any
    log_zt0: Any
    fused: Any

    def __init__(
        self, solution, load, flat, *, t0, h, scale, kind, orders, N, window, delta
    ) -> None:
        n = flat.size
        stress = kind == "stress"
        force = isinstance(load, Force)
        self.n = n
        # close kinks as moments (no cancellation after short ramps); s <= TAU_MIN t0 is the kink
        jump0, idx, s, jumps, slopes = clustered_pieces(load, flat, unit=t0, at_kink=TAU_MIN * t0)
        # dimensionless pieces: u0/h (or F/(h k_el)) against tau = t/t0 (a slope in m/s becomes
        # t0/h per unit tau)
        jumps, slopes = jumps / scale, slopes * (t0 / scale)
        self.jump0, self.idx = jump0 / scale, idx
        self.units = [(jmp, w) for jmp, w in ((True, jumps), (False, slopes)) if np.any(w != 0.0)]
        # the (unit, order, derivative) triples that have a regular part and a nonzero moment;
        # T_1 = u0hat is u0(t) itself
        self.t1_is_u0hat = _is_u0hat(solution)
        self.exact_T1 = not stress and not force and self.t1_is_u0hat
        moments = [np.flatnonzero(np.any(w != 0.0, axis=1)).tolist() for _, w in self.units]
        self.todo = [
            (u, o, d)
            for u, (jmp, _) in enumerate(self.units)
            for o in range(orders)
            if not _no_regular_part(solution, jmp, stress, force)[o]
            and not (o == 0 and self.exact_T1)
            for d in moments[u]  # the nonzero moments M_d of this unit
        ]
        self.T1 = np.asarray(load.value(flat), dtype=float) / h if self.exact_T1 else None
        self.any_jump0 = bool(np.any(self.jump0 != 0.0))
        # orders after the last one with a triple are zero (order 1 may hold u0 or R(0+) J)
        self.live_orders = max([o + 1 for _, o, _ in self.todo], default=1)
        self.contour = self.z = self.zt0 = self.log_zt0 = None
        self.pre: list = []
        self.higher: set[int] = set()
        self.weights: list = []
        self.zero_w: list = []
        self.nbytes = 0
        self.fused = None
        self.point: Any = False  # the Point of a one-time plan (:func:`point`), once asked for
        if not (idx.size and self.todo):
            return
        c = Contour(s / t0, N=N, window=window, delta=delta)
        self.contour, self.z = c, c.nodes
        self.zt0 = c.nodes / t0
        self.log_zt0 = np.log(self.zt0)  # shared by every kernel's (tau p)^gamma
        # order-1 stress of a displacement load is (1 - K*) u0hat: the kernel-independent
        # factor u0hat p^d of each triple is computed here once
        with np.errstate(over="ignore", invalid="ignore"):  # p^d: only where M_d != 0
            zpow = [c.nodes**d for d in range(max(d for _, _, d in self.todo) + 1)]
            for u, o, d in self.todo:
                jmp = self.units[u][0]
                if o == 0 and self.t1_is_u0hat and not force:
                    Fhat = 1.0 / c.nodes if jmp else 1.0 / (c.nodes * c.nodes)
                    self.pre.append(Fhat * zpow[d] if d else Fhat)
                else:
                    self.pre.append(zpow[d] if d else None)
                    self.higher.add(u)
        for u, _, d in self.todo:
            w = self.units[u][1][d]
            self.weights.append(w)
            # p^d overflows on the nodes of tiny s, whose moment M_d (d >= 1) is zero
            self.zero_w.append(np.flatnonzero(w == 0.0) if d else None)
        # the unit transforms, and the contour's weights and exps (kept once computed)
        self.nbytes = sum(x.nbytes for x in self.pre if x is not None) + 40 * idx.size * c.N
        self.fused = self._fuse() if stress and not force and self.t1_is_u0hat else None

    def _fuse(self):
        """Order 1 of a displacement load is linear in the kernel's 1 - K* on the nodes:

            G_1(t) = Im sum_(windows w) sum_n (1 - K*)(z_wn) Q(t, w, n),
            Q(t, w, n) = sum_(shifted times s of t in window w) sum_(triples of order 1)
                         M_d(s) u0hat(z_wn) z_wn^d h_wn e^{s z_wn}

        (h_wn: the quadrature weights of window w).  Q is summed here once over the triples
        (jump, slope and their moments) and over the pieces whose shifted times share a
        window, so a call costs one product with the kernel's values per (time, window) --
        the terms of the contour sum, added in another order.  A load of many pieces then
        costs about as much per call as a step.  Sets ``fused`` = (Q, the time of each row,
        the row range of each window), or None when Q would be large (then every call sums
        the triples itself)."""
        c = self.contour
        mine = [i for i, (_, o, _) in enumerate(self.todo) if o == 0]
        if not mine:
            return None
        order = c._order
        idx = self.idx[order]
        rows_t, rows_w, blocks, size = [], [], [], 0
        with np.errstate(over="ignore", invalid="ignore"):
            for w, (i, j) in enumerate(c._bounds):
                for lo in range(i, j, _FUSE_CHUNK):
                    hi = min(j, lo + _FUSE_CHUNK)
                    e = np.exp(c._ts[lo:hi, None] * c.nodes[w])  # (rows, N)
                    q = np.zeros((hi - lo, c.N), dtype=np.complex128)
                    for k in mine:
                        m = self.weights[k][order[lo:hi]]
                        term = m[:, None] * ((self.pre[k][w] * c._weights[w]) * e)
                        if self.zero_w[k] is not None:  # p^d overflowed where M_d = 0
                            term[m == 0.0] = 0.0
                        q += term
                    # pieces of the same time in this window: one row (one row is one time)
                    t_of, first = (
                        np.unique(idx[lo:hi], return_inverse=True)
                        if hi - lo > 1
                        else (idx[lo:hi], None)
                    )
                    if t_of.size < hi - lo:
                        agg = np.zeros((t_of.size, c.N), dtype=np.complex128)
                        np.add.at(agg, first, q)
                        q = agg
                    else:  # one shifted time per time (a step): rows stay in s order
                        t_of = idx[lo:hi]
                    size += q.nbytes
                    if size > _FUSED_BYTES:
                        return None
                    rows_t.append(t_of)
                    rows_w.append(np.full(t_of.size, w))
                    blocks.append(q)
        Q = np.concatenate(blocks)
        win = np.concatenate(rows_w)
        spans = np.searchsorted(win, np.arange(len(c._bounds) + 1))
        self.nbytes += Q.nbytes
        return Q, np.concatenate(rows_t), spans, win


#: largest fused order-1 sum Q kept in a plan (bytes; above it each call sums the triples)
#: and the rows of shifted times fused at a time
_FUSED_BYTES, _FUSE_CHUNK = 1 << 25, 1 << 14
#: up to this many fused rows a call gathers the kernel's values per row (one einsum pair)
#: instead of looping over the windows
_GATHER_ROWS = 4096
#: plans of the last evaluations (load, times, options), at most _PLAN_BYTES in all
_PLANS: dict = {}
_PLAN_BYTES = 1 << 26


#: loads whose equality is equality of their values (frozen dataclasses of floats and tuples):
#: the only ones a plan (or a memoised call, :class:`pdlsym.Model`) is kept for -- a Load
#: subclass of a user may be mutable and hash by identity
VALUE_LOADS = (Step, Ramp, History, Superposition)


def by_value(load: Load | Force) -> bool:
    """Whether ``load`` (or the load a Force wraps) is one of :data:`VALUE_LOADS`."""
    return type(load.load if type(load) is Force else load) in VALUE_LOADS


def _plan(solution, load, flat, **opts) -> _Plan:
    if not by_value(load):  # a user's load may change under the same hash: no reuse
        return _Plan(solution, load, flat, **opts)
    key = (solution, type(load), load, flat.tobytes(), *opts.values())
    plan = _PLANS.get(key)
    if plan is not None:
        return plan
    plan = _PLANS[key] = _Plan(solution, load, flat, **opts)
    try:  # the oldest first; another thread (a threaded sweep) may be evicting too
        total = sum(p.nbytes for p in list(_PLANS.values()))
        while len(_PLANS) > 1 and (total > _PLAN_BYTES or len(_PLANS) > 64):
            total -= _PLANS.pop(next(iter(_PLANS))).nbytes
    except (KeyError, RuntimeError, StopIteration):
        pass
    return plan


def evaluate(
    solution: Solution,
    ks: tuple[Kernel, ...],
    load: Load | Force,
    T: NDArray[np.float64],
    *,
    t0: float,
    h: float,
    scale: float,
    kind: str,
    orders: int,
    N: int | None = None,
    window: float = DEFAULT_WINDOW,
    delta: float = DEFAULT_DELTA,
    trimmed: bool = False,
) -> NDArray[np.float64]:
    """:func:`time_factors` without validation, for callers that validated every argument
    (:class:`pdlsym.Model` validates once at its public boundary): ``ks`` a tuple of kernels,
    ``T`` times in s (>= 0, finite), ``scale`` = h (displacement) or h k_el (Force).

    The kernel-independent work is cached per (load, times, options) (:class:`_Plan`).
    ``trimmed``: drop the trailing orders that vanish identically (as :func:`trim`, known
    from the plan without looking at the values).
    """
    force = isinstance(load, Force)
    stress = kind == "stress"
    flat = T.ravel()
    K, n, nk = len(ks), flat.size, orders
    plan = _plan(
        solution, load, flat, t0=t0, h=h, scale=scale, kind=kind, orders=nk, N=N,
        window=window, delta=delta,
    )  # fmt: skip
    if trimmed:  # orders without a triple are exactly zero: not even allocated
        nk = plan.live_orders
    out = np.zeros((nk, K, n))
    if plan.exact_T1:
        out[0] = plan.T1
    elif plan.any_jump0:
        initial = np.array([k.initial for k in ks])
        # initial-value theorem: G_1(0+) = J R(0+), T_1(0+) = J; under force control
        # u0(0+) = J / R(0+) and G_1(0+) = J
        at0 = (initial if stress else np.ones(K)) / (initial if force else 1.0)
        out[0] += at0[:, None] * plan.jump0
    todo = plan.todo
    if plan.contour is None:
        return out.reshape(nk, K, *T.shape)
    c, z, idx = plan.contour, plan.z, plan.idx
    if plan.fused is not None:
        todo = [x for x in todo if x[1] > 0]
        _fused_order1(plan, ks, out[0])
        if not todo:
            return out.reshape(nk, K, *T.shape)
    nb = -(-K // max(1, _BATCH_NODES // (len(todo) * z.size)))  # kernel batches
    bounds = [0, K] if nb == 1 else np.linspace(0, K, nb + 1).astype(int)
    for k0, k1 in itertools.pairwise(bounds):
        kk = ks[k0:k1]
        B = len(kk)
        omk = one_minus_K_star_unchecked(kk, plan.zt0, plan.log_zt0)  # (B, W, N)
        f = -omk  # f = -1 + K*
        TF = {}
        if plan.higher:
            unit_args = [_unit(z, f, jmp, force, kk) for jmp, _ in plan.units]
            # T_1 = u0hat was established on exact probes: order 1 needs no generated call
            TF = {
                u: (solution.time_factors(z, f, *unit_args[u]), unit_args[u]) for u in plan.higher
            }
        vals = np.empty((len(todo), B, *z.shape), dtype=np.complex128)
        with np.errstate(over="ignore", invalid="ignore"):  # p^d: only where M_d != 0
            for i, (u, o, _) in enumerate(todo):
                pre = plan.pre[plan.todo.index((u, o, _))]
                if u not in TF or (o == 0 and plan.t1_is_u0hat and not force):
                    np.multiply(omk, pre, out=vals[i])  # (1 - K*) u0hat p^d
                    continue
                tf, args = TF[u]
                X = args[0] if (o == 0 and plan.t1_is_u0hat) else tf[o]
                v = omk * X if stress else X
                vals[i] = v if pre is None else v * pre
            inv = c.apply(vals)  # (triples, B, S)
        for i, (u, o, d) in enumerate(todo):
            j = plan.todo.index((u, o, d))
            contrib = plan.weights[j] * inv[i]
            zw = plan.zero_w[j]
            if zw is not None and zw.size:
                contrib[:, zw] = 0.0
            if B == 1:
                out[o, k0] += np.bincount(idx, weights=contrib[0], minlength=n)
            else:
                rows = (np.arange(B)[:, None] * n + idx[None, :]).ravel()
                out[o, k0:k1] += np.bincount(
                    rows, weights=contrib.ravel(), minlength=B * n
                ).reshape(B, n)
    return out.reshape(nk, K, *T.shape)


def _fused_order1(plan: _Plan, ks: tuple[Kernel, ...], out0: NDArray[np.float64]) -> None:
    """Add G_1 of every kernel to ``out0`` (K, n) from the plan's fused sum (``_Plan._fuse``)."""
    Q, t_of, spans, row_win = plan.fused
    K, n = len(ks), out0.shape[1]
    if K == 1 and n == 1:  # one kernel at one time: the sum of :class:`Point` (same values)
        omk = one_minus_K_star_unchecked(ks, plan.zt0, plan.log_zt0)[0, row_win]
        out0[0, 0] += _im_sum(omk.ravel(), Q.real.ravel(), Q.imag.ravel())
        return
    res = np.empty((K, Q.shape[0]))
    step = max(1, _BATCH_NODES // plan.zt0.size)
    for k0 in range(0, K, step):
        kk = ks[k0 : k0 + step]
        omk = one_minus_K_star_unchecked(kk, plan.zt0, plan.log_zt0)  # (B, W, N)
        if Q.shape[0] <= _GATHER_ROWS:  # few rows: each row with its window's values at once
            o = omk[:, row_win]  # (B, rows, N)
            res[k0 : k0 + len(kk)] = np.einsum("brn,rn->br", o.real, Q.imag) + np.einsum(
                "brn,rn->br", o.imag, Q.real
            )
            continue
        for w in range(omk.shape[1]):  # Im sum_n omk Q, window by window (einsum, no BLAS)
            i, j = spans[w], spans[w + 1]
            if j > i:
                o = omk[:, w]
                res[k0 : k0 + len(kk), i:j] = np.einsum(
                    "bn,sn->bs", o.real, Q[i:j].imag
                ) + np.einsum("bn,sn->bs", o.imag, Q[i:j].real)
    if K == 1:
        out0[0] += np.bincount(t_of, weights=res[0], minlength=n)
    else:
        rows = (np.arange(K)[:, None] * n + t_of[None, :]).ravel()
        out0 += np.bincount(rows, weights=res.ravel(), minlength=K * n).reshape(K, n)


def _im_sum(omk, q_real, q_imag) -> float:
    """Im sum_i omk_i Q_i of flat arrays: two real dot products (no complex temporaries)."""
    return float(np.dot(omk.real, q_imag) + np.dot(omk.imag, q_real))


class Point:
    """The order-1 stress factor G_1(t) of a displacement load at one time t, for any kernel:
    the fused sum of its plan (:meth:`_Plan._fuse`) flattened over the windows of t's
    shifted times,

        G_1(t) = Im sum_(w, n) (1 - K*)(z_wn) Q(t, w, n),

    one kernel evaluation on those nodes and two real dot products per call (what
    :func:`evaluate` computes for one kernel at one time, with the same values).  Holds
    copies of the plan's arrays, a few kB.  Built by :func:`point`."""

    __slots__ = ("zt0", "log_zt0", "log_zt0_real_max", "q_real", "q_imag")

    def __init__(self, plan: _Plan) -> None:
        Q, _, _, row_win = plan.fused
        self.zt0 = plan.zt0[row_win].ravel()
        self.log_zt0 = plan.log_zt0[row_win].ravel()
        # bounds |(tau p)^gamma| so that a Rabotnov kernel can skip its overflow guard
        self.log_zt0_real_max = float(self.log_zt0.real.max())
        self.q_real = np.ascontiguousarray(Q.real).ravel()
        self.q_imag = np.ascontiguousarray(Q.imag).ravel()
        for a in (self.zt0, self.log_zt0, self.q_real, self.q_imag):
            a.flags.writeable = False

    def order1(self, kernel: Kernel) -> float:
        """G_1(t) for ``kernel`` (dimensionless, per unit u0/h of the load)."""
        omk = one_minus_K_star_unchecked((kernel,), self.zt0, self.log_zt0, self.log_zt0_real_max)
        return 0.0 + _im_sum(omk[0], self.q_real, self.q_imag)


def point(
    solution: Solution, load: Load, t: float, *, t0: float, h: float, orders: int
) -> Point | None:
    """G_1 of a displacement ``load`` at one time ``t`` (s, > 0) as a :class:`Point`, or None
    when the stress factor there is more than the fused order-1 sum (an order >= 2 with a
    regular part, a jump at t itself, nothing to invert): then :func:`evaluate` is the path.

    Validated arguments only (as :func:`evaluate`); the plan is the one :func:`evaluate`
    builds and caches for these arguments (``kind="stress"``, default contour options)."""
    plan = _plan(
        solution, load, np.array([t], dtype=float), t0=t0, h=h, scale=h, kind="stress",
        orders=orders, N=None, window=DEFAULT_WINDOW, delta=DEFAULT_DELTA,
    )  # fmt: skip
    if plan.point is False:  # shared by every Model (kernel) that asks for this plan
        only_order1 = plan.fused is not None and not any(o for _, o, _ in plan.todo)
        plan.point = Point(plan) if only_order1 and not plan.any_jump0 else None
    return plan.point


def _stiffness(stiffness: float | None) -> float:
    if stiffness is None:
        raise ValueError(
            "stiffness=None is invalid for a Force load: need k_el > 0 in N/m^2 "
            "(pdlsym.quantities.elastic_stiffness)"
        )
    k = _v.real("stiffness", stiffness)
    if not k > 0.0:
        raise ValueError(f"stiffness={k!r} is out of range: need 0 < stiffness < inf (N/m^2)")
    return k


def _unit(z, f, jump: bool, force: bool, kernels: Sequence[Kernel]):
    """(u0hat, u0(0+)) of the unit jump (or slope) of the displacement, or of the force:
    u0hat = F*/(1 - K*) = -F*/f, u0(0+) = F(0+)/R(0+) (:mod:`pdlsym.forces`)."""
    Fhat = 1.0 / z if jump else 1.0 / (z * z)
    if not force:
        return Fhat, 1.0 if jump else 0.0
    init = np.array([k.initial for k in kernels]).reshape(-1, *([1] * z.ndim))
    return -Fhat / f, (1.0 / init if jump else 0.0)


def trim(X: NDArray[np.float64]) -> NDArray[np.float64]:
    """Drop trailing orders whose factor is zero everywhere (e.g. T_k, G_k of a step, k >= 2),
    so that only the fields of the orders that contribute are evaluated."""
    k = X.shape[0]
    while k > 1 and not np.any(X[k - 1]):
        k -= 1
    return X[:k]


#: Shifted times below TAU_MIN t0 count as the kink itself (their limit s -> 0+, an error of
#: order TAU_MIN); the contour's nodes scale like 1/s and overflow for smaller s.
TAU_MIN = 1e-150
#: Largest t / t0 accepted: beyond it the nodes' squares underflow.
TAU_MAX = 1e150

#: complex values per kernel batch (kernels x pairs x nodes): bounds the memory of a large study
_BATCH_NODES = 1 << 19


def _probe(
    solution: Solution, jump: bool, stress: bool, force: bool = False
) -> NDArray[np.float64]:
    """The factors of the unit jump/slope at p = 2, 4, 8 and f = -1/2, -1/4: shape (6, orders).

    Powers of two make every product and sum of the generated rational expression exact.
    For a force, u0hat = -F*/f and u0(0+) = 1 (R(0+) = 1 here: f is a free variable).
    """
    vals = []
    for p in (2.0, 4.0, 8.0):
        for f in (-0.5, -0.25):
            U0hat = 1.0 / p if jump else 1.0 / (p * p)
            if force:
                U0hat = -U0hat / f
            with np.errstate(all="ignore"):
                tf = np.asarray(
                    solution.time_factors(
                        np.array(p), np.array(f), np.array(U0hat), np.array(1.0 if jump else 0.0)
                    )
                ).reshape(solution.orders)
            vals.append(-f * tf if stress else tf)
    return np.array(vals)


@functools.lru_cache(maxsize=64)
def _is_u0hat(solution: Solution) -> bool:
    """Whether the generated T_1 is u0hat itself (then T_1(t) = u0(t), no inversion needed)."""
    ok = True
    for jump in (True, False):
        v = _probe(solution, jump, stress=False)[:, 0]
        want = np.array(
            [1.0 / p if jump else 1.0 / (p * p) for p in (2.0, 4.0, 8.0) for _ in (0, 1)]
        )
        ok = ok and bool(np.array_equal(v, want))
    return ok


@functools.lru_cache(maxsize=64)
def _no_regular_part(
    solution: Solution, jump: bool, stress: bool, force: bool = False
) -> NDArray[np.bool_]:
    """Orders whose factor of the unit jump (or slope) has no regular part for t > 0.

    That is the case when the factor vanishes identically (T_2 of a step: -(1/p) p^2 + p) or is
    a constant c (G_2 of a unit slope: p^2/p^2 = 1), whose inverse c delta(t) lives at the kink
    only.  Probed at p = 2, 4, 8 with f = -1/2, -1/4: powers of two make every product and
    sum of the generated rational expression exact, so such a factor gives exactly equal
    values there, while on the contour nodes rounding would leave ~1e-16 |p| that the
    inversion turns into noise.
    """
    v = _probe(solution, jump, stress, force)
    return np.all(v == v[0], axis=0) & np.all(np.isfinite(v), axis=0)


def at_own_times(
    solution: Solution,
    kernels: Sequence[Kernel],
    load: Load,
    t: NDArray[np.float64],
    *,
    t0: float,
    h: float,
    N: int | None = None,
    window: float = DEFAULT_WINDOW,
    delta: float = DEFAULT_DELTA,
) -> NDArray[np.float64]:
    """Order-1 stress factor G_1 of kernel j at its own time t[j] only, shape (K,).

    For root finding over many kernels at once (each kernel iterates on its own time): the
    same contours as :func:`time_factors`, but kernel j is evaluated only at the nodes of
    t[j]'s window -- K values, not K x K.  Displacement loads only (the relaxation time).
    """
    check_displacement("load", load)
    ks = _kernels(kernels)
    tj = np.asarray(t, dtype=float).ravel()
    out = np.zeros(tj.size)
    owner_parts, s_parts, w_parts = [], [], []
    for ti, ji, si in load.pieces():
        d = tj - ti
        if ji != 0.0:
            at = d == 0.0
            out[at] += ji / h * np.array([ks[k].initial for k in np.nonzero(at)[0]])
        pos = np.nonzero(d > 0.0)[0]
        for amp, unit in ((ji / h, 0), (si * t0 / h, 1)):
            if amp != 0.0 and pos.size:
                owner_parts.append(np.stack([pos, np.full(pos.size, unit)]))
                s_parts.append(d[pos] / t0)
                w_parts.append(np.full(pos.size, amp))
    if not s_parts:
        return out
    owner, unit = np.concatenate(owner_parts, axis=1)
    s, w = np.concatenate(s_parts), np.concatenate(w_parts)
    c = Contour(s, N=N, window=window, delta=delta)
    z = c.nodes_per_time()  # (S, N): the nodes of each time's window
    f = -one_minus_K_star_rows(ks, owner, z / t0)
    U0hat = np.where(unit[:, None] == 0, 1.0 / z, 1.0 / (z * z))
    U0init = np.where(unit[:, None] == 0, 1.0, 0.0)
    G1 = -f * np.broadcast_to(solution.time_factors(z, f, U0hat, U0init)[0], z.shape)
    out += np.bincount(owner, weights=w * c.apply_per_time(G1), minlength=tj.size)
    return out
