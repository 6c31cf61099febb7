"""Compliant alveolar bone (spec ``outer = "bone"``): eight constants for two layers.

The ligament b <= r <= b1 (Poisson's ratio nu, Laplace-domain modulus E0 (1 - K*(p)) = -E0 f,
paper (2.1), (2.8)) is bonded at r = b1 to an elastic bone layer b1 <= r <= b2 (E_bone, nu_b;
bone creeps far less than the PDL) clamped at r = b2.  Quasi-static (order eps^0 of (2.9)):
in each layer the amplitudes solve the same Euler system C (u, v) = 0 of (2.10), whose basis
(2.12) holds with nu -> nu_b in the bone (its characteristic roots do not depend on nu).  The
conditions, per unit root displacement (u0/h)^ = 1:

    u(b) = 1, v(b) = -1                       (rigid translation, as the rigid-wall model)
    u, v continuous at b1                     (bonded)
    beta s_L[u, v](b1) = s_B[u, v](b1)        (tractions s_rr, s_rphi per unit modulus)
    u(b2) = v(b2) = 0                         (clamped: the rest of the jaw is rigid)

with beta = E0 (1 - K*) / E_bone.  The eight constants are solved by condensing the bone onto
the interface: the bone clamped at b2 is a 2 x 2 traction-displacement stiffness K at b1, the
ligament's field is the rigid-wall field plus the fields of a unit interface displacement
(u or v at b1), and the interface displacement is X = beta (K - beta T)^-1 t0 (t0, T: the
ligament's tractions at b1 of those fields).  Each piece is a small symbolic quotient
(:func:`.boundary.inverse_matrix`, Cramer's rule, as for the rigid wall); the constants depend
on p only through beta, so no separated form sum_k T_k(p) W_k(r) exists: the runtime inverts
the whole field (docs/evaluation.md, "Compliant alveolar bone").

This closed form is the symbolic reference of the tests (tests/test_bone_derivation.py); the
generated module evaluates the same problem by the Euler form of each layer
(:mod:`.bonegen`): in double precision these quotients cancel across a thin, nearly
incompressible ligament (issue 24).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import sympy as sp

from . import symbols as S
from .boundary import V_SIGN, inverse_matrix
from .homogeneous import HomogeneousSolution
from .pipeline import derive
from .spec import Spec
from .stresses import stress_amplitudes

#: nested symbols of the condensed solution (printed as the generated code's temporaries)
RIGID = tuple(sp.Symbol(f"g0_{k}") for k in range(1, 5))  # rigid-wall constants gamma_k
UNIT_U = tuple(sp.Symbol(f"ga_{k}") for k in range(1, 5))  # ligament, unit u(b1)
UNIT_V = tuple(sp.Symbol(f"gb_{k}") for k in range(1, 5))  # ligament, unit v(b1)
BONE_U = tuple(sp.Symbol(f"da_{k}") for k in range(1, 5))  # bone, unit u(b1), clamped at b2
BONE_V = tuple(sp.Symbol(f"db_{k}") for k in range(1, 5))
T0 = tuple(sp.Symbol(f"t0_{i}") for i in (1, 2))  # ligament tractions at b1, rigid field
TAB = tuple(sp.Symbol(f"T{i}{j}") for i in (1, 2) for j in (1, 2))  # ... of the unit fields
KB = tuple(sp.Symbol(f"K{i}{j}") for i in (1, 2) for j in (1, 2))  # bone stiffness at b1
Y = tuple(sp.Symbol(f"y{i}") for i in (1, 2))  # interface displacement / beta


@dataclass(frozen=True)
class BoneSolution:
    """The condensed two-layer solution, every block in terms of the previous blocks' symbols.

    ``blocks`` maps each symbol tuple above to its values; ``ligament`` and ``bone`` are the
    eight constants (c_1..c_4 of the ligament's basis with nu, beta d_1..beta d_4 of the
    bone's basis with nu_b: ``bone`` holds d_k, the bone constants divided by beta).
    """

    spec: Spec
    homogeneous: HomogeneousSolution
    blocks: dict
    ligament: tuple[sp.Expr, ...]
    bone: tuple[sp.Expr, ...]

    def basis(self, layer: str) -> list[tuple[sp.Expr, sp.Expr]]:
        """(u, v) of each basis function of (2.12) in ``layer`` ("ligament" or "bone")."""
        comps = [bf.components() for bf in self.homogeneous.basis]
        if layer == "bone":
            comps = [tuple(c.xreplace({S.nu: S.nu_b}) for c in cc) for cc in comps]
        return comps  # type: ignore[return-value]

    def values(self) -> dict[sp.Symbol, sp.Expr]:
        """Every nested symbol in terms of b, b1, b2, nu, nu_b and beta."""
        vals: dict[sp.Symbol, sp.Expr] = {}
        for syms, exprs in self.blocks.items():
            for s_, e in zip(syms, exprs, strict=True):
                vals[s_] = e.xreplace(vals)
        return vals

    def constants(self) -> tuple[tuple[sp.Expr, ...], tuple[sp.Expr, ...]]:
        """The eight constants resolved: ligament c_k, bone constants beta d_k."""
        v = self.values()
        return (
            tuple(c.xreplace(v) for c in self.ligament),
            tuple(S.beta * d.xreplace(v) for d in self.bone),
        )

    def field(self, layer: str) -> tuple[sp.Expr, sp.Expr]:
        """(u, v) amplitudes per unit root displacement in ``layer``, resolved."""
        c = self.constants()[0 if layer == "ligament" else 1]
        comps = self.basis(layer)
        return tuple(  # type: ignore[return-value]
            sum(c[k] * comps[k][i] for k in range(4)) for i in range(2)
        )


def tractions(comps, n: int, plane: str, rad: sp.Expr) -> list[tuple[sp.Expr, sp.Expr]]:
    """(s_rr, s_rphi) per unit modulus at ``rad`` of each basis function (Hooke's law (2.1))."""
    out = []
    for u, v in comps:
        amp = stress_amplitudes(u, v, n, plane)
        out.append((amp["rr"].subs(S.r, rad), amp["rp"].subs(S.r, rad)))
    return out


def _dot(row, col) -> sp.Expr:
    return sp.Add(*[a * b for a, b in zip(row, col, strict=True)])


@functools.cache
def derive_bone(spec: Spec) -> BoneSolution:
    """Step 7 for ``outer = "bone"``: the eight constants, symbolically (see the module doc)."""
    if spec.outer != "bone":
        raise ValueError(f"outer={spec.outer!r}: derive_bone needs outer = 'bone'")
    d = derive(spec)
    hom, n, plane = d.homogeneous, spec.harmonic, spec.plane
    sub_b = {S.nu: S.nu_b}
    inv_l = inverse_matrix(hom)  # rows u(b), v(b), u(b1), v(b1)
    inv_b = inverse_matrix(hom, (S.b1, S.b2), sub_b)  # rows u(b1), v(b1), u(b2), v(b2)
    data = (1, V_SIGN[spec.boundary], 0, 0)
    rigid = [sp.factor(sp.Add(*[inv_l[i][j] * data[j] for j in range(4)])) for i in range(4)]
    unit_u = [sp.factor(inv_l[i][2]) for i in range(4)]
    unit_v = [sp.factor(inv_l[i][3]) for i in range(4)]
    bone_u = [sp.factor(inv_b[i][0]) for i in range(4)]
    bone_v = [sp.factor(inv_b[i][1]) for i in range(4)]
    comps = [bf.components() for bf in hom.basis]
    tl = tractions(comps, n, plane, S.b1)  # ligament basis at b1, with nu
    tb = [tuple(x.xreplace(sub_b) for x in pair) for pair in tl]  # bone basis at b1, nu_b
    col = [[tl[k][i] for k in range(4)] for i in range(2)]
    colb = [[tb[k][i] for k in range(4)] for i in range(2)]
    # tractions of the ligament fields at b1, in terms of the constants' symbols
    t0 = [_dot(col[i], RIGID) for i in range(2)]
    T = [_dot(col[i], g) for i in range(2) for g in (UNIT_U, UNIT_V)]
    K = [_dot(colb[i], g) for i in range(2) for g in (BONE_U, BONE_V)]
    # interface: beta (t0 + T X) = K X, X = beta y  =>  (K - beta T) y = t0 (Cramer)
    a11, a12, a21, a22 = (KB[i] - S.beta * TAB[i] for i in range(4))
    det = a11 * a22 - a12 * a21
    y = [(a22 * T0[0] - a12 * T0[1]) / det, (a11 * T0[1] - a21 * T0[0]) / det]
    ligament = tuple(RIGID[k] + S.beta * (Y[0] * UNIT_U[k] + Y[1] * UNIT_V[k]) for k in range(4))
    bone = tuple(Y[0] * BONE_U[k] + Y[1] * BONE_V[k] for k in range(4))
    blocks = {
        RIGID: tuple(rigid),
        UNIT_U: tuple(unit_u),
        UNIT_V: tuple(unit_v),
        BONE_U: tuple(bone_u),
        BONE_V: tuple(bone_v),
        T0: tuple(t0),
        TAB: tuple(T),
        KB: tuple(K),
        Y: tuple(y),
    }
    return BoneSolution(spec, hom, blocks, ligament, bone)
