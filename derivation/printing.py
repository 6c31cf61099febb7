"""Printing pieces shared by the code-generation families (:mod:`.families`).

A family (the rigid wall, :mod:`.rigidgen`; the ligament on bone, :mod:`.bonegen`) turns a
derivation into a :class:`PrintSpec`: the template to render and its context of plain
strings.  The pieces here are what both use: the rewriting for double precision
(:func:`stable`), logical blocks with their own CSE counters (:func:`block`), private helper
functions (:func:`helper`), the Euler form of the unit-field problems (:func:`system_helper`)
and the parallel rewriting (:func:`rewrite_all`).  The framework (:mod:`.codegen`) adds the
header and the inputs hash and renders; nothing here depends on it.
"""

from __future__ import annotations

import contextlib
import functools
import os
import time
from collections.abc import Callable, Mapping
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

import flint
import sympy as sp
from sympy.core.exprtools import gcd_terms
from sympy.core.mul import _keep_coeff

from . import symbols as S
from .emitted import verbatim
from .firstorder import euler_form, first_order_system
from .pipeline import derive
from .printer import cse_block
from .spec import Spec

L1 = sp.Symbol("L1")  # log(b1) - log(b), printed as np.log1p((b1 - b)/b)
ETA = sp.Symbol("eta")  # 1/2 - nu, exact in floating point for 1/4 <= nu < 1/2 (Sterbenz)


@dataclass(frozen=True)
class PrintSpec:
    """What a family hands to the framework: a complete description of one module.

    ``template`` is the module template, ``templates`` every template it reads (hashed into
    the header's ``inputs-sha256``), ``context`` the template's variables -- plain strings,
    numbers, lists and dicts of them, never a SymPy object.  The framework adds the header
    keys (:func:`.codegen.header_context`) and the hash."""

    template: str
    templates: tuple[str, ...]
    context: Mapping[str, object]


@dataclass(frozen=True)
class Family:
    """A registered code-generation family: the specs whose ``outer`` is ``outer``.

    ``build(spec, jobs)`` derives and prints the module (``jobs`` processes may share the
    rewriting, the text does not depend on their number)."""

    outer: str
    summary: str
    build: Callable[[Spec, int], PrintSpec]


@functools.cache
def _factor_in_eta(coeffs: tuple[tuple[int, int, int], ...]) -> sp.Expr:
    """``sp.factor`` of the polynomial sum(p/q eta^k) over (k, p, q) in ``coeffs``.

    The expression ``sp.factor`` builds: the content times the irreducible factors, primitive
    over the integers with a positive leading coefficient -- a normalisation that makes them
    unique, so FLINT's factorisation (``fmpq_poly.factor``) gives SymPy's factors and the
    same expression (``Poly.factor_list``, SymPy's Zassenhaus in Python, was a tenth of a
    profiled orders-4 render).  Cached: the same coefficient recurs across the components of a
    block."""
    dense = [flint.fmpq(0)] * (1 + max(k for k, _, _ in coeffs))
    for k, num, den in coeffs:
        dense[k] = flint.fmpq(num, den)
    content, factors = flint.fmpq_poly(dense).factor()
    product = sp.Mul(
        *[
            sp.Add(*[sp.Integer(int(c)) * ETA**j for j, c in enumerate(f.coeffs()) if c]) ** k
            for f, k in factors
        ]
    )
    return _keep_coeff(sp.Rational(int(content.p), int(content.q)), product)


def together(e: sp.Expr, memo: dict | None = None) -> sp.Expr:
    """``sp.together(e)`` (``deep=False, fraction=True``), each distinct subexpression once.

    The same recursion as SymPy's (``gcd_terms`` of every sum, bottom up), with the result of
    each subexpression kept in ``memo``: the derived fields are trees with few distinct nodes
    (the paper spec at three orders: 92,000 nodes, 1,600 distinct), which SymPy's ``together``
    walks in full -- it was half of the rewriting's cost.  ``_together`` is a pure function of
    its argument, so the result is SymPy's, term for term."""
    memo = {} if memo is None else memo
    with dicts_not_sympified():
        return _together(sp.sympify(e), memo)


@contextlib.contextmanager
def dicts_not_sympified():
    """Within: a dict is not converted to a SymPy ``Dict`` (``sympify`` raises).

    ``gcd_terms`` builds its ``Factors`` from dicts, and ``Factors(d)`` first tests
    ``d in (None, S.One)``: ``S.One == d`` sympifies the whole dict (a sorted ``Dict`` of its
    items) only to answer False -- two thirds of ``together``'s cost in a profiled orders-4
    render.  Refused, the
    comparison is False at once; nothing in ``gcd_terms`` needs a ``Dict``, so the result is
    the same (``converter`` is SymPy's hook for user converters, consulted first)."""
    from sympy.core.sympify import SympifyError, converter

    def refuse(d):
        raise SympifyError(d)

    previous = converter.get(dict)
    converter[dict] = refuse
    try:
        yield
    finally:
        if previous is None:
            del converter[dict]
        else:
            converter[dict] = previous


def _together(e: sp.Expr, memo: dict) -> sp.Expr:
    def rec(x):
        if x.is_Atom or x.is_Function:
            return x
        hit = memo.get(x)
        if hit is not None:
            return hit
        if x.is_Add:
            out = gcd_terms([rec(a) for a in sp.Add.make_args(x)], fraction=True)
        elif x.is_Pow:
            out = x.func(rec(x.base), x.exp)
        else:
            out = x.func(*[rec(a) for a in x.args])
        memo[x] = out
        return out

    return rec(e)


def polynomial(gens: list[sp.Expr], p: sp.Expr):
    """``p`` (a polynomial in ``gens``, rational coefficients, unexpanded) multiplied out as a
    FLINT ``fmpq_mpoly`` in ``gens`` (lex order), each distinct subexpression converted once.

    FLINT's sparse multiplication in C replaced SymPy's ``PolyRing`` (dict-based, in Python),
    whose products were a third of the rewriting at four orders; the expanded polynomial is
    unique, so the result is the same.  A coefficient that is not rational raises (as
    ``QQ.convert`` did)."""
    ctx = flint.fmpq_mpoly_ctx.get(tuple(f"x{i}" for i in range(len(gens))), "lex")
    mapping = dict(zip(gens, ctx.gens(), strict=True))
    memo: dict = {}

    def rec(x):
        gen = mapping.get(x)
        if gen is not None:
            return gen
        hit = memo.get(x)
        if hit is not None:
            return hit
        if x.is_Add:
            out = functools.reduce(lambda a, b: a + b, [rec(a) for a in x.args])
        elif x.is_Mul:
            out = functools.reduce(lambda a, b: a * b, [rec(a) for a in x.args])
        else:
            base, exp = x.as_base_exp()
            if exp.is_Integer and exp > 1:
                out = rec(base) ** int(exp)
            elif x.is_Rational:
                out = ctx.from_dict({(0,) * len(gens): flint.fmpq(int(x.p), int(x.q))})
            else:
                raise ValueError(f"polynomial: {x} is not a polynomial in {gens}")
        memo[x] = out
        return out

    return rec(p)


def factored_coefficients(p: sp.Expr) -> sp.Expr:
    """Write a polynomial as sum(monomial * factor(coefficient in eta)).

    ``p`` (a numerator or denominator from ``together``, unexpanded) is multiplied out in
    its symbols, its logarithms and eta (:func:`polynomial`) -- not by ``sp.expand``, which
    builds every intermediate product as a SymPy expression and was most of the cost of
    regeneration at three or more orders."""
    gens = sorted(p.free_symbols - {ETA}, key=str)
    gens += sorted((a for a in p.atoms(sp.log)), key=str)
    if not gens:
        p = sp.expand(p)
        return p if p == 0 else sp.factor(p)
    poly = polynomial([*gens, ETA], p)
    if poly.is_zero():
        return sp.Integer(0)
    coeffs: dict[tuple[int, ...], list[tuple[int, int, int]]] = {}
    for monom, c in poly.terms():
        coeffs.setdefault(monom[:-1], []).append((monom[-1], int(c.p), int(c.q)))
    return sp.Add(
        *[
            _factor_in_eta(tuple(cs)) * sp.Mul(*[g**k for g, k in zip(gens, m, strict=True)])
            for m, cs in coeffs.items()
        ]
    )


#: results of :func:`stable` in this process (a pure function of its argument): a spec
#: rendered again in one process -- without the formatter, after a render of all specs, with
#: the inertia coefficients every first-harmonic plane-strain module shares -- is not
#: rewritten again
_STABLE: dict[sp.Expr, sp.Expr] = {}


def stable(e: sp.Expr, memo: dict | None = None) -> sp.Expr:
    """Rewrite for accuracy in double precision (thin ligament, near incompressibility).

    * log(b1) -> log(b) + L1 with L1 = log1p((b1 - b)/b), cancelling the log(b) terms: the
      difference of logs loses ~1.3 digits for b1/b = 1.08;
    * nu -> 1/2 - eta with eta = 0.5 - nu computed exactly, and every coefficient factored as a
      polynomial in eta: expanded polynomials in nu such as 16 nu^2 - 24 nu + 9 = (1 + 4 eta)^2
      cancel near nu = 1/2 (measured: 4e-8 relative error of sigma_rr at nu = 0.4999 before).

    ``memo``: :func:`together`'s results, shared by the calls of one rewriting (the fields and
    their stresses have subexpressions in common); the result does not depend on it.
    """
    hit = _STABLE.get(e)
    if hit is not None:
        return hit
    x = _replace(e, {sp.log(S.b1): sp.log(S.b) + L1, S.nu: sp.Rational(1, 2) - ETA})
    num, den = sp.fraction(together(x, memo))
    out = _STABLE[e] = factored_coefficients(num) / factored_coefficients(den)
    return out


def _replace(e: sp.Expr, rule: dict) -> sp.Expr:
    """``e.xreplace(rule)``, each distinct subexpression once (the fields' trees repeat
    their subexpressions; ``subs``, used before, walked all of them and tried its
    ``_eval_subs`` rules at each node -- a tenth of the rewriting).  For the atoms replaced
    here (a symbol, a logarithm) it is ``subs`` of each in turn: none is inside the other's
    replacement."""
    memo: dict = {}

    def rec(x):
        hit = rule.get(x)
        if hit is not None:
            return hit
        if not x.args:
            return x
        hit = memo.get(x)
        if hit is None:
            args = [rec(a) for a in x.args]
            hit = memo[x] = x.func(*args) if args != list(x.args) else x
        return hit

    return rec(sp.sympify(e))


def basis_desc(basis) -> str:
    """The exponents and log powers of the basis of (2.12), as the modules' ``BASIS``."""
    return repr(tuple((int(bf.exponent), bf.log_power) for bf in basis))


#: descriptions of the helpers' arguments (dimensionless throughout)
ARG_DOC = {
    "r": "radius / h, b <= r <= b1",
    "eta": "1/2 - nu (exact in floating point for 1/4 <= nu < 1/2)",
    "L1": "log(b1 / b), computed as log1p((b1 - b) / b)",
    "b": "inner radius (root surface) / h",
    "b1": "outer radius (socket wall) / h",
}
#: RHS longer than this is parenthesised, so that ruff may break it at its operators
WRAP = 40


def block(comment: list[str], prefix: str, names: list[str], exprs) -> dict:
    """One logical block: its own CSE counter ``prefix``, the paper equation it realises."""
    exprs = list(exprs)
    lines = [
        (target, f"({code})" if len(code) > WRAP else code)
        for target, code in cse_block(names, exprs, prefix)
    ]
    free = set().union(*(sp.sympify(e).free_symbols for e in exprs))
    return {"comment": comment, "lines": lines, "free": free, "names": names}


def helper(name: str, summary: str, blocks: list[dict], returns: str, returns_doc: str, order):
    """A private function computing ``blocks``; its arguments are the blocks' free symbols."""
    free = set().union(*(b["free"] for b in blocks))
    args = [s_ for s_ in order if s_ in free]
    unknown = free - set(args)
    if unknown:
        raise ValueError(f"{name}: unexpected symbols {sorted(map(str, unknown))}")
    args = [str(s_) for s_ in args]
    docs = [(a, ARG_DOC[a]) for a in args if a in ARG_DOC]
    if "gamma1" in args:
        docs.append(("gamma1 .. gamma4", "boundary constants of W_1 (from ``_gamma``)"))
    for k in sorted({int(a[1:].split("_")[0]) for a in args if a.startswith("q")}):
        group = [a for a in args if a.startswith(f"q{k}_")]
        if group:
            docs.append((f"{group[0]} .. {group[-1]}", f"constants of W_{k} (``_constants{k}``)"))
    return {
        "name": name,
        "args": args,
        "summary": summary,
        "arg_docs": docs,
        "blocks": [{k: b[k] for k in ("comment", "lines")} for b in blocks],
        "returns": returns,
        "returns_doc": returns_doc,
    }


@functools.cache
def euler(spec: Spec):
    """The Euler form (:func:`.firstorder.euler_form`) of the spec's unit-field problems."""
    d = derive(spec)
    return euler_form(first_order_system(d.hierarchy.C, d.spec.harmonic, d.spec.plane))


@functools.cache
def system_entries(spec: Spec) -> tuple[tuple[str, ...], tuple[sp.Expr, ...]]:
    """Names and entries (before :func:`stable`) of M, G and Ot of :func:`.firstorder.euler_form`."""
    eu = euler(spec)
    exprs, names = [], []
    for label, M in (("M", eu.M), ("G", eu.G), ("O", eu.Ot)):
        for i in range(M.rows):
            for j in range(M.cols):
                names.append(f"{label}{i + 1}_{j + 1}")
                exprs.append(sp.factor(sp.cancel(M[i, j])))
    return tuple(names), tuple(exprs)


def system_helper(spec: Spec, rewrite=None) -> dict:
    """``_system(eta)``: the unit-field problems in Euler form (:func:`.firstorder.euler_form`).

    M (4 x 4), G (4 x 2) and Ot (2 x 4): dz/dt = M z + r^q G w in t = log r for
    z = (U, V, r T_r, r T_phi), and r (S_pp, S_zz) = Ot z.  Their entries, row by row and one
    matrix after the other, split into the constant ones (``constant``, 0 in place of the
    others, printed as the literal ``_SYSTEM_CONSTANT``) and those that depend on eta, which
    ``_system`` returns (their positions: ``variable``, printed as ``_SYSTEM_VARIABLE``): the
    verbatim numerics assemble the matrices of many parameter sets in three array operations
    (pdlsym_derivation/emitted/interface.py).  ``rewrite`` is :func:`stable` (the default) or
    a lookup of its precomputed results.
    """
    rewrite = rewrite or stable
    names_, entries = system_entries(spec)
    names = list(names_)
    exprs = [rewrite(e) for e in entries]
    variable = [i for i, e in enumerate(exprs) if e.free_symbols]
    if not variable:  # a model without eta in its Euler form would need no _system at all
        raise ValueError("_system: no coefficient of the Euler form depends on nu")
    blk = block(
        [
            "the unit-field problems in t = log r for z = (U, V, r T_r, r T_phi), T = tractions",
            "S_rr, S_rphi: dz/dt = M z + r^q G w (w = (U, V) of the previous order, C W_k = W_(k-1)",
            "of (2.11)); r (S_pp, S_zz) = Ot z (Hooke's law (2.1) of the strains (2.2), U', V'",
            "eliminated); M, G, Ot do not depend on r (equidimensional operators)",
        ],
        "_a",
        [names[i] for i in variable],
        [exprs[i] for i in variable],
    )
    h = helper(
        "_system",
        "Coefficients of the unit-field problems in Euler form that depend on eta (see ``fields``).",
        [blk],
        ", ".join(names[i] for i in variable) + ("," if len(variable) == 1 else ""),
        "the entries of M, G and Ot at the positions ``_SYSTEM_VARIABLE``, in that order",
        [ETA],  # the Euler form depends on nu only; any other symbol is an error
    )
    h["args"] = ["eta"]  # the signature the verbatim numerics call (emitted/interface.py)
    h["arg_docs"] = [("eta", ARG_DOC["eta"])]
    h["constant"] = ", ".join(
        "0.0" if i in variable else repr(float(e)) for i, e in enumerate(exprs)
    )
    h["variable"] = ", ".join(map(str, variable))
    return h


def numerics(files) -> list[dict[str, str]]:
    """The emitted part of each file of :mod:`.emitted` (its module name, file name, text)."""
    return [
        {
            "module": f"pdlsym_derivation.emitted.{f.removesuffix('.py')}",
            "file": f,
            "text": verbatim(f),
        }
        for f in files
    ]


def rewrite_all(exprs: list[sp.Expr], jobs: int = 1) -> dict[sp.Expr, sp.Expr]:
    """{e: stable(e)} for ``exprs`` (in their order), on ``jobs`` processes.

    The blocks are independent, and :func:`stable` is a pure function of its argument, so the
    result does not depend on the number of workers or on the order they finish in.  The last
    expressions (the highest order's fields and constants) are the largest: submitted first,
    they do not leave one worker running alone at the end."""
    todo = [e for e in exprs if e not in _STABLE]
    if jobs <= 1 or len(todo) < 2:
        memo: dict = {}
        return {e: stable(e, memo) for e in exprs}
    with ProcessPoolExecutor(
        max_workers=jobs, initializer=die_with_parent, initargs=(os.getpid(),)
    ) as pool:
        done = list(pool.map(stable, todo[::-1]))
    _STABLE.update(zip(todo, done[::-1], strict=True))
    return {e: _STABLE[e] for e in exprs}


def die_with_parent(parent: int) -> None:
    """Worker initializer: exit when the parent process is gone (killed `pdlsym generate`).

    A SIGKILLed parent cannot shut its pool down, and a worker in the middle of a SymPy
    render would run on for minutes; a daemon thread polls the parent pid and ends the worker.
    """
    import threading

    def watch() -> None:
        while True:
            time.sleep(0.2)
            if os.getppid() != parent:
                os._exit(1)

    threading.Thread(target=watch, daemon=True, name="die-with-parent").start()


def moduli_block() -> dict:
    """The printed block of ``moduli_hat`` (every family's modules emit it, macro
    ``moduli_hat`` of ``_macros.jinja``): E*/E0 and eta* of separately relaxing shear and
    bulk moduli (:mod:`.constitutive`)."""
    from . import constitutive

    moduli = constitutive.derive()
    blk = block(
        [
            "E*/E0 and eta* = 1/2 - nu* of separately relaxing shear and bulk moduli:",
            "Hooke's law (2.1) with mu0 g_shear, K0 g_bulk (correspondence principle)",
        ],
        "_m",
        ["E_ratio", "eta_star"],
        [moduli.E_ratio, moduli.eta],
    )
    return {k: blk[k] for k in ("comment", "lines")}
