"""Steps 1-2: from strains, hereditary law and equations of motion to a_ij and A_ij.

Paper equations (2.1)-(2.6).  Everything is computed from the definitions; nothing is
transcribed.  The hereditary operator H[w] = w - int_0^t K(t - s) w(s) ds is linear and
commutes with spatial derivatives, so the stresses of (2.1) are Hooke's law applied to the
strains of the *relaxed* displacements H[u_r], H[u_phi]; we carry those as the functions
``Hu_r``, ``Hu_phi`` and only the inertia term sees the displacements themselves.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from . import symbols as S
from .linop import LinOp

#: dimensional time (s); the derivation's ``S.t`` is t / t0
t_dim = sp.Symbol("t_dim", nonnegative=True)


def strains(ur: sp.Expr, uphi: sp.Expr, rad: sp.Symbol) -> dict[str, sp.Expr]:
    """Small-strain components in polar coordinates, (2.2)."""
    return {
        "rr": sp.diff(ur, rad),
        "pp": (sp.diff(uphi, S.phi) + ur) / rad,
        "rp": (sp.diff(ur, S.phi) / rad + sp.diff(uphi, rad) - uphi / rad) / 2,
    }


def lame(plane: str) -> tuple[sp.Expr, sp.Expr]:
    """Lame parameters in terms of E0, nu (below (2.1)); plane stress uses lambda* = 2 lam mu/(lam+2mu)."""
    lam = S.E0 * S.nu / ((1 - 2 * S.nu) * (1 + S.nu))
    mu = S.E0 / (2 * (1 + S.nu))
    if plane == "stress":
        lam = sp.simplify(2 * lam * mu / (lam + 2 * mu))
    return lam, mu


def hooke(e: dict[str, sp.Expr], plane: str) -> dict[str, sp.Expr]:
    """Stresses of (2.1) for given (relaxed) strains: sigma = lam tr(e) I + 2 mu e.

    sigma_zz is lam (e_rr + e_pp) in plane strain (e_zz = 0) and 0 in plane stress.
    """
    lam, mu = lame(plane)
    tr = e["rr"] + e["pp"]
    return {
        "rr": lam * tr + 2 * mu * e["rr"],
        "pp": lam * tr + 2 * mu * e["pp"],
        "rp": 2 * mu * e["rp"],
        "zz": lam * tr if plane == "strain" else sp.Integer(0),
    }


def equilibrium(sig: dict[str, sp.Expr], rad: sp.Symbol) -> tuple[sp.Expr, sp.Expr]:
    """Divergence of the stress in polar coordinates: the left-hand sides of (2.3)."""
    er = sp.diff(sig["rr"], rad) + sp.diff(sig["rp"], S.phi) / rad + (sig["rr"] - sig["pp"]) / rad
    ep = sp.diff(sig["pp"], S.phi) / rad + sp.diff(sig["rp"], rad) + 2 * sig["rp"] / rad
    return er, ep


@dataclass(frozen=True)
class DimensionlessMotion:
    """(2.4): a_i1 H[u] + a_i2 H[v] = inertia_i * d^2/dt^2 (u, v)_i."""

    a: tuple[tuple[LinOp, LinOp], tuple[LinOp, LinOp]]
    #: factor multiplying d^2 u/dt^2 on the right-hand side (paper prints eps; r*eps follows)
    inertia: sp.Expr
    #: the factor the dimensional equations were multiplied by
    normalisation: sp.Expr
    #: eps in terms of the dimensional constants
    eps_definition: sp.Expr


def dimensionless_operators(plane: str = "strain") -> DimensionlessMotion:
    """Step 1, (2.1)-(2.4): the operators a_ij and the inertia term.

    Scales r0 = h r, u_r = h u, u_phi = h v, t_dim = t0 t.  The equations of motion (2.3) are
    multiplied by r (1+nu)(1-2nu) h / E0 -- the factor for which the coefficient of
    d^2/dr^2 in a_11 is r(1-nu), as printed -- and eps = rho h^2 (1+nu)(1-2nu)/(E0 t0^2)
    is identified in the inertia term.
    """
    Hu, Hv = sp.Function("Hu"), sp.Function("Hv")  # dimensionless H[u], H[v]
    xi = (S.r0 / S.h, S.phi, t_dim / S.t0)
    Hur, Hup = S.h * Hu(*xi), S.h * Hv(*xi)  # dimensional relaxed displacements
    ur, up = S.h * S.u(*xi), S.h * S.v(*xi)
    sig = hooke(strains(Hur, Hup, S.r0), plane)
    lhs = equilibrium(sig, S.r0)
    rhs = (S.rho * sp.diff(ur, t_dim, 2), S.rho * sp.diff(up, t_dim, 2))

    norm = S.r * (1 + S.nu) * (1 - 2 * S.nu) * S.h / S.E0
    eps_def = S.rho * S.h**2 * (1 + S.nu) * (1 - 2 * S.nu) / (S.E0 * S.t0**2)
    back = {S.r0: S.h * S.r, t_dim: S.t0 * S.t}

    def to_dimensionless(e: sp.Expr) -> sp.Expr:
        return sp.expand((e * norm).subs(back).doit())

    fu, fv = Hu(S.r, S.phi, S.t), Hv(S.r, S.phi, S.t)
    ops = []
    inertia = []
    for i in range(2):
        L = to_dimensionless(lhs[i])
        row = (
            LinOp.extract(L.subs(fv, 0).doit(), fu, (S.r, S.phi)),
            LinOp.extract(L.subs(fu, 0).doit(), fv, (S.r, S.phi)),
        )
        ops.append(row)
        R = to_dimensionless(rhs[i])
        target = sp.diff((S.u if i == 0 else S.v)(S.r, S.phi, S.t), S.t, 2)
        # The right-hand side is (factor) * d^2/dt^2 of the unknown; factor must contain eps.
        factor = sp.simplify(R / target)
        factor = sp.simplify(factor.subs(S.rho, sp.solve(sp.Eq(S.eps, eps_def), S.rho)[0]))
        inertia.append(factor)
    if sp.simplify(inertia[0] - inertia[1]) != 0:
        raise AssertionError("inertia factors of the two equations differ")
    return DimensionlessMotion(
        a=(tuple(ops[0]), tuple(ops[1])),  # type: ignore[arg-type]
        inertia=inertia[0],
        normalisation=norm,
        eps_definition=eps_def,
    )


@dataclass(frozen=True)
class SeparatedMotion:
    """(2.6): A_i1 H[u1] + A_i2 H[v1] = inertia * d^2/dt^2 (u1, v1)_i."""

    A: tuple[tuple[LinOp, LinOp], tuple[LinOp, LinOp]]
    inertia: sp.Expr
    harmonic: int


def angular_factors(n: int) -> tuple[sp.Expr, sp.Expr]:
    """Angular factors of (u, v) in the ansatz (2.5): (cos n phi, sin n phi) for n >= 1.

    For n = 0 both are 1 (u = u1(r, t), v = v1(r, t)): the axisymmetric problem, whose radial
    part u1 and torsional part v1 decouple; a root turning about its axis drives only v1.
    sigma_rr, sigma_phiphi, sigma_zz carry the factor of u and sigma_rphi that of v.
    """
    if n == 0:
        return sp.Integer(1), sp.Integer(1)
    return sp.cos(n * S.phi), sp.sin(n * S.phi)


def separate(motion: DimensionlessMotion, n: int) -> SeparatedMotion:
    """Step 2, (2.5)-(2.6): u = u1(r,t) cos(n phi), v = v1(r,t) sin(n phi) gives A_ij
    (n = 0: u = u1(r, t), v = v1(r, t), :func:`angular_factors`)."""
    w = sp.Function("w")(S.r)
    ang = angular_factors(n)  # angular factor of (u, v), and of row i
    A = []
    for i in range(2):
        row = []
        for j in range(2):
            applied = motion.a[i][j](w * ang[j]) / ang[i]
            applied = sp.simplify(sp.expand_trig(sp.simplify(applied)))
            if applied.has(S.phi):
                raise AssertionError(f"separation failed for a{i + 1}{j + 1}: {applied}")
            row.append(LinOp.extract(applied, w, (S.r,)))
        A.append(tuple(row))
    return SeparatedMotion(A=(A[0], A[1]), inertia=motion.inertia, harmonic=n)  # type: ignore[arg-type]
