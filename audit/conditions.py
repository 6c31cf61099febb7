"""Checkers of the boundary conditions (2.14) and the initial conditions (2.7)."""

from __future__ import annotations

import itertools
from typing import Any

import sympy as sp
from pdlsym_derivation.boundary import V_SIGN, boundary_data
from pdlsym_derivation.paper import PrintedItem

from pdlsym.verdicts import MATCH, MISMATCH, NOT_CHECKED

from .checks import numeric_note
from .comparison import compare_exprs, describe_diffs
from .numeric import numeric_agree
from .references import Context
from .results import AuditResult, make_result
from .vocab import VF, b, b1, to_vocab_source, u0


def _rigid_conditions(d: Any) -> list[tuple[sp.Expr, sp.Expr]]:
    """The derivation's boundary data at t = 0: u1(b) = u0, v1(b) = V_SIGN u0, zero at b1."""
    data = [x * u0 for x in boundary_data(d.spec.boundary)]
    u1_, v1_ = VF["u1"], VF["v1"]
    return [
        (u1_(b, 0), data[0]),
        (v1_(b, 0), data[1]),
        (u1_(b1, 0), data[2]),
        (v1_(b1, 0), data[3]),
    ]


def check_boundary(ctx: Context, item: PrintedItem) -> AuditResult:
    labels = sorted(
        (lab for lab, it in ctx.items.items() if lab.startswith("2.14:") and it.kind == "condition")
    )
    derived = _rigid_conditions(ctx.d)

    def build() -> dict:
        printed = [ctx.items[lab] for lab in labels]
        cost = [[None] * len(derived) for _ in printed]
        cmps = {}
        for i, it in enumerate(printed):
            for j, (lhs, rhs) in enumerate(derived):
                c = compare_exprs(it.lhs - it.rhs, lhs - rhs, free_factor=True)
                cmps[(i, j)] = c
                cost[i][j] = 0 if c.ok else len(c.diffs)
        best = None
        for perm in itertools.permutations(range(len(derived)), min(len(printed), len(derived))):
            total = sum(cost[i][j] for i, j in enumerate(perm))
            if best is None or total < best[0]:
                best = (total, perm)
        return {"labels": labels, "perm": best[1] if best else (), "cmps": cmps}

    key = "boundary/" + "|".join(
        f"{lab}:{sp.srepr(ctx.items[lab].lhs)}={sp.srepr(ctx.items[lab].rhs)}" for lab in labels
    )
    table = ctx.refs.cached(key, build)
    i = table["labels"].index(item.label)
    if i >= len(table["perm"]):
        return make_result(item, MISMATCH, "more printed boundary conditions than derived ones")
    j = table["perm"][i]
    lhs, rhs = derived[j]
    cmp = table["cmps"][(i, j)]
    form = (lhs, rhs)
    sign = "-" if V_SIGN[ctx.d.spec.boundary] < 0 else "+"
    base = (
        f"boundary '{ctx.d.spec.boundary}': u_r(b) = u0 cos(phi), u_phi(b) = {sign}u0 sin(phi), "
        "u_r(b1) = u_phi(b1) = 0 for all t >= 0, compared at t = 0 as printed"
    )
    if not cmp.ok:  # a failed proof of equality gets the numeric second opinion
        agree, worst = numeric_agree(item.lhs - item.rhs, lhs - rhs, cmp.factor)
        disagreement = numeric_note(agree, worst, cmp.ok)
        if disagreement:
            return make_result(item, NOT_CHECKED, disagreement, form)
    if cmp.ok:
        return make_result(
            item,
            MATCH,
            f"the derived {to_vocab_source(lhs)} = {to_vocab_source(rhs)} ({base})",
            form,
        )
    return make_result(
        item,
        MISMATCH,
        f"corresponds to the derived {to_vocab_source(lhs)} = {to_vocab_source(rhs)}: "
        + describe_diffs(cmp.diffs)
        + f" ({base})",
        form,
    )
