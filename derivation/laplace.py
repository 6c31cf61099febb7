"""Steps 3-4: Laplace transform with the initial conditions (2.7) -> system (2.8), and the
regular eps-expansion (2.9) -> hierarchy (2.10), (2.11), ... with operators C_ij.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from . import symbols as S
from .linop import LinOp
from .motion import SeparatedMotion


@dataclass(frozen=True)
class LaplaceSystem:
    """(2.8) normalised as printed: sum_k B_ik d^k/dr^k (U, V) + B_i0 = 0.

    ``B[i]`` maps the paper's index (0 = free term, 1-3 = U, U', U'' for row 1 / V, V', V''
    for row 2, 4-5 = the other unknown and its derivative) to the coefficient.
    ``equations`` are the two left-hand sides in terms of U(r), V(r), u2(r), v2(r).
    """

    equations: tuple[sp.Expr, sp.Expr]
    B: tuple[dict[int, sp.Expr], dict[int, sp.Expr]]
    #: the factor (2.6) was multiplied by after the transform
    normalisation: sp.Expr


def laplace_system(sep: SeparatedMotion) -> LaplaceSystem:
    """Step 3, (2.7)-(2.8).

    H[w] = w - K * w transforms to (1 - K*) W = -f W (convolution theorem, f = -1 + K*);
    d^2 w/dt^2 transforms to p^2 W - p w(0) - w'(0), with w(0) = u2 or v2 and w'(0) = 0 (2.7).
    The transformed equations are divided by -r so that the coefficient of U'' is f(1-nu), the
    normalisation of the printed (2.8).
    """
    Ur, Vr = S.U(S.r), S.V(S.r)
    w0 = (S.u2(S.r), S.v2(S.r))
    # Laplace transform of the inertia term, from SymPy's rule for derivatives
    g = sp.Function("g")
    lt = sp.laplace_transform(sp.diff(g(S.t), S.t, 2), S.t, S.p, noconds=True)
    G = sp.laplace_transform(g(S.t), S.t, S.p, noconds=True)
    eqs = []
    norm = -1 / S.r
    for i, (X, x0) in enumerate(((Ur, w0[0]), (Vr, w0[1]))):
        inertia_lt = lt.subs(G, X).subs(sp.Subs(sp.Derivative(g(S.t), S.t), S.t, 0), 0)
        inertia_lt = inertia_lt.subs(g(0), x0)
        lhs = -S.f * (sep.A[i][0](Ur) + sep.A[i][1](Vr)) - sep.inertia * inertia_lt
        eqs.append(sp.expand(lhs * norm))
    B: list[dict[int, sp.Expr]] = []
    for i, eq in enumerate(eqs):
        own, other = (Ur, Vr) if i == 0 else (Vr, Ur)
        d = {
            1: eq.coeff(own),
            2: eq.coeff(sp.diff(own, S.r)),
            3: eq.coeff(sp.diff(own, S.r, 2)),
            4: eq.coeff(other),
            5: eq.coeff(sp.diff(other, S.r)),
        }
        d[0] = sp.expand(
            eq
            - sum(
                d[k] * t
                for k, t in zip(
                    (1, 2, 3, 4, 5),
                    (own, sp.diff(own, S.r), sp.diff(own, S.r, 2), other, sp.diff(other, S.r)),
                    strict=True,
                )
            )
        )
        if eq.coeff(sp.diff(other, S.r, 2)) != 0:
            raise AssertionError("unexpected second derivative of the coupled unknown")
        B.append({k: sp.simplify(v) for k, v in sorted(d.items())})
    return LaplaceSystem(equations=(eqs[0], eqs[1]), B=(B[0], B[1]), normalisation=norm)


@dataclass(frozen=True)
class Hierarchy:
    """(2.10), (2.11), ...: f C X_k + p^2 X_{k-1} - delta_{k2} p (u2, v2) = 0.

    ``C`` are the r-operators C_ij of the printed hierarchy (without f); ``equations[k]`` are
    the left-hand sides at eps^(k-1) in terms of the unknowns u0k, v0k (k = 1..orders).
    """

    C: tuple[tuple[LinOp, LinOp], tuple[LinOp, LinOp]]
    equations: tuple[tuple[sp.Expr, sp.Expr], ...]
    unknowns: tuple[tuple[sp.Function, sp.Function], ...]


def expand_in_eps(system: LaplaceSystem, orders: int) -> Hierarchy:
    """Step 4, (2.9)-(2.11): substitute U = sum_k eps^(k-1) u0k(r) and collect powers of eps."""
    unknowns = tuple((sp.Function(f"u0{k}"), sp.Function(f"v0{k}")) for k in range(1, orders + 1))
    sub = {
        S.U(S.r): sum(S.eps ** (k - 1) * unknowns[k - 1][0](S.r) for k in range(1, orders + 1)),
        S.V(S.r): sum(S.eps ** (k - 1) * unknowns[k - 1][1](S.r) for k in range(1, orders + 1)),
    }
    eqs = []
    for k in range(orders):
        row = []
        for e in system.equations:
            ee = sp.expand(e.subs(sub).doit())
            row.append(sp.expand(ee.coeff(S.eps, k)))
        eqs.append(tuple(row))
    # C_ij: the operator multiplying f at order eps^0
    C = []
    for i in range(2):
        e = eqs[0][i] / S.f
        u01, v01 = unknowns[0][0](S.r), unknowns[0][1](S.r)
        C.append(
            (
                LinOp.extract(sp.expand(e.subs(v01, 0).doit()), u01, (S.r,)),
                LinOp.extract(sp.expand(e.subs(u01, 0).doit()), v01, (S.r,)),
            )
        )
    return Hierarchy(C=(C[0], C[1]), equations=tuple(eqs), unknowns=unknowns)
