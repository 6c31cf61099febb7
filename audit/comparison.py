"""Comparison engine: exact zero tests, canonical forms, term-by-term comparison up to a factor.

Two expressions are compared after evaluating derivatives and splitting hereditary integrals;
terms are keyed by the unknown-function atoms they carry.  A mismatching print is retried with the
notational repairs (:data:`REPAIRS`) to say what the difference is.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import sympy as sp
from sympy.core.function import AppliedUndef

from .vocab import VF, K, h, r, r0, s, short_text, t, t0, to_vocab_source


def short_expr(expr: Any, width: int = 60) -> str:
    text = to_vocab_source(nice_expr(expr))
    return text if len(text) <= width else text[: width - 1] + "…"


def _field_element(e: sp.Expr) -> Any:
    """e as an element of QQ(symbols) if it is a rational function (fast exact arithmetic)."""
    if e.atoms(sp.Function, sp.Float) or e.has(sp.Integral, sp.Sum, sp.Derivative, sp.Subs):
        return None
    if not all(x.exp.is_Integer for x in e.atoms(sp.Pow) if x.base.free_symbols):
        return None
    syms = sorted(e.free_symbols, key=lambda x: x.name)
    try:
        K = sp.QQ.frac_field(*syms) if syms else sp.QQ
        return K, K.from_sympy(e)
    except Exception:  # noqa: BLE001 - not representable: fall back to SymPy
        return None


def is_zero_expr(e: Any) -> bool:
    e = sp.sympify(e)
    if e == 0:
        return True
    fe = _field_element(e)
    if fe is not None:
        return bool(fe[1] == fe[0].zero)
    e = sp.expand(e)
    if e == 0:
        return True
    try:
        if sp.cancel(sp.together(e)) == 0:
            return True
    except sp.PolynomialError:
        pass
    if e.has(sp.Integral, sp.Sum, AppliedUndef):
        return False
    return bool(sp.simplify(e) == 0)


def nice_expr(e: Any) -> Any:
    """A readable normal form (factored numerator / denominator)."""
    e = sp.sympify(e)
    fe = _field_element(e)
    if fe is not None:
        K, el = fe
        if K is sp.QQ:
            return K.to_sympy(el)
        return sp.factor(el.numer.as_expr()) / sp.factor(el.denom.as_expr())
    try:
        return sp.factor(sp.cancel(sp.together(e)))
    except sp.PolynomialError:
        return sp.simplify(e)


def _sort_derivative(d: sp.Derivative) -> sp.Expr:
    counts: dict[sp.Symbol, int] = {}
    for v, c in d.variable_count:
        counts[v] = counts.get(v, 0) + int(c)
    order = sorted(counts, key=sp.default_sort_key)
    return sp.Derivative(d.expr, *[(v, counts[v]) for v in order])


def _split_integral(integral: sp.Integral) -> sp.Expr:
    """Integral of a sum -> sum of integrals; factors free of the dummy moved outside."""
    dummies = {lim[0] for lim in integral.limits}
    out = sp.Integer(0)
    for term in sp.Add.make_args(sp.expand(integral.function)):
        inside, outside = [], []
        for fac in sp.Mul.make_args(term):
            (inside if fac.free_symbols & dummies else outside).append(fac)
        out += sp.Mul(*outside) * sp.Integral(sp.Mul(*inside), *integral.limits)
    return out


def canon(expr: Any) -> sp.Expr:
    """Derivatives evaluated (mixed partials in one order), integrals split; expanded."""
    e = sp.sympify(expr).doit(integrals=False, sums=False)
    e = e.replace(lambda x: isinstance(x, sp.Derivative), _sort_derivative)
    e = sp.expand(e)
    e = e.replace(lambda x: isinstance(x, sp.Integral), _split_integral)
    return sp.expand(e)


_UNKNOWN_TYPES = (sp.Integral, sp.Derivative, sp.Subs, AppliedUndef)


def unknown_atoms(expr: Any) -> list[sp.Expr]:
    """Maximal sub-expressions that carry an unknown function (or the kernel K)."""
    out: list[sp.Expr] = []

    def walk(e: Any) -> None:
        if isinstance(e, _UNKNOWN_TYPES) and e.has(AppliedUndef):
            if e not in out:
                out.append(e)
            return
        for a in e.args:
            walk(a)

    walk(sp.sympify(expr))
    return out


def term_map(expr: sp.Expr, amap: dict) -> dict[sp.Expr, sp.Expr]:
    """expr (atoms replaced by dummies) -> {monomial in dummies: coefficient}."""
    dummies = tuple(amap.values())
    e = sp.expand(sp.sympify(expr).xreplace(amap))
    out: dict[sp.Expr, sp.Expr] = {}
    for term in sp.Add.make_args(e):
        if term == 0:
            continue
        coeff, mono = term.as_independent(*dummies, as_Add=False) if dummies else (term, 1)
        mono = sp.sympify(mono)
        out[mono] = out.get(mono, 0) + coeff
    return {m: c for m, c in out.items() if not is_zero_expr(c)}


@dataclass
class Cmp:
    ok: bool
    factor: sp.Expr
    diffs: list[tuple[sp.Expr, sp.Expr, sp.Expr]]  # (term, printed coeff, derived coeff)


def compare_exprs(
    P: Any, D: Any, *, free_factor: bool, designated: Sequence[sp.Symbol] = ()
) -> Cmp:
    """Compare P with factor * D term by term over the unknown-function terms."""
    Pc, Dc = canon(P), canon(D)
    atoms = unknown_atoms(Pc)
    atoms += [a for a in unknown_atoms(Dc) if a not in atoms]
    atoms += [x for x in designated if x not in atoms]
    amap = {a: sp.Dummy(f"A{i}") for i, a in enumerate(atoms)}
    inv = {v: k for k, v in amap.items()}
    Pt, Dt = term_map(Pc, amap), term_map(Dc, amap)
    keys = sorted(set(Pt) | set(Dt), key=lambda m: sp.default_sort_key(m.xreplace(inv)))
    factor: sp.Expr = sp.Integer(1)
    if free_factor:
        classes: list[list[Any]] = []  # [ratio, count]
        for m in keys:
            if m in Pt and m in Dt:
                q = nice_expr(Pt[m] / Dt[m])
                for cl in classes:
                    if is_zero_expr(cl[0] - q):
                        cl[1] += 1
                        break
                else:
                    classes.append([q, 1])
        if classes:
            best = max(c[1] for c in classes)
            factor = nice_expr(next(c[0] for c in classes if c[1] == best))
    diffs = []
    for m in keys:
        pc, dc = Pt.get(m, sp.Integer(0)), factor * Dt.get(m, sp.Integer(0))
        if not is_zero_expr(pc - dc):
            diffs.append((m.xreplace(inv), pc, dc))
    ok = not diffs and not is_zero_expr(factor) and not factor.has(AppliedUndef)
    return Cmp(ok, factor, diffs)


def describe_diffs(diffs: list[tuple[sp.Expr, sp.Expr, sp.Expr]], limit: int = 3) -> str:
    only_p = [d for d in diffs if is_zero_expr(d[2])]
    only_d = [d for d in diffs if is_zero_expr(d[1])]
    both = [d for d in diffs if d not in only_p and d not in only_d]
    parts = []
    for d in both[:limit]:
        parts.append(
            f"coefficient of {short_text(d[0], 40)}: printed {short_expr(d[1])}, derived {short_expr(d[2])}"
        )
    if only_p:
        names = ", ".join(short_text(d[0], 45) for d in only_p[:limit])
        parts.append(
            f"only in print: {names}"
            + (f" (+{len(only_p) - limit})" if len(only_p) > limit else "")
        )
    if only_d:
        names = ", ".join(short_text(d[0], 45) for d in only_d[:limit])
        parts.append(
            f"only in derivation: {names}"
            + (f" (+{len(only_d) - limit})" if len(only_d) > limit else "")
        )
    if len(both) > limit:
        parts.append(f"(+{len(both) - limit} more differing coefficients)")
    return "; ".join(parts)


# ============================================================================================
# Repairs: notational slips tried on a mismatching print to say what the difference is
# ============================================================================================
def _fix_integrand(e: Any) -> Any:
    """Hereditary integrals over s whose integrand is evaluated at t: evaluate it at s."""

    def fix(integral: sp.Integral) -> sp.Expr:
        var = integral.limits[0][0]
        g = integral.function.replace(
            lambda x: isinstance(x, AppliedUndef) and x.func != K,
            lambda x: x.func(*[a.xreplace({t: var}) for a in x.args]),
        )
        return sp.Integral(g, *integral.limits)

    return e.replace(lambda x: isinstance(x, sp.Integral) and x.limits[0][0] == s, fix)


def _fix_r_for_r0(e: Any) -> Any:
    return e.xreplace({r: r0}) if e.has(r0) else e


def _fix_dimensional_point(e: Any) -> Any:
    """u_r(r, phi, t) in a dimensionless relation: the dimensional field at r0 = h r, t0 t."""
    if e.has(r0):
        return e
    return e.replace(
        lambda x: isinstance(x, AppliedUndef) and x.func in (VF["u_r"], VF["u_phi"]),
        lambda x: x.func(h * x.args[0], x.args[1], t0 * x.args[2]),
    )


REPAIRS: tuple[tuple[str, Callable[[Any], Any]], ...] = (
    ("integrand evaluated at the dummy s (printed: at t)", _fix_integrand),
    ("r written for the dimensional r0", _fix_r_for_r0),
    ("dimensional u_r, u_phi evaluated at (h r, phi, t0 t)", _fix_dimensional_point),
)
