"""The whole derivation for one spec, step by step (paper Section 2).

``derive(spec)`` runs steps 1-8 and returns a :class:`Derivation`.  Besides the paper-style
results (operators, (2.12), (2.13) with c0k and p0k kept symbolic), it builds the separated
form the code generator emits: for a rigid-translation load u0(t),

    X_hat(r, p) = sum_k eps^(k-1) T_k(p) W_k(r),     sigma_hat = E0 sum_k eps^(k-1) G_k(p) S_k(r)

with T_1 = U0hat, T_2 = -(p^2 U0hat - p U0init)/f, T_(k+1) = -p^2 T_k / f and G_k = -f T_k;
W_1 is the unit order-0 field (constants gamma_k), W_(k+1) solves C W_(k+1) = W_k with zero
boundary data.  The p-dependence thus separates from the r-dependence exactly.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import sympy as sp

from . import symbols as S
from .boundary import (
    boundary_data,
    condition_rows,
    condition_value,
    conditions,
    inverse_matrix,
    solve_constants,
)
from .homogeneous import HomogeneousSolution, apply_C, homogeneous_solution
from .laplace import Hierarchy, LaplaceSystem, expand_in_eps, laplace_system
from .motion import DimensionlessMotion, SeparatedMotion, dimensionless_operators, separate
from .particular import collect_basis, particular_solution
from .spec import Spec
from .stresses import stress_amplitudes

DEFAULT_SPEC = Spec()

#: symbols standing for the order-0 unit constants gamma_k in later orders
GAMMA = tuple(sp.Symbol(f"gamma{k}") for k in range(1, 5))


def field_constants(order: int) -> tuple[sp.Symbol, ...]:
    """Symbols for the homogeneous constants of the unit field W_order (gamma_k for order 1)."""
    if order == 1:
        return GAMMA
    return tuple(sp.Symbol(f"q{order}_{k}") for k in range(1, 5))


@dataclass(frozen=True)
class OrderField:
    """W_k(r) = particular + homogeneous correction, with its constants, and its stresses.

    ``u``, ``v`` and ``stress`` are written with the constant *symbols*
    :func:`field_constants` (k) and (k-1); ``constants`` holds the values of this field's
    symbols in terms of b, b1, nu and the previous field's symbols -- the nesting the
    generated code follows.
    """

    order: int  # k = 1 .. orders (the paper's second index: u0k)
    u: sp.Expr
    v: sp.Expr
    constants: tuple[sp.Expr, ...]  # values of field_constants(order)
    particular: tuple[sp.Expr, sp.Expr]  # (0, 0) for k = 1
    stress: dict[str, sp.Expr] = field(compare=False)


@dataclass(frozen=True)
class Derivation:
    spec: Spec
    motion: DimensionlessMotion
    separated: SeparatedMotion
    laplace: LaplaceSystem
    hierarchy: Hierarchy
    homogeneous: HomogeneousSolution
    #: (2.12): u01, v01 with symbolic c0k
    general: tuple[sp.Expr, sp.Expr]
    #: (2.13): u02, v02 particular solution with symbolic c0k, p0k (u2 = same basis with p0k)
    particular2: tuple[sp.Expr, sp.Expr]
    #: order-0 constants per unit u0: c0k = U0hat * gamma_k, p0k = U0init * gamma_k
    gamma: tuple[sp.Expr, ...]
    fields: tuple[OrderField, ...]
    time_factors: tuple[sp.Expr, ...]  # T_k(p)
    #: step 7, the boundary system: per condition (:func:`.boundary.conditions`) its name
    #: ("BC inner: u_r"), its left-hand side on the general solution (2.12) (symbolic c0k) and
    #: its order-0 unit data
    boundary: tuple[tuple[str, sp.Expr, sp.Expr], ...] = ()

    @property
    def n(self) -> int:
        return self.spec.harmonic

    def coefficients2(self) -> dict[str, dict[tuple, sp.Expr]]:
        """Coefficients of r^m ln^j r in u02, v02 -- the b_ij, f_ij of (2.13)."""
        return {"u": collect_basis(self.particular2[0]), "v": collect_basis(self.particular2[1])}

    def constant_values(self) -> dict[sp.Symbol, sp.Expr]:
        """All field constants in terms of b, b1, nu alone (nesting resolved, order by order)."""
        vals: dict[sp.Symbol, sp.Expr] = {}
        for f in self.fields:
            for s_, e in zip(field_constants(f.order), f.constants, strict=True):
                vals[s_] = e.xreplace(vals)
        return vals

    def displacement_hat(self) -> tuple[sp.Expr, sp.Expr]:
        """Laplace-domain amplitudes U(r, p), V(r, p) of u1*, v1* (dimensionless), all orders."""
        sub = self.constant_values()
        return tuple(  # type: ignore[return-value]
            sum(
                S.eps ** (f.order - 1) * self.time_factors[f.order - 1] * (f.u if i == 0 else f.v)
                for f in self.fields
            ).xreplace(sub)
            for i in range(2)
        )

    def stress_hat(self) -> dict[str, sp.Expr]:
        """Laplace-domain stress amplitudes / E0 (multiply by cos or sin of n phi)."""
        sub = self.constant_values()
        out = {}
        for key in self.fields[0].stress:
            out[key] = sum(
                S.eps ** (f.order - 1) * (-S.f * self.time_factors[f.order - 1]) * f.stress[key]
                for f in self.fields
            ).xreplace(sub)
        return out


def unit_fields(spec: Spec, hier: Hierarchy, hom: HomogeneousSolution):
    """Steps 6-8 of the boundary-value problem: gamma_k, the fields W_k with their constants
    and stresses, the time factors T_k, and the boundary system (:attr:`Derivation.boundary`).

    The boundary conditions are data (:func:`.boundary.conditions`): each row is the prescribed
    quantity of the basis functions at its surface, and the higher orders take minus the same
    quantity of their particular part as data.  For displacement conditions these are the
    values of u, v at b and b1."""
    n, plane = spec.harmonic, spec.plane
    conds = conditions(spec.boundary, spec.motion)
    rows = condition_rows(hom, conds, n, plane)
    R = sp.symbols("R1:5")
    inv = inverse_matrix(hom, rows=rows, conds=conds)
    inverse = solve_constants(hom, sp.Matrix(R), inv)  # M^-1 R, linear in R
    data = boundary_data(spec.boundary, spec.motion)
    gamma = tuple(sp.factor(x) for x in solve_constants(hom, data, inv))
    c0 = [S.c(0, k) for k in range(1, 5)]
    system = tuple(
        (f"BC {c[0]}: {c[1]}", sum(cj * mj for cj, mj in zip(c0, row, strict=True)), data[i])
        for i, (c, row) in enumerate(zip(conds, rows, strict=True))
    )
    comps = [bf.components() for bf in hom.basis]
    W = tuple(sum(GAMMA[j] * comps[j][i] for j in range(4)) for i in range(2))
    zero = (sp.Integer(0), sp.Integer(0))
    fields = [OrderField(1, W[0], W[1], gamma, zero, stress_amplitudes(W[0], W[1], n, plane))]
    for k in range(2, spec.orders + 1):
        P = particular_solution(hier.C, hom, (fields[-1].u, fields[-1].v))
        vals = [condition_value(P, c, n, plane) for c in conds]
        d = tuple(x.xreplace(dict(zip(R, [-v for v in vals], strict=True))) for x in inverse)
        q = field_constants(k)
        Wk = tuple(P[i] + sum(q[j] * comps[j][i] for j in range(4)) for i in range(2))
        fields.append(OrderField(k, Wk[0], Wk[1], d, P, stress_amplitudes(Wk[0], Wk[1], n, plane)))
    T = [S.U0hat]
    if spec.orders >= 2:
        T.append(-(S.p**2 * S.U0hat - S.p * S.U0init) / S.f)
    for _ in range(3, spec.orders + 1):
        T.append(-(S.p**2) * T[-1] / S.f)
    return gamma, tuple(fields), tuple(T), system


@functools.cache
def _operator_steps(plane: str, harmonic: int, orders: int) -> tuple:
    """Steps 1-6 (2.4)-(2.13): they depend on the plane, the harmonic and the number of
    eps-orders only, so specs that differ in their name or boundary data share them (an edited
    spec derives only its boundary value problem again, about 40 % of the paper's derivation)."""
    motion = dimensionless_operators(plane)  # step 1, (2.4)
    sep = separate(motion, harmonic)  # step 2, (2.6)
    lap = laplace_system(sep)  # step 3, (2.8)
    hier = expand_in_eps(lap, orders)  # step 4, (2.10)-(2.11)
    hom = homogeneous_solution(hier.C)  # step 5, (2.12)
    general = hom.general(0)
    init = tuple(g.subs({S.c(0, k): S.pconst(k) for k in range(1, 5)}) for g in general)
    forcing = tuple(-(S.p**2 * general[i] - S.p * init[i]) / S.f for i in range(2))
    part2 = particular_solution(hier.C, hom, forcing)  # step 6, (2.13)
    return motion, sep, lap, hier, hom, general, part2


@functools.cache
def derive(spec: Spec = DEFAULT_SPEC) -> Derivation:
    """Run steps 1-8 of the derivation for ``spec`` (default: the paper's model)."""
    steps = _operator_steps(spec.plane, spec.harmonic, max(spec.orders, 2))
    motion, sep, lap, hier, hom, general, part2 = steps
    gamma, fields, T, system = unit_fields(spec, hier, hom)  # steps 6-8 for the BVP
    return Derivation(spec, motion, sep, lap, hier, hom, general, part2, gamma, fields, T, system)


def residual(d: Derivation, X: tuple[sp.Expr, sp.Expr], forcing=(0, 0)) -> tuple[sp.Expr, sp.Expr]:
    """C X - forcing, for substitution checks."""
    CX = apply_C(d.hierarchy.C, X)
    return tuple(sp.simplify(CX[i] - forcing[i]) for i in range(2))  # type: ignore[return-value]
