"""Step 6, (2.13): particular solutions of C X = g by undetermined coefficients.

The forcing g is a sum of terms w r^m ln^j r.  Since C lowers the power of r by two, the
ansatz for the group of power m is r^(m+2) times a polynomial in ln r of degree
J + mult(m+2), where J is the highest log power of the group and mult(q) the multiplicity of q
as a characteristic root: resonance adds log powers exactly where the forcing hits a root, and
the solve drops those that are not needed.  The homogeneous part of the ansatz is removed by
requiring each top vector of a resonant basis function to be orthogonal to the matching
ansatz vector, so the particular solution is unique.
"""

from __future__ import annotations

from collections import defaultdict

import sympy as sp

from . import symbols as S
from .homogeneous import L_, BasisFunction, HomogeneousSolution, apply_C, log_coefficients


def split_terms(expr: sp.Expr) -> dict[sp.Expr, dict[int, sp.Expr]]:
    """Decompose expr = sum_{m, j} coeff_{m,j} r^m ln^j r -> {m: {j: coeff}}."""
    e = sp.expand(sp.powsimp(sp.expand(expr), force=True).subs(sp.log(S.r), L_))
    out: dict[sp.Expr, dict[int, sp.Expr]] = defaultdict(dict)
    for term in sp.Add.make_args(e):
        if term == 0:
            continue
        coeff, rest = term.as_independent(S.r, L_)
        m = sp.Integer(0)
        j = 0
        for fac in sp.Mul.make_args(rest):
            base, ex = fac.as_base_exp()
            if base == S.r:
                m += ex
            elif base == L_:
                j += int(ex)
            elif fac != 1:
                raise ValueError(f"forcing term {term} is not of the form r^m ln^j r")
        out[m][j] = out[m].get(j, 0) + coeff
    return dict(out)


def particular_solution(
    C, hom: HomogeneousSolution, forcing: tuple[sp.Expr, sp.Expr]
) -> tuple[sp.Expr, sp.Expr]:
    """A particular solution X of C X = forcing (componentwise u, v)."""
    parts = [split_terms(g) for g in forcing]
    powers = sorted(set(parts[0]) | set(parts[1]), key=sp.default_sort_key)
    X = [sp.Integer(0), sp.Integer(0)]
    for m in powers:
        q = m + 2
        J = max(max(parts[0].get(m, {0: 0})), max(parts[1].get(m, {0: 0})))
        mult = hom.roots.get(q, 0)
        deg = J + mult
        unk = [sp.Symbol(f"x{i}_{comp}") for i in range(deg + 1) for comp in range(2)]
        vecs = tuple((unk[2 * i], unk[2 * i + 1]) for i in range(deg + 1))
        trial = BasisFunction(q, vecs).components()
        CX = apply_C(C, trial)
        eqs = []
        for comp in range(2):
            lhs = log_coefficients(CX[comp], m)
            rhs = parts[comp].get(m, {})
            for j in range(deg + 1):
                eqs.append(sp.expand(lhs.coeff_monomial(L_**j) - rhs.get(j, 0)))
        # remove the homogeneous part: orthogonality to the resonant basis functions' tops
        for bf in hom.basis:
            if sp.simplify(bf.exponent - q) == 0:
                top = bf.vecs[-1]
                jt = bf.log_power
                eqs.append(sp.expand(vecs[jt][0] * top[0] + vecs[jt][1] * top[1]))
        sol = sp.linsolve(eqs, unk)
        if not sol:
            raise ArithmeticError(f"no particular solution for the forcing power r^{m}")
        (values,) = sol
        free = set().union(*(sp.sympify(v).free_symbols for v in values)) & set(unk)
        if free:
            raise AssertionError(f"particular solution for r^{m} not unique: free {free}")
        sub = dict(zip(unk, values, strict=True))
        Xm = [sp.expand(sp.sympify(t).subs(sub)) for t in trial]
        X = [X[i] + Xm[i] for i in range(2)]
    return X[0], X[1]


def collect_basis(expr: sp.Expr) -> dict[tuple[sp.Expr, int], sp.Expr]:
    """{(power of r, power of ln r): coefficient} of a solution, for reading off b_ij, f_ij.

    Terms whose denominator mixes r into a sum (such as 1/(f r (8 nu^2 - 12 nu + 5)) of the
    second harmonic) are factored first, so that their power of r can be read off.
    """
    out: dict[tuple[sp.Expr, int], sp.Expr] = defaultdict(lambda: sp.Integer(0))
    for term in sp.Add.make_args(sp.expand(expr)):
        coeff, rest = term.as_independent(S.r)
        if any(a.has(S.r) for a in sp.denom(rest).atoms(sp.Add)):
            coeff, rest = sp.factor_terms(term).as_independent(S.r)
            if any(a.has(S.r) for a in sp.denom(rest).atoms(sp.Add)):
                coeff, rest = sp.factor(term).as_independent(S.r)
        for m, d in split_terms(rest).items():
            for j, c in d.items():
                out[(m, j)] += coeff * c
    factored = {key: sp.factor(c) for key, c in out.items()}
    return {key: c for key, c in factored.items() if c != 0}
