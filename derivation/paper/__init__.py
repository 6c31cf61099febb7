"""The paper's printed formulas and quoted numbers, transcribed literally (typos included).

``printed.toml`` (packaged with the runtime as ``pdlsym/data/printed.toml``, so that
:mod:`pdlsym.published` reads its numbers without SymPy) holds one ``[[item]]`` per printed
formula or quoted number of Bosiakov, Mikhasev & Rogosin.  It is the *reference* side of the
audit: every entry is written exactly as printed, never corrected, so that a later comparison
with the SymPy rederivation can flag the paper's misprints instead of hiding them.

Expressions are parsed with :func:`sympy.parsing.sympy_parser.parse_expr` against the fixed
vocabulary :data:`VOCAB` only (standard transformations, no implicit multiplication).  A name
outside the vocabulary -- a misspelled symbol or function -- is an error, not a fresh symbol.

Public API: :data:`VOCAB`, :data:`KINDS`, :class:`PrintedItem`, :class:`PrintedParseError`,
:func:`load_printed`, :func:`parse_printed`.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import sympy as sp
from sympy.core.function import AppliedUndef, UndefinedFunction
from sympy.parsing.sympy_parser import parse_expr, standard_transformations

from pdlsym.published import PRINTED_PATH

__all__ = [
    "DEFAULT_PATH",
    "EQUATION_KINDS",
    "EXPR_KINDS",
    "KINDS",
    "VOCAB",
    "VOCAB_FUNCTIONS",
    "VOCAB_SYMBOLS",
    "PrintedItem",
    "PrintedParseError",
    "load_printed",
    "parse_printed",
    "parse_printed_expr",
]

DEFAULT_PATH = PRINTED_PATH

# --------------------------------------------------------------------------------------------
# Vocabulary
# --------------------------------------------------------------------------------------------
# Symbol *names* and assumptions follow derivation/symbols.py where the brief agrees with it
# (``lam`` is Symbol("lambda"), ``eps`` is Symbol("epsilon")), so parsed items compare with the
# rederivation by plain equality.  ``t`` is real here as the brief prescribes (symbols.py has
# it nonnegative): substitute before comparing if that matters.
_SYMBOL_SPECS: dict[str, tuple[str, dict[str, bool]]] = {
    "r": ("r", {"positive": True}),  # dimensionless radius r0/h
    "phi": ("phi", {"real": True}),  # polar angle
    "t": ("t", {"real": True}),  # time
    "r0": ("r0", {"positive": True}),  # dimensional radius
    "nu": ("nu", {"real": True}),  # Poisson's ratio
    "E0": ("E0", {"positive": True}),  # instantaneous Young's modulus
    "rho": ("rho", {"positive": True}),  # density
    "h": ("h", {"positive": True}),  # root height
    "t0": ("t0", {"positive": True}),  # characteristic time
    "lam": ("lambda", {"real": True}),  # Lame lambda
    "mu": ("mu", {"positive": True}),  # Lame mu
    "p": ("p", {}),  # Laplace variable
    "f": ("f", {}),  # f(p) = f*(p) = -1 + K*(p), a plain symbol
    "Kstar": ("Kstar", {}),  # K*(p)
    "eps": ("epsilon", {"positive": True}),  # small parameter
    "b": ("b", {"positive": True}),  # inner radius (dimensionless)
    "b1": ("b1", {"positive": True}),  # outer radius (dimensionless)
    "u0": ("u0", {"real": True}),  # root displacement (dimensionless)
    "gamma": ("gamma", {"positive": True}),  # fractional parameter, 0 < gamma < 1
    "tau_eps": ("tau_eps", {"positive": True}),  # Rabotnov time
    "n": ("n", {"integer": True, "nonnegative": True}),  # summation index
    "s": ("s", {"real": True}),  # hereditary-integral dummy (the paper's tau)
    **{f"c0{k}": (f"c0{k}", {}) for k in range(1, 5)},  # constants of (2.12)
    **{f"p0{k}": (f"p0{k}", {}) for k in range(1, 5)},  # constants of u2, v2 in (2.13)
}

VOCAB_SYMBOLS: dict[str, sp.Symbol] = {
    key: sp.Symbol(name, **assumptions) for key, (name, assumptions) in _SYMBOL_SPECS.items()
}

_FUNCTION_NAMES = (
    "u_r u_phi e_rr e_pp e_rp sigma_rr sigma_pp sigma_rp K u v u1 v1 u2 v2 U V u01 v01 u02 v02 w"
).split()

#: undefined functions: u_r, u_phi (r0, phi, t); e_*, sigma_*; K (one argument); u, v
#: (r, phi, t); u1, v1 (r, t; also u1(r) as printed in B10); u2, v2 (r); U, V = u1*, v1*
#: (r; p a parameter); u01 .. v02 (r); w = generic function the operators act on.
VOCAB_FUNCTIONS: dict[str, UndefinedFunction] = {
    name: sp.Function(name) for name in _FUNCTION_NAMES
}

_VOCAB_BUILTINS: dict[str, Any] = {
    "log": sp.log,
    "Gamma": sp.gamma,  # the Gamma function; ``gamma`` is the fractional parameter
    "Integral": sp.Integral,
    "Sum": sp.Sum,
    "Derivative": sp.Derivative,
    "diff": sp.diff,
    "Subs": sp.Subs,  # for the evaluated-at-t=0 bars of (2.7)
    "exp": sp.exp,
    "sqrt": sp.sqrt,
    "oo": sp.oo,
    "cos": sp.cos,
    "sin": sp.sin,
    "pi": sp.pi,
    "Eq": sp.Eq,
}

#: the fixed vocabulary every printed.toml expression is parsed against
VOCAB: dict[str, Any] = {**VOCAB_SYMBOLS, **VOCAB_FUNCTIONS, **_VOCAB_BUILTINS}

# What parse_expr's standard transformations emit (auto_symbol, auto_number, lambda_notation,
# factorial_notation, repeated_decimals); nothing else of SymPy is reachable.
_GLOBAL_DICT: dict[str, Any] = {
    "Integer": sp.Integer,
    "Float": sp.Float,
    "Rational": sp.Rational,
    "Symbol": sp.Symbol,
    "Function": sp.Function,
    "Lambda": sp.Lambda,
    "factorial": sp.factorial,
    "factorial2": sp.factorial2,
}

_ALLOWED_SYMBOLS = frozenset(VOCAB_SYMBOLS.values())
_ALLOWED_FUNCTIONS = frozenset(VOCAB_FUNCTIONS.values())

# --------------------------------------------------------------------------------------------
# Items
# --------------------------------------------------------------------------------------------
EQUATION_KINDS = frozenset({"equation", "condition"})
EXPR_KINDS = frozenset({"operator", "expression", "coefficient", "solution"})
KINDS = EQUATION_KINDS | EXPR_KINDS | {"number"}

_COMMON_KEYS = {"label", "kind", "printed", "page_context", "note", "status_hint"}
_KEYS_BY_KIND = {
    **{k: {"lhs", "rhs"} for k in EQUATION_KINDS},
    **{k: {"expr"} for k in EXPR_KINDS},
    "number": {"value", "unit", "conditions"},
}
_STATUS_HINTS = frozenset({"not-printed"})


class PrintedParseError(ValueError):
    """An entry of printed.toml is malformed; ``label`` names it (None if it has none)."""

    def __init__(self, label: str | None, message: str):
        self.label = label
        self.message = message
        super().__init__(f"[{label}] {message}")


@dataclass(frozen=True)
class PrintedItem:
    """One printed formula or quoted number.

    ``expr`` (non-equation kinds) or ``lhs``/``rhs`` (``equation``, ``condition``) are the
    parsed SymPy objects, ``raw_*`` the strings they came from.  ``expr`` is None for an item
    with ``status_hint == "not-printed"``.  Numbers carry ``value``/``unit``/``conditions``.
    """

    label: str
    kind: str
    printed: str
    page_context: str
    note: str = ""
    status_hint: str = ""
    expr: sp.Expr | None = None
    lhs: sp.Expr | None = None
    rhs: sp.Expr | None = None
    value: float | None = None
    unit: str | None = None
    conditions: str | None = None
    raw_expr: str | None = None
    raw_lhs: str | None = None
    raw_rhs: str | None = None
    raw: Mapping[str, Any] = field(default_factory=dict, repr=False, compare=False)

    @property
    def equation(self) -> sp.Eq:
        """``Eq(lhs, rhs)`` unevaluated (equation/condition kinds only)."""
        if self.kind not in EQUATION_KINDS:
            raise TypeError(f"{self.label}: kind {self.kind!r} is not an equation")
        return sp.Eq(self.lhs, self.rhs, evaluate=False)

    @property
    def residual(self) -> sp.Expr:
        """``lhs - rhs`` for equations, else ``expr``."""
        if self.kind in EQUATION_KINDS:
            return self.lhs - self.rhs
        if self.kind == "number":
            raise TypeError(f"{self.label}: a number has no expression")
        return self.expr


def parse_printed_expr(s: str, label: str | None = None, what: str = "expr") -> sp.Expr:
    """Parse one printed.toml string against :data:`VOCAB`; names outside it are errors."""
    if not isinstance(s, str):
        raise PrintedParseError(label, f"{what} must be a string, got {type(s).__name__}")
    if not s.strip():
        raise PrintedParseError(label, f"{what} is empty")
    try:
        # fresh dicts: parse_expr/eval may write into them
        result = parse_expr(
            s,
            local_dict=dict(VOCAB),
            global_dict={**_GLOBAL_DICT, "__builtins__": {}},
            transformations=standard_transformations,
        )
    except Exception as exc:  # SyntaxError, TokenError, TypeError, ... from SymPy/Python
        raise PrintedParseError(
            label, f"cannot parse {what} {s!r}: {type(exc).__name__}: {exc}"
        ) from exc
    if not isinstance(result, sp.Expr):
        raise PrintedParseError(
            label,
            f"{what} {s!r} parses to {type(result).__name__}, not a SymPy expression",
        )
    unknown_symbols = sorted({str(x) for x in result.atoms(sp.Symbol) if x not in _ALLOWED_SYMBOLS})
    if unknown_symbols:
        raise PrintedParseError(
            label,
            f"{what} {s!r} uses names outside VOCAB (or with wrong assumptions): "
            + ", ".join(unknown_symbols),
        )
    unknown_functions = sorted(
        {str(a.func) for a in result.atoms(AppliedUndef) if a.func not in _ALLOWED_FUNCTIONS}
    )
    if unknown_functions:
        raise PrintedParseError(
            label, f"{what} {s!r} uses functions outside VOCAB: " + ", ".join(unknown_functions)
        )
    return result


def _item_from_table(table: Mapping[str, Any], index: int) -> PrintedItem:
    label = table.get("label")
    if not isinstance(label, str) or not label.strip():
        raise PrintedParseError(None, f"item #{index} has no (string) label")
    kind = table.get("kind")
    if kind not in KINDS:
        raise PrintedParseError(label, f"unknown kind {kind!r}; expected one of {sorted(KINDS)}")
    allowed = _COMMON_KEYS | _KEYS_BY_KIND[kind]
    extra = sorted(set(table) - allowed)
    if extra:
        raise PrintedParseError(label, f"unexpected field(s) for kind {kind!r}: {extra}")
    for key in ("printed", "page_context"):
        if not isinstance(table.get(key), str) or not table[key].strip():
            raise PrintedParseError(label, f"missing or empty field {key!r}")
    for key in ("note", "status_hint", "unit", "conditions"):
        if key in table and not isinstance(table[key], str):
            raise PrintedParseError(label, f"field {key!r} must be a string")
    status = table.get("status_hint", "")
    if status and status not in _STATUS_HINTS:
        raise PrintedParseError(label, f"unknown status_hint {status!r}")

    common = dict(
        label=label,
        kind=kind,
        printed=table["printed"],
        page_context=table["page_context"],
        note=table.get("note", ""),
        status_hint=status,
        raw=dict(table),
    )
    if kind == "number":
        for key in ("value", "unit", "conditions"):
            if key not in table:
                raise PrintedParseError(label, f"missing field {key!r}")
        value = table["value"]
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise PrintedParseError(label, f"value must be a number, got {value!r}")
        if not math.isfinite(value):
            raise PrintedParseError(label, f"value must be finite, got {value!r}")
        return PrintedItem(
            **common, value=float(value), unit=table["unit"], conditions=table["conditions"]
        )
    if kind in EQUATION_KINDS:
        for key in ("lhs", "rhs"):
            if key not in table:
                raise PrintedParseError(label, f"missing field {key!r}")
        return PrintedItem(
            **common,
            lhs=parse_printed_expr(table["lhs"], label, "lhs"),
            rhs=parse_printed_expr(table["rhs"], label, "rhs"),
            raw_lhs=table["lhs"],
            raw_rhs=table["rhs"],
        )
    # expression-like kinds
    if "expr" not in table:
        raise PrintedParseError(label, "missing field 'expr'")
    raw_expr = table["expr"]
    if status == "not-printed":
        if not isinstance(raw_expr, str) or raw_expr.strip():
            raise PrintedParseError(label, "a not-printed item must have an empty expr")
        return PrintedItem(**common, expr=None, raw_expr=raw_expr)
    expr = parse_printed_expr(raw_expr, label, "expr")
    if kind == "operator" and not any(a.func == VOCAB["w"] for a in expr.atoms(AppliedUndef)):
        raise PrintedParseError(label, "an operator must be written as its action on w(...)")
    return PrintedItem(**common, expr=expr, raw_expr=raw_expr)


def parse_printed(data: Mapping[str, Any]) -> list[PrintedItem]:
    """Build the items from an already-loaded TOML document (``{"item": [...]}``)."""
    tables = data.get("item")
    if not isinstance(tables, list) or not tables:
        raise PrintedParseError(None, "no [[item]] tables found")
    items: list[PrintedItem] = []
    seen: set[str] = set()
    for index, table in enumerate(tables):
        if not isinstance(table, Mapping):
            raise PrintedParseError(None, f"item #{index} is not a table")
        item = _item_from_table(table, index)
        if item.label in seen:
            raise PrintedParseError(item.label, "duplicate label")
        seen.add(item.label)
        items.append(item)
    return items


def load_printed(path: str | Path | None = None) -> list[PrintedItem]:
    """Load and parse printed.toml (default: the copy packaged with the runtime)."""
    path = DEFAULT_PATH if path is None else Path(path)
    try:
        with open(path, "rb") as fh:
            data = tomllib.load(fh)
    except tomllib.TOMLDecodeError as exc:
        raise PrintedParseError(None, f"{path}: invalid TOML: {exc}") from exc
    return parse_printed(data)
