"""References read from the Derivation: the derived form of every printed item, in the
printed vocabulary (operators of (2.4)/(2.6)/(2.11), equations (2.1)-(2.11), (2.12)-(2.13)).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import sympy as sp
from pdlsym_derivation import symbols as S
from pdlsym_derivation.motion import equilibrium, hooke, lame, strains
from pdlsym_derivation.paper import PrintedItem

from .comparison import is_zero_expr, nice_expr, term_map, unknown_atoms
from .vocab import (
    E0,
    VF,
    K,
    Kstar,
    eps,
    f_,
    h,
    in_vocab,
    lam,
    mu,
    nu,
    p,
    phi,
    r,
    r0,
    rho,
    s,
    t,
    t0,
    w,
)


def _hereditary(fn: Any, args: Sequence[Any]) -> sp.Expr:
    """H[w] = w - int_0^t K(t - s) w(s) ds of the paper's (2.1), with the dummy s."""
    later = [a.xreplace({t: s}) for a in args]
    return fn(*args) - sp.Integral(K(t - s) * fn(*later), (s, 0, t))


def _to_lame(expr: Any) -> Any:
    """E0, nu -> Lame lambda, mu (inverse of the relations below (2.1))."""
    return expr.xreplace({E0: mu * (3 * lam + 2 * mu) / (lam + mu), nu: lam / (2 * (lam + mu))})


def _collect_over(expr: Any, atoms_of: Callable[[Any], list], simplify: Callable) -> sp.Expr:
    atoms = atoms_of(expr)
    amap = {a: sp.Dummy(f"B{i}") for i, a in enumerate(atoms)}
    inv = {v: k for k, v in amap.items()}
    return sp.Add(*[simplify(c) * m.xreplace(inv) for m, c in term_map(expr, amap).items()])


def _in_lame(expr: Any) -> sp.Expr:
    return _collect_over(expr, unknown_atoms, lambda c: sp.factor(sp.simplify(_to_lame(c))))


def _replace_brackets(expr: Any, mapping: dict) -> Any:
    """Opaque H[u] functions -> the bracket u - int K u (unevaluated derivatives kept)."""
    for fn, (target, argmap) in mapping.items():
        expr = expr.replace(fn, lambda *a, _t=target, _m=argmap: _hereditary(_t, _m(a)))
    return expr


def scale_display(expr: Any, factor: Any) -> Any:
    if factor == 1:
        return expr
    return _collect_over(expr, unknown_atoms, lambda c: nice_expr(c * factor))


class ReferenceSet:
    """The derivation's forms of every printed item, in the printed vocabulary."""

    def __init__(self, d: Any):
        self.d = d
        self.plane = d.spec.plane
        self._cache: dict[str, Any] = {}

    def cached(self, key: str, fn: Callable[[], Any]) -> Any:
        if key not in self._cache:
            self._cache[key] = fn()
        return self._cache[key]

    # ---- (2.1)-(2.3), dimensional ---------------------------------------------------------
    def lame_check(self) -> None:
        lm = [sp.simplify(_to_lame(x)) for x in lame(self.plane)]
        if self.plane == "strain" and (lm[0] != lam or lm[1] != mu):  # pragma: no cover
            raise AssertionError(f"Lame inversion failed: {lm}")

    def constitutive(self, comp: str) -> tuple[sp.Expr, sp.Expr]:
        def build() -> dict:
            self.lame_check()
            He = {k: sp.Symbol(f"_He_{k}") for k in ("rr", "pp", "rp")}
            sig = hooke(He, self.plane)
            out = {}
            for key in ("rr", "pp", "rp"):
                rhs = sum(
                    sp.factor(sp.simplify(_to_lame(sp.expand(sig[key]).coeff(He[k]))))
                    * _hereditary(VF[f"e_{k}"], (r0, phi, t))
                    for k in He
                )
                out[key] = (VF[f"sigma_{key}"](r0, phi, t), rhs)
            return out

        return self.cached("constitutive", build)[comp]

    def lame_params(self, which: str) -> tuple[sp.Expr, sp.Expr]:
        la, m = (in_vocab(x) for x in lame(self.plane))
        return (lam, la) if which == "lam" else (mu, m)

    def strain(self, comp: str) -> tuple[sp.Expr, sp.Expr]:
        e = strains(VF["u_r"](r0, phi, t), VF["u_phi"](r0, phi, t), r0)
        return VF[f"e_{comp}"](r0, phi, t), in_vocab(e[comp])

    def motion_dimensional(self, i: int) -> tuple[sp.Expr, sp.Expr]:
        sig = {k: VF[f"sigma_{k}"](r0, phi, t) for k in ("rr", "pp", "rp")}
        lhs = in_vocab(equilibrium(sig, r0)[i])
        target = VF["u_r"] if i == 0 else VF["u_phi"]
        return lhs, rho * sp.Derivative(target(r0, phi, t), (t, 2))

    def motion_hereditary(self, i: int) -> tuple[sp.Expr, sp.Expr]:
        def build() -> list:
            Hr, Hp = sp.Function("Hu_r"), sp.Function("Hu_phi")
            sig = hooke(strains(Hr(r0, phi, t), Hp(r0, phi, t), r0), self.plane)
            eqs = [sp.expand(in_vocab(x)) for x in equilibrium(sig, r0)]
            out = []
            for k, eq in enumerate(eqs):
                lhs = _in_lame(eq)
                lhs = _replace_brackets(
                    lhs, {Hr: (VF["u_r"], lambda a: a), Hp: (VF["u_phi"], lambda a: a)}
                )
                target = VF["u_r"] if k == 0 else VF["u_phi"]
                out.append((lhs, rho * sp.Derivative(target(r0, phi, t), (t, 2))))
            return out

        return self.cached("pre2.4", build)[i]

    # ---- (2.4)-(2.6) ---------------------------------------------------------------------
    def operator(self, family: str, i: int, j: int) -> sp.Expr:
        if family == "a":
            return in_vocab(self.d.motion.a[i][j](w(r, phi)))
        if family == "A":
            return in_vocab(self.d.separated.A[i][j](w(r)))
        return in_vocab(self.d.hierarchy.C[i][j](w(r)))

    def motion_dimensionless(self, i: int) -> tuple[sp.Expr, sp.Expr]:
        Hu, Hv = sp.Function("Hu"), sp.Function("Hv")
        a = self.d.motion.a
        lhs = a[i][0](Hu(r, phi, t)) + a[i][1](Hv(r, phi, t))
        lhs = _replace_brackets(
            in_vocab(lhs), {Hu: (VF["u"], lambda x: x), Hv: (VF["v"], lambda x: x)}
        )
        target = VF["u"] if i == 0 else VF["v"]
        return lhs, in_vocab(self.d.motion.inertia) * sp.Derivative(target(r, phi, t), (t, 2))

    def separated(self, i: int) -> tuple[sp.Expr, sp.Expr]:
        Hu, Hv = sp.Function("Hu1"), sp.Function("Hv1")
        A = self.d.separated.A
        lhs = A[i][0](Hu(r, t)) + A[i][1](Hv(r, t))
        lhs = _replace_brackets(
            in_vocab(lhs), {Hu: (VF["u1"], lambda x: x), Hv: (VF["v1"], lambda x: x)}
        )
        target = VF["u1"] if i == 0 else VF["v1"]
        return lhs, in_vocab(self.d.separated.inertia) * sp.Derivative(target(r, t), (t, 2))

    def scaling(self, which: str) -> tuple[sp.Expr, sp.Expr]:
        # motion.py: r0 = h r, t_dim = t0 t, u_r = h u, u_phi = h v
        if which == "r":
            return r, r0 / h
        fn, dim = (VF["u"], VF["u_r"]) if which == "u" else (VF["v"], VF["u_phi"])
        return fn(r, phi, t), dim(h * r, phi, t0 * t) / h

    def eps_definition(self) -> tuple[sp.Expr, sp.Expr]:
        return eps, in_vocab(self.d.motion.eps_definition)

    def separation(self, which: str) -> tuple[sp.Expr, sp.Expr]:
        n = self.d.separated.harmonic
        if which == "u":
            return VF["u"](r, phi, t), VF["u1"](r, t) * sp.cos(n * phi)
        return VF["v"](r, phi, t), VF["v1"](r, t) * sp.sin(n * phi)

    # ---- (2.7)-(2.11) --------------------------------------------------------------------
    def initial_condition(self, row: int, derivative: bool) -> tuple[sp.Expr, sp.Expr]:
        """x(r,0) and x_t(r,0) read off the derived (2.8): B_i0 = -c (p x(0) + x_t(0))."""
        B = self.d.laplace.B[row]
        c = sp.expand(B[1]).coeff(S.p, 2)  # inertia factor in front of p^2 U
        free = sp.expand(B[0])
        fn = VF["u1"] if row == 0 else VF["v1"]
        if derivative:
            return sp.Subs(sp.Derivative(fn(r, t), t), t, 0), in_vocab(
                nice_expr(-free.coeff(S.p, 0) / c)
            )
        return fn(r, 0), in_vocab(nice_expr(-free.coeff(S.p, 1) / c))

    def laplace_equation(self, row: int) -> tuple[sp.Expr, sp.Expr]:
        """(2.8) as B_i0 + (B_i1 + B_i2 d + B_i3 d^2) X + (B_i4 + B_i5 d) Y (the derived
        equation itself if that normalised form does not reproduce it)."""
        B = {k: sp.factor(in_vocab(v)) for k, v in self.d.laplace.B[row].items()}
        own, other = (VF["U"](r), VF["V"](r)) if row == 0 else (VF["V"](r), VF["U"](r))
        lhs = (
            B[0]
            + B[1] * own
            + B[2] * sp.Derivative(own, r)
            + B[3] * sp.Derivative(own, (r, 2))
            + B[4] * other
            + B[5] * sp.Derivative(other, r)
        )
        eq = in_vocab(self.d.laplace.equations[row])
        if not is_zero_expr(sp.expand(lhs.doit() - eq)):  # pragma: no cover - pipeline invariant
            lhs = eq
        return lhs, sp.Integer(0)

    def laplace_coefficient(self, row: int, k: int) -> sp.Expr:
        return in_vocab(self.d.laplace.B[row][k])

    def series(self, which: str) -> tuple[sp.Expr, sp.Expr]:
        idx = 0 if which == "u" else 1
        unknowns = self.d.hierarchy.unknowns
        total = sum(eps ** (k) * unknowns[k][idx](r) for k in range(len(unknowns)))
        return (VF["U"] if idx == 0 else VF["V"])(r), total

    def hierarchy(self, order: int, row: int) -> tuple[sp.Expr, sp.Expr]:
        return in_vocab(self.d.hierarchy.equations[order][row]), sp.Integer(0)

    def f_definition(self) -> tuple[sp.Expr, sp.Expr]:
        # laplace.py: H[w] = w - K*w transforms to (1 - K*) W = -f W
        return f_, Kstar - 1

    def kstar_definition(self) -> tuple[sp.Expr, sp.Expr]:
        return Kstar, sp.Integral(K(t) * sp.exp(-p * t), (t, 0, sp.oo))

    # ---- (2.12)-(2.13) -------------------------------------------------------------------
    def general(self) -> tuple[sp.Expr, sp.Expr]:
        return tuple(in_vocab(x) for x in self.d.general)  # type: ignore[return-value]

    def initial_displacement(self) -> tuple[sp.Expr, sp.Expr]:
        sub = {S.c(0, k): S.pconst(k) for k in range(1, 5)}
        return tuple(in_vocab(x.subs(sub)) for x in self.d.general)  # type: ignore[return-value]

    def hierarchy_substituted(
        self, order: int, X: tuple[Any, Any], values: dict | None = None
    ) -> list[sp.Expr]:
        """Residuals of the derived (2.10) (order 0) or (2.11) (order 1) for (u0k, v0k) = X.

        ``values`` (symbol -> number, r excluded) are substituted before differentiating.
        """
        (U1, V1), (U2, V2) = self.d.hierarchy.unknowns[:2]
        if order == 0:
            sub = {U1(r): X[0], V1(r): X[1]}
        else:
            g, i = self.general(), self.initial_displacement()
            sub = {U1(r): g[0], V1(r): g[1], VF["u2"](r): i[0], VF["v2"](r): i[1]}
            sub.update({U2(r): X[0], V2(r): X[1]})
        eqs = [in_vocab(e) for e in self.d.hierarchy.equations[order]]
        if values:
            sub = {k: sp.sympify(v).xreplace(values) for k, v in sub.items()}
            eqs = [e.xreplace(values) for e in eqs]
        return [sp.expand(e.subs(sub).doit()) for e in eqs]


# ============================================================================================
# Checkers
# ============================================================================================
class Context:
    def __init__(self, d: Any, items: Sequence[PrintedItem]):
        self.d = d
        self.refs = _references(d)
        self.items = {it.label: it for it in items}


_REFS: dict[int, tuple[Any, ReferenceSet]] = {}


def _references(d: Any) -> ReferenceSet:
    key = id(d)
    if key not in _REFS or _REFS[key][0] is not d:
        _REFS[key] = (d, ReferenceSet(d))
    return _REFS[key][1]
