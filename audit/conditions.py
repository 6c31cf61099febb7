"""Checkers of the boundary conditions (2.14) and the initial conditions (2.7)."""

from __future__ import annotations

import itertools
from typing import Any

import sympy as sp
from pdlsym_derivation.boundary import V_SIGN, conditions
from pdlsym_derivation.paper import PrintedItem
from pdlsym_derivation.spec import DISPLACEMENTS

from pdlsym.verdicts import MATCH, MISMATCH, NOT_CHECKED

from .checks import numeric_note
from .comparison import compare_exprs, describe_diffs
from .numeric import numeric_agree
from .references import Context
from .results import AuditResult, make_result
from .vocab import VF, b, b1, to_vocab_source, u0


def _derived_conditions(d: Any) -> list[tuple[str, tuple[sp.Expr, sp.Expr] | None]]:
    """The derivation's four boundary conditions (:func:`.boundary.conditions`) at t = 0, by
    name ("boundary.outer.t_rphi"): a displacement condition as the pair u1(b) = u0 (its
    printed form in (2.14)), a traction condition as None -- (2.14) prescribes displacements
    only, so a traction has no printed counterpart."""
    out: list[tuple[str, tuple[sp.Expr, sp.Expr] | None]] = []
    for surface, q, value in conditions(d.spec.boundary, d.spec.motion):
        name = f"boundary.{surface}.{q} = {value}"
        if q not in DISPLACEMENTS:
            out.append((name, None))
            continue
        fn = VF["u1"] if q == "u_r" else VF["v1"]
        out.append((name, (fn(b if surface == "inner" else b1, 0), sp.nsimplify(value) * u0)))
    return out


def _describe(spec: Any) -> str:
    """The derived set in words, for the verdicts' notes."""
    if spec.is_data:
        return (
            f"boundary data '{spec.boundary}' (displacements per unit u0, tractions per unit "
            "E0 H[u0]/h), compared at t = 0 as printed"
        )
    sign = "-" if V_SIGN[spec.boundary] < 0 else "+"
    return (
        f"boundary '{spec.boundary}': u_r(b) = u0 cos(phi), u_phi(b) = {sign}u0 sin(phi), "
        "u_r(b1) = u_phi(b1) = 0 for all t >= 0, compared at t = 0 as printed"
    )


def check_boundary(ctx: Context, item: PrintedItem) -> AuditResult:
    labels = sorted(
        (lab for lab, it in ctx.items.items() if lab.startswith("2.14:") and it.kind == "condition")
    )
    named = _derived_conditions(ctx.d)
    derived = [form for _, form in named]
    #: pairing a printed condition with a derived traction (no printed counterpart) costs
    #: the same for every pairing, so the displacement conditions are paired at least cost
    no_counterpart = 1000

    def build() -> dict:
        printed = [ctx.items[lab] for lab in labels]
        cost = [[None] * len(derived) for _ in printed]
        cmps = {}
        for i, it in enumerate(printed):
            for j, form in enumerate(derived):
                if form is None:
                    cost[i][j] = no_counterpart
                    continue
                c = compare_exprs(it.lhs - it.rhs, form[0] - form[1], free_factor=True)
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
    base = _describe(ctx.d.spec)
    if derived[j] is None:
        return make_result(
            item,
            NOT_CHECKED,
            f"no printed counterpart: the spec prescribes the traction {named[j][0]} in its "
            f"place, and (2.14) prescribes displacements only ({base})",
        )
    lhs, rhs = derived[j]
    cmp = table["cmps"][(i, j)]
    form = (lhs, rhs)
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
