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

This module is the *separable transfer* of the engine (:mod:`pdlsym.engine`): per unit
(jump, slope) and order it evaluates the generated T_k or G_k on the plan's nodes, and the
engine's one contraction inverts them.  Everything is vectorised over kernels: ``kernels`` may hold many kernels (a parameter study),
evaluated together on one set of contour nodes (:func:`pdlsym.kernels.one_minus_K_star`).
"""

from __future__ import annotations

import functools
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _validate as _v
from . import engine
from .engine import DEFAULT_DELTA, DEFAULT_WINDOW, TAU_MAX, TAU_MIN
from .forces import Force
from .kernels import Kernel, one_minus_K_star_nodes, one_minus_K_star_rows
from .loads import Load, values
from .solution import Solution

__all__ = ["KINDS", "TAU_MAX", "TAU_MIN", "evaluate", "time_factors", "trim"]

#: "stress": G_k; "displacement": T_k
KINDS = ("stress", "displacement")
#: complex values per kernel batch (kernels x orders x units x nodes): bounds the memory of a
#: large study
_BATCH_NODES = 1 << 20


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
    engine.check_method(method)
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
    N, window, delta = engine.check_options(N, window, delta)
    return evaluate(
        solution, ks, load, _v.times(t), t0=float(t0), h=float(h), scale=float(scale),
        kind=kind, orders=nk, N=N, window=window, delta=delta,
    )  # fmt: skip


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
    own_times: bool = False,
) -> NDArray[np.float64]:
    """:func:`time_factors` without validation, for callers that validated every argument
    (:class:`pdlsym.Model` validates once at its public boundary): ``ks`` a tuple of kernels,
    ``T`` times in s (>= 0, finite), ``scale`` = h (displacement) or h k_el (Force).

    ``trimmed``: drop the trailing orders that vanish identically (as :func:`trim`, known
    from the probes without looking at the values).  ``own_times``: kernel j at the time
    T[j] only (``len(ks) == T.size``; root finding over many kernels at once, each on its
    own time): returns shape (orders, T.size).
    """
    force = isinstance(load, Force)
    stress = kind == "stress"
    flat = T.ravel()
    K, n = len(ks), flat.size
    units = engine.units(load)
    exact_T1, live_all, top = _live(solution, units, stress, force, orders)
    nk = top if trimmed else orders
    shape = (nk, 1 if own_times else K, n)
    out = None  # made where a part is added to it (a lone inversion is the result itself)
    if exact_T1:
        out = np.zeros(shape)
        # (times validated by the caller; exact_T1: a displacement load, not a Force)
        out[0] = values(load, flat) / scale  # type: ignore[arg-type]
        if not any(live_all):  # no live order: u0(t) itself, nothing to invert
            return out.reshape(nk, -1, *T.shape) if not own_times else out[:, 0]
    plan, amplitude = engine.plan(load, flat, t0=t0, N=N, window=window, delta=delta)
    weight = amplitude / scale
    live = (
        live_all if plan.units == units else tuple(live_all[units.index(u)] for u in plan.units)
    )  # the units seen from t
    if not exact_T1 and plan.any_jump0:
        # initial-value theorem: G_1(0+) = J R(0+), T_1(0+) = J; under force control
        # u0(0+) = J / R(0+) and G_1(0+) = J
        initial = np.array([k.initial for k in ks])
        at0 = (initial if stress else np.ones(K)) / (initial if force else 1.0)
        out = np.zeros(shape)
        out[0] += (at0[:, None] if not own_times else at0) * (plan.jump0 * weight)
    if not plan.size or not any(live):  # (every live order is below nk)
        out = np.zeros(shape) if out is None else out
        return out.reshape(nk, -1, *T.shape) if not own_times else out[:, 0]
    t1_is_u0hat = _is_u0hat(solution)
    nodes = plan.size * plan.log_unit.size  # (the plan's z is made only where it is read)
    step = K if own_times else max(1, _BATCH_NODES // (nk * len(plan.units) * nodes))
    order0 = nk == 1 and t1_is_u0hat and not force and live.count((0,)) == len(live)
    for k0 in range(0, K, step):
        kk = ks[k0 : k0 + step]
        if own_times:  # kernel j on the rows of time j
            omk = one_minus_K_star_rows(kk, plan.rows, plan.zt0)[None]  # (1, R, N)
        else:
            omk = one_minus_K_star_nodes(kk, plan)  # (B, R, N)
        if order0:
            # (1 - K*) u0hat of one order (a Model's order-0 stress): 1 - K* per unit load
            # transform, the plan's weights hold the units' 1/z, 1/z^2
            X = engine.contract_nodes(plan, omk)[None]
        else:
            H = _transfers(solution, plan, live, nk, omk, kk, stress, force, t1_is_u0hat)
            X = engine.contract(plan, H)
        if out is None and len(kk) == K:  # one batch holds every kernel: X is the result
            out = X * weight
            continue
        out = np.zeros(shape) if out is None else out
        if own_times:
            out[:, 0] += X[:, 0] * weight
        elif len(kk) == K:
            out += X * weight
        else:
            out[:, k0 : k0 + len(kk)] += X * weight
    assert out is not None
    if own_times:
        return out[:, 0]
    return out.reshape(nk, K, *T.shape)


def _transfers(solution, plan, live, nk, omk, kk, stress, force, t1_is_u0hat):
    """H (orders, kernels, units, R, N): the generated T_k (G_k = (1 - K*) T_k for the
    stress) of every live order and unit on the plan's nodes, zero elsewhere."""
    z = plan.z
    H = np.zeros((nk, omk.shape[0], len(plan.units), *z.shape), dtype=np.complex128)
    for ui, u in enumerate(plan.units):
        os = [o for o in live[ui] if o < nk]
        if not os:
            continue
        Fhat = 1.0 / z if u == 0 else 1.0 / (z * z)
        if os == [0] and t1_is_u0hat and not force:  # (1 - K*) u0hat: no module call
            np.multiply(omk, Fhat, out=H[0, :, ui])
            continue
        with np.errstate(over="ignore", invalid="ignore"):  # the module's p^k / f^k
            f = -omk  # f = -1 + K*
            U0hat, U0init = _unit(Fhat, f, u == 0, force, kk)
            tf = np.asarray(solution.time_factors(z, f, U0hat, U0init))  # (orders, B, R, N)
            for o in os:
                X = U0hat if (o == 0 and t1_is_u0hat) else tf[o]
                H[o, :, ui] = omk * X if stress else X
    return H


@functools.lru_cache(maxsize=256)
def _live(solution: Solution, units: tuple[int, ...], stress: bool, force: bool, orders: int):
    """(T_1 is u0(t) itself, the orders with a regular part of each unit, 1 + the highest)."""
    exact_T1 = not stress and not force and _is_u0hat(solution)
    live = tuple(
        tuple(
            o
            for o in range(orders)
            if not _no_regular_part(solution, u == 0, stress, force)[o]
            and not (o == 0 and exact_T1)
        )
        for u in units
    )
    return exact_T1, live, max([o + 1 for os in live for o in os], default=1)


def live_orders(solution: Solution, load: Load | Force, kind: str, orders: int) -> int:
    """How many leading orders of ``load``'s factors can be nonzero (the rest vanish
    identically, known from the probes): what :func:`evaluate` keeps with ``trimmed``."""
    force, stress = isinstance(load, Force), kind == "stress"
    return _live(solution, engine.units(load), stress, force, orders)[2]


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


def _unit(Fhat, f, jump: bool, force: bool, kernels: Sequence[Kernel]):
    """(u0hat, u0(0+)) of the unit jump (or slope) of the displacement, or of the force:
    u0hat = F*/(1 - K*) = -F*/f, u0(0+) = F(0+)/R(0+) (:mod:`pdlsym.forces`)."""
    if not force:
        return Fhat, 1.0 if jump else 0.0
    init = np.array([k.initial for k in kernels]).reshape(-1, *([1] * Fhat.ndim))
    return -Fhat / f, (1.0 / init if jump else 0.0)


def trim(X: NDArray[np.float64]) -> NDArray[np.float64]:
    """Drop trailing orders whose factor is zero everywhere (e.g. T_k, G_k of a step, k >= 2),
    so that only the fields of the orders that contribute are evaluated."""
    k = X.shape[0]
    while k > 1 and not np.any(X[k - 1]):
        k -= 1
    return X[:k]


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
