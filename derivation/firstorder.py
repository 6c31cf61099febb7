"""The unit-field problems as a first-order system in displacements and tractions.

For the evaluators of the unit fields W_k (not for the paper-style results): with
y = (U, V, T_r, T_phi), T_r = S_rr and T_phi = S_rphi the traction amplitudes of W on the
circle r (stresses / E0, from :func:`~.stresses.stress_amplitudes`), the Euler-type system
C W_k = W_(k-1) of (2.11) is

    y' = A(r) y + F(r) W_(k-1),        S_pp, S_zz = O(r) y,

obtained by solving the traction relations for U', V' and the equilibrium equations (2.3)
(the separated divergence of the stress) for T_r', T_phi'.  C itself is the divergence times
a scalar factor Q_i per row (the normalisation of (2.4)/(2.8)), checked here symbolically.

Unlike the second-order form, this system stays regular as nu -> 1/2: the tractions carry the
finite pressure lambda div u, and A, F, O are rational in eta = 1/2 - nu without a pole at
eta = 0 (F has a factor 1/eta, which only scales W_k).

The system is equidimensional (Euler type): in t = log r and for z = (U, V, r T_r, r T_phi),

    dz/dt = M z + r^q G W_(k-1),        (S_pp, S_zz) = Ot z / r,

with M, G, Ot constant in r (functions of nu only) and q = 2 (the inertia term of (2.11)),
checked here symbolically (:func:`euler_form`).  The orders then form one constant-coefficient
system whose solution is a matrix exponential; the generated ``fields`` evaluate it (codegen)
and keep 1e-15 .. 1e-12 accuracy in thin ligaments where the closed form of W_k cancels
(issue 12).
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from . import symbols as S
from .homogeneous import apply_C
from .motion import angular_factors, equilibrium
from .stresses import stress_amplitudes


@dataclass(frozen=True)
class FirstOrderSystem:
    """y' = A y + F w (w = the previous order's (U, V)); S_pp, S_zz = O y (rows pp, zz)."""

    A: sp.Matrix  # 4 x 4, entries in r, nu
    F: sp.Matrix  # 4 x 2
    O: sp.Matrix  # 2 x 4: S_pp, S_zz in terms of y
    unknowns: tuple[str, ...] = ("U", "V", "T_r", "T_phi")


def first_order_system(C, n: int, plane: str) -> FirstOrderSystem:
    """Derive A, F, O for the harmonic n from the stresses (2.1)-(2.2) and (2.3), and check
    that C (the operator of (2.11)) is the divergence up to a factor per row."""
    Uf, Vf = sp.Function("Uf")(S.r), sp.Function("Vf")(S.r)
    U, V, dU, dV, Tr, Tp = sp.symbols("U V dU dV T_r T_phi")
    amp = stress_amplitudes(Uf, Vf, n, plane)

    def plain(e):
        e = e.subs({sp.Derivative(Uf, S.r): dU, sp.Derivative(Vf, S.r): dV})
        return sp.expand(e.subs({Uf: U, Vf: V}))

    sol = sp.solve([plain(amp["rr"]) - Tr, plain(amp["rp"]) - Tp], [dU, dV], dict=True)
    if len(sol) != 1:
        raise AssertionError(f"traction relations not solvable for U', V': {sol}")
    dUe, dVe = (sp.factor(sol[0][x]) for x in (dU, dV))
    rest = {k: sp.factor(plain(amp[k]).subs(sol[0])) for k in ("pp", "zz")}

    # equilibrium (2.3) of the separated stresses, with the angular factors divided out
    au, av = angular_factors(n)
    ang = {"rr": au, "pp": au, "zz": au, "rp": av}
    er, ep = equilibrium({k: amp[k] * ang[k] for k in amp}, S.r)
    at_v = sp.pi / (2 * n) if n else sp.Integer(0)  # where the factor of v is 1
    div = (sp.expand(er.subs(S.phi, 0)), sp.expand(ep.subs(S.phi, at_v)))
    CW = apply_C(C, (Uf, Vf))
    F_rows = []
    for i, comp in enumerate((Uf, Vf)):
        d2 = sp.Derivative(comp, (S.r, 2))
        Q = sp.factor(sp.expand(CW[i]).coeff(d2) / div[i].coeff(d2))
        if Q.has(S.phi) or sp.simplify(sp.expand(CW[i] - Q * div[i])) != 0:
            raise AssertionError(f"row {i + 1} of C is not a multiple of the divergence")
        F_rows.append(Q)
    # divergence = T' + (terms in y); C W_k = W_(k-1)  <=>  div = W_(k-1) / Q
    dT = []
    for i, key in ((0, "rr"), (1, "rp")):
        e = div[i] - sp.diff(amp[key], S.r)  # the divergence without T'
        dT.append(sp.factor(-plain(e).subs(sol[0])))
    y = (U, V, Tr, Tp)
    rhs = (dUe, dVe, *dT)
    A = sp.Matrix(4, 4, lambda i, j: sp.factor(sp.expand(rhs[i]).coeff(y[j])))
    for i in range(4):
        if sp.cancel(rhs[i] - sum(A[i, j] * y[j] for j in range(4))) != 0:
            raise AssertionError("first-order system is not linear in y")
    F = sp.zeros(4, 2)
    F[2, 0], F[3, 1] = 1 / F_rows[0], 1 / F_rows[1]
    O = sp.Matrix(2, 4, lambda i, j: sp.factor(sp.expand(rest[("pp", "zz")[i]]).coeff(y[j])))
    return FirstOrderSystem(A=A, F=sp.simplify(F), O=O)


@dataclass(frozen=True)
class EulerSystem:
    """dz/dt = M z + r^power G w in t = log r, z = (U, V, r T_r, r T_phi); r (S_pp, S_zz) = Ot z."""

    M: sp.Matrix  # 4 x 4, entries in nu
    G: sp.Matrix  # 4 x 2
    Ot: sp.Matrix  # 2 x 4
    power: int  # q: the forcing of order k + 1 by order k carries r^q


def euler_form(fo: FirstOrderSystem) -> EulerSystem:
    """The constant-coefficient form of ``fo``: z = D y, D = diag(1, 1, r, r), t = log r.

    dz/dt = r dz/dr = (r D A D^-1 + r D' D^-1) z + r D F w, and r D F = r^q G.  Raises
    AssertionError when M, G or Ot depend on r, or no integer power q makes G constant (the
    unit-field evaluators rely on this form).
    """
    r = S.r
    D = sp.diag(1, 1, r, r)
    Dinv = sp.diag(1, 1, 1 / r, 1 / r)
    M = (r * D * fo.A * Dinv + r * sp.diff(D, r) * Dinv).applyfunc(sp.cancel)
    rDF = (r * D * fo.F).applyfunc(sp.cancel)
    Ot = (r * fo.O * Dinv).applyfunc(sp.cancel)
    nonzero = [e for e in rDF if e != 0]
    if not nonzero:
        raise AssertionError("the first-order system has no forcing: no inertia term")
    q = sp.degree(sp.numer(sp.together(nonzero[0])), r) - sp.degree(
        sp.denom(sp.together(nonzero[0])), r
    )
    G = (rDF / r**q).applyfunc(sp.cancel)
    for name, mat in (("M", M), ("G", G), ("Ot", Ot)):
        if any(e.has(r) for e in mat):
            raise AssertionError(f"{name} of the Euler form depends on r: {mat}")
    return EulerSystem(
        M=M.applyfunc(sp.factor), G=G.applyfunc(sp.factor), Ot=Ot.applyfunc(sp.factor), power=int(q)
    )


def spectrum(eu: EulerSystem) -> tuple[int, ...]:
    """The eigenvalues of M with multiplicity, largest first: the exponents of r of the
    homogeneous solutions in z (for harmonic n, n + 1, n - 1, 1 - n, -1 - n: Michell's
    solution).  The generated exponential (``_exp``, Cayley-Hamilton) relies on them being
    the same for every nu and integers; raises ValueError naming the polynomial otherwise."""
    lam = sp.Symbol("lambda")
    poly = sp.Poly(sp.expand(eu.M.charpoly(lam).as_expr()), lam)
    coeffs = [sp.nsimplify(sp.cancel(c)) for c in poly.all_coeffs()]
    if any(c.free_symbols for c in coeffs):
        raise ValueError(
            f"the Euler matrix M has the characteristic polynomial {sp.factor(poly.as_expr())}, "
            "which depends on nu: the unit-field exponential needs a spectrum that does not"
        )
    roots = sp.roots(sp.Poly(coeffs, lam))
    if sum(roots.values()) != eu.M.shape[0] or not all(x.is_integer for x in roots):
        raise ValueError(
            f"the Euler matrix M has the characteristic polynomial {sp.factor(poly.as_expr())}, "
            "whose roots are not all integers: the unit-field exponential needs integer ones"
        )
    return tuple(int(x) for x in sorted(roots, reverse=True) for _ in range(roots[x]))
