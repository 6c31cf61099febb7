"""The printed.toml vocabulary on the audit side: renaming derivation symbols, printing back.

A derived form printed by :func:`to_vocab_source` can be pasted into printed.toml.
"""

from __future__ import annotations

from typing import Any

import sympy as sp
from pdlsym_derivation.paper import VOCAB_FUNCTIONS, VOCAB_SYMBOLS
from sympy.printing.str import StrPrinter

VS = VOCAB_SYMBOLS
VF = VOCAB_FUNCTIONS
r, phi, t, r0, s, n_ = VS["r"], VS["phi"], VS["t"], VS["r0"], VS["s"], VS["n"]
nu, E0, rho, h, t0 = VS["nu"], VS["E0"], VS["rho"], VS["h"], VS["t0"]
lam, mu, p, f_, Kstar, eps = VS["lam"], VS["mu"], VS["p"], VS["f"], VS["Kstar"], VS["eps"]
b, b1, u0 = VS["b"], VS["b1"], VS["u0"]
gamma_, tau_eps = VS["gamma"], VS["tau_eps"]
K = VF["K"]
w = VF["w"]

_NAME_TO_VOCAB = {sym.name: sym for sym in VS.values()}
_NAME_TO_VOCAB["t_dim"] = t  # the derivation's dimensional time is the printed t of (2.1)-(2.3)
_NAME_TO_KEY = {sym.name: key for key, sym in VS.items()}


def in_vocab(expr: Any) -> Any:
    """Rename derivation symbols to the printed vocabulary (by name; t is real there)."""
    expr = sp.sympify(expr)
    rep = {x: _NAME_TO_VOCAB[x.name] for x in expr.free_symbols if x.name in _NAME_TO_VOCAB}
    return expr.xreplace(rep)


class _VocabPrinter(StrPrinter):
    """str() in the printed.toml vocabulary, so a derived form can be pasted back."""

    def _print_Symbol(self, expr: sp.Symbol) -> str:
        return _NAME_TO_KEY.get(expr.name, expr.name)

    _print_Dummy = _print_Symbol

    def _print_gamma(self, expr: sp.Expr) -> str:
        return f"Gamma({self._print(expr.args[0])})"


def to_vocab_source(expr: Any) -> str:
    """A SymPy expression as a printed.toml expression string."""
    return _VocabPrinter({"order": "none"}).doprint(expr)


def latex_of(expr: Any) -> str:
    return sp.latex(expr)


def short_text(expr: Any, width: int = 60) -> str:
    text = _compact(expr)
    return text if len(text) <= width else text[: width - 1] + "…"


def _compact(expr: Any) -> str:
    """A compact readable form for notes: d_rr U for derivatives, ∫… for integrals."""

    def rep(e: Any) -> str:
        if isinstance(e, sp.Derivative):
            vs = "".join(str(v) * c for v, c in e.variable_count)
            return f"d_{vs}[{rep(e.expr)}]"
        if isinstance(e, sp.Integral):
            var = e.limits[0][0]
            return f"∫{to_vocab_source(e.function)} d{var}"
        return to_vocab_source(e)

    if isinstance(expr, sp.Mul):
        return "·".join(rep(a) for a in sp.Mul.make_args(expr))
    return rep(expr)
