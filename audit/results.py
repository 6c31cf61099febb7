"""The verdict on one printed item (:class:`AuditResult`) and how it is built."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import sympy as sp
from pdlsym_derivation.paper import PrintedItem, parse_printed_expr

from pdlsym.verdicts import VERDICTS

from .vocab import latex_of, to_vocab_source

#: the verdict vocabulary, shared with the claims of the runtime (pdlsym.verdicts)
STATUSES = VERDICTS


class AuditInputError(ValueError):
    """The printed items cannot be audited (e.g. a label the audit does not know)."""

    def __init__(self, label: str | None, message: str):
        self.label = label
        self.message = message
        super().__init__(f"[{label}] {message}")


@dataclass(frozen=True)
class AuditResult:
    """The verdict on one printed item.

    ``derived`` is the derivation's form (for a mismatch: the corrected form) written in the
    printed.toml vocabulary; ``derived_form`` holds it as SymPy objects (``expr``, or
    ``(lhs, rhs)``, or a float for numbers), so a corrected transcription can be built from it.
    """

    label: str
    status: str
    printed: str
    derived: str
    note: str
    printed_latex: str
    derived_latex: str
    kind: str = ""
    derived_form: Any = field(default=None, compare=False, repr=False)

    def as_dict(self) -> dict[str, str]:
        return {
            "label": self.label,
            "status": self.status,
            "printed": self.printed,
            "derived": self.derived,
            "note": self.note,
        }


def _printed_str(item: PrintedItem) -> str:
    def src(raw: str | None, expr: Any, what: str) -> str:
        if raw:
            try:
                if parse_printed_expr(raw, item.label, what) == expr:
                    return raw
            except Exception:  # noqa: BLE001 - a stale raw string: print the expression
                pass
        return to_vocab_source(expr)

    if item.kind == "number":
        return f"{item.value!r} {item.unit}"
    if item.status_hint == "not-printed":
        return "(not printed)"
    if item.lhs is not None:
        return f"{src(item.raw_lhs, item.lhs, 'lhs')} = {src(item.raw_rhs, item.rhs, 'rhs')}"
    return src(item.raw_expr, item.expr, "expr")


def _form_strings(form: Any) -> tuple[str, str]:
    if form is None:
        return "", ""
    if isinstance(form, tuple):
        lhs, rhs = form
        return (
            f"{to_vocab_source(lhs)} = {to_vocab_source(rhs)}",
            f"{latex_of(lhs)} = {latex_of(rhs)}",
        )
    if isinstance(form, float):
        return f"{form:.6g}", latex_of(sp.Float(form, 6))
    return to_vocab_source(form), latex_of(form)


def _lhs_latex(item: PrintedItem) -> str | None:
    """The printed name of an operator / coefficient / solution, from its label."""
    name = item.label.partition(":")[2]
    if item.kind in ("operator", "coefficient") and len(name) == 3:
        return f"{name[0]}_{{{name[1:]}}}" + (r"\,w" if item.kind == "operator" else "")
    if item.kind == "solution" and len(name) == 3:
        return rf"{name[0]}_{{{name[1:]}}}^{{\star}}(r,p)"
    return None


def make_result(
    item: PrintedItem,
    status: str,
    note: str,
    form: Any = None,
    derived: str | None = None,
    derived_latex: str | None = None,
) -> AuditResult:
    ds, dl = _form_strings(form)
    lhs = _lhs_latex(item)
    if lhs and dl and not isinstance(form, tuple):
        dl = f"{lhs} = {dl}"
    return AuditResult(
        label=item.label,
        status=status,
        printed=_printed_str(item),
        derived=derived if derived is not None else ds,
        note=" ".join(note.split()),
        printed_latex=item.printed,
        derived_latex=derived_latex if derived_latex is not None else dl,
        kind=item.kind,
        derived_form=form,
    )


def printed_residual(item: PrintedItem) -> sp.Expr:
    return item.lhs - item.rhs if item.lhs is not None else item.expr
