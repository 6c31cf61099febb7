"""Linear differential operators with symbolic coefficients.

The paper writes operators such as a_11 = r(1-nu) d^2/dr^2 + ...; we keep them as a map
{derivative orders -> coefficient} so they can be printed, compared by their action on an
arbitrary function, and composed with a separation ansatz.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp


@dataclass(frozen=True)
class LinOp:
    """sum_k coeffs[k] * d^{k_1}/dx_1^{k_1} ... applied to a function of ``variables``."""

    variables: tuple[sp.Symbol, ...]
    coeffs: tuple[tuple[tuple[int, ...], sp.Expr], ...]

    @classmethod
    def from_dict(cls, variables, coeffs: dict) -> LinOp:
        simplified = ((k, sp.simplify(c)) for k, c in sorted(coeffs.items()))
        return cls(tuple(variables), tuple((k, c) for k, c in simplified if c != 0))

    @classmethod
    def extract(cls, expr: sp.Expr, func: sp.Expr, variables) -> LinOp:
        """Read off the operator acting on ``func`` in an expression linear in it.

        Other unknown functions in ``expr`` must have been set to zero beforehand.
        """
        variables = tuple(variables)
        expr = sp.expand(expr)
        derivs = sorted(expr.atoms(sp.Derivative), key=sp.default_sort_key)
        placeholders = {}
        for d in derivs:
            if d.expr != func:
                raise ValueError(f"unexpected derivative {d} while extracting operator on {func}")
            orders = tuple(sum(cnt for var, cnt in d.variable_count if var == x) for x in variables)
            placeholders[d] = (sp.Dummy(), orders)
        z0 = sp.Dummy()
        e = expr.subs({d: s for d, (s, _) in placeholders.items()}).subs(func, z0)
        coeffs = {(0,) * len(variables): sp.diff(e, z0)}
        for s, orders in placeholders.values():
            coeffs[orders] = coeffs.get(orders, 0) + sp.diff(e, s)
        rest = (
            e
            - sum(sp.diff(e, s) * s for s, _ in placeholders.values())
            - coeffs[(0,) * len(variables)] * z0
        )
        # expand proves the usual zero remainder; simplify only when it does not
        if sp.expand(rest) != 0 and (rest := sp.simplify(rest)) != 0:
            raise ValueError(f"expression is not linear homogeneous in {func}: remainder {rest}")
        return cls.from_dict(variables, coeffs)

    def __call__(self, w: sp.Expr) -> sp.Expr:
        out = sp.Integer(0)
        for orders, c in self.coeffs:
            d = w
            for x, k in zip(self.variables, orders, strict=True):
                if k:
                    d = sp.diff(d, x, k)
            out += c * d
        return out

    def scaled(self, factor: sp.Expr) -> LinOp:
        return LinOp.from_dict(self.variables, {k: factor * c for k, c in self.coeffs})

    def as_dict(self) -> dict:
        return dict(self.coeffs)

    def latex(self) -> str:
        terms = []
        for orders, c in self.coeffs:
            parts = []
            total = sum(orders)
            for x, k in zip(self.variables, orders, strict=True):
                if k:
                    parts.append(rf"\partial {sp.latex(x)}" + (f"^{{{k}}}" if k > 1 else ""))
            if total:
                num = r"\partial" + (f"^{{{total}}}" if total > 1 else "")
                terms.append(rf"\left({sp.latex(c)}\right)\frac{{{num}}}{{{' '.join(parts)}}}")
            else:
                terms.append(rf"\left({sp.latex(c)}\right)")
        return " + ".join(terms) if terms else "0"
