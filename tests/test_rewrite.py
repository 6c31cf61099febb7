"""The fast rewriting path of the code generator (issue 19) gives the expressions of the plain one.

* ``printing.factored_coefficients`` (FLINT expansion and factorisation per coefficient) is
  structurally equal to the definition it replaced -- ``sp.expand``, ``sp.Poly`` in the same
  generators, ``sp.factor`` of each coefficient in eta -- on random polynomials of the shape
  ``together`` produces (unexpanded products of sums in b, b1, L1, log b, gamma_k and eta);
* ``printing.together`` (memoised per distinct subexpression, the memo shared across calls) is
  structurally equal to ``sp.together`` on random rational expressions with shared subtrees,
  and the FLINT polynomial of ``factored_coefficients`` (``printing.polynomial``) has the
  terms of ``sp.Poly`` of the same expression;
* ``printing._replace`` (memoised) is ``subs`` of log(b1), then of nu; gcd_terms within
  ``printing.dicts_not_sympified`` gives its usual result, and SymPy's dict conversion is
  restored after;
* ``rewrite_all`` on two workers maps every expression to its own ``printing.stable`` result;
* (slow) the paper spec's module is the same text on two workers as on one (the committed file).

Each can fail: a lost or reordered coefficient, a different factor normalisation (content,
signs, powers), a worker result assigned to the wrong block.
"""

from __future__ import annotations

import random
from pathlib import Path

import pytest
import sympy as sp
from pdlsym_derivation import codegen, printing
from pdlsym_derivation import symbols as S
from pdlsym_derivation.pipeline import GAMMA
from pdlsym_derivation.spec import Spec

GENERATED = Path(__file__).resolve().parents[1] / "generated"

ETA, L1 = printing.ETA, printing.L1
ATOMS = (S.b, S.b1, L1, sp.log(S.b), GAMMA[0], GAMMA[2], ETA, ETA, sp.Rational(1, 2) - ETA)


def reference_factored_coefficients(p: sp.Expr) -> sp.Expr:
    """The definition before issue 19, kept here as the reference."""
    p = sp.expand(p)
    if p == 0:
        return p
    gens = sorted(p.free_symbols - {ETA}, key=str)
    gens += sorted((a for a in p.atoms(sp.log)), key=str)
    if not gens:
        return sp.factor(p)
    poly = sp.Poly(p, *gens)
    return sp.Add(
        *[
            sp.factor(c) * sp.Mul(*[g**k for g, k in zip(gens, m, strict=True)])
            for m, c in poly.terms()
        ]
    )


def random_polynomial(rng: random.Random) -> sp.Expr:
    """An unexpanded product of sums with rational coefficients, like a ``together`` numerator."""
    factors = []
    for _ in range(rng.randint(1, 4)):
        terms = [
            sp.Rational(rng.randint(-9, 9), rng.choice((1, 2, 3, 4)))
            * sp.Mul(*rng.sample(ATOMS, rng.randint(0, 3)))
            for _ in range(rng.randint(1, 4))
        ]
        factors.append(sp.Add(*terms) ** rng.randint(1, 2))
    return sp.Mul(*factors)


@pytest.mark.parametrize("seed", range(12))
def test_factored_coefficients_equal_the_reference(seed):
    p = random_polynomial(random.Random(seed))
    got = printing.factored_coefficients(p)
    want = reference_factored_coefficients(p)
    assert sp.srepr(got) == sp.srepr(want), f"{p}:\n{got}\n!=\n{want}"


def test_factored_coefficients_of_constants_and_zero():
    for p in (sp.Integer(0), sp.Integer(6), (1 - 2 * ETA) ** 2 * 4, GAMMA[0] - GAMMA[0]):
        assert sp.srepr(printing.factored_coefficients(p)) == sp.srepr(
            reference_factored_coefficients(p)
        )


def random_rational(rng: random.Random, shared: list[sp.Expr]) -> sp.Expr:
    """A sum of quotients of random polynomials, half of them drawn from ``shared`` (the
    repeated subtrees that the memo of ``printing.together`` serves from its first result)."""
    terms = []
    for _ in range(rng.randint(2, 3)):
        num = rng.choice(shared) if shared and rng.random() < 0.5 else rng.choice(ATOMS) + 1
        den = rng.choice(ATOMS[:4]) + rng.randint(1, 3) * rng.choice(ATOMS)
        shared.append(num / den)
        terms.append(rng.choice((1, -2, sp.Rational(3, 4))) * num / den)
    return sp.Add(*terms)


@pytest.mark.parametrize("seed", range(8))
def test_memoised_together_and_ring_conversion_equal_sympys(seed):
    rng = random.Random(f"together-{seed}")
    shared: list[sp.Expr] = []
    memo: dict = {}
    for _ in range(3):  # one memo across expressions, as in rewrite_all
        e = random_rational(rng, shared)
        got, want = printing.together(e, memo), sp.together(e)
        assert sp.srepr(got) == sp.srepr(want), f"{e}:\n{got}\n!=\n{want}"
        num = sp.fraction(want)[0]
        gens = sorted(num.free_symbols - {ETA}, key=str)
        gens += sorted(num.atoms(sp.log), key=str)
        poly = printing.polynomial([*gens, ETA], num)
        want_terms = sp.Poly(num, *gens, ETA).terms()
        got_terms = [(m, sp.Rational(int(c.p), int(c.q))) for m, c in poly.terms()]
        assert sorted(got_terms) == sorted(want_terms)


def test_rewrite_all_maps_each_expression_to_its_own_result():
    nu = S.nu
    exprs = [
        (1 - 2 * nu) / (sp.log(S.b1) - sp.log(S.b)),
        (16 * nu**2 - 24 * nu + 9) * S.r**2 / (S.b1**2 - S.b**2),
        GAMMA[1] * sp.log(S.b1) + nu * GAMMA[3] / (1 - nu),
        S.r * sp.log(S.r) / (3 - 4 * nu),
    ]
    parallel = printing.rewrite_all(exprs, jobs=2)
    assert list(parallel) == exprs
    for e in exprs:
        assert sp.srepr(parallel[e]) == sp.srepr(printing.stable(e))
    assert sp.srepr(printing.rewrite_all(exprs, jobs=1)) == sp.srepr(parallel)


@pytest.mark.long  # renders the paper module twice more (~8 CPU-s)
def test_the_paper_module_renders_the_same_on_two_workers_as_on_one():
    """The paper spec (two orders, 32 blocks rewritten on two workers) rendered on two workers is
    byte for byte the committed generated/paper.py, which is the one-worker render:
    ``render_all`` gives each spec one worker, and test_codegen.py's
    test_generated_files_are_up_to_date checks that a fresh one-worker render equals it.

    The one-worker render is not repeated here: it is the committed file.  The three-order
    spec (20 s per render) shows nothing more: the blocks of every spec go through the same
    ``rewrite_all``."""
    two = codegen.render_spec(Spec(), use_cache=False, jobs=2)
    committed = (GENERATED / "paper.py").read_text()
    assert two == committed, (
        "the two-worker render of the paper spec differs from generated/paper.py "
        "(if test_generated_files_are_up_to_date fails too, generated/ is only stale)"
    )


@pytest.mark.parametrize("seed", range(6))
def test_memoised_replacement_equals_subs(seed):
    """``printing._replace`` (one memoised walk) is ``subs`` of log(b1) and then of nu, on
    random rational expressions in nu, log(b1), b and b1 with shared subtrees."""
    rng = random.Random(f"replace-{seed}")
    atoms = (S.nu, sp.log(S.b1), S.b, S.b1, sp.log(S.b), S.nu**2, 1 - 2 * S.nu)
    shared: list[sp.Expr] = []
    for _ in range(3):
        e = sp.Add(
            *[
                (rng.choice(shared) if shared and rng.random() < 0.5 else rng.choice(atoms))
                * rng.choice(atoms) ** rng.randint(1, 2)
                / (rng.choice(atoms[2:4]) + rng.randint(1, 3) * rng.choice(atoms))
                for _ in range(rng.randint(2, 4))
            ]
        )
        shared.append(e)
        want = e.subs(sp.log(S.b1), sp.log(S.b) + L1).subs(S.nu, sp.Rational(1, 2) - ETA)
        rule = {sp.log(S.b1): sp.log(S.b) + L1, S.nu: sp.Rational(1, 2) - ETA}
        assert sp.srepr(printing._replace(e, rule)) == sp.srepr(want)


def test_gcd_terms_without_dict_sympification_is_unchanged():
    """Within ``dicts_not_sympified`` gcd_terms gives its usual result, a dict is not
    sympified, and afterwards SymPy's dict conversion is back."""
    from sympy.core.exprtools import gcd_terms
    from sympy.core.sympify import SympifyError

    rng = random.Random("dicts")
    exprs = [random_rational(rng, []) for _ in range(4)]
    want = [gcd_terms(sp.Add.make_args(e), fraction=True) for e in exprs]
    with printing.dicts_not_sympified():
        got = [gcd_terms(sp.Add.make_args(e), fraction=True) for e in exprs]
        with pytest.raises(SympifyError):
            sp.sympify({S.b: 1})
    assert [sp.srepr(g) for g in got] == [sp.srepr(w) for w in want]
    assert sp.sympify({S.b: 1}) == sp.Dict({S.b: 1})
