"""Step 7, boundary conditions: rigid root translated by u0(t) along x, outer surface bonded.

u_r(b) = u0 cos(phi), u_phi(b) = -u0 sin(phi), u_r(b1) = u_phi(b1) = 0 for all t >= 0, i.e.
for the harmonic n: u1(b) = u0, v1(b) = -u0, u1(b1) = v1(b1) = 0.  In the Laplace domain the
order-0 data are the transform of u0 (``U0hat``); every higher order has homogeneous data.
The alternative set "as-printed" takes the paper's (2.14) literally: v1(b) = +u0 (and its last
condition, printed v1(b, 0) = 0, which contradicts the second, read as v1(b1) = 0).
A root rotated by theta(t) about its axis (spec ``motion = "rotation"``, harmonic 0) has
u1(b) = 0, v1(b) = b theta, u1(b1) = v1(b1) = 0.
"""

from __future__ import annotations

import sympy as sp

from . import symbols as S
from .homogeneous import HomogeneousSolution

#: sign of v1(b) relative to u1(b) in each boundary-condition set
V_SIGN = {"rigid": -1, "as-printed": +1}


def basis_matrix(hom: HomogeneousSolution, radii=(S.b, S.b1), subs=None) -> sp.Matrix:
    """Rows u(b), v(b), u(b1), v(b1); one column per basis function of (2.12).

    ``radii`` and ``subs`` (e.g. nu -> nu_b) give the same matrix for another layer
    (:mod:`.bone`)."""
    rows = []
    for rad in radii:
        comps = [bf.components(rad) for bf in hom.basis]
        if subs:
            comps = [tuple(c.xreplace(subs) for c in cc) for cc in comps]
        rows.append([c[0] for c in comps])
        rows.append([c[1] for c in comps])
    return sp.Matrix(rows)


def boundary_data(boundary: str, motion: str = "translation") -> sp.Matrix:
    """Unit data (u1(b), v1(b), u1(b1), v1(b1)) for the order-0 problem.

    Translation: per unit u0.  Rotation by theta about the root's axis (harmonic 0):
    u_r(b) = 0, u_phi(b) = b theta, per unit root-surface displacement b theta (the runtime
    scales theta by b), so that the unit field is, as for the translation, per unit
    displacement of the root surface."""
    if motion == "rotation":
        return sp.Matrix([0, 1, 0, 0])
    return sp.Matrix([1, V_SIGN[boundary], 0, 0])


def inverse_matrix(hom: HomogeneousSolution, radii=(S.b, S.b1), subs=None) -> list[list[sp.Expr]]:
    """Inverse of the basis matrix by Cramer's rule: cofactors over the factored determinant.

    Symbolic, not numeric, because near incompressibility the system is ill-conditioned
    (condition number ~1e5 at nu = 0.49, docs/numerics.md).  Cofactors and determinant are each
    small; a generic LU solve followed by simplification costs ~30x more."""
    M = basis_matrix(hom, radii, subs)
    D = sp.factor(sp.expand(M.det(method="berkowitz")))
    if D == 0:
        raise ArithmeticError("the boundary-value problem is singular")
    cof = [[sp.factor(sp.expand(M.cofactor(i, j))) for j in range(4)] for i in range(4)]
    return [[sp.cancel(cof[j][i] / D) for j in range(4)] for i in range(4)]


def solve_constants(hom: HomogeneousSolution, rhs, inverse=None) -> list[sp.Expr]:
    """Constants c_k with basis_matrix . c = rhs (rhs may be symbolic)."""
    inv = inverse if inverse is not None else inverse_matrix(hom)
    return [sp.Add(*[rhs[j] * inv[i][j] for j in range(4) if rhs[j] != 0]) for i in range(4)]
