"""Numeric second opinion: random smooth test functions, mpmath at 30 digits.

A symbolic comparison that fails to prove equality is checked by evaluating both sides at
random points, the unknown functions replaced by random smooth functions and hereditary
integrals by quadrature (an equality proven symbolically needs no second opinion).
"""

from __future__ import annotations

import functools
import itertools
import random
import zlib
from collections.abc import Callable, Sequence
from typing import Any

import mpmath as mp
import sympy as sp
from sympy.core.function import AppliedUndef

from .comparison import canon, unknown_atoms

NUM_DPS = 30
NUM_TOL = 1e-15  # relative residual below which the numeric opinion says 'equal'


def seeded_rng(tag: str) -> random.Random:
    return random.Random(zlib.crc32(tag.encode()))


def _rat(rng: random.Random, lo: float, hi: float) -> sp.Rational:
    return sp.Rational(rng.randint(round(lo * 1000), round(hi * 1000)), 1000)


def _test_function(name: str, args: Sequence[Any], seed: int) -> sp.Expr:
    """A random smooth non-separable function exp(a.x) (c + b.x + x.C.x + cubic)."""
    rng = seeded_rng(f"{name}/{len(args)}/{seed}")
    lin = sum(_rat(rng, -0.6, 0.6) * x for x in args)
    poly = _rat(rng, 0.5, 1.5) + sum(_rat(rng, -1, 1) * x for x in args)
    for i, j in itertools.combinations_with_replacement(range(len(args)), 2):
        poly += _rat(rng, -0.5, 0.5) * args[i] * args[j]
    for i, j, k in itertools.combinations_with_replacement(range(len(args)), 3):
        poly += _rat(rng, -0.2, 0.2) * args[i] * args[j] * args[k]
    return sp.exp(lin) * poly


def sample_value(x: sp.Symbol, rng: random.Random) -> sp.Rational:
    if x.name == "nu":
        return _rat(rng, 0.05, 0.45)
    if x.is_integer:
        return sp.Integer(rng.randint(1, 4))
    return _rat(rng, 0.3, 1.7)


_GENERIC = sp.symbols("x0:6")


@functools.cache
def _test_parts(name: str, arity: int, seed: int) -> tuple[tuple[sp.Expr, ...], sp.Poly]:
    xs = _GENERIC[:arity]
    g = _test_function(name, xs, seed)
    (lin,) = [a.args[0] for a in sp.Mul.make_args(g) if isinstance(a, sp.exp)]
    poly = sp.Poly(sp.expand(g / sp.exp(lin)), *xs)
    return tuple(lin.coeff(x) for x in xs), poly


@functools.cache
def _test_derivative(name: str, arity: int, seed: int, orders: tuple[int, ...]) -> sp.Expr:
    """d^orders of the test function exp(a.x) P(x) of ``name`` in the generic variables x0..:
    exp(a.x) sum_{beta <= orders} prod_i binom(o_i, beta_i) a_i^(o_i - beta_i) d^beta P."""
    xs = _GENERIC[:arity]
    a, P = _test_parts(name, arity, seed)
    Q = sp.Poly(0, *xs)
    for beta in itertools.product(*(range(o + 1) for o in orders)):
        c = sp.Integer(1)
        dP = P
        for i, (o, bb) in enumerate(zip(orders, beta, strict=True)):
            c *= sp.binomial(o, bb) * a[i] ** (o - bb)
            if bb:
                dP = dP.diff((xs[i], bb))
        Q += dP * c
    return sp.exp(sum(ai * x for ai, x in zip(a, xs, strict=True))) * Q.as_expr()


def _apply_test(name: str, args: Sequence[Any], seed: int, orders: tuple[int, ...]) -> sp.Expr:
    g = _test_derivative(name, len(args), seed, orders)
    return g.xreplace(dict(zip(_GENERIC[: len(args)], args, strict=False)))


def _with_test_functions(expr: Any, seed: int) -> sp.Expr:
    """Unknown functions -> test functions; derivatives from the cached generic derivatives."""

    def is_plain_derivative(e: Any) -> bool:
        if not isinstance(e, sp.Derivative) or not isinstance(e.expr, AppliedUndef):
            return False
        args = e.expr.args
        return (
            all(isinstance(a, sp.Symbol) for a in args)
            and len(set(args)) == len(args)
            and all(v in args for v, _ in e.variable_count)
        )

    def derivative(e: sp.Derivative) -> sp.Expr:
        fn, args = e.expr, e.expr.args
        orders = [0] * len(args)
        for v, c in e.variable_count:
            orders[args.index(v)] += int(c)
        return _apply_test(type(fn).__name__, args, seed, tuple(orders))

    e = sp.sympify(expr).replace(is_plain_derivative, derivative)
    return e.replace(
        lambda x: isinstance(x, AppliedUndef),
        lambda x: _apply_test(type(x).__name__, x.args, seed, (0,) * len(x.args)),
    )


@functools.cache
def _test_numeric(name: str, arity: int, seed: int, orders: tuple[int, ...]) -> Callable:
    return sp.lambdify(_GENERIC[:arity], _test_derivative(name, arity, seed, orders), "mpmath")


Evaluator = Callable[[dict], Any]


def _compile(expr: Any, seed: int) -> Evaluator:
    """A numeric evaluator env -> value of expr, the unknown functions being test functions:
    derivatives from the cached generic derivatives, integrals by quadrature."""
    expr = sp.sympify(expr)
    if isinstance(expr, sp.Symbol):
        return lambda env: env[expr]
    if expr.is_number:
        const = mp.mpmathify(sp.N(expr, NUM_DPS + 5))
        return lambda env: const
    atoms = unknown_atoms(expr)
    dums = [sp.Dummy(f"a{i}") for i in range(len(atoms))]
    body = expr.xreplace(dict(zip(atoms, dums, strict=True)))
    names = sorted(body.free_symbols - set(dums), key=lambda x: x.name)
    f_body = sp.lambdify(names + dums, body, "mpmath")
    evals = [_atom_evaluator(x, seed) for x in atoms]
    return lambda env: f_body(*[env[v] for v in names], *[ev(env) for ev in evals])


def _atom_evaluator(atom: sp.Expr, seed: int) -> Evaluator:
    fn, orders = None, None
    if isinstance(atom, AppliedUndef):
        fn, orders = atom, (0,) * len(atom.args)
    elif isinstance(atom, sp.Derivative) and isinstance(atom.expr, AppliedUndef):
        args = atom.expr.args
        plain = all(isinstance(x, sp.Symbol) for x in args) and len(set(args)) == len(args)
        if plain and all(v in args for v, _ in atom.variable_count):
            ords = [0] * len(args)
            for v, c in atom.variable_count:
                ords[args.index(v)] += int(c)
            fn, orders = atom.expr, tuple(ords)
    if fn is not None:
        g = _test_numeric(type(fn).__name__, len(fn.args), seed, orders)
        arg_evals = [_compile(x, seed) for x in fn.args]
        return lambda env: g(*[ev(env) for ev in arg_evals])
    if isinstance(atom, sp.Integral) and len(atom.limits) == 1 and len(atom.limits[0]) == 3:
        var, lo, hi = atom.limits[0]
        inner = _compile(atom.function, seed)
        lo_ev = _compile(lo, seed)
        hi_ev = None if hi == sp.oo else _compile(hi, seed)

        def integral(env: dict) -> Any:
            a_, b_ = lo_ev(env), (mp.inf if hi_ev is None else hi_ev(env))
            method = "tanh-sinh" if b_ == mp.inf else "gauss-legendre"
            with mp.workdps(22):
                val = mp.quad(lambda x: inner({**env, var: x}), [a_, b_], method=method)
            return val

        return integral
    if isinstance(atom, sp.Subs):
        inner = _compile(atom.expr, seed)
        points = [_compile(x, seed) for x in atom.point]
        return lambda env: inner(
            {**env, **dict(zip(atom.variables, [pt(env) for pt in points], strict=True))}
        )
    # anything else: substitute the test functions symbolically
    return _compile(_with_test_functions(atom, seed).doit(), seed)


def eval_numeric(expr: Any, values: dict, seed: int) -> Any:
    """mpmath value of a (canonical) expression with test functions and symbol values."""
    env = {
        x: mp.mpf(v.p) / v.q if isinstance(v, sp.Rational) else mp.mpmathify(v)
        for x, v in values.items()
    }
    with mp.workdps(NUM_DPS):
        return _compile(expr, seed)(env)


def numeric_agree(P: Any, D: Any, factor: Any, samples: int | None = None) -> tuple[bool, float]:
    """Is P == factor * D at random points for random test functions?  (agree, worst rel.)

    Two samples; one when hereditary integrals (quadratures) are involved.
    """
    exprs = [canon(P), canon(D), sp.sympify(factor)]
    if samples is None:
        samples = 1 if any(e.has(sp.Integral) for e in exprs) else 2
    syms = sorted(set().union(*(e.free_symbols for e in exprs)), key=lambda x: x.name)
    worst = 0.0
    for k in range(samples):
        rng = seeded_rng(f"sample/{k}")
        values = {x: sample_value(x, rng) for x in syms}
        with mp.workdps(NUM_DPS):
            pv, dv, fv = (eval_numeric(e, values, k) for e in exprs)
            diff = abs(pv - fv * dv)
            scale = max(abs(pv), abs(fv * dv), mp.mpf(10) ** -30)
            worst = max(worst, float(diff / scale))
    return worst < NUM_TOL, worst
