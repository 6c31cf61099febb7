"""Checkers of operators, coefficients and equations (up to a nonzero factor), and the
numeric checks of f and K* of (2.8).
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Sequence
from typing import Any

import mpmath as mp
import sympy as sp
from pdlsym_derivation.paper import PrintedItem
from sympy.core.function import AppliedUndef

from pdlsym.verdicts import MATCH, MISMATCH, NOT_CHECKED

from .comparison import (
    REPAIRS,
    Cmp,
    compare_exprs,
    describe_diffs,
    is_zero_expr,
    nice_expr,
    short_expr,
)
from .numeric import NUM_DPS, NUM_TOL, eval_numeric, numeric_agree
from .references import Context, scale_display
from .results import AuditResult, make_result, printed_residual
from .vocab import K, Kstar, f_, p, s, short_text


def numeric_note(agree: bool, worst: float, expect: bool) -> str | None:
    """None if the numeric opinion agrees with the symbolic one, else a reason."""
    if agree == expect:
        return None
    return f"symbolic and numeric comparisons disagree (numeric relative residual {worst:.1e})"


def _check_expression_like(
    item: PrintedItem,
    derived: Any,
    *,
    free_factor: bool,
    form: Any,
    what: str,
    designated: Sequence[sp.Symbol] = (),
    numeric: Callable[[], tuple[bool, float]] | None = None,
    display_scale: Callable[[sp.Expr], Any] | None = None,
) -> AuditResult:
    """Shared body of the operator / coefficient / equation comparisons."""
    P = printed_residual(item)
    cmp = compare_exprs(P, derived, free_factor=free_factor, designated=designated)
    if display_scale is not None:
        form = display_scale(cmp.factor)
    if not cmp.ok:  # equality proven exactly needs no second opinion; a failed proof does
        agree, worst = numeric_agree(P, derived, cmp.factor) if numeric is None else numeric()
        disagreement = numeric_note(agree, worst, cmp.ok)
        if disagreement:
            return make_result(item, NOT_CHECKED, disagreement, form)
    if cmp.ok:
        note = f"{what} agree"
        if free_factor and cmp.factor != 1:
            note += f" up to the nonzero factor {short_text(cmp.factor)}"
        return make_result(item, MATCH, note, form)
    # mismatch: say what differs, after the notational repairs that help most
    best: tuple[int, tuple[str, ...], Cmp] = (len(cmp.diffs), (), cmp)
    for k in range(1, len(REPAIRS) + 1):
        for combo in itertools.combinations(REPAIRS, k):
            Q = P
            for _, fn in combo:
                Q = fn(Q)
            if Q == P:
                continue
            c2 = compare_exprs(Q, derived, free_factor=free_factor, designated=designated)
            score = 0 if c2.ok else len(c2.diffs)
            if score < best[0]:
                best = (score, tuple(name for name, _ in combo), c2)
    score, names, c2 = best
    if score == 0:
        note = "notational slip only: agrees once " + " and ".join(names)
    elif (
        not names
        and [d[0] for d in c2.diffs] == [sp.Integer(1)]
        and not is_zero_expr(c2.diffs[0][2])
    ):
        # a plain coefficient: say by which factor it is off
        ratio = nice_expr(c2.diffs[0][1] / c2.diffs[0][2])
        note = f"printed/derived = {short_expr(ratio, 120)}"
    else:
        note = ("after " + " and ".join(names) + ": " if names else "") + describe_diffs(c2.diffs)
    return make_result(item, MISMATCH, note, form)


def check_operator(ctx: Context, item: PrintedItem, family: str, i: int, j: int) -> AuditResult:
    D = ctx.refs.operator(family, i, j)
    return _check_expression_like(
        item, D, free_factor=False, form=D, what="actions on an arbitrary w"
    )


def check_coefficient(ctx: Context, item: PrintedItem, D: sp.Expr) -> AuditResult:
    return _check_expression_like(
        item, D, free_factor=False, form=nice_expr(D), what="coefficients"
    )


def check_equation(
    ctx: Context,
    item: PrintedItem,
    ref: tuple[sp.Expr, sp.Expr],
    *,
    numeric: Callable[[], tuple[bool, float]] | None = None,
) -> AuditResult:
    lhs, rhs = ref
    designated = [x for x in (item.lhs, lhs) if isinstance(x, sp.Symbol)]

    def scaled(factor: sp.Expr) -> tuple[Any, Any]:
        return scale_display(lhs, factor), scale_display(rhs, factor)

    return _check_expression_like(
        item,
        lhs - rhs,
        free_factor=True,
        form=ref,
        what="equations",
        designated=designated,
        numeric=numeric,
        display_scale=scaled,
    )


# ---- (2.8): f and K* --------------------------------------------------------------------
def numeric_f(item: PrintedItem) -> tuple[bool, float]:
    """Convolution theorem with a test kernel: -L[w - K*w]/L[w] against the printed f."""
    T = sp.Symbol("T", positive=True)
    P = sp.Symbol("P", positive=True)
    worst = 0.0
    for a, c in ((2, 3), (sp.Rational(1, 2), sp.Rational(7, 3))):
        kern, wt = sp.exp(-a * T), sp.exp(-c * T)
        conv = sp.integrate(kern.subs(T, T - s) * wt.subs(T, s), (s, 0, T))
        Hw = sp.laplace_transform(wt - conv, T, P, noconds=True)
        W = sp.laplace_transform(wt, T, P, noconds=True)
        kst = sp.laplace_transform(kern, T, P, noconds=True)
        f_derived = -Hw / W
        f_printed = item.rhs.subs(Kstar, kst.subs(P, p)) if item.lhs == f_ else None
        if f_printed is None:
            return False, float("inf")
        for pv in (sp.Rational(3, 2), sp.Rational(17, 5)):
            dv = sp.N(f_derived.subs(P, pv), NUM_DPS)
            pv_ = sp.N(f_printed.subs(p, pv), NUM_DPS)
            worst = max(worst, abs(complex(dv - pv_)) / max(abs(complex(dv)), 1e-30))
    return worst < NUM_TOL, worst


def numeric_kstar(item: PrintedItem) -> tuple[bool, float]:
    """The printed integral against SymPy's Laplace transform, for test kernels."""
    T = sp.Symbol("T", positive=True)
    worst = 0.0
    for a, c in ((2, 1), (sp.Rational(1, 3), sp.Rational(5, 2))):
        kern = sp.exp(-a * T) * (1 + c * T)
        for pv in (sp.Rational(3, 2), sp.Rational(17, 5)):
            ref = sp.N(1 / (pv + a) + c / (pv + a) ** 2, NUM_DPS)  # standard transform pair
            expr = item.rhs.replace(K, lambda x, _k=kern: _k.subs(T, x)).subs(p, pv)
            if expr.has(AppliedUndef):
                return False, float("inf")
            val = eval_numeric(expr, {}, 0)
            worst = max(worst, float(abs(val - mp.mpf(sp.N(ref, NUM_DPS))) / abs(complex(ref))))
    return worst < NUM_TOL, worst
