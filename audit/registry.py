"""Registry: printed label -> checker, and the kind each label must have."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from pdlsym_derivation.paper import PrintedItem

from pdlsym import published

from .checks import check_coefficient, check_equation, check_operator, numeric_f, numeric_kstar
from .conditions import check_boundary
from .numbers import (
    INPUT_REASONS,
    PAPER_CONSTANTS,
    check_difference,
    check_eps,
    check_input,
    check_relaxation_time,
    check_u0,
    check_u0_ratio,
    not_printed,
)
from .rabotnov import check_rabotnov
from .references import Context, ReferenceSet
from .results import AuditResult
from .solutions import COEFF_INDEX, check_coefficient_213, check_solution

Checker = Callable[[Context, PrintedItem], AuditResult]


def _eq(ref: Callable[[ReferenceSet], tuple], **kw: Any) -> Checker:
    def check(ctx: Context, item: PrintedItem) -> AuditResult:
        numeric = kw.get("numeric")
        return check_equation(
            ctx, item, ref(ctx.refs), numeric=(lambda: numeric(item)) if numeric else None
        )

    return check


def _build_registry() -> dict[str, Checker]:
    reg: dict[str, Checker] = {}
    for comp, lab in (("rr", "srr"), ("rp", "srp"), ("pp", "spp")):
        reg[f"2.1:{lab}"] = _eq(lambda R, c=comp: R.constitutive(c))
    reg["2.1:lam"] = _eq(lambda R: R.lame_params("lam"))
    reg["2.1:mu"] = _eq(lambda R: R.lame_params("mu"))
    for comp in ("rr", "pp", "rp"):
        reg[f"2.2:e{comp}"] = _eq(lambda R, c=comp: R.strain(c))
    reg["2.3:r"] = _eq(lambda R: R.motion_dimensional(0))
    reg["2.3:phi"] = _eq(lambda R: R.motion_dimensional(1))
    reg["pre2.4:eq1"] = _eq(lambda R: R.motion_hereditary(0))
    reg["pre2.4:eq2"] = _eq(lambda R: R.motion_hereditary(1))
    reg["2.4:eq1"] = _eq(lambda R: R.motion_dimensionless(0))
    reg["2.4:eq2"] = _eq(lambda R: R.motion_dimensionless(1))
    for family, label in (("a", "2.4:a"), ("A", "2.6:A"), ("C", "2.11:C")):
        for i in range(2):
            for j in range(2):
                reg[f"{label}{i + 1}{j + 1}"] = lambda ctx, item, fam=family, ii=i, jj=j: (
                    check_operator(ctx, item, fam, ii, jj)
                )
    reg["2.4:u"] = _eq(lambda R: R.scaling("u"))
    reg["2.4:v"] = _eq(lambda R: R.scaling("v"))
    reg["2.4:r"] = _eq(lambda R: R.scaling("r"))
    reg["2.4:eps"] = _eq(lambda R: R.eps_definition())
    reg["2.5"] = _eq(lambda R: R.separation("u"))
    reg["2.5:v"] = _eq(lambda R: R.separation("v"))
    reg["2.6:eq1"] = _eq(lambda R: R.separated(0))
    reg["2.6:eq2"] = _eq(lambda R: R.separated(1))
    reg["2.7:u1"] = _eq(lambda R: R.initial_condition(0, False))
    reg["2.7:v1"] = _eq(lambda R: R.initial_condition(1, False))
    reg["2.7:du1"] = _eq(lambda R: R.initial_condition(0, True))
    reg["2.7:dv1"] = _eq(lambda R: R.initial_condition(1, True))
    reg["2.8:eq1"] = _eq(lambda R: R.laplace_equation(0))
    reg["2.8:eq2"] = _eq(lambda R: R.laplace_equation(1))
    for row in range(2):
        for k in range(6):
            reg[f"2.8:B{row + 1}{k}"] = lambda ctx, item, rr=row, kk=k: check_coefficient(
                ctx, item, ctx.refs.laplace_coefficient(rr, kk)
            )
    reg["2.8:f"] = _eq(lambda R: R.f_definition(), numeric=numeric_f)
    reg["2.8:Kstar"] = _eq(lambda R: R.kstar_definition(), numeric=numeric_kstar)
    reg["2.9:u"] = _eq(lambda R: R.series("u"))
    reg["2.9:v"] = _eq(lambda R: R.series("v"))
    for order, lab in ((0, "2.10"), (1, "2.11")):
        for row in range(2):
            reg[f"{lab}:eq{row + 1}"] = _eq(lambda R, o=order, rw=row: R.hierarchy(o, rw))
    reg["2.12:u01"] = lambda ctx, item: check_solution(ctx, item, 0, 0)
    reg["2.12:v01"] = lambda ctx, item: check_solution(ctx, item, 0, 1)
    reg["2.13:u02"] = lambda ctx, item: check_solution(ctx, item, 1, 0)
    reg["2.13:v02"] = lambda ctx, item: check_solution(ctx, item, 1, 1)
    for comp, letter in ((0, "b"), (1, "f")):
        for name, k in COEFF_INDEX.items():
            reg[f"2.13:{letter}{name}"] = lambda ctx, item, c=comp, kk=k: check_coefficient_213(
                ctx, item, c, kk
            )
    for k in range(1, 5):
        reg[f"2.14:{k}"] = check_boundary
    reg["rabotnov"] = check_rabotnov
    reg["rabotnov:laplace"] = not_printed
    reg["eps"] = check_eps
    reg["u0:1N"] = lambda ctx, item: check_u0(ctx, item, PAPER_CONSTANTS["load_1N"])
    reg["u0:5N"] = lambda ctx, item: check_u0(ctx, item, PAPER_CONSTANTS["load_5N"])
    reg["u0:ratio_nu"] = check_u0_ratio
    reg["relax_hours"] = check_relaxation_time
    for nuv, label in published.FIG4_DIFF_LABELS.items():
        reg[label] = lambda ctx, item, x=nuv: check_difference(ctx, item, x)
    for label in INPUT_REASONS:
        reg[label] = check_input
    return reg


REGISTRY = _build_registry()

#: every label the audit knows how to judge
KNOWN_LABELS: frozenset[str] = frozenset(REGISTRY)

#: kinds each label must have (a mismatch is an input error, not a verdict)
EXPECTED_KIND = {
    **{
        lab: "operator"
        for lab in REGISTRY
        if lab[:5] in ("2.4:a", "2.6:A") or lab.startswith("2.11:C")
    },
    **{
        lab: "coefficient"
        for lab in REGISTRY
        if lab.startswith("2.8:B") or lab[:6] in ("2.13:b", "2.13:f")
    },
    **{lab: "solution" for lab in ("2.12:u01", "2.12:v01", "2.13:u02", "2.13:v02")},
    **{lab: "condition" for lab in REGISTRY if lab.startswith(("2.14:", "2.7:"))},
    **{lab: "expression" for lab in ("rabotnov", "rabotnov:laplace")},
    **{lab: "number" for lab in INPUT_REASONS},
    **{
        lab: "number"
        for lab in ("eps", "u0:1N", "u0:5N", "u0:ratio_nu", "relax_hours")
        + tuple(published.FIG4_DIFF_LABELS.values())
    },
}
