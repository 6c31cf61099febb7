"""Transfers: how a generated solution's response depends on the Laplace variable p.

The engine (:mod:`pdlsym.engine`) inverts any transfer; this module says, per *family* of
generated modules, what the transfer of each quantity is, over *parameter columns* (1-D arrays
of n points; one :class:`pdlsym.Model` is one column, a sweep or the slices of a tooth many):

:class:`Separable` (the rigid wall, one kernel: ``FAMILY = "separable"``)::

    u*(r, p) = h sum_k eps^(k-1) T_k(p) W_k(r),  sigma*(r, p) = E0 sum_k eps^(k-1) G_k(p) S_k(r)

  the engine inverts the time factors T_k, G_k (:mod:`pdlsym.timefactors`) once per kernel,
  and the unit fields multiply them afterwards.

:class:`Coupled` (fields that depend on p through the kernel, e.g. the ligament on compliant
bone: ``FAMILY = "coupled"``)::

    u*(r, p)/h = (u0*/h) W(r; beta(p)),  sigma*(r, p)/E0 = (1 - K*)(u0*/h) S(r; beta(p)),
    beta = E0 (1 - K*(p))/E_bone

  the whole field is evaluated on the engine's nodes at every radius and inverted there
  (:mod:`pdlsym.bone`).

A generated module names its family in its manifest (``FAMILY``; a module without it is
separable, one with ``OUTER = "bone"`` coupled); :func:`of` returns the transfer of a bound
solution from :data:`FAMILIES`.  Every quantity of :mod:`pdlsym.quantities` and
:class:`pdlsym.Model` is defined once, in terms of these methods; nothing branches on a
family's name.

Units: SI (Pa, m, N/m, N m/m); the unit fields are dimensionless (radii/h, stress/E0,
displacement per unit root-surface displacement).
"""

from __future__ import annotations

import inspect
import math
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from . import engine, timefactors, validity
from .forces import Force
from .kernels import Kernel, one_minus_K_star_nodes
from .solution import Solution

__all__ = [
    "FAMILIES",
    "Bone",
    "Columns",
    "Coupled",
    "Moduli",
    "Separable",
    "Transfer",
    "layer_columns",
    "of",
]


@dataclass(frozen=True)
class Columns:
    """Parameter columns of n points (SI units), all 1-D of length n.

    ``kernels`` are the unique kernels and ``kernel_index[i]`` the kernel of point i, so that
    the time factors are inverted once per unique kernel.  ``amplitude[i]`` scales the study's
    reference load at point i (linearity).  ``t0`` is common to all points.  ``E_bone``,
    ``nu_bone``, ``b2``: the bone layer of a coupled (bone) family, None otherwise.
    """

    E0: NDArray[np.float64]
    nu: NDArray[np.float64]
    h: NDArray[np.float64]
    b: NDArray[np.float64]
    b1: NDArray[np.float64]
    eps: NDArray[np.float64]
    kernels: tuple[Kernel, ...]
    kernel_index: NDArray[np.intp]
    amplitude: NDArray[np.float64]
    t0: float
    #: the bulk kernel of each of ``kernels`` (then those relax the shear modulus alone), or
    #: None: one kernel relaxes the whole modulus at constant nu (the paper)
    bulk: tuple[Kernel, ...] | None = None
    E_bone: NDArray[np.float64] | None = None
    nu_bone: NDArray[np.float64] | None = None
    b2: NDArray[np.float64] | None = None
    #: what a transfer derives from the parameters alone (unit fields at the root, reaction
    #: factors), shared by the columns' :meth:`scaled` copies
    cache: dict = field(default_factory=dict, init=False, repr=False, compare=False)
    #: what is derived from the parameters and the amplitudes (not shared by :meth:`scaled`)
    weights: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    @property
    def n(self) -> int:
        return int(self.E0.size)

    def scaled(self, amplitude: NDArray[np.float64]) -> Columns:
        """The same points with other amplitudes (and the same data derived from the
        parameters; what depends on the amplitudes is derived again)."""
        new = self._copy()
        object.__setattr__(new, "amplitude", amplitude)
        object.__setattr__(new, "weights", {})
        return new

    def _copy(self) -> Columns:
        """A shallow copy (the fields are validated already: no dataclasses.replace, whose
        re-initialisation dominates a fit's per-kernel call)."""
        new = object.__new__(Columns)
        new.__dict__.update(self.__dict__)
        return new

    def with_kernels(self, kernels: tuple[Kernel, ...], kernel_index, bulk=None) -> Columns:
        """The same points with other kernels (and bulk kernels, aligned with ``kernels``; and
        the same data derived from the parameters: nothing in the cache depends on them)."""
        new = self._copy()
        object.__setattr__(new, "kernels", kernels)
        object.__setattr__(new, "kernel_index", kernel_index)
        object.__setattr__(new, "bulk", bulk)
        return new


def layer_columns(model: Any, b1: NDArray[np.float64]) -> dict[str, NDArray[np.float64]]:
    """The bone layer of ``model`` (a :class:`pdlsym.Model`) as columns over the outer radii
    ``b1`` of the ligament (its thickness b2 - b1 kept): E_bone, nu_bone, b2; {} for a model
    without one."""
    if getattr(model, "E_bone", None) is None:
        return {}
    b1 = np.asarray(b1, dtype=float)
    return {
        "E_bone": np.full(b1.shape, float(model.E_bone)),
        "nu_bone": np.full(b1.shape, float(model.nu_bone)),
        "b2": b1 + (float(model.b2) - float(model.b1)),
    }


def load_length(solution: Solution, h, b):
    """The length a load value is divided by to give the generated modules' U0 (m).

    Translation: h (U0 = u0/h, u0 in m).  Rotation by theta (rad) about the root's axis: the
    unit fields are per unit root-surface displacement b theta (boundary data u_phi(b) =
    b theta), so U0 = b theta / h and the length is h / b.  Broadcasts over columns."""
    if solution.motion == "rotation":
        return np.asarray(h, dtype=float) / np.asarray(b, dtype=float)
    return np.asarray(h, dtype=float)


def reaction_factor(solution: Solution, b, S_at_b: NDArray[Any], what: str) -> NDArray[Any]:
    """The reaction per unit E0 G and unit root height of the unit stresses ``S_at_b`` at the
    root (component axis first): ``what = "force"`` b int (S_rr cos - S_rphi sin) dphi (first
    harmonic, translation), ``"moment"`` 2 pi b^2 S_rphi(b) (rotation).  A motion without
    that reaction is a ValueError naming the motion."""
    comps = solution.components
    check_reaction(solution, what)
    if what == "moment":
        return 2.0 * math.pi * np.asarray(b) ** 2 * S_at_b[comps.index("rp")]
    rr = S_at_b[comps.index("rr")] if solution.angular["rr"] == "cos" else 0.0
    rp = S_at_b[comps.index("rp")] if solution.angular["rp"] == "sin" else 0.0
    return math.pi * np.asarray(b) * (rr - rp)


def check_reaction(solution: Solution, what: str) -> None:
    """A ValueError naming the motion (or the harmonic) where the solution exerts no such
    reaction (``what`` = "force" or "moment") on the root."""
    if what == "moment":
        if solution.motion != "rotation":
            raise ValueError(
                f"motion={solution.motion!r} (spec {solution.name!r}) exerts no moment about "
                "the root's axis: reaction_moment needs motion='rotation'; use reaction_force"
            )
        return
    if solution.motion != "translation":
        raise ValueError(
            f"motion={solution.motion!r} (spec {solution.name!r}) exerts no net force on the "
            "root: reaction_force needs motion='translation'; use reaction_moment"
        )
    if solution.harmonic != 1:
        raise ValueError(
            f"reaction_force needs the first harmonic (n = 1): spec {solution.name!r} has "
            f"n = {solution.harmonic}, whose net force is zero"
        )


def conjugate(solution: Solution) -> str:
    """The reaction conjugate to the root's motion: "force" or "moment"."""
    return "moment" if solution.motion == "rotation" else "force"


def _col(x, shape):
    return np.asarray(x, dtype=float).reshape(shape)


class Transfer:
    """A family of generated modules: the transfer of every quantity over parameter columns.

    Subclasses implement :meth:`field` (a field at radii per column), :meth:`reaction`,
    :meth:`root_displacement` and :meth:`stiffness`; ``opts`` are validated contour options
    (``N``, ``window``, ``delta``)."""

    FAMILY: ClassVar[str]
    #: whether the response is sum_k W_k(r) T_k(p) (time factors exist)
    separable: ClassVar[bool]

    def __init__(self, solution: Solution) -> None:
        self.solution = solution

    def field(self, cols: Columns, r, load, t, kind: str, orders: int, opts) -> NDArray[Any]:
        """Stress amplitudes (Pa; ``kind="stress"``, components of the manifest) or
        displacement amplitudes (m; ``"displacement"``, u and v) at radii ``r`` (m, shape
        (n, M)) and flat times ``t`` (s): shape (C, n, M, T); the angular factors are not
        applied."""
        raise NotImplementedError

    def grid(self, cols: Columns, R, T, load, kind: str, orders: int, opts) -> NDArray[Any]:
        """:meth:`field` of one column on broadcasting radii ``R`` (m) and times ``T`` (s):
        shape ``(C, *broadcast(R, T))`` (a field that depends on r and t jointly is evaluated at
        the unique radii and times and gathered)."""
        ru, ri = np.unique(R, return_inverse=True)
        tu, ti = np.unique(T, return_inverse=True)
        X = self.field(cols, ru[None, :], load, tu, kind, orders, opts)[:, 0]  # (C, radii, t)
        shape = np.broadcast_shapes(R.shape, T.shape)
        ri = np.broadcast_to(ri.reshape(R.shape), shape)
        ti = np.broadcast_to(ti.reshape(T.shape), shape)
        return X[:, ri, ti]

    def reaction(self, cols: Columns, load, t, orders: int, opts, what: str) -> NDArray[Any]:
        """Reaction per unit root height on the root (N/m, or N m/m for ``what="moment"``),
        shape (n, T)."""
        raise NotImplementedError

    def root_displacement(self, cols: Columns, load, t, opts) -> NDArray[Any]:
        """u0(t) in m (theta in rad for a rotation), shape (n, T): the load, or the creep
        under a Force."""
        raise NotImplementedError

    def stiffness(self, cols: Columns, *, restoring: bool = True) -> NDArray[np.float64]:
        """The instantaneous stiffness of force control per column (N/m^2; N for a
        rotation); positive for a restoring ligament (ValueError otherwise, unless
        ``restoring=False``)."""
        raise NotImplementedError

    def k_star(self, cols: Columns, plan: engine.Nodes | None) -> NDArray[Any]:
        """k*(p), the quasi-static reaction per unit root motion (N/m^2; N for a rotation),
        of every column at the plan's nodes, (n, R, N); at the kernels' R(0+) for
        ``plan=None``, (n,).  What a quantity that couples columns (a whole tooth) solves
        with at every node."""
        raise NotImplementedError

    def nodes_field(self, cols: Columns, r, plan: engine.Nodes | None, kind: str) -> NDArray[Any]:
        """The quasi-static field per unit root motion at radii ``r`` (m, (n, M)) in the
        Laplace domain at the plan's nodes, (C, n, M, R, N) (Pa or m per unit load value);
        at R(0+) for ``plan=None``, (C, n, M)."""
        raise NotImplementedError

    @classmethod
    def coupled(cls, solution: Solution) -> type[Transfer]:
        """The transfer of this family when the moduli depend on p (separate shear and bulk
        kernels: ``Columns.bulk``); a ValueError where the family has none."""
        raise ValueError(f"bulk_kernel is not available for spec={solution.name!r}")

    def _check_restoring(self, k: NDArray[np.float64], restoring: bool) -> NDArray[np.float64]:
        if restoring and not np.all(k > 0):
            sol = self.solution
            unit = "N (N m/m per rad)" if sol.motion == "rotation" else "N/m^2"
            raise ValueError(
                f"stiffness={k!r} {unit} is out of range: force control needs k_el > 0 "
                f"(spec {sol.name!r})"
            )
        return k


class Separable(Transfer):
    """sum_k eps^(k-1) W_k(r) T_k(p): time factors once per kernel, unit fields afterwards."""

    FAMILY = "separable"
    separable = True

    @classmethod
    def coupled(cls, solution: Solution) -> type[Transfer]:
        if not hasattr(solution.module, "moduli_hat"):
            raise ValueError(
                f"bulk_kernel needs a module that emits moduli_hat: spec={solution.name!r} was "
                "generated before separate shear and bulk kernels existed; regenerate it "
                "(`pdlsym generate --spec FILE --out DIR`)"
            )
        return Moduli

    def factors(
        self, cols: Columns, load, t, kind: str, orders: int, opts, trimmed: bool = True
    ) -> NDArray[Any]:
        """T_k or G_k per column, (orders', n, T), for the reference load scaled by the
        amplitudes.  ``trimmed`` (the evaluation's factors): trailing orders that vanish
        identically dropped, and the order-eps factors zero inside a kink window
        (:func:`pdlsym.validity.in_kink_window`: the expansion is not valid there, the
        quasi-static order is the answer); ``trimmed=False``: the raw factors of every order
        (``Model.time_factors``).  A Force is inverted once per kernel for unit k_el and
        divided by each column's length k_el."""
        sol = self.solution
        force = isinstance(load, Force)
        w = cols.weights.get(force)
        if w is None:  # amplitude / (load length [x k_el]) per column: the parameters'
            length = load_length(sol, cols.h, cols.b) * np.ones(cols.n)
            scale = length * self.stiffness(cols) if force else length
            # one column: its (load length [x k_el]) / amplitude divides the factors in the
            # evaluation, no product afterwards
            one = float(scale[0] / cols.amplitude[0]) if cols.n == 1 and cols.amplitude[0] else None
            w = cols.weights[force] = ((cols.amplitude / scale)[None, :, None], one)
        weight, one = w
        if one is not None and len(cols.kernels) == 1:
            return self._trim_window(cols, load, t, trimmed, timefactors.evaluate(
                sol, cols.kernels, load, t, t0=cols.t0, h=1.0, scale=one, kind=kind,
                orders=orders, trimmed=trimmed, **opts,
            ))  # fmt: skip
        X = timefactors.evaluate(
            sol, cols.kernels, load, t, t0=cols.t0, h=1.0, scale=1.0, kind=kind,
            orders=orders, trimmed=trimmed, **opts,
        )  # fmt: skip
        return self._trim_window(cols, load, t, trimmed, X[:, cols.kernel_index] * weight)

    @staticmethod
    def _trim_window(cols: Columns, load, t, trimmed: bool, X: NDArray[Any]) -> NDArray[Any]:
        """The factors with the order-eps terms zero inside a kink window (``trimmed``)."""
        if trimmed and X.shape[0] > 1:  # inside a kink window only the quasi-static order
            window = (cols.t0 * np.sqrt(np.asarray(cols.eps, dtype=float)))[:, None]
            inside = validity.in_kink_window(load, np.asarray(t, dtype=float)[None, :], window)
            if inside.any():  # (the order-eps terms grow like (t - t_i)^(gamma - 2) there)
                X[1:] = np.where(inside, 0.0, X[1:])
        return X

    def unit_fields(self, cols: Columns, r, orders: int):
        """(W, S) of orders 1..orders at radii r (m, broadcasting with the columns)."""
        h = cols.h.reshape(cols.h.shape + (1,) * (np.ndim(r) - 1))
        pad = (1,) * (np.ndim(r) - 1)
        return self.solution.unit_fields(
            np.asarray(r) / h,
            cols.nu.reshape(-1, *pad),
            (cols.b / cols.h).reshape(-1, *pad),
            (cols.b1 / cols.h).reshape(-1, *pad),
            orders,
        )

    def field(self, cols, r, load, t, kind, orders, opts):
        X = self.factors(cols, load, t, kind, orders, opts)  # (k, n, T)
        W, S = self.unit_fields(cols, r, X.shape[0])  # (k, C, n, M)
        F = S if kind == "stress" else W
        # u = h sum eps^(k-1) T_k W_k: the factors are per unit load / load_length already
        scale = np.asarray(cols.E0 if kind == "stress" else cols.h, dtype=float) * np.ones(cols.n)
        return _series(F[..., None], X[:, None, :, None, :], scale[:, None, None], cols.eps)

    def grid(self, cols, R, T, load, kind, orders, opts):
        # the product structure: fields on R's shape, factors on T's, then broadcast
        X = self.factors(cols, load, T.ravel(), kind, orders, opts)[:, 0]  # (k, T.size)
        k = X.shape[0]
        one = cols.cache.get("one column")
        if one is None:  # the column's numbers as floats, once (h, nu, b/h, b1/h, E0, eps)
            h = float(cols.h[0])
            one = cols.cache["one column"] = (
                h, float(cols.nu[0]), float(cols.b[0] / cols.h[0]), float(cols.b1[0] / cols.h[0]),
                float(cols.E0[0]), float(cols.eps[0]),
            )  # fmt: skip
        h, nu, bh, b1h, E0, eps = one
        W, S = self.solution.unit_fields(R / h, nu, bh, b1h, k)
        F = S if kind == "stress" else W
        if R.ndim or T.ndim:  # fields on R's axes, factors on T's, broadcast
            nd = len(np.broadcast_shapes(R.shape, T.shape))
            F = F.reshape(*F.shape[:2], *(1,) * (nd - R.ndim), *R.shape)
            X = X.reshape(k, 1, *(1,) * (nd - T.ndim), *T.shape)
        else:
            X = X.reshape(k, 1)
        return _series(F, X, E0 if kind == "stress" else h, eps)

    def reaction(self, cols, load, t, orders, opts, what):
        sol = self.solution
        check_reaction(sol, what)  # the motion's check first
        force = isinstance(load, Force)
        if force and orders == 1:  # the massless root's equilibrium: -F(t), not inverted
            self.stiffness(cols)  # (force control's check)
            return _equilibrium(cols, load, t)
        G = self.factors(cols, load, t, "stress", orders, opts)
        key = ("reaction", what, G.shape[0])
        Fk = cols.cache.get(key)
        if Fk is None:  # a property of the points: per unit E0 and G, per order
            _, S = self.unit_fields(cols, cols.b, G.shape[0])  # (k, C, n)
            Fk = cols.cache[key] = reaction_factor(sol, cols.b[None, :], np.moveaxis(S, 1, 0), what)
        X = _series(Fk[:, :, None], G, cols.E0[:, None], cols.eps)
        if force:  # order 1 exactly, the order-eps terms (zero in a kink window) on top
            X = _equilibrium(cols, load, t) + (X - Fk[0][:, None] * (cols.E0[:, None] * G[0]))
        return X

    def root_displacement(self, cols, load, t, opts):
        if not isinstance(load, Force):
            v = np.asarray(load.value(t), dtype=float)
            return cols.amplitude[:, None] * v[None, :]
        T1 = self.factors(cols, load, t, "displacement", 1, opts)[0]
        return load_length(self.solution, cols.h, cols.b)[:, None] * T1

    def stiffness(self, cols, *, restoring=True):
        sol = self.solution
        if sol.motion == "translation" and sol.harmonic != 1:
            raise ValueError(
                f"spec={sol.name!r} has harmonic n = {sol.harmonic}, whose net force is "
                "zero: force control (a Force load) needs the first harmonic, n = 1"
            )
        k = cols.cache.get("stiffness")
        if k is None:
            _, S = self.unit_fields(cols, cols.b, 1)
            react = reaction_factor(sol, cols.b, S[0], conjugate(sol))
            k = cols.cache["stiffness"] = np.asarray(
                -cols.E0 * react / load_length(sol, cols.h, cols.b), dtype=float
            )
        return self._check_restoring(k, restoring)

    def k_star(self, cols, plan):
        g = _gather(cols.kernels, cols.kernel_index, plan)  # k* = k_el (1 - K*): relaxes with R
        k = self.stiffness(cols, restoring=False)
        return np.real(k * g[:, 0, 0]) if plan is None else k[:, None, None] * g

    def nodes_field(self, cols, r, plan, kind):
        W, S = self.unit_fields(cols, r, 1)
        L = (load_length(self.solution, cols.h, cols.b) * np.ones(cols.n))[:, None]
        if kind == "stress":
            F = S[0] * (cols.E0[:, None] / L)  # (C, n, M)
        else:
            F = W[0] * (cols.h[:, None] / L)
        g = _gather(cols.kernels, cols.kernel_index, plan)
        if plan is None:
            return F * (np.real(g[:, 0, 0])[:, None] if kind == "stress" else 1.0)
        return F[..., None, None] * (g[:, None] if kind == "stress" else 1.0)


def _equilibrium(cols: Columns, load: Force, t) -> NDArray[np.float64]:
    """The quasi-static reaction under a Force, -F(t) per column (n, T): the massless root in
    equilibrium with the ligament.  Given exactly, not inverted: the inversion of F*/k* times
    k* leaves the contour's rounding (7e-7 F 12 us after two kinks 1e-15 s apart)."""
    return -cols.amplitude[:, None] * np.asarray(load.value(t), dtype=float)[None, :]


def moduli(solution: Solution, nu, g, g_bulk):
    """(E*/E0, eta* = 1/2 - nu*) at points p from 1 - K*(p) of the (shear) kernel ``g`` and
    of the bulk kernel ``g_bulk`` (None: one kernel, E*/E0 = 1 - K*, nu* = nu); separate
    kernels through the generated ``moduli_hat`` (derived: derivation/constitutive.py)."""
    if g_bulk is None:
        return g, 0.5 - nu
    return solution.module.moduli_hat(nu, g, g_bulk)


def _gather(ks: tuple[Kernel, ...], ki, plan: engine.Nodes | None) -> NDArray[Any]:
    """1 - K* of the kernels ``ks[ki]`` at the plan's nodes (n, R, N), or R(0+) (n, 1, 1)
    for ``plan=None`` (the limit p -> inf)."""
    if plan is None:
        return np.array([complex(k.initial) for k in ks])[ki][:, None, None]
    return one_minus_K_star_nodes(ks, plan)[ki]


def _series(fields, factors, scale, eps) -> NDArray[Any]:
    """sum_k scale eps^(k-1) F_k X_k (order 1 first: it is the result for eps ~ 6e-16).  An
    overflow is inf (the callers refuse non-finite results, under one np.errstate each:
    :class:`pdlsym.Model`, :func:`pdlsym.quantities.evaluate`)."""
    out = fields[0] * (scale * factors[0])
    if min(fields.shape[0], factors.shape[0]) > 1:
        eps = np.asarray(eps, dtype=float).reshape(np.shape(scale)) if np.ndim(scale) else eps
        for k in range(1, min(fields.shape[0], factors.shape[0])):
            out = out + fields[k] * (scale * eps**k * factors[k])
    return out


#: geometries (column sets x radii) whose beta-free coefficients a coupled transfer keeps, and
#: the largest kept (radii x columns)
_COEFFICIENTS_KEPT, _COEFFICIENTS_SIZE = 16, 1 << 14


class Coupled(Transfer):
    """Fields that depend on p: W(r; p), S(r; p) evaluated at every node and inverted whole.

    At a node p the ligament's material is (E*(p)/E0, eta*(p) = 1/2 - nu*(p)): one kernel
    gives (1 - K*(p), 1/2 - nu); separate shear and bulk kernels the generated
    ``moduli_hat`` (a complex eta*).  A subclass evaluates the wall's fields there
    (:meth:`_wall`): W per unit load length and S = stress / (E0 E*/E0).  Under a Force the
    root is in quasi-static equilibrium with the wall, u0* = F*/k*(p), k*(p) = -E0 (E*/E0)
    F_S(b; p)/L (L the load length; the reaction conjugate to the motion).  Quasi-static:
    one order."""

    separable = False
    #: complex values per block of columns (components x radii x rows x nodes)
    _BLOCK = 1 << 20

    def _wall(self, cols: Columns, sel, r, E_ratio, eta):
        """W (2, n, M, R, N) and S (C, n, M, R, N) of columns ``sel`` at radii r (m, (n, M))
        for the nodes' E*/E0 and eta* = 1/2 - nu* ((n, R, N) or broadcasting; real for one
        kernel)."""
        raise NotImplementedError

    def _moduli(self, cols: Columns, sel, g, g_bulk):
        """(E*/E0, eta* = 1/2 - nu*) of columns ``sel`` at the nodes (:func:`moduli`)."""
        return moduli(self.solution, cols.nu[sel][:, None, None], g, g_bulk)

    def _moduli_at(self, cols: Columns, sel, plan: engine.Nodes | None):
        """(E*/E0, eta*) of columns ``sel`` at the plan's nodes, (n, R, N) each, or at the
        kernels' R(0+) for ``plan=None``, (n, 1, 1) (eta* real, (n, 1, 1), for one kernel)."""
        ki, kb = cols.kernel_index[sel], cols.bulk
        g = _gather(cols.kernels, ki, plan)
        return self._moduli(cols, sel, g, _gather(kb, ki, plan) if kb else None)

    def k_star(self, cols: Columns, plan: engine.Nodes | None):
        """k*(p) of every column at the plan's nodes (n, R, N), or at R(0+) for ``plan=None``
        (n,): the reaction per unit root motion (N/m^2; N for a rotation) of force control."""
        sel = np.arange(cols.n)
        if plan is None:
            return np.real(self._k_star(cols, sel, self._moduli_at(cols, sel, None)))[:, 0, 0]
        return self._k_star(cols, sel, self._moduli_at(cols, sel, plan))

    def _k_star(self, cols: Columns, sel, mat):
        """k*(p) = -E0 (E*/E0) F_S(b; p)/L per column of ``sel``: the shape of E*/E0."""
        E_ratio, eta = mat
        _, S = self._wall(cols, sel, cols.b[sel][:, None], E_ratio, eta)
        F = reaction_factor(
            self.solution, cols.b[sel][:, None, None], S[:, :, 0], conjugate(self.solution)
        )
        L = load_length(self.solution, cols.h[sel], cols.b[sel])[:, None, None]
        return -cols.E0[sel][:, None, None] * E_ratio * F / L

    def _invert(self, cols, load, t, opts, transform, ncomp: int) -> NDArray[Any]:
        """Invert ``transform(sel, mat, force) -> (ncomp, n_sel, M, R, N)`` (per unit load
        transform, complex; ``mat`` = (E*/E0, eta*) at the nodes) over blocks of columns; at
        the kinks the same at the kernels' R(0+).  Returns (ncomp, n, M, T) for the columns'
        amplitudes."""
        force = isinstance(load, Force)
        plan, amplitude = engine.plan(load, t, t0=cols.t0, **opts)
        out = None
        per = max(1, self._BLOCK // max(1, ncomp * plan.z.size))
        for lo in range(0, cols.n, per):
            sel = np.arange(lo, min(cols.n, lo + per))
            phi0 = phi = None
            if plan.any_jump0:  # at a kink's own time: 1 - K* -> R(0+)
                phi0 = np.real(transform(sel, self._moduli_at(cols, sel, None), force))[..., 0, 0]
            if plan.size:
                phi = transform(sel, self._moduli_at(cols, sel, plan), force)  # (C, n, M, R, N)
            part = engine.invert_nodes(plan, amplitude, phi, phi0)
            block = np.broadcast_to(part, (ncomp, sel.size, *np.shape(part)[2:-1], t.size))
            if out is None:
                out = np.empty((ncomp, cols.n, *block.shape[2:]))
            out[:, sel] = block
        assert out is not None
        return out * cols.amplitude.reshape(1, -1, *([1] * (out.ndim - 2)))

    def _unit(self, cols: Columns, sel, r, mat, kind: str):
        """The field per unit load value of columns ``sel`` at radii r, (C, n, M, R, N)."""
        E_ratio, eta = mat
        W, S = self._wall(cols, sel, r, E_ratio, eta)
        L = load_length(self.solution, cols.h[sel], cols.b[sel]) * np.ones(sel.size)
        if kind == "stress":
            return (cols.E0[sel] / L)[:, None, None, None] * E_ratio[:, None] * S
        return (cols.h[sel] / L)[:, None, None, None] * W

    def nodes_field(self, cols, r, plan, kind):
        sel = np.arange(cols.n)
        r = np.asarray(r, dtype=float)
        if plan is None:
            return np.real(self._unit(cols, sel, r, self._moduli_at(cols, sel, None), kind))[
                ..., 0, 0
            ]
        return self._unit(cols, sel, r, self._moduli_at(cols, sel, plan), kind)

    def field(self, cols, r, load, t, kind, orders, opts):
        r = np.asarray(r, dtype=float)

        def transform(sel, mat, force):
            X = self._unit(cols, sel, r[sel], mat, kind)
            return X / self._k_star(cols, sel, mat)[:, None] if force else X

        ncomp = len(self.solution.components) if kind == "stress" else 2
        return self._invert(cols, load, t, opts, transform, ncomp)

    def reaction(self, cols, load, t, orders, opts, what):
        check_reaction(self.solution, what)  # the motion's check
        if isinstance(load, Force):  # quasi-static: the root's equilibrium, -F(t)
            self.stiffness(cols)  # (force control's check)
            return _equilibrium(cols, load, t)

        def transform(sel, mat, force):  # the ligament's reaction on the root: -k* u0*
            return -self._k_star(cols, sel, mat)[None, :, None]

        return self._invert(cols, load, t, opts, transform, 1)[0, :, 0]

    def root_displacement(self, cols, load, t, opts):
        if not isinstance(load, Force):
            v = np.asarray(load.value(t), dtype=float)
            return cols.amplitude[:, None] * v[None, :]

        def transform(sel, mat, force):  # u0* = F*/k*(p)
            return (1.0 / self._k_star(cols, sel, mat))[None, :, None]

        return self._invert(cols, load, t, opts, transform, 1)[0, :, 0]

    def stiffness(self, cols, *, restoring=True):
        sol = self.solution
        if sol.motion == "translation" and sol.harmonic != 1:
            raise ValueError(
                f"spec={sol.name!r} has harmonic n = {sol.harmonic}, whose net force is "
                "zero: force control (a Force load) needs the first harmonic, n = 1"
            )
        sel = np.arange(cols.n)
        one = np.ones((cols.n, 1, 1), dtype=complex)
        mat = self._moduli(cols, sel, one, one if cols.bulk else None)
        k = np.real(self._k_star(cols, sel, mat))[:, 0, 0]
        return self._check_restoring(k, restoring)


class Bone(Coupled):
    """The ligament on an elastic layer: beta(p) = E0 (E*/E0)/E_bone enters the fields.

    The generated module's ``coefficients(r, nu, b, b1, nu_b, b2, eta=)`` (the beta-free part)
    and ``evaluate(coeffs, beta)`` give W and S (stress over the ligament's modulus) in both
    layers.  With one kernel the coefficients depend on the geometry only and are kept with
    the columns; with separate shear and bulk kernels the ligament's eta*(p) enters them, and
    they are computed at every node."""

    FAMILY = "coupled"

    @classmethod
    def coupled(cls, solution: Solution) -> type[Transfer]:
        if "eta" not in inspect.signature(solution.module.coefficients).parameters:
            raise ValueError(
                f"bulk_kernel needs a bone module whose coefficients take eta: "
                f"spec={solution.name!r} was generated before separate shear and bulk kernels "
                "existed; regenerate it (`pdlsym generate --spec FILE --out DIR`)"
            )
        return cls

    def _bone(self, cols: Columns):
        if cols.E_bone is None or cols.nu_bone is None or cols.b2 is None:
            raise ValueError(
                f"spec={self.solution.name!r} is a compliant wall: its columns need E_bone, "
                "nu_bone and b2 (the bone layer)"
            )
        return cols.E_bone, cols.nu_bone, cols.b2

    def _wall(self, cols, sel, r, E_ratio, eta):
        E_bone, nu_b, b2 = self._bone(cols)
        h = cols.h[sel][:, None, None, None]

        def c(x):
            return np.asarray(x)[sel][:, None, None, None]

        beta = (cols.E0[sel] / E_bone[sel])[:, None, None] * E_ratio
        mod = self.solution.module
        r = np.asarray(r, dtype=float)
        args = (r[:, :, None, None] / h, c(cols.nu), c(cols.b) / h, c(cols.b1) / h)
        if cols.bulk is not None:  # eta*(p) of the nodes: coefficients per node
            eta = np.asarray(eta)
            coeffs = mod.coefficients(*args, c(nu_b), c(b2) / h, eta=eta[:, None])
            W, S = mod.evaluate(coeffs, beta[:, None])
            return np.asarray(W)[0], np.asarray(S)[0]
        # the beta-free part depends on the geometry only: kept with the columns (a few
        # geometries), so a new time or kernel costs the per-beta part alone
        key = ("coefficients", sel.tobytes(), r.shape, r.tobytes())
        coeffs = cols.cache.get(key)
        if coeffs is None:
            coeffs = mod.coefficients(*args, c(nu_b), c(b2) / h)
            kept = [k for k in cols.cache if k[0] == "coefficients"]
            for k in kept[: max(0, len(kept) - _COEFFICIENTS_KEPT + 1)]:
                del cols.cache[k]
            if r.size * sel.size <= _COEFFICIENTS_SIZE:
                cols.cache[key] = coeffs
        W, S = mod.evaluate(coeffs, beta[:, None])
        return np.asarray(W)[0], np.asarray(S)[0]


class Moduli(Coupled):
    """A rigid wall with p-dependent moduli (separate shear and bulk kernels): the module's
    order-0 unit fields at the complex nu*(p) of ``moduli_hat``, at every node.

    The response of a separable module when the columns carry a bulk kernel
    (:meth:`Separable.coupled`); equal kernels give the separable transfer's order 0."""

    FAMILY = "moduli"

    def _wall(self, cols, sel, r, E_ratio, eta):
        h = cols.h[sel][:, None, None, None]
        eta = np.asarray(eta)
        W, S = self.solution.module.order0_fields(
            np.asarray(r, dtype=float)[:, :, None, None] / h,
            None,
            (cols.b[sel] / cols.h[sel])[:, None, None, None],
            (cols.b1[sel] / cols.h[sel])[:, None, None, None],
            eta=eta[:, None] if eta.ndim == 3 else eta.reshape(-1, 1, 1, 1),
        )
        return W, S


#: the families of generated modules, by the manifest's FAMILY
FAMILIES: dict[str, type[Transfer]] = {t.FAMILY: t for t in (Separable, Bone)}


def family(module: Any) -> str:
    """The family a generated module declares (``FAMILY``; older modules: "coupled" for
    ``OUTER = "bone"``, else "separable")."""
    name = getattr(module, "FAMILY", None)
    if name is None:
        name = "coupled" if getattr(module, "OUTER", "rigid") == "bone" else "separable"
    return str(name)


def of(solution: Solution, cols: Columns | None = None) -> Transfer:
    """The transfer of a bound solution (:data:`FAMILIES`, by the module's family); for
    columns that carry bulk kernels (``cols.bulk``: the moduli depend on p) the family's
    coupled counterpart (``coupled(solution)``: a ValueError where there is none)."""
    name = family(solution.module)
    if name not in FAMILIES:
        raise ValueError(
            f"spec={solution.name!r} declares FAMILY={name!r}: need one of "
            f"{', '.join(map(repr, FAMILIES))}"
        )
    cls = FAMILIES[name]
    if cols is not None and cols.bulk is not None:
        return cls.coupled(solution)(solution)
    return cls(solution)
