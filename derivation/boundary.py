"""Step 7, boundary conditions: rigid root translated by u0(t) along x, outer surface bonded.

u_r(b) = u0 cos(phi), u_phi(b) = -u0 sin(phi), u_r(b1) = u_phi(b1) = 0 for all t >= 0, i.e.
for the harmonic n: u1(b) = u0, v1(b) = -u0, u1(b1) = v1(b1) = 0.  In the Laplace domain the
order-0 data are the transform of u0 (``U0hat``); every higher order has homogeneous data.
The alternative set "as-printed" takes the paper's (2.14) literally: v1(b) = +u0 (and its last
condition, printed v1(b, 0) = 0, which contradicts the second, read as v1(b1) = 0).
A root rotated by theta(t) about its axis (spec ``motion = "rotation"``, harmonic 0) has
u1(b) = 0, v1(b) = b theta, u1(b1) = v1(b1) = 0.

**Boundary conditions as data.**  Every set is four conditions, two per surface (``inner``:
r = b, the root; ``outer``: r = b1, the socket wall), each prescribing one of

* ``u_r``, ``u_phi`` -- the displacement amplitudes u1, v1 (per unit load), or
* ``t_rr``, ``t_rphi`` -- the traction amplitudes sigma_rr, sigma_rphi on the surface (outward
  normal +e_r), per unit E0 (1 - K*) u0 / h in the Laplace domain (the elastic stress of the
  relaxed displacements, (2.1)): ``t_rr = 1`` is sigma_rr = E0 H[u0](t)/h cos(n phi),
  ``t_rphi = 0`` a traction-free tangential direction (a sliding interface),

one radial (u_r or t_rr) and one tangential (u_phi or t_rphi) condition per surface.  The
built-in sets are such data (:func:`conditions`): "rigid" is inner u_r = 1, u_phi = -1, outer
u_r = u_phi = 0; "as-printed" has inner u_phi = +1; the rotation inner u_r = 0, u_phi = 1.  A
spec writes its own set as TOML tables (:mod:`.spec`), canonically the string
``"inner: u_r = 1, u_phi = -1; outer: u_r = 0, t_rphi = 0"`` (:func:`canonical`).  A set with a
wrong count or direction is refused by :func:`parse`, a singular system by :func:`inverse_matrix`
(:class:`BoundaryError`, naming the conditions).  Higher orders have the homogeneous data of
the same conditions.
"""

from __future__ import annotations

import sympy as sp

from . import symbols as S
from .homogeneous import HomogeneousSolution
from .spec import DISPLACEMENTS, BoundaryError, Condition, canonical, parse

#: sign of v1(b) relative to u1(b) in each boundary-condition set
V_SIGN = {"rigid": -1, "as-printed": +1}


def conditions(boundary: str, motion: str = "translation") -> tuple[Condition, ...]:
    """The four conditions of a boundary set: a named set ("rigid", "as-printed", and the
    rotation's) or a canonical condition text, in canonical order."""
    if boundary in V_SIGN:
        inner = (0, 1) if motion == "rotation" else (1, V_SIGN[boundary])
        return (
            ("inner", "u_r", inner[0]),
            ("inner", "u_phi", inner[1]),
            ("outer", "u_r", 0),
            ("outer", "u_phi", 0),
        )
    return parse(boundary)


def data_comment(boundary: str) -> list[str]:
    """The generated code's comment on gamma_k for boundary conditions given as data."""
    return ["boundary constants gamma_k: the spec's boundary conditions (data)", f"({boundary})"]


def has_tractions(boundary: str, motion: str = "translation") -> bool:
    return any(q not in DISPLACEMENTS for _, q, _ in conditions(boundary, motion))


def condition_rows(hom: HomogeneousSolution, conds, n: int, plane: str) -> list[list[sp.Expr]]:
    """One row per condition, one column per basis function of (2.12): the prescribed
    quantity of the basis function at the condition's surface (a traction: its elastic stress
    amplitude / E0, :func:`.stresses.stress_amplitudes`)."""
    from .stresses import stress_amplitudes

    radius = {"inner": S.b, "outer": S.b1}
    key = {"t_rr": "rr", "t_rphi": "rp"}
    stress = None
    rows = []
    for surface, q, _ in conds:
        rad = radius[surface]
        if q in DISPLACEMENTS:
            rows.append([bf.components(rad)[DISPLACEMENTS.index(q)] for bf in hom.basis])
            continue
        if stress is None:
            stress = [stress_amplitudes(*bf.components(), n, plane) for bf in hom.basis]
        rows.append([sp.expand(st[key[q]].xreplace({S.r: rad})) for st in stress])
    return rows


def condition_value(X: tuple[sp.Expr, sp.Expr], cond: Condition, n: int, plane: str) -> sp.Expr:
    """The prescribed quantity of the field X = (u, v) at the condition's surface."""
    from .stresses import stress_amplitudes

    surface, q, _ = cond
    rad = S.b if surface == "inner" else S.b1
    if q in DISPLACEMENTS:
        return X[DISPLACEMENTS.index(q)].subs(S.r, rad)
    amp = stress_amplitudes(X[0], X[1], n, plane)["rr" if q == "t_rr" else "rp"]
    return amp.subs(S.r, rad)


def basis_matrix(hom: HomogeneousSolution, radii=(S.b, S.b1), subs=None, rows=None) -> sp.Matrix:
    """Rows u(b), v(b), u(b1), v(b1); one column per basis function of (2.12).

    ``radii`` and ``subs`` (e.g. nu -> nu_b) give the same matrix for another layer
    (:mod:`.bone`); ``rows`` (:func:`condition_rows`) replaces it by the rows of other
    boundary conditions."""
    if rows is not None:
        return sp.Matrix(rows)
    rows = []
    for rad in radii:
        comps = [bf.components(rad) for bf in hom.basis]
        if subs:
            comps = [tuple(c.xreplace(subs) for c in cc) for cc in comps]
        rows.append([c[0] for c in comps])
        rows.append([c[1] for c in comps])
    return sp.Matrix(rows)


def boundary_data(boundary: str, motion: str = "translation") -> sp.Matrix:
    """Unit data of the four conditions (:func:`conditions`) for the order-0 problem: for the
    displacement sets (u1(b), v1(b), u1(b1), v1(b1)).

    Translation: per unit u0.  Rotation by theta about the root's axis (harmonic 0):
    u_r(b) = 0, u_phi(b) = b theta, per unit root-surface displacement b theta (the runtime
    scales theta by b), so that the unit field is, as for the translation, per unit
    displacement of the root surface."""
    if motion == "rotation" and boundary in V_SIGN:
        return sp.Matrix([0, 1, 0, 0])
    if boundary in V_SIGN:
        return sp.Matrix([1, V_SIGN[boundary], 0, 0])
    return sp.Matrix([sp.nsimplify(v) for _, _, v in conditions(boundary, motion)])


def inverse_matrix(
    hom: HomogeneousSolution, radii=(S.b, S.b1), subs=None, rows=None, conds=None
) -> list[list[sp.Expr]]:
    """Inverse of the basis matrix by Cramer's rule: cofactors over the factored determinant.

    Symbolic, not numeric, because near incompressibility the system is ill-conditioned
    (condition number ~1e5 at nu = 0.49, docs/numerics.md).  Cofactors and determinant are each
    small; a generic LU solve followed by simplification costs ~30x more.  ``rows`` (with
    ``conds``, for the message) are the rows of other boundary conditions."""
    M = basis_matrix(hom, radii, subs, rows)
    D = sp.factor(sp.expand(M.det(method="berkowitz")))
    if D == 0:
        if conds is not None:
            raise BoundaryError(
                f"boundary conditions {canonical(conds)!r} are singular (det = 0 for every "
                "nu, b, b1): they leave a rigid-body motion free or do not fix the field"
            )
        raise ArithmeticError("the boundary-value problem is singular")
    cof = [[sp.factor(sp.expand(M.cofactor(i, j))) for j in range(4)] for i in range(4)]
    return [[sp.cancel(cof[j][i] / D) for j in range(4)] for i in range(4)]


def solve_constants(hom: HomogeneousSolution, rhs, inverse=None) -> list[sp.Expr]:
    """Constants c_k with basis_matrix . c = rhs (rhs may be symbolic)."""
    inv = inverse if inverse is not None else inverse_matrix(hom)
    return [sp.Add(*[rhs[j] * inv[i][j] for j in range(4) if rhs[j] != 0]) for i in range(4)]
