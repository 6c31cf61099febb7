"""NumPy printer for generated code, and deterministic common-subexpression elimination.

Overrides of SymPy's ``NumPyPrinter``:

* ``_module_format``: ``numpy.log`` -> ``np.log`` (the generated modules ``import numpy as np``);
* ``_print_Float``: ``repr(float(x))`` so every float round-trips (never a 15-digit cut);
* ``_print_Rational``: ``(p/q)`` as a float literal that round-trips, not ``p/q`` integer
  arithmetic (which would be evaluated on every call);
* ``_print_log``: the logarithm of a rational number as its correctly rounded value (printing
  ``np.log(p/q)`` would round p/q first: for p/q near 1 that loses digits, e.g. 7e-13 of
  ``log(6562/6561)``);
* ``_print_Symbol``: Greek names that clash with Python or read badly (``lambda``, ``epsilon``)
  get short ASCII names;
* ``_print_Function`` of ``log1p``-marked symbols is not needed: the code generator substitutes
  ``log(b1) = log(b) + L1`` with ``L1 = np.log1p((b1 - b)/b)`` before printing, because
  ``log(b1) - log(b)`` cancels catastrophically for a thin ligament (b1/b ~ 1.08).
"""

from __future__ import annotations

import sympy as sp
from sympy.printing.numpy import NumPyPrinter

RENAMES = {"lambda": "lam", "epsilon": "eps"}


class PdlsymPrinter(NumPyPrinter):
    """Prints expressions as vectorised NumPy code for the generated modules."""

    def __init__(self, settings=None):
        super().__init__(settings or {"fully_qualified_modules": True})

    def _module_format(self, fqn, register=True):
        out = super()._module_format(fqn, register)
        return out.replace("numpy.", "np.") if out.startswith("numpy.") else out

    def _print_Float(self, expr):
        return repr(float(expr))

    def _print_Rational(self, expr):
        if expr.q == 1:
            return f"{expr.p}.0" if abs(expr.p) > 2**53 else str(expr.p)
        return repr(float(expr))

    def _print_log(self, expr):
        (arg,) = expr.args
        if arg.is_Rational and arg > 0:
            return repr(float(sp.log(arg).evalf(30)))
        return super()._print_log(expr)

    def _print_Half(self, expr):
        return "0.5"

    def _print_Symbol(self, expr):
        return RENAMES.get(expr.name, expr.name)

    def _print_Pow(self, expr, rational=False):
        base, exp = expr.as_base_exp()
        # small integer powers as products: cheaper than np.power and exact to the same ulp
        if exp.is_Integer and 2 <= abs(int(exp)) <= 4:
            b = self.parenthesize(base, 100)
            # always parenthesised: the Mul printer may put this power in a denominator,
            # where a bare r*r*r would print as -2/r*r*r
            prod = "(" + "*".join([b] * abs(int(exp))) + ")"
            return prod if exp > 0 else f"(1/{prod})"
        if exp == -1:
            return f"1/{self.parenthesize(base, 100)}"
        return super()._print_Pow(expr, rational=rational)


def print_expr(expr: sp.Expr) -> str:
    return PdlsymPrinter().doprint(expr)


def cse_block(names, exprs, prefix: str) -> list[tuple[str, str]]:
    """CSE of one logical block: temporaries ``{prefix}0, {prefix}1, ...`` of its own.

    A per-block counter keeps an edit in one block from renumbering the temporaries of every
    later block (the generated code then reads as a diff).  Deterministic: SymPy's ``cse``
    with ``order="canonical"`` and a counter-based symbol generator.  Returns (target, code)
    assignments in evaluation order.
    """
    reps, reduced = sp.cse(list(exprs), symbols=sp.numbered_symbols(prefix), order="canonical")
    lines = [(str(s_), print_expr(e)) for s_, e in reps]
    lines += [(name, print_expr(e)) for name, e in zip(names, reduced, strict=True)]
    return lines
