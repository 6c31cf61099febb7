"""Checkers of the solutions (2.12), (2.13) by substitution, and of the coefficients of (2.13)
on the affine space of solutions of the derived (2.11).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import replace
from typing import Any

import sympy as sp
from pdlsym_derivation.paper import PrintedItem, parse_printed_expr

from pdlsym.verdicts import MATCH, MISMATCH, NOT_CHECKED

from .checks import check_coefficient
from .comparison import is_zero_expr, nice_expr
from .numeric import NUM_DPS, sample_value, seeded_rng
from .references import Context, ReferenceSet
from .results import AuditResult, make_result
from .vocab import VS, f_, in_vocab, nu, p, r, short_text

_L = sp.Dummy("L")  # ln r while splitting


def _split_r(e: sp.Expr) -> dict[tuple[sp.Expr, sp.Expr], sp.Expr]:
    """e = sum c_(m,j) r^m ln^j r -> {(m, j): c}; ValueError if not of that form."""
    out: dict[tuple[sp.Expr, sp.Expr], sp.Expr] = {}
    for term in sp.Add.make_args(sp.expand(e).subs(sp.log(r), _L)):
        term = sp.factor_terms(term)  # r^k hidden in an expanded denominator comes out
        coeff, rest = term.as_independent(r, _L, as_Add=False)
        m, j = sp.Integer(0), sp.Integer(0)
        for fac in sp.Mul.make_args(rest):
            base, ex = fac.as_base_exp()
            if base == r:
                m += ex
            elif base == _L:
                j += ex
            elif fac != 1:
                raise ValueError(f"term {term} is not of the form r^m ln^j r")
        out[(m, j)] = out.get((m, j), 0) + coeff
    return out


def _residual_zero(res: Sequence[sp.Expr]) -> bool:
    for e in res:
        try:
            parts = _split_r(e)
        except ValueError:
            if not is_zero_expr(e):
                return False
            continue
        if not all(is_zero_expr(c) for c in parts.values()):
            return False
    return True


def _numeric_solution_residual(refs: ReferenceSet, order: int, X: tuple[Any, Any]) -> float:
    """Worst |residual| / (largest term) of the substitution at random points (30 digits)."""
    syms = set().union(*(sp.sympify(x).free_symbols for x in X))
    syms |= {nu, p, f_, *_C0, *(VS[f"p0{k}"] for k in range(1, 5))}
    syms = sorted(syms - {r}, key=lambda x: x.name)
    worst = 0.0
    for k in range(2):
        rng = seeded_rng(f"solution/{k}")
        values = {x: sample_value(x, rng) for x in syms}
        for e in refs.hierarchy_substituted(order, X, values):
            for rv in (sp.Rational(5, 7), sp.Rational(13, 8)):
                terms = [sp.N(a.xreplace({r: rv}), NUM_DPS) for a in sp.Add.make_args(e)]
                tot = abs(complex(sp.Add(*terms)))
                scale = max([abs(complex(x)) for x in terms] + [1e-30])
                worst = max(worst, tot / scale)
    return worst


def _independent(X: tuple[sp.Expr, sp.Expr], consts: Sequence[sp.Symbol]) -> bool:
    """The coefficient functions of the constants are linearly independent (rank test)."""
    rows = []
    for rv in (sp.Rational(3, 7), sp.Rational(11, 9)):
        for comp in X:
            rows.append([sp.diff(comp, c).subs({r: rv, nu: sp.Rational(1, 5)}) for c in consts])
    return sp.Matrix(rows).rank() == len(consts)


_C0 = tuple(VS[f"c0{k}"] for k in range(1, 5))
_ANSATZ_TERMS = (r**4, r**2 * sp.log(r), sp.Integer(1), r**2)  # b/f 13, 23, 33, 43 of (2.13)
COEFF_INDEX = {"13": 0, "23": 1, "33": 2, "43": 3}


class _Space213:
    """Coefficient 8-tuples (b13, b23, b33, b43, f13, f23, f33, f43) of the printed ansatz
    (2.13) that solve the derived (2.11): particular solution + homogeneous part."""

    def __init__(self, refs: ReferenceSet):
        self.refs = refs
        self.X = sp.symbols("x_b13 x_b23 x_b33 x_b43 x_f13 x_f23 x_f33 x_f43")
        self.pair = self.ansatz(self.X[:4], self.X[4:])
        res = refs.hierarchy_substituted(1, self.pair)
        eqs = [c for e in res for c in _split_r(e).values()]
        (vals,) = sp.linsolve(eqs, self.X)
        self.values = tuple(sp.factor(v) for v in vals)
        self.params = sorted(
            set().union(*(v.free_symbols for v in self.values)) & set(self.X), key=str
        )
        self._solved: dict = {}
        # derived convention (the pipeline's particular2): the parameters it corresponds to
        coeffs = refs.d.coefficients2()
        keys = [(4, 0), (2, 1), (0, 0), (2, 0)]
        self.derived_point = tuple(
            in_vocab(coeffs[comp].get(k, sp.Integer(0))) for comp in ("u", "v") for k in keys
        )

    @staticmethod
    def ansatz(bs: Sequence[Any], fs: Sequence[Any]) -> tuple[sp.Expr, sp.Expr]:
        return (
            sum(c * m for c, m in zip(bs, _ANSATZ_TERMS, strict=True)),
            sum(c * m for c, m in zip(fs, _ANSATZ_TERMS, strict=True)),
        )

    def group(self, j: int) -> list[int]:
        """Coordinates tied to coordinate j through the free parameters (j included)."""
        pj = self.values[j].free_symbols & set(self.params)
        if not pj:
            return [j]
        return [k for k in range(8) if self.values[k].free_symbols & pj]

    def params_of(self, coords: Iterable[int]) -> list[sp.Symbol]:
        free = set().union(*(self.values[k].free_symbols for k in coords)) & set(self.params)
        return sorted(free, key=str)

    def solve_params(self, given: dict[int, sp.Expr]) -> dict | None:
        """Values of the parameters tied to ``given`` putting those coordinates at the given
        values (None if inconsistent); parameters left free by them stay symbolic."""
        key = tuple(sorted(given.items(), key=lambda kv: kv[0]))
        if key not in self._solved:
            self._solved[key] = self._solve(given)
        return self._solved[key]

    def _solve(self, given: dict[int, sp.Expr]) -> dict | None:
        """The coordinates are affine in the parameters; each parameter is read off a given
        coordinate that depends on it alone, then every given coordinate is checked."""
        params = self.params_of(given)
        pars: dict = {}
        for pp in params:
            for k, v in given.items():
                deps = self.values[k].free_symbols & set(self.params)
                a = sp.diff(self.values[k], pp)
                if deps == {pp} and not is_zero_expr(a):
                    pars[pp] = nice_expr((v - self.values[k].subs(pp, 0)) / a)
                    break
        if set(pars) != set(params):  # coupled parameters: a general linear solve
            eqs = [sp.numer(sp.together(self.values[k] - v)) for k, v in given.items()]
            try:
                sol = sp.linsolve(eqs, params)
            except ZeroDivisionError:  # pragma: no cover - SymPy field arithmetic
                return None
            if not sol:
                return None
            (vals,) = sol
            pars = {pp: v for pp, v in zip(params, vals, strict=True) if v != pp}
        if not all(is_zero_expr(self.values[k].subs(pars) - v) for k, v in given.items()):
            return None
        return pars

    def point(self, given: dict[int, sp.Expr]) -> tuple[sp.Expr, ...]:
        """The point of the space closest to ``given``: the printed values of the free
        coordinates where they fit, otherwise the derivation's convention."""
        sub: dict = {}
        done: set[int] = set()
        for j in range(8):
            g = self.group(j)
            if len(g) == 1 or j in done:
                continue
            done.update(g)
            pars = self.solve_params({k: given[k] for k in g if k in given})
            params = self.params_of(g)
            if pars is None or set(pars) != set(params):
                pars = self.solve_params({k: self.derived_point[k] for k in g})
            sub.update(pars or {})
        return tuple(nice_expr(v.subs(sub)) for v in self.values)


def _space(ctx: Context) -> _Space213:
    return ctx.refs.cached("space213", lambda: _Space213(ctx.refs))


def _basis_coefficients(expr: sp.Expr) -> dict[int, sp.Expr] | None:
    """Coefficients of the printed ansatz terms in a (2.13) solution, None if not of that form."""
    try:
        parts: dict = {}
        for (m, j), c in _split_r(expr).items():
            parts.setdefault(m, {})[j] = c
    except ValueError:
        return None
    where = {(4, 0): 0, (2, 1): 1, (0, 0): 2, (2, 0): 3}
    out = {}
    for m, d in parts.items():
        for j, c in d.items():
            if (m, j) not in where:
                return None
            out[where[(m, j)]] = nice_expr(c)
    return out


def check_solution(ctx: Context, item: PrintedItem, order: int, comp: int) -> AuditResult:
    """(2.12) / (2.13) by substitution into the derived (2.10) / (2.11).

    u and v are printed as separate entries but only the pair solves the system.  The printed
    pair is substituted first; if it fails, the entry is judged alone -- (2.12) with the derived
    partner (the constants c0k name the same basis functions), (2.13) against the solution space
    of the printed ansatz -- and is right when it passes alone and its partner does not.
    """
    refs = ctx.refs
    partner_label = {
        (0, 0): "2.12:v01",
        (0, 1): "2.12:u01",
        (1, 0): "2.13:v02",
        (1, 1): "2.13:u02",
    }[(order, comp)]
    partner = ctx.items.get(partner_label)
    other = partner.expr if partner is not None else None
    mine = item.expr

    def pair(x: Any, y: Any, c: int) -> tuple[Any, Any]:
        return (x, y) if c == 0 else (y, x)

    def residual_zero(X: tuple[Any, Any]) -> bool:
        if order == 1:  # of the printed ansatz form: on the solution space of the ansatz?
            coeffs = [_basis_coefficients(x) for x in X]
            if coeffs[0] is not None and coeffs[1] is not None:
                given = {4 * c + k: v for c in range(2) for k, v in coeffs[c].items()}
                given.update({g: sp.Integer(0) for g in range(8) if g not in given})
                return _space(ctx).solve_params(given) is not None
        return _residual_zero(refs.hierarchy_substituted(order, X))

    def solves(X: tuple[Any, Any]) -> bool:
        return residual_zero(X) and (order == 1 or _independent(X, _C0))

    joint = other is not None and solves(pair(mine, other, comp))
    if order == 0:
        derived_pair = refs.general()
        alone = solves(pair(mine, derived_pair[1 - comp], comp))
        other_alone = other is not None and solves(pair(other, derived_pair[comp], 1 - comp))
        form = derived_pair[comp]
        what = "(2.10)"
        mine_c = None
    else:
        space = _space(ctx)
        mine_c = _basis_coefficients(mine)
        other_c = _basis_coefficients(other) if other is not None else None

        def alone_ok(coeffs: dict | None, c: int) -> bool:
            if coeffs is None:
                return False
            given = {4 * c + k: v for k, v in coeffs.items()}
            pars = space.solve_params(given)
            return pars is not None and all(
                is_zero_expr(space.values[g].subs(pars) - v) for g, v in given.items()
            )

        alone = alone_ok(mine_c, comp)
        other_alone = alone_ok(other_c, 1 - comp)
        given = {}
        for c, coeffs in ((comp, mine_c), (1 - comp, other_c)):
            for k, v in (coeffs or {}).items():
                given[4 * c + k] = v
        pt = space.point(given)
        # where the corrected coordinate equals the printed one, show the printed form
        pt = tuple(
            given[k] if k in given and is_zero_expr(pt[k] - given[k]) else pt[k] for k in range(8)
        )
        form = _Space213.ansatz(pt[:4], pt[4:])[comp]
        what = "(2.11) with u01, v01 = (2.12) and u2, v2 = (2.12) with c0k -> p0k"

    if joint:
        status = MATCH
    elif other is None:
        status = MATCH if alone else MISMATCH
    else:  # the pair fails: the entry is right if it works alone and its partner does not
        status = MATCH if alone and not other_alone else MISMATCH

    # numeric second opinion on the substitutions that decided and were not proven zero
    checks = []
    if other is not None:
        checks.append(pair(mine, other, comp))
    if order == 0:
        checks.append(pair(mine, refs.general()[1 - comp], comp))
    for X in checks:
        if residual_zero(X):  # exact: nothing for a second opinion to add
            continue
        worst = _numeric_solution_residual(refs, order, X)
        if worst < 1e-18:
            return make_result(
                item,
                NOT_CHECKED,
                f"symbolic and numeric substitution disagree ({worst:.1e})",
                form,
            )

    if status == MATCH:
        if joint:
            note = f"the printed pair substituted into the derived {what} solves it"
        else:
            note = (
                f"solves the derived {what} with the derived partner; the printed partner "
                f"{partner_label} does not"
            )
        if order == 0:
            note += "; the four basis functions are independent"
        return make_result(item, MATCH, note, form)

    if order == 0:
        X = pair(mine, refs.general()[1 - comp], comp)
        res = refs.hierarchy_substituted(0, X)
        bad = [c for c in _C0 if not _residual_zero([sp.expand(e).coeff(c) for e in res])]
        if bad:
            note = f"not a solution of the derived {what} (with the derived partner): " + "; ".join(
                f"the {c} term {short_text(sp.factor(sp.expand(mine).coeff(c)), 40)} fails"
                for c in bad
            )
        elif not _independent(X, _C0):
            note = "the four basis functions are not independent (not the general solution)"
        else:
            note = "solves the derived (2.10) only together with the derived partner"
    else:
        space = _space(ctx)
        letter = "b" if comp == 0 else "f"
        if mine_c is None:
            note = "not of the printed ansatz form r^4, r^2 ln r, 1, r^2"
        else:
            wrong = []
            for k, v in mine_c.items():
                val = space.values[4 * comp + k]
                if not (val.free_symbols & set(space.params)) and not is_zero_expr(val - v):
                    wrong.append(f"{letter}{('13', '23', '33', '43')[k]}")
            if wrong:
                note = (
                    f"not a solution of the derived {what}: coefficient(s) {', '.join(wrong)} "
                    "differ from every particular solution"
                )
            elif alone:
                note = "u02 and v02 each fit a particular solution, but not the same one"
            else:
                note = f"not a solution of the derived {what}"
    return make_result(item, MISMATCH, note, form)


def _formula_in(item: PrintedItem, other: PrintedItem) -> Callable[[Any], Any] | None:
    """If item's printed expression contains other's printed expression (as text), item as a
    function of that sub-expression."""
    raw, sub = item.raw_expr, other.raw_expr
    if not raw or not sub or sub not in raw or other.expr is None:
        return None
    try:
        if parse_printed_expr(raw) != item.expr or parse_printed_expr(sub) != other.expr:
            return None
        from pdlsym_derivation.paper import VOCAB

        X = sp.Symbol("_placeholder")
        text = raw.replace(sub, "_placeholder")
        e = sp.parsing.sympy_parser.parse_expr(text, local_dict={**VOCAB, "_placeholder": X})
    except Exception:  # noqa: BLE001 - no usable formula
        return None
    return lambda value: e.xreplace({X: value})


def _coord(label: str) -> int | None:
    """Index of a (2.13) coefficient label in the 8-tuple (b13 .. b43, f13 .. f43)."""
    if not label.startswith("2.13:") or len(label) != 8 or label[5] not in "bf":
        return None
    k = COEFF_INDEX.get(label[6:])
    return None if k is None else 4 * (label[5] == "f") + k


def check_coefficient_213(ctx: Context, item: PrintedItem, comp: int, k: int) -> AuditResult:
    space = _space(ctx)
    j = 4 * comp + k
    letter = "b" if comp == 0 else "f"
    name = f"{letter}{('13', '23', '33', '43')[k]}"
    P = item.expr
    group = space.group(j)
    if len(group) == 1:
        D = space.values[j]
        res = check_coefficient(ctx, item, D)
        note = "fixed on the solution space of the derived (2.11); " + res.note
        # diagnose a dependence on another printed coefficient (f23 is printed in terms of b23)
        if res.status == MISMATCH:
            for other_label, oitem in ctx.items.items():
                oj = _coord(other_label)
                if oj is None or oj == j:
                    continue
                formula = _formula_in(item, oitem)
                if formula is not None and is_zero_expr(formula(space.values[oj]) - D):
                    note = (
                        f"fixed on the solution space of the derived (2.11); printed in terms of "
                        f"{other_label[5:]}: with the derived {other_label[5:]} in its printed "
                        f"formula it agrees (the error is inherited from {other_label[5:]})"
                    )
        return replace(res, note=note)
    # a free coordinate: judged together with the coordinates it is tied to
    partner_items = {}
    for g in group:
        if g == j:
            continue
        lab = f"2.13:{'b' if g < 4 else 'f'}{('13', '23', '33', '43')[g % 4]}"
        if lab in ctx.items and ctx.items[lab].expr is not None:
            partner_items[g] = ctx.items[lab].expr
    given = {j: P, **partner_items}
    pars = space.solve_params(given)
    consistent = pars is not None and all(
        is_zero_expr(space.values[g].subs(pars) - v) for g, v in given.items()
    )
    pt = space.point(given)
    form = P if is_zero_expr(pt[j] - P) else pt[j]
    partners = ", ".join(
        f"{'b' if g < 4 else 'f'}{('13', '23', '33', '43')[g % 4]}" for g in partner_items
    )
    # numeric second opinion: residual of (2.11) at the point with the printed value
    if consistent:
        note = (
            f"{name} is free on the solution space of the derived (2.11) (homogeneous part); "
            + (
                f"together with the printed {partners} it is a particular solution"
                if partners
                else "any value fits"
            )
        )
        if not is_zero_expr(space.derived_point[j] - P):
            note += " (the derivation's orthogonality convention gives another value)"
        return make_result(item, MATCH, note, form)
    alone = space.solve_params({j: P}) is not None
    note = (
        f"{name} with the printed {partners} is not a particular solution of the derived (2.11)"
        + ("; each alone is admissible (free along the homogeneous solution)" if alone else "")
    )
    return make_result(item, MISMATCH, note, form)
