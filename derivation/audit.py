"""Audit: every printed formula and quoted number of the paper against the rederivation.

``run_audit()`` takes the literal transcription (:mod:`pdlsym_derivation.paper`,
``printed.toml``) and the SymPy rederivation (:func:`pdlsym_derivation.pipeline.derive`) and
returns one :class:`AuditResult` per printed item.  No verdict is typed in anywhere: each status
comes from a comparison, and for a mismatch ``derived`` holds the corrected form.

How each kind is compared
-------------------------
* **operators** -- by their action on an arbitrary function ``w``: the two actions are split
  into terms (derivatives of ``w`` times coefficients) whose coefficients must agree exactly;
  second opinion: both actions evaluated at random points for a random smooth ``w`` with
  mpmath at 30 digits.
* **equations, conditions** -- up to a nonzero factor: ``lhs - rhs`` of the print must equal
  ``lambda * (lhs - rhs)`` of the derivation for one ``lambda != 0`` free of the unknown
  functions (matched term by term over the unknown-function terms; hereditary integrals are
  terms of their own).  Second opinion: random test functions for every unknown function and
  the kernel, hereditary integrals by mpmath quadrature.
* **coefficients** -- exact equality with the derived coefficient; for (2.13), the set of
  coefficient 8-tuples of the printed ansatz that solve the *derived* (2.11) is an affine space
  (a particular solution is fixed only up to homogeneous solutions) and a coefficient is judged
  on that space (a coordinate fixed on it must equal its value there; a free one together with
  the coordinates it is tied to).
* **solutions** -- by substitution into the derived equations (and, for (2.12), linear
  independence of the four basis functions).
* **Rabotnov's function** -- its Laplace transform term by term against the kernel
  ``K*(p) = 1/(1 + (tau p)^gamma)``.
* **numbers** -- recomputed from the paper's constants (see :data:`PAPER_CONSTANTS`); a printed
  number matches when the recomputed value rounds to it at the printed number of digits.

Items that nothing in the derivation determines (literature inputs, plot times, ...) are
``not-checked`` with the reason.  Public API: :func:`run_audit`, :class:`AuditResult`,
:class:`AuditInputError`, :data:`KNOWN_LABELS`, :data:`STATUSES`, :func:`to_vocab_source`.
"""

from __future__ import annotations

import functools
import itertools
import math
import random
import zlib
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import mpmath as mp
import sympy as sp
from sympy.core.function import AppliedUndef
from sympy.printing.str import StrPrinter

from . import symbols as S
from .boundary import V_SIGN, boundary_data
from .motion import equilibrium, hooke, lame, strains
from .paper import VOCAB_FUNCTIONS, VOCAB_SYMBOLS, PrintedItem, load_printed, parse_printed_expr

__all__ = [
    "PAPER_CONSTANTS",
    "KNOWN_LABELS",
    "STATUSES",
    "AuditInputError",
    "AuditResult",
    "default_inner_radius",
    "run_audit",
    "to_vocab_source",
    "validate_items",
]

STATUSES = ("match", "mismatch", "not-checked")

#: the paper's quoted inputs (SI) used to recompute the quoted numbers
PAPER_CONSTANTS: dict[str, float] = {
    "E0": 680e3,  # Pa
    "nu": 0.49,
    "h": 13.0e-3,  # m, root height = length scale
    "rho": 1060.0,  # kg/m^3
    "t0": 3600.0,  # s, characteristic time (1 h)
    "thickness": 0.229e-3,  # m, b1 - b (dimensional)
    "crest_radius": 3.9e-3,  # m, root radius at the alveolar crest
    "load_1N": 1.0,  # N
    "load_5N": 5.0,  # N
}


def default_inner_radius() -> float:
    """Dimensionless inner radius b: circular paraboloid r(z) = R sqrt(z/H) at z = H/2."""
    c = PAPER_CONSTANTS
    return c["crest_radius"] * math.sqrt(0.5) / c["h"]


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


# ============================================================================================
# Vocabulary helpers
# ============================================================================================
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


def _vocab(expr: Any) -> Any:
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


def _latex(expr: Any) -> str:
    return sp.latex(expr)


def _short(expr: Any, width: int = 60) -> str:
    text = _compact(expr)
    return text if len(text) <= width else text[: width - 1] + "…"


def _short_expr(expr: Any, width: int = 60) -> str:
    text = to_vocab_source(_nice(expr))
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


# ============================================================================================
# Zero tests and canonical forms
# ============================================================================================
def _field_element(e: sp.Expr) -> Any:
    """e as an element of QQ(symbols) if it is a rational function (fast exact arithmetic)."""
    if e.atoms(sp.Function, sp.Float) or e.has(sp.Integral, sp.Sum, sp.Derivative, sp.Subs):
        return None
    if not all(x.exp.is_Integer for x in e.atoms(sp.Pow) if x.base.free_symbols):
        return None
    syms = sorted(e.free_symbols, key=lambda x: x.name)
    try:
        K = sp.QQ.frac_field(*syms) if syms else sp.QQ
        return K, K.from_sympy(e)
    except Exception:  # noqa: BLE001 - not representable: fall back to SymPy
        return None


def _is_zero(e: Any) -> bool:
    e = sp.sympify(e)
    if e == 0:
        return True
    fe = _field_element(e)
    if fe is not None:
        return bool(fe[1] == fe[0].zero)
    e = sp.expand(e)
    if e == 0:
        return True
    try:
        if sp.cancel(sp.together(e)) == 0:
            return True
    except sp.PolynomialError:
        pass
    if e.has(sp.Integral, sp.Sum, AppliedUndef):
        return False
    return bool(sp.simplify(e) == 0)


def _nice(e: Any) -> Any:
    """A readable normal form (factored numerator / denominator)."""
    e = sp.sympify(e)
    fe = _field_element(e)
    if fe is not None:
        K, el = fe
        if K is sp.QQ:
            return K.to_sympy(el)
        return sp.factor(el.numer.as_expr()) / sp.factor(el.denom.as_expr())
    try:
        return sp.factor(sp.cancel(sp.together(e)))
    except sp.PolynomialError:
        return sp.simplify(e)


def _sort_derivative(d: sp.Derivative) -> sp.Expr:
    counts: dict[sp.Symbol, int] = {}
    for v, c in d.variable_count:
        counts[v] = counts.get(v, 0) + int(c)
    order = sorted(counts, key=sp.default_sort_key)
    return sp.Derivative(d.expr, *[(v, counts[v]) for v in order])


def _split_integral(integral: sp.Integral) -> sp.Expr:
    """Integral of a sum -> sum of integrals; factors free of the dummy moved outside."""
    dummies = {lim[0] for lim in integral.limits}
    out = sp.Integer(0)
    for term in sp.Add.make_args(sp.expand(integral.function)):
        inside, outside = [], []
        for fac in sp.Mul.make_args(term):
            (inside if fac.free_symbols & dummies else outside).append(fac)
        out += sp.Mul(*outside) * sp.Integral(sp.Mul(*inside), *integral.limits)
    return out


def _canon(expr: Any) -> sp.Expr:
    """Derivatives evaluated (mixed partials in one order), integrals split; expanded."""
    e = sp.sympify(expr).doit(integrals=False, sums=False)
    e = e.replace(lambda x: isinstance(x, sp.Derivative), _sort_derivative)
    e = sp.expand(e)
    e = e.replace(lambda x: isinstance(x, sp.Integral), _split_integral)
    return sp.expand(e)


_UNKNOWN_TYPES = (sp.Integral, sp.Derivative, sp.Subs, AppliedUndef)


def _unknown_atoms(expr: Any) -> list[sp.Expr]:
    """Maximal sub-expressions that carry an unknown function (or the kernel K)."""
    out: list[sp.Expr] = []

    def walk(e: Any) -> None:
        if isinstance(e, _UNKNOWN_TYPES) and e.has(AppliedUndef):
            if e not in out:
                out.append(e)
            return
        for a in e.args:
            walk(a)

    walk(sp.sympify(expr))
    return out


def _terms(expr: sp.Expr, amap: dict) -> dict[sp.Expr, sp.Expr]:
    """expr (atoms replaced by dummies) -> {monomial in dummies: coefficient}."""
    dummies = tuple(amap.values())
    e = sp.expand(sp.sympify(expr).xreplace(amap))
    out: dict[sp.Expr, sp.Expr] = {}
    for term in sp.Add.make_args(e):
        if term == 0:
            continue
        coeff, mono = term.as_independent(*dummies, as_Add=False) if dummies else (term, 1)
        mono = sp.sympify(mono)
        out[mono] = out.get(mono, 0) + coeff
    return {m: c for m, c in out.items() if not _is_zero(c)}


@dataclass
class _Cmp:
    ok: bool
    factor: sp.Expr
    diffs: list[tuple[sp.Expr, sp.Expr, sp.Expr]]  # (term, printed coeff, derived coeff)


def _compare(P: Any, D: Any, *, free_factor: bool, designated: Sequence[sp.Symbol] = ()) -> _Cmp:
    """Compare P with factor * D term by term over the unknown-function terms."""
    Pc, Dc = _canon(P), _canon(D)
    atoms = _unknown_atoms(Pc)
    atoms += [a for a in _unknown_atoms(Dc) if a not in atoms]
    atoms += [x for x in designated if x not in atoms]
    amap = {a: sp.Dummy(f"A{i}") for i, a in enumerate(atoms)}
    inv = {v: k for k, v in amap.items()}
    Pt, Dt = _terms(Pc, amap), _terms(Dc, amap)
    keys = sorted(set(Pt) | set(Dt), key=lambda m: sp.default_sort_key(m.xreplace(inv)))
    factor: sp.Expr = sp.Integer(1)
    if free_factor:
        classes: list[list[Any]] = []  # [ratio, count]
        for m in keys:
            if m in Pt and m in Dt:
                q = _nice(Pt[m] / Dt[m])
                for cl in classes:
                    if _is_zero(cl[0] - q):
                        cl[1] += 1
                        break
                else:
                    classes.append([q, 1])
        if classes:
            best = max(c[1] for c in classes)
            factor = _nice(next(c[0] for c in classes if c[1] == best))
    diffs = []
    for m in keys:
        pc, dc = Pt.get(m, sp.Integer(0)), factor * Dt.get(m, sp.Integer(0))
        if not _is_zero(pc - dc):
            diffs.append((m.xreplace(inv), pc, dc))
    ok = not diffs and not _is_zero(factor) and not factor.has(AppliedUndef)
    return _Cmp(ok, factor, diffs)


def _describe_diffs(diffs: list[tuple[sp.Expr, sp.Expr, sp.Expr]], limit: int = 3) -> str:
    only_p = [d for d in diffs if _is_zero(d[2])]
    only_d = [d for d in diffs if _is_zero(d[1])]
    both = [d for d in diffs if d not in only_p and d not in only_d]
    parts = []
    for d in both[:limit]:
        parts.append(
            f"coefficient of {_short(d[0], 40)}: printed {_short_expr(d[1])}, derived {_short_expr(d[2])}"
        )
    if only_p:
        names = ", ".join(_short(d[0], 45) for d in only_p[:limit])
        parts.append(
            f"only in print: {names}"
            + (f" (+{len(only_p) - limit})" if len(only_p) > limit else "")
        )
    if only_d:
        names = ", ".join(_short(d[0], 45) for d in only_d[:limit])
        parts.append(
            f"only in derivation: {names}"
            + (f" (+{len(only_d) - limit})" if len(only_d) > limit else "")
        )
    if len(both) > limit:
        parts.append(f"(+{len(both) - limit} more differing coefficients)")
    return "; ".join(parts)


# ============================================================================================
# Numeric second opinion
# ============================================================================================
_NUM_DPS = 30
_NUM_TOL = 1e-15  # relative residual below which the numeric opinion says 'equal'


def _rng(tag: str) -> random.Random:
    return random.Random(zlib.crc32(tag.encode()))


def _rat(rng: random.Random, lo: float, hi: float) -> sp.Rational:
    return sp.Rational(rng.randint(round(lo * 1000), round(hi * 1000)), 1000)


def _test_function(name: str, args: Sequence[Any], seed: int) -> sp.Expr:
    """A random smooth non-separable function exp(a.x) (c + b.x + x.C.x + cubic)."""
    rng = _rng(f"{name}/{len(args)}/{seed}")
    lin = sum(_rat(rng, -0.6, 0.6) * x for x in args)
    poly = _rat(rng, 0.5, 1.5) + sum(_rat(rng, -1, 1) * x for x in args)
    for i, j in itertools.combinations_with_replacement(range(len(args)), 2):
        poly += _rat(rng, -0.5, 0.5) * args[i] * args[j]
    for i, j, k in itertools.combinations_with_replacement(range(len(args)), 3):
        poly += _rat(rng, -0.2, 0.2) * args[i] * args[j] * args[k]
    return sp.exp(lin) * poly


def _sample_value(x: sp.Symbol, rng: random.Random) -> sp.Rational:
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
        const = mp.mpmathify(sp.N(expr, _NUM_DPS + 5))
        return lambda env: const
    atoms = _unknown_atoms(expr)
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


def _eval_numeric(expr: Any, values: dict, seed: int) -> Any:
    """mpmath value of a (canonical) expression with test functions and symbol values."""
    env = {
        x: mp.mpf(v.p) / v.q if isinstance(v, sp.Rational) else mp.mpmathify(v)
        for x, v in values.items()
    }
    with mp.workdps(_NUM_DPS):
        return _compile(expr, seed)(env)


def _numeric_agree(P: Any, D: Any, factor: Any, samples: int | None = None) -> tuple[bool, float]:
    """Is P == factor * D at random points for random test functions?  (agree, worst rel.)

    Two samples; one when hereditary integrals (quadratures) are involved.
    """
    exprs = [_canon(P), _canon(D), sp.sympify(factor)]
    if samples is None:
        samples = 1 if any(e.has(sp.Integral) for e in exprs) else 2
    syms = sorted(set().union(*(e.free_symbols for e in exprs)), key=lambda x: x.name)
    worst = 0.0
    for k in range(samples):
        rng = _rng(f"sample/{k}")
        values = {x: _sample_value(x, rng) for x in syms}
        with mp.workdps(_NUM_DPS):
            pv, dv, fv = (_eval_numeric(e, values, k) for e in exprs)
            diff = abs(pv - fv * dv)
            scale = max(abs(pv), abs(fv * dv), mp.mpf(10) ** -30)
            worst = max(worst, float(diff / scale))
    return worst < _NUM_TOL, worst


# ============================================================================================
# Repairs: notational slips tried on a mismatching print to say what the difference is
# ============================================================================================
def _fix_integrand(e: Any) -> Any:
    """Hereditary integrals over s whose integrand is evaluated at t: evaluate it at s."""

    def fix(integral: sp.Integral) -> sp.Expr:
        var = integral.limits[0][0]
        g = integral.function.replace(
            lambda x: isinstance(x, AppliedUndef) and x.func != K,
            lambda x: x.func(*[a.xreplace({t: var}) for a in x.args]),
        )
        return sp.Integral(g, *integral.limits)

    return e.replace(lambda x: isinstance(x, sp.Integral) and x.limits[0][0] == s, fix)


def _fix_r_for_r0(e: Any) -> Any:
    return e.xreplace({r: r0}) if e.has(r0) else e


def _fix_dimensional_point(e: Any) -> Any:
    """u_r(r, phi, t) in a dimensionless relation: the dimensional field at r0 = h r, t0 t."""
    if e.has(r0):
        return e
    return e.replace(
        lambda x: isinstance(x, AppliedUndef) and x.func in (VF["u_r"], VF["u_phi"]),
        lambda x: x.func(h * x.args[0], x.args[1], t0 * x.args[2]),
    )


_REPAIRS: tuple[tuple[str, Callable[[Any], Any]], ...] = (
    ("integrand evaluated at the dummy s (printed: at t)", _fix_integrand),
    ("r written for the dimensional r0", _fix_r_for_r0),
    ("dimensional u_r, u_phi evaluated at (h r, phi, t0 t)", _fix_dimensional_point),
)


# ============================================================================================
# Results
# ============================================================================================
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
            f"{_latex(lhs)} = {_latex(rhs)}",
        )
    if isinstance(form, float):
        return f"{form:.6g}", _latex(sp.Float(form, 6))
    return to_vocab_source(form), _latex(form)


def _lhs_latex(item: PrintedItem) -> str | None:
    """The printed name of an operator / coefficient / solution, from its label."""
    name = item.label.partition(":")[2]
    if item.kind in ("operator", "coefficient") and len(name) == 3:
        return f"{name[0]}_{{{name[1:]}}}" + (r"\,w" if item.kind == "operator" else "")
    if item.kind == "solution" and len(name) == 3:
        return rf"{name[0]}_{{{name[1:]}}}^{{\star}}(r,p)"
    return None


def _result(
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


def _residual(item: PrintedItem) -> sp.Expr:
    return item.lhs - item.rhs if item.lhs is not None else item.expr


# ============================================================================================
# Derived references (in the printed vocabulary)
# ============================================================================================
def _hereditary(fn: Any, args: Sequence[Any]) -> sp.Expr:
    """H[w] = w - int_0^t K(t - s) w(s) ds of the paper's (2.1), with the dummy s."""
    later = [a.xreplace({t: s}) for a in args]
    return fn(*args) - sp.Integral(K(t - s) * fn(*later), (s, 0, t))


def _to_lame(expr: Any) -> Any:
    """E0, nu -> Lame lambda, mu (inverse of the relations below (2.1))."""
    return expr.xreplace({E0: mu * (3 * lam + 2 * mu) / (lam + mu), nu: lam / (2 * (lam + mu))})


def _collect_over(expr: Any, atoms_of: Callable[[Any], list], simplify: Callable) -> sp.Expr:
    atoms = atoms_of(expr)
    amap = {a: sp.Dummy(f"B{i}") for i, a in enumerate(atoms)}
    inv = {v: k for k, v in amap.items()}
    return sp.Add(*[simplify(c) * m.xreplace(inv) for m, c in _terms(expr, amap).items()])


def _in_lame(expr: Any) -> sp.Expr:
    return _collect_over(expr, _unknown_atoms, lambda c: sp.factor(sp.simplify(_to_lame(c))))


def _replace_brackets(expr: Any, mapping: dict) -> Any:
    """Opaque H[u] functions -> the bracket u - int K u (unevaluated derivatives kept)."""
    for fn, (target, argmap) in mapping.items():
        expr = expr.replace(fn, lambda *a, _t=target, _m=argmap: _hereditary(_t, _m(a)))
    return expr


def _scale_display(expr: Any, factor: Any) -> Any:
    if factor == 1:
        return expr
    return _collect_over(expr, _unknown_atoms, lambda c: _nice(c * factor))


class _References:
    """The derivation's forms of every printed item, in the printed vocabulary."""

    def __init__(self, d: Any):
        self.d = d
        self.plane = d.spec.plane
        self._cache: dict[str, Any] = {}

    def cached(self, key: str, fn: Callable[[], Any]) -> Any:
        if key not in self._cache:
            self._cache[key] = fn()
        return self._cache[key]

    # ---- (2.1)-(2.3), dimensional ---------------------------------------------------------
    def lame_check(self) -> None:
        lm = [sp.simplify(_to_lame(x)) for x in lame(self.plane)]
        if self.plane == "strain" and (lm[0] != lam or lm[1] != mu):  # pragma: no cover
            raise AssertionError(f"Lame inversion failed: {lm}")

    def constitutive(self, comp: str) -> tuple[sp.Expr, sp.Expr]:
        def build() -> dict:
            self.lame_check()
            He = {k: sp.Symbol(f"_He_{k}") for k in ("rr", "pp", "rp")}
            sig = hooke(He, self.plane)
            out = {}
            for key in ("rr", "pp", "rp"):
                rhs = sum(
                    sp.factor(sp.simplify(_to_lame(sp.expand(sig[key]).coeff(He[k]))))
                    * _hereditary(VF[f"e_{k}"], (r0, phi, t))
                    for k in He
                )
                out[key] = (VF[f"sigma_{key}"](r0, phi, t), rhs)
            return out

        return self.cached("constitutive", build)[comp]

    def lame_params(self, which: str) -> tuple[sp.Expr, sp.Expr]:
        la, m = (_vocab(x) for x in lame(self.plane))
        return (lam, la) if which == "lam" else (mu, m)

    def strain(self, comp: str) -> tuple[sp.Expr, sp.Expr]:
        e = strains(VF["u_r"](r0, phi, t), VF["u_phi"](r0, phi, t), r0)
        return VF[f"e_{comp}"](r0, phi, t), _vocab(e[comp])

    def motion_dimensional(self, i: int) -> tuple[sp.Expr, sp.Expr]:
        sig = {k: VF[f"sigma_{k}"](r0, phi, t) for k in ("rr", "pp", "rp")}
        lhs = _vocab(equilibrium(sig, r0)[i])
        target = VF["u_r"] if i == 0 else VF["u_phi"]
        return lhs, rho * sp.Derivative(target(r0, phi, t), (t, 2))

    def motion_hereditary(self, i: int) -> tuple[sp.Expr, sp.Expr]:
        def build() -> list:
            Hr, Hp = sp.Function("Hu_r"), sp.Function("Hu_phi")
            sig = hooke(strains(Hr(r0, phi, t), Hp(r0, phi, t), r0), self.plane)
            eqs = [sp.expand(_vocab(x)) for x in equilibrium(sig, r0)]
            out = []
            for k, eq in enumerate(eqs):
                lhs = _in_lame(eq)
                lhs = _replace_brackets(
                    lhs, {Hr: (VF["u_r"], lambda a: a), Hp: (VF["u_phi"], lambda a: a)}
                )
                target = VF["u_r"] if k == 0 else VF["u_phi"]
                out.append((lhs, rho * sp.Derivative(target(r0, phi, t), (t, 2))))
            return out

        return self.cached("pre2.4", build)[i]

    # ---- (2.4)-(2.6) ---------------------------------------------------------------------
    def operator(self, family: str, i: int, j: int) -> sp.Expr:
        if family == "a":
            return _vocab(self.d.motion.a[i][j](w(r, phi)))
        if family == "A":
            return _vocab(self.d.separated.A[i][j](w(r)))
        return _vocab(self.d.hierarchy.C[i][j](w(r)))

    def motion_dimensionless(self, i: int) -> tuple[sp.Expr, sp.Expr]:
        Hu, Hv = sp.Function("Hu"), sp.Function("Hv")
        a = self.d.motion.a
        lhs = a[i][0](Hu(r, phi, t)) + a[i][1](Hv(r, phi, t))
        lhs = _replace_brackets(
            _vocab(lhs), {Hu: (VF["u"], lambda x: x), Hv: (VF["v"], lambda x: x)}
        )
        target = VF["u"] if i == 0 else VF["v"]
        return lhs, _vocab(self.d.motion.inertia) * sp.Derivative(target(r, phi, t), (t, 2))

    def separated(self, i: int) -> tuple[sp.Expr, sp.Expr]:
        Hu, Hv = sp.Function("Hu1"), sp.Function("Hv1")
        A = self.d.separated.A
        lhs = A[i][0](Hu(r, t)) + A[i][1](Hv(r, t))
        lhs = _replace_brackets(
            _vocab(lhs), {Hu: (VF["u1"], lambda x: x), Hv: (VF["v1"], lambda x: x)}
        )
        target = VF["u1"] if i == 0 else VF["v1"]
        return lhs, _vocab(self.d.separated.inertia) * sp.Derivative(target(r, t), (t, 2))

    def scaling(self, which: str) -> tuple[sp.Expr, sp.Expr]:
        # motion.py: r0 = h r, t_dim = t0 t, u_r = h u, u_phi = h v
        if which == "r":
            return r, r0 / h
        fn, dim = (VF["u"], VF["u_r"]) if which == "u" else (VF["v"], VF["u_phi"])
        return fn(r, phi, t), dim(h * r, phi, t0 * t) / h

    def eps_definition(self) -> tuple[sp.Expr, sp.Expr]:
        return eps, _vocab(self.d.motion.eps_definition)

    def separation(self, which: str) -> tuple[sp.Expr, sp.Expr]:
        n = self.d.separated.harmonic
        if which == "u":
            return VF["u"](r, phi, t), VF["u1"](r, t) * sp.cos(n * phi)
        return VF["v"](r, phi, t), VF["v1"](r, t) * sp.sin(n * phi)

    # ---- (2.7)-(2.11) --------------------------------------------------------------------
    def initial_condition(self, row: int, derivative: bool) -> tuple[sp.Expr, sp.Expr]:
        """x(r,0) and x_t(r,0) read off the derived (2.8): B_i0 = -c (p x(0) + x_t(0))."""
        B = self.d.laplace.B[row]
        c = sp.expand(B[1]).coeff(S.p, 2)  # inertia factor in front of p^2 U
        free = sp.expand(B[0])
        fn = VF["u1"] if row == 0 else VF["v1"]
        if derivative:
            return sp.Subs(sp.Derivative(fn(r, t), t), t, 0), _vocab(_nice(-free.coeff(S.p, 0) / c))
        return fn(r, 0), _vocab(_nice(-free.coeff(S.p, 1) / c))

    def laplace_equation(self, row: int) -> tuple[sp.Expr, sp.Expr]:
        """(2.8) as B_i0 + (B_i1 + B_i2 d + B_i3 d^2) X + (B_i4 + B_i5 d) Y (the derived
        equation itself if that normalised form does not reproduce it)."""
        B = {k: sp.factor(_vocab(v)) for k, v in self.d.laplace.B[row].items()}
        own, other = (VF["U"](r), VF["V"](r)) if row == 0 else (VF["V"](r), VF["U"](r))
        lhs = (
            B[0]
            + B[1] * own
            + B[2] * sp.Derivative(own, r)
            + B[3] * sp.Derivative(own, (r, 2))
            + B[4] * other
            + B[5] * sp.Derivative(other, r)
        )
        eq = _vocab(self.d.laplace.equations[row])
        if not _is_zero(sp.expand(lhs.doit() - eq)):  # pragma: no cover - pipeline invariant
            lhs = eq
        return lhs, sp.Integer(0)

    def laplace_coefficient(self, row: int, k: int) -> sp.Expr:
        return _vocab(self.d.laplace.B[row][k])

    def series(self, which: str) -> tuple[sp.Expr, sp.Expr]:
        idx = 0 if which == "u" else 1
        unknowns = self.d.hierarchy.unknowns
        total = sum(eps ** (k) * unknowns[k][idx](r) for k in range(len(unknowns)))
        return (VF["U"] if idx == 0 else VF["V"])(r), total

    def hierarchy(self, order: int, row: int) -> tuple[sp.Expr, sp.Expr]:
        return _vocab(self.d.hierarchy.equations[order][row]), sp.Integer(0)

    def f_definition(self) -> tuple[sp.Expr, sp.Expr]:
        # laplace.py: H[w] = w - K*w transforms to (1 - K*) W = -f W
        return f_, Kstar - 1

    def kstar_definition(self) -> tuple[sp.Expr, sp.Expr]:
        return Kstar, sp.Integral(K(t) * sp.exp(-p * t), (t, 0, sp.oo))

    # ---- (2.12)-(2.13) -------------------------------------------------------------------
    def general(self) -> tuple[sp.Expr, sp.Expr]:
        return tuple(_vocab(x) for x in self.d.general)  # type: ignore[return-value]

    def initial_displacement(self) -> tuple[sp.Expr, sp.Expr]:
        sub = {S.c(0, k): S.pconst(k) for k in range(1, 5)}
        return tuple(_vocab(x.subs(sub)) for x in self.d.general)  # type: ignore[return-value]

    def hierarchy_substituted(
        self, order: int, X: tuple[Any, Any], values: dict | None = None
    ) -> list[sp.Expr]:
        """Residuals of the derived (2.10) (order 0) or (2.11) (order 1) for (u0k, v0k) = X.

        ``values`` (symbol -> number, r excluded) are substituted before differentiating.
        """
        (U1, V1), (U2, V2) = self.d.hierarchy.unknowns[:2]
        if order == 0:
            sub = {U1(r): X[0], V1(r): X[1]}
        else:
            g, i = self.general(), self.initial_displacement()
            sub = {U1(r): g[0], V1(r): g[1], VF["u2"](r): i[0], VF["v2"](r): i[1]}
            sub.update({U2(r): X[0], V2(r): X[1]})
        eqs = [_vocab(e) for e in self.d.hierarchy.equations[order]]
        if values:
            sub = {k: sp.sympify(v).xreplace(values) for k, v in sub.items()}
            eqs = [e.xreplace(values) for e in eqs]
        return [sp.expand(e.subs(sub).doit()) for e in eqs]


# ============================================================================================
# Checkers
# ============================================================================================
class _Context:
    def __init__(self, d: Any, items: Sequence[PrintedItem]):
        self.d = d
        self.refs = _references(d)
        self.items = {it.label: it for it in items}


_REFS: dict[int, tuple[Any, _References]] = {}


def _references(d: Any) -> _References:
    key = id(d)
    if key not in _REFS or _REFS[key][0] is not d:
        _REFS[key] = (d, _References(d))
    return _REFS[key][1]


def _numeric_note(agree: bool, worst: float, expect: bool) -> str | None:
    """None if the numeric opinion agrees with the symbolic one, else a reason."""
    if agree == expect:
        return None
    return f"symbolic and numeric comparisons disagree (numeric relative residual {worst:.1e})"


def _check_expression_like(
    item: PrintedItem,
    derived: Any,
    *,
    free_factor: bool,
    form: Any,
    what: str,
    designated: Sequence[sp.Symbol] = (),
    numeric: Callable[[], tuple[bool, float]] | None = None,
    display_scale: Callable[[sp.Expr], Any] | None = None,
) -> AuditResult:
    """Shared body of the operator / coefficient / equation comparisons."""
    P = _residual(item)
    cmp = _compare(P, derived, free_factor=free_factor, designated=designated)
    if numeric is None:
        agree, worst = _numeric_agree(P, derived, cmp.factor)
    else:
        agree, worst = numeric()
    if display_scale is not None:
        form = display_scale(cmp.factor)
    disagreement = _numeric_note(agree, worst, cmp.ok)
    if disagreement:
        return _result(item, "not-checked", disagreement, form)
    if cmp.ok:
        note = f"{what} agree"
        if free_factor and cmp.factor != 1:
            note += f" up to the nonzero factor {_short(cmp.factor)}"
        return _result(item, "match", note, form)
    # mismatch: say what differs, after the notational repairs that help most
    best: tuple[int, tuple[str, ...], _Cmp] = (len(cmp.diffs), (), cmp)
    for k in range(1, len(_REPAIRS) + 1):
        for combo in itertools.combinations(_REPAIRS, k):
            Q = P
            for _, fn in combo:
                Q = fn(Q)
            if Q == P:
                continue
            c2 = _compare(Q, derived, free_factor=free_factor, designated=designated)
            score = 0 if c2.ok else len(c2.diffs)
            if score < best[0]:
                best = (score, tuple(name for name, _ in combo), c2)
    score, names, c2 = best
    if score == 0:
        note = "notational slip only: agrees once " + " and ".join(names)
    elif not names and [d[0] for d in c2.diffs] == [sp.Integer(1)] and not _is_zero(c2.diffs[0][2]):
        # a plain coefficient: say by which factor it is off
        ratio = _nice(c2.diffs[0][1] / c2.diffs[0][2])
        note = f"printed/derived = {_short_expr(ratio, 120)}"
    else:
        note = ("after " + " and ".join(names) + ": " if names else "") + _describe_diffs(c2.diffs)
    return _result(item, "mismatch", note, form)


def _check_operator(ctx: _Context, item: PrintedItem, family: str, i: int, j: int) -> AuditResult:
    D = ctx.refs.operator(family, i, j)
    return _check_expression_like(
        item, D, free_factor=False, form=D, what="actions on an arbitrary w"
    )


def _check_coefficient(ctx: _Context, item: PrintedItem, D: sp.Expr) -> AuditResult:
    return _check_expression_like(item, D, free_factor=False, form=_nice(D), what="coefficients")


def _check_equation(
    ctx: _Context,
    item: PrintedItem,
    ref: tuple[sp.Expr, sp.Expr],
    *,
    numeric: Callable[[], tuple[bool, float]] | None = None,
) -> AuditResult:
    lhs, rhs = ref
    designated = [x for x in (item.lhs, lhs) if isinstance(x, sp.Symbol)]

    def scaled(factor: sp.Expr) -> tuple[Any, Any]:
        return _scale_display(lhs, factor), _scale_display(rhs, factor)

    return _check_expression_like(
        item,
        lhs - rhs,
        free_factor=True,
        form=ref,
        what="equations",
        designated=designated,
        numeric=numeric,
        display_scale=scaled,
    )


# ---- (2.8): f and K* --------------------------------------------------------------------
def _numeric_f(item: PrintedItem) -> tuple[bool, float]:
    """Convolution theorem with a test kernel: -L[w - K*w]/L[w] against the printed f."""
    T = sp.Symbol("T", positive=True)
    P = sp.Symbol("P", positive=True)
    worst = 0.0
    for a, c in ((2, 3), (sp.Rational(1, 2), sp.Rational(7, 3))):
        kern, wt = sp.exp(-a * T), sp.exp(-c * T)
        conv = sp.integrate(kern.subs(T, T - s) * wt.subs(T, s), (s, 0, T))
        Hw = sp.laplace_transform(wt - conv, T, P, noconds=True)
        W = sp.laplace_transform(wt, T, P, noconds=True)
        kst = sp.laplace_transform(kern, T, P, noconds=True)
        f_derived = -Hw / W
        f_printed = item.rhs.subs(Kstar, kst.subs(P, p)) if item.lhs == f_ else None
        if f_printed is None:
            return False, float("inf")
        for pv in (sp.Rational(3, 2), sp.Rational(17, 5)):
            dv = sp.N(f_derived.subs(P, pv), _NUM_DPS)
            pv_ = sp.N(f_printed.subs(p, pv), _NUM_DPS)
            worst = max(worst, abs(complex(dv - pv_)) / max(abs(complex(dv)), 1e-30))
    return worst < _NUM_TOL, worst


def _numeric_kstar(item: PrintedItem) -> tuple[bool, float]:
    """The printed integral against SymPy's Laplace transform, for test kernels."""
    T = sp.Symbol("T", positive=True)
    worst = 0.0
    for a, c in ((2, 1), (sp.Rational(1, 3), sp.Rational(5, 2))):
        kern = sp.exp(-a * T) * (1 + c * T)
        for pv in (sp.Rational(3, 2), sp.Rational(17, 5)):
            ref = sp.N(1 / (pv + a) + c / (pv + a) ** 2, _NUM_DPS)  # standard transform pair
            expr = item.rhs.replace(K, lambda x, _k=kern: _k.subs(T, x)).subs(p, pv)
            if expr.has(AppliedUndef):
                return False, float("inf")
            val = _eval_numeric(expr, {}, 0)
            worst = max(worst, float(abs(val - mp.mpf(sp.N(ref, _NUM_DPS))) / abs(complex(ref))))
    return worst < _NUM_TOL, worst


# ---- (2.12), (2.13): solutions and coefficients -----------------------------------------------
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
            if not _is_zero(e):
                return False
            continue
        if not all(_is_zero(c) for c in parts.values()):
            return False
    return True


def _numeric_solution_residual(refs: _References, order: int, X: tuple[Any, Any]) -> float:
    """Worst |residual| / (largest term) of the substitution at random points (30 digits)."""
    syms = set().union(*(sp.sympify(x).free_symbols for x in X))
    syms |= {nu, p, f_, *_C0, *(VS[f"p0{k}"] for k in range(1, 5))}
    syms = sorted(syms - {r}, key=lambda x: x.name)
    worst = 0.0
    for k in range(2):
        rng = _rng(f"solution/{k}")
        values = {x: _sample_value(x, rng) for x in syms}
        for e in refs.hierarchy_substituted(order, X, values):
            for rv in (sp.Rational(5, 7), sp.Rational(13, 8)):
                terms = [sp.N(a.xreplace({r: rv}), _NUM_DPS) for a in sp.Add.make_args(e)]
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
_COEFF_INDEX = {"13": 0, "23": 1, "33": 2, "43": 3}


class _Space213:
    """Coefficient 8-tuples (b13, b23, b33, b43, f13, f23, f33, f43) of the printed ansatz
    (2.13) that solve the derived (2.11): particular solution + homogeneous part."""

    def __init__(self, refs: _References):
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
            _vocab(coeffs[comp].get(k, sp.Integer(0))) for comp in ("u", "v") for k in keys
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
                if deps == {pp} and not _is_zero(a):
                    pars[pp] = _nice((v - self.values[k].subs(pp, 0)) / a)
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
        if not all(_is_zero(self.values[k].subs(pars) - v) for k, v in given.items()):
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
        return tuple(_nice(v.subs(sub)) for v in self.values)


def _space(ctx: _Context) -> _Space213:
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
            out[where[(m, j)]] = _nice(c)
    return out


def _check_solution(ctx: _Context, item: PrintedItem, order: int, comp: int) -> AuditResult:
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
                _is_zero(space.values[g].subs(pars) - v) for g, v in given.items()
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
            given[k] if k in given and _is_zero(pt[k] - given[k]) else pt[k] for k in range(8)
        )
        form = _Space213.ansatz(pt[:4], pt[4:])[comp]
        what = "(2.11) with u01, v01 = (2.12) and u2, v2 = (2.12) with c0k -> p0k"

    if joint:
        status = "match"
    elif other is None:
        status = "match" if alone else "mismatch"
    else:  # the pair fails: the entry is right if it works alone and its partner does not
        status = "match" if alone and not other_alone else "mismatch"

    # numeric second opinion on the substitutions that decided
    checks = []
    if other is not None:
        checks.append(pair(mine, other, comp))
    if order == 0:
        checks.append(pair(mine, refs.general()[1 - comp], comp))
    for X in checks:
        worst = _numeric_solution_residual(refs, order, X)
        if residual_zero(X) != (worst < 1e-18):
            return _result(
                item,
                "not-checked",
                f"symbolic and numeric substitution disagree ({worst:.1e})",
                form,
            )

    if status == "match":
        if joint:
            note = f"the printed pair substituted into the derived {what} solves it"
        else:
            note = (
                f"solves the derived {what} with the derived partner; the printed partner "
                f"{partner_label} does not"
            )
        if order == 0:
            note += "; the four basis functions are independent"
        return _result(item, "match", note, form)

    if order == 0:
        X = pair(mine, refs.general()[1 - comp], comp)
        res = refs.hierarchy_substituted(0, X)
        bad = [c for c in _C0 if not _residual_zero([sp.expand(e).coeff(c) for e in res])]
        if bad:
            note = f"not a solution of the derived {what} (with the derived partner): " + "; ".join(
                f"the {c} term {_short(sp.factor(sp.expand(mine).coeff(c)), 40)} fails" for c in bad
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
                if not (val.free_symbols & set(space.params)) and not _is_zero(val - v):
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
    return _result(item, "mismatch", note, form)


def _formula_in(item: PrintedItem, other: PrintedItem) -> Callable[[Any], Any] | None:
    """If item's printed expression contains other's printed expression (as text), item as a
    function of that sub-expression."""
    raw, sub = item.raw_expr, other.raw_expr
    if not raw or not sub or sub not in raw or other.expr is None:
        return None
    try:
        if parse_printed_expr(raw) != item.expr or parse_printed_expr(sub) != other.expr:
            return None
        from .paper import VOCAB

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
    k = _COEFF_INDEX.get(label[6:])
    return None if k is None else 4 * (label[5] == "f") + k


def _check_coefficient_213(ctx: _Context, item: PrintedItem, comp: int, k: int) -> AuditResult:
    space = _space(ctx)
    j = 4 * comp + k
    letter = "b" if comp == 0 else "f"
    name = f"{letter}{('13', '23', '33', '43')[k]}"
    P = item.expr
    group = space.group(j)
    if len(group) == 1:
        D = space.values[j]
        res = _check_coefficient(ctx, item, D)
        note = "fixed on the solution space of the derived (2.11); " + res.note
        # diagnose a dependence on another printed coefficient (f23 is printed in terms of b23)
        if res.status == "mismatch":
            for other_label, oitem in ctx.items.items():
                oj = _coord(other_label)
                if oj is None or oj == j:
                    continue
                formula = _formula_in(item, oitem)
                if formula is not None and _is_zero(formula(space.values[oj]) - D):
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
        _is_zero(space.values[g].subs(pars) - v) for g, v in given.items()
    )
    pt = space.point(given)
    form = P if _is_zero(pt[j] - P) else pt[j]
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
        if not _is_zero(space.derived_point[j] - P):
            note += " (the derivation's orthogonality convention gives another value)"
        return _result(item, "match", note, form)
    alone = space.solve_params({j: P}) is not None
    note = (
        f"{name} with the printed {partners} is not a particular solution of the derived (2.11)"
        + ("; each alone is admissible (free along the homogeneous solution)" if alone else "")
    )
    return _result(item, "mismatch", note, form)


# ---- (2.14) and (2.7): conditions --------------------------------------------------------------
def _rigid_conditions(d: Any) -> list[tuple[sp.Expr, sp.Expr]]:
    """The derivation's boundary data at t = 0: u1(b) = u0, v1(b) = V_SIGN u0, zero at b1."""
    data = [x * u0 for x in boundary_data(d.spec.boundary)]
    u1_, v1_ = VF["u1"], VF["v1"]
    return [
        (u1_(b, 0), data[0]),
        (v1_(b, 0), data[1]),
        (u1_(b1, 0), data[2]),
        (v1_(b1, 0), data[3]),
    ]


def _check_boundary(ctx: _Context, item: PrintedItem) -> AuditResult:
    labels = sorted(
        (
            lab
            for lab, it in ctx.items.items()
            if lab.startswith("2.14:") and it.kind == "condition"
        ),
    )
    derived = _rigid_conditions(ctx.d)

    def build() -> dict:
        printed = [ctx.items[lab] for lab in labels]
        cost = [[None] * len(derived) for _ in printed]
        cmps = {}
        for i, it in enumerate(printed):
            for j, (lhs, rhs) in enumerate(derived):
                c = _compare(it.lhs - it.rhs, lhs - rhs, free_factor=True)
                cmps[(i, j)] = c
                cost[i][j] = 0 if c.ok else len(c.diffs)
        best = None
        for perm in itertools.permutations(range(len(derived)), min(len(printed), len(derived))):
            total = sum(cost[i][j] for i, j in enumerate(perm))
            if best is None or total < best[0]:
                best = (total, perm)
        return {"labels": labels, "perm": best[1] if best else (), "cmps": cmps}

    key = "boundary/" + "|".join(
        f"{lab}:{sp.srepr(ctx.items[lab].lhs)}={sp.srepr(ctx.items[lab].rhs)}" for lab in labels
    )
    table = ctx.refs.cached(key, build)
    i = table["labels"].index(item.label)
    if i >= len(table["perm"]):
        return _result(item, "mismatch", "more printed boundary conditions than derived ones")
    j = table["perm"][i]
    lhs, rhs = derived[j]
    cmp = table["cmps"][(i, j)]
    agree, worst = _numeric_agree(item.lhs - item.rhs, lhs - rhs, cmp.factor)
    form = (lhs, rhs)
    sign = "-" if V_SIGN[ctx.d.spec.boundary] < 0 else "+"
    base = (
        f"boundary '{ctx.d.spec.boundary}': u_r(b) = u0 cos(phi), u_phi(b) = {sign}u0 sin(phi), "
        "u_r(b1) = u_phi(b1) = 0 for all t >= 0, compared at t = 0 as printed"
    )
    disagreement = _numeric_note(agree, worst, cmp.ok)
    if disagreement:
        return _result(item, "not-checked", disagreement, form)
    if cmp.ok:
        return _result(
            item,
            "match",
            f"the derived {to_vocab_source(lhs)} = {to_vocab_source(rhs)} ({base})",
            form,
        )
    return _result(
        item,
        "mismatch",
        f"corresponds to the derived {to_vocab_source(lhs)} = {to_vocab_source(rhs)}: "
        + _describe_diffs(cmp.diffs)
        + f" ({base})",
        form,
    )


# ---- Rabotnov ---------------------------------------------------------------------------------
def _kernel_transform() -> sp.Expr:
    """K*(p) of the fractional-exponential kernel used by the runtime (pdlsym.kernels)."""
    return 1 / (1 + (tau_eps * p) ** gamma_)


def _check_rabotnov(ctx: _Context, item: PrintedItem) -> AuditResult:
    Tp = sp.Symbol("T", positive=True)
    Pp = sp.Symbol("P", positive=True)
    nn = sp.Symbol("nn", integer=True, nonnegative=True)
    e = item.expr
    sums = list(e.atoms(sp.Sum))
    # derived time-domain series: inverse transform of K* = sum_n (-1)^n (tau p)^(-gamma(n+1))
    a = gamma_ * (n_ + 1)
    term_d = (-1) ** n_ * sp.inverse_laplace_transform(Pp ** (-a), Pp, Tp).subs(sp.Heaviside(Tp), 1)
    derived = sp.Sum(sp.powsimp(term_d.subs(Tp, t) * tau_eps ** (-a)), (n_, 0, sp.oo))
    kst = _kernel_transform()
    if len(sums) != 1:
        return _result(item, "mismatch", "not a single power series in t", derived)
    (ser,) = sums
    prefactor = sp.simplify(e / ser)
    if prefactor.has(sp.Sum) or ser.limits[0][1:] != (0, sp.oo):
        return _result(item, "mismatch", "not of the form prefactor * sum_{n>=0}", derived)
    var = ser.limits[0][0]
    term = (prefactor * ser.function).subs(var, nn).subs(t, Tp)
    term = sp.powsimp(sp.expand_power_base(term, force=True), force=True)
    lt = sp.laplace_transform(term, Tp, Pp, noconds=True)
    expected = (-1) ** nn * (tau_eps * Pp) ** (-gamma_ * (nn + 1))
    ratio = sp.simplify(sp.powsimp(sp.expand_power_base(lt / expected, force=True), force=True))
    symbolic_ok = ratio == 1
    # numeric second opinion: the first terms' transforms by quadrature, and the resummation
    g, tau, pv = mp.mpf("0.3"), mp.mpf(550), mp.mpf("0.05")
    worst = 0.0
    vals = {gamma_: sp.Rational(3, 10), tau_eps: sp.Integer(550)}
    with mp.workdps(_NUM_DPS):
        for k in range(4):
            fn = sp.lambdify(Tp, term.subs(nn, k).xreplace(vals), "mpmath")
            num = mp.quad(lambda x, fn=fn: fn(x) * mp.exp(-pv * x), [0, 1, 10, 100, 1000, mp.inf])
            ref = (-1) ** k * (tau * pv) ** (-g * (k + 1))
            worst = max(worst, float(abs(num - ref) / abs(ref)))
        partial = mp.nsum(lambda k: (-1) ** int(k) * (tau * pv) ** (-g * (k + 1)), [0, mp.inf])
        closed = 1 / (1 + (tau * pv) ** g)
        worst = max(worst, float(abs(partial - closed) / closed))
    numeric_ok = worst < 1e-10
    if symbolic_ok != numeric_ok:
        return _result(
            item, "not-checked", f"symbolic and numeric checks disagree ({worst:.1e})", derived
        )
    if symbolic_ok:
        return _result(
            item,
            "match",
            "term n of the series transforms to (-1)^n (tau_eps p)^(-gamma(n+1)), the expansion of "
            "the kernel K*(p) = 1/(1 + (tau_eps p)^gamma) for |tau_eps p| > 1 (the paper does not "
            "state that K(t) is this function)",
            derived,
        )
    return _result(
        item,
        "mismatch",
        f"term-by-term Laplace transform is {_short(lt, 60)}, kernel term {_short(expected, 60)}; "
        f"K*(p) = {to_vocab_source(kst)}",
        derived,
    )


# ---- numbers ----------------------------------------------------------------------------------
def _tolerance(value: float) -> float:
    """Half a unit in the last printed digit (trailing zeros are not significant)."""
    text = repr(float(value))
    mant, _, ex = text.lower().partition("e")
    exp10 = int(ex) if ex else 0
    digits = mant.replace("-", "")
    if "." in digits:
        whole, frac = digits.split(".")
    else:
        whole, frac = digits, ""
    frac = frac.rstrip("0")
    if frac:
        last = -len(frac)
    else:
        stripped = whole.rstrip("0")
        last = len(whole) - len(stripped)
    return 0.5 * 10.0 ** (last + exp10)


class _Elastic:
    """Order-0 (elastic) annulus fields for unit dimensionless u0, evaluated with mpmath."""

    def __init__(self, d: Any):
        cv = d.constant_values()
        g = {k: v for k, v in cv.items() if str(k).startswith("gamma")}
        st = d.fields[0].stress
        self.fn = {
            key: sp.lambdify((S.r, S.b, S.b1, S.nu), st[key].subs(g), "mpmath")
            for key in ("rr", "rp")
        }

    def stress(self, key: str, rad: Any, bv: Any, nuv: Any) -> Any:
        c = PAPER_CONSTANTS
        with mp.workdps(40):
            bb = mp.mpf(bv)
            return self.fn[key](mp.mpf(rad), bb, bb + mp.mpf(c["thickness"]) / c["h"], mp.mpf(nuv))

    def u0_for_load(self, load: float, bv: Any, nuv: float) -> Any:
        """u0 = F / stiffness, total force F = F' h, F' = -int (s_rr cos - s_rp sin) b0 dphi."""
        c = PAPER_CONSTANTS
        with mp.workdps(40):
            srr = self.stress("rr", bv, bv, nuv)
            srp = self.stress("rp", bv, bv, nuv)
            stiffness = -mp.pi * c["E0"] * (srr - srp) * mp.mpf(bv) * c["h"] ** 2
            return load / stiffness

    def rel_difference(self, bv: Any, nuv: float) -> Any:
        c = PAPER_CONSTANTS
        with mp.workdps(40):
            b1v = mp.mpf(bv) + mp.mpf(c["thickness"]) / c["h"]
            inner = self.stress("rr", bv, bv, nuv)
            outer = self.stress("rr", b1v, bv, nuv)
            return (inner - outer) / inner * 100


def _elastic(ctx: _Context) -> _Elastic:
    return ctx.refs.cached("elastic", lambda: _Elastic(ctx.d))


def _solve_b(
    fn: Callable[[Any], Any], target: float, lo: float = 0.002, hi: float = 2.0
) -> list[float]:
    """Radii b in [lo, hi] (log grid, then a bracketed secant) with fn(b) = target."""
    grid = [lo * (hi / lo) ** (k / 24) for k in range(25)]
    vals = [float(fn(x)) - target for x in grid]
    roots = []
    for k in range(24):
        if vals[k] == 0 or vals[k] * vals[k + 1] < 0:
            with mp.workdps(20):
                root = mp.findroot(
                    lambda x: fn(x) - target, (grid[k], grid[k + 1]), solver="anderson"
                )
            roots.append(float(root))
    return roots


def _b_text(roots: list[float]) -> str:
    h_mm = PAPER_CONSTANTS["h"] * 1e3
    if not roots:
        return "no inner radius b in [0.002, 2] (dimensionless) reproduces it"
    return "reproduced with b = " + ", ".join(f"{x:.4g} (b0 = {x * h_mm:.3g} mm)" for x in roots)


def _number_result(item: PrintedItem, value: float, note: str) -> AuditResult:
    tol = _tolerance(item.value)
    ok = abs(value - item.value) <= tol * (1 + 1e-12)
    status = "match" if ok else "mismatch"
    unit = "" if item.unit in ("1", "", None) else f" {item.unit}"
    note = f"recomputed {value:.6g}{unit} (printed {item.value!r}{unit} ± {tol:.2g}); " + note
    return _result(item, status, note, float(value), derived_latex=_latex(sp.Float(value, 6)))


def _check_eps(ctx: _Context, item: PrintedItem) -> AuditResult:
    c = PAPER_CONSTANTS
    vals = {S.rho: c["rho"], S.h: c["h"], S.E0: c["E0"], S.t0: c["t0"], S.nu: c["nu"]}
    with mp.workdps(30):
        value = float(sp.N(ctx.d.motion.eps_definition.subs(vals), 30))
    return _number_result(
        item,
        value,
        "derived eps = rho h^2 (1+nu)(1-2nu)/(E0 t0^2) with rho = 1060 kg/m^3, h = 13.0 mm, "
        "E0 = 680 kPa, nu = 0.49, t0 = 1 h",
    )


def _check_u0(ctx: _Context, item: PrintedItem, load: float) -> AuditResult:
    el = _elastic(ctx)
    c = PAPER_CONSTANTS
    bdef = default_inner_radius()
    value = float(el.u0_for_load(load, bdef, c["nu"]))
    roots = _solve_b(lambda x: el.u0_for_load(load, x, c["nu"]), item.value)
    note = (
        f"elastic order-0 annulus, plane strain, nu = {c['nu']}, b = {bdef:.4g} (3.9 mm sqrt(1/2): "
        f"paraboloid, middle of the root), b1 = b + 0.229 mm/h; reaction force per unit height "
        f"F' = -int (sigma_rr cos - sigma_rphi sin) b0 dphi at the root, total force assumed F' h "
        f"(load {load:g} N); printed value {_b_text(roots)}"
    )
    return _number_result(item, value, note)


def _check_u0_ratio(ctx: _Context, item: PrintedItem) -> AuditResult:
    el = _elastic(ctx)
    bdef = default_inner_radius()
    value = float(el.u0_for_load(1.0, bdef, 0.30) / el.u0_for_load(1.0, bdef, 0.49))
    return _number_result(
        item,
        value,
        f"u0(nu = 0.30)/u0(nu = 0.49) at equal load, same 2-D model and b = {bdef:.4g} "
        "(independent of E0 and of the F' h assumption); the print quotes [14]",
    )


def _check_difference(ctx: _Context, item: PrintedItem, nuv: float) -> AuditResult:
    el = _elastic(ctx)
    bdef = default_inner_radius()
    value = float(el.rel_difference(bdef, nuv))
    roots = _solve_b(lambda x: el.rel_difference(x, nuv), item.value)
    note = (
        f"(sigma_rr(b) - sigma_rr(b1))/sigma_rr(b) at phi = 0, nu = {nuv}, b = {bdef:.4g}, "
        "b1 = b + 0.229 mm/h; at order eps^0 sigma = E0 S1(r) g(t), so the ratio does not depend "
        f"on t (correspondence principle; O(eps) ~ 1e-16 corrections); printed value {_b_text(roots)}"
    )
    return _number_result(item, value, note)


_INPUT_REASONS = {
    "relax_hours": "assumption quoted from [7] (used to fix the kernel), not derivable",
    "gamma": "kernel parameter quoted from [19], not derivable",
    "tau_eps": "kernel parameter quoted from [19], not derivable",
    "E0": "material input (literature value), not derivable",
    "nu": "material input (literature value), not derivable",
    "E:sec2.1": "material input (repeats E0), not derivable",
    "nu:sec2.1": "material input (repeats nu), not derivable",
    "rho": "material input quoted from [28], not derivable",
    "h": "geometric input, not derivable",
    "h:sec2.1": "geometric input (repeats h), not derivable",
    "thickness": "geometric input quoted from [15], not derivable",
    "thickness:sec2.1": "geometric input (repeats thickness), not derivable",
    "crest_radius": "geometric input quoted from [15], not derivable",
    "crest_radius:sec2.1": "geometric input (repeats crest_radius), not derivable",
    "t0": "choice of the time scale, not derivable",
    "t1": "plot time of Fig. 2, a choice",
    "t2": "plot time of Fig. 2, a choice",
    "t3": "plot time of Fig. 2, a choice",
    "t4": "plot time of Fig. 2, a choice",
    "fig4:t3": "plot time of Fig. 4, a choice",
    "load:1N": "load value, an input (used by the u0 recomputation)",
    "load:5N": "load value, an input (used by the u0 recomputation)",
    "nu:lowest": "literature range quoted from [1, 22-24], not derivable",
    "E:lowest": "literature range quoted from [1, 22-24], not derivable",
    "nu:alt0.30": "Poisson's ratio chosen for Fig. 4, an input",
    "nu:alt0.45": "Poisson's ratio chosen for Fig. 4, an input",
}

_INPUT_CONSTANT = {
    "E0": "E0",
    "E:sec2.1": "E0",
    "nu": "nu",
    "nu:sec2.1": "nu",
    "rho": "rho",
    "h": "h",
    "h:sec2.1": "h",
    "thickness": "thickness",
    "thickness:sec2.1": "thickness",
    "crest_radius": "crest_radius",
    "crest_radius:sec2.1": "crest_radius",
    "t0": "t0",
    "load:1N": "load_1N",
    "load:5N": "load_5N",
}


def _check_input(ctx: _Context, item: PrintedItem) -> AuditResult:
    note = _INPUT_REASONS[item.label]
    key = _INPUT_CONSTANT.get(item.label)
    if key is not None:
        used = PAPER_CONSTANTS[key]
        if item.kind == "number" and not math.isclose(item.value, used, rel_tol=1e-12):
            note += (
                f"; NOTE the audit's recomputations use {used!r}, not the printed {item.value!r}"
            )
        else:
            note += "; the audit's recomputations use this value"
    return _result(item, "not-checked", note, None)


def _not_printed(ctx: _Context, item: PrintedItem) -> AuditResult:
    return _result(
        item,
        "not-checked",
        "not printed in the paper: nothing to compare (the kernel transform used by the "
        f"runtime is K*(p) = {to_vocab_source(_kernel_transform())})",
        None,
    )


# ============================================================================================
# Registry: label -> checker
# ============================================================================================
Checker = Callable[[_Context, PrintedItem], AuditResult]


def _eq(ref: Callable[[_References], tuple], **kw: Any) -> Checker:
    def check(ctx: _Context, item: PrintedItem) -> AuditResult:
        numeric = kw.get("numeric")
        return _check_equation(
            ctx, item, ref(ctx.refs), numeric=(lambda: numeric(item)) if numeric else None
        )

    return check


def _build_registry() -> dict[str, Checker]:
    reg: dict[str, Checker] = {}
    for comp, lab in (("rr", "srr"), ("rp", "srp"), ("pp", "spp")):
        reg[f"2.1:{lab}"] = _eq(lambda R, c=comp: R.constitutive(c))
    reg["2.1:lam"] = _eq(lambda R: R.lame_params("lam"))
    reg["2.1:mu"] = _eq(lambda R: R.lame_params("mu"))
    for comp in ("rr", "pp", "rp"):
        reg[f"2.2:e{comp}"] = _eq(lambda R, c=comp: R.strain(c))
    reg["2.3:r"] = _eq(lambda R: R.motion_dimensional(0))
    reg["2.3:phi"] = _eq(lambda R: R.motion_dimensional(1))
    reg["pre2.4:eq1"] = _eq(lambda R: R.motion_hereditary(0))
    reg["pre2.4:eq2"] = _eq(lambda R: R.motion_hereditary(1))
    reg["2.4:eq1"] = _eq(lambda R: R.motion_dimensionless(0))
    reg["2.4:eq2"] = _eq(lambda R: R.motion_dimensionless(1))
    for family, label in (("a", "2.4:a"), ("A", "2.6:A"), ("C", "2.11:C")):
        for i in range(2):
            for j in range(2):
                reg[f"{label}{i + 1}{j + 1}"] = lambda ctx, item, fam=family, ii=i, jj=j: (
                    _check_operator(ctx, item, fam, ii, jj)
                )
    reg["2.4:u"] = _eq(lambda R: R.scaling("u"))
    reg["2.4:v"] = _eq(lambda R: R.scaling("v"))
    reg["2.4:r"] = _eq(lambda R: R.scaling("r"))
    reg["2.4:eps"] = _eq(lambda R: R.eps_definition())
    reg["2.5"] = _eq(lambda R: R.separation("u"))
    reg["2.5:v"] = _eq(lambda R: R.separation("v"))
    reg["2.6:eq1"] = _eq(lambda R: R.separated(0))
    reg["2.6:eq2"] = _eq(lambda R: R.separated(1))
    reg["2.7:u1"] = _eq(lambda R: R.initial_condition(0, False))
    reg["2.7:v1"] = _eq(lambda R: R.initial_condition(1, False))
    reg["2.7:du1"] = _eq(lambda R: R.initial_condition(0, True))
    reg["2.7:dv1"] = _eq(lambda R: R.initial_condition(1, True))
    reg["2.8:eq1"] = _eq(lambda R: R.laplace_equation(0))
    reg["2.8:eq2"] = _eq(lambda R: R.laplace_equation(1))
    for row in range(2):
        for k in range(6):
            reg[f"2.8:B{row + 1}{k}"] = lambda ctx, item, rr=row, kk=k: _check_coefficient(
                ctx, item, ctx.refs.laplace_coefficient(rr, kk)
            )
    reg["2.8:f"] = _eq(lambda R: R.f_definition(), numeric=_numeric_f)
    reg["2.8:Kstar"] = _eq(lambda R: R.kstar_definition(), numeric=_numeric_kstar)
    reg["2.9:u"] = _eq(lambda R: R.series("u"))
    reg["2.9:v"] = _eq(lambda R: R.series("v"))
    for order, lab in ((0, "2.10"), (1, "2.11")):
        for row in range(2):
            reg[f"{lab}:eq{row + 1}"] = _eq(lambda R, o=order, rw=row: R.hierarchy(o, rw))
    reg["2.12:u01"] = lambda ctx, item: _check_solution(ctx, item, 0, 0)
    reg["2.12:v01"] = lambda ctx, item: _check_solution(ctx, item, 0, 1)
    reg["2.13:u02"] = lambda ctx, item: _check_solution(ctx, item, 1, 0)
    reg["2.13:v02"] = lambda ctx, item: _check_solution(ctx, item, 1, 1)
    for comp, letter in ((0, "b"), (1, "f")):
        for name, k in _COEFF_INDEX.items():
            reg[f"2.13:{letter}{name}"] = lambda ctx, item, c=comp, kk=k: _check_coefficient_213(
                ctx, item, c, kk
            )
    for k in range(1, 5):
        reg[f"2.14:{k}"] = _check_boundary
    reg["rabotnov"] = _check_rabotnov
    reg["rabotnov:laplace"] = _not_printed
    reg["eps"] = _check_eps
    reg["u0:1N"] = lambda ctx, item: _check_u0(ctx, item, PAPER_CONSTANTS["load_1N"])
    reg["u0:5N"] = lambda ctx, item: _check_u0(ctx, item, PAPER_CONSTANTS["load_5N"])
    reg["u0:ratio_nu"] = _check_u0_ratio
    reg["fig4:diff_nu0.49"] = lambda ctx, item: _check_difference(ctx, item, 0.49)
    reg["fig4:diff_nu0.45"] = lambda ctx, item: _check_difference(ctx, item, 0.45)
    reg["fig4:diff_nu0.30"] = lambda ctx, item: _check_difference(ctx, item, 0.30)
    for label in _INPUT_REASONS:
        reg[label] = _check_input
    return reg


_REGISTRY = _build_registry()

#: every label the audit knows how to judge
KNOWN_LABELS: frozenset[str] = frozenset(_REGISTRY)

#: kinds each label must have (a mismatch is an input error, not a verdict)
_EXPECTED_KIND = {
    **{
        lab: "operator"
        for lab in _REGISTRY
        if lab[:5] in ("2.4:a", "2.6:A") or lab.startswith("2.11:C")
    },
    **{
        lab: "coefficient"
        for lab in _REGISTRY
        if lab.startswith("2.8:B") or lab[:6] in ("2.13:b", "2.13:f")
    },
    **{lab: "solution" for lab in ("2.12:u01", "2.12:v01", "2.13:u02", "2.13:v02")},
    **{lab: "condition" for lab in _REGISTRY if lab.startswith(("2.14:", "2.7:"))},
    **{lab: "expression" for lab in ("rabotnov", "rabotnov:laplace")},
    **{lab: "number" for lab in _INPUT_REASONS},
    **{
        lab: "number"
        for lab in ("eps", "u0:1N", "u0:5N", "u0:ratio_nu")
        + tuple(f"fig4:diff_nu{x}" for x in ("0.49", "0.45", "0.30"))
    },
}


# ============================================================================================
# Entry point
# ============================================================================================
_MEMO: dict[Any, AuditResult] = {}

#: items whose verdict also depends on other items (pairs judged together)
_DEPENDS = {
    "2.12:u01": ("2.12:v01",),
    "2.12:v01": ("2.12:u01",),
    "2.13:u02": ("2.13:v02",),
    "2.13:v02": ("2.13:u02",),
}


def _memo_key(d: Any, item: PrintedItem, items: dict[str, PrintedItem]) -> Any:
    deps: Iterable[str]
    if item.label.startswith("2.14:"):
        deps = sorted(lab for lab in items if lab.startswith("2.14:"))
    elif item.label.startswith("2.13:") and item.kind == "coefficient":
        deps = sorted(lab for lab in items if lab.startswith("2.13:") and lab != item.label)
    else:
        deps = _DEPENDS.get(item.label, ())
    return (id(d), item, tuple(items.get(lab) for lab in deps))


def validate_items(items: Sequence[PrintedItem]) -> None:
    """Raise :class:`AuditInputError` for items the audit cannot judge (unknown label, kind)."""
    seen: set[str] = set()
    for item in items:
        if item.label in seen:
            raise AuditInputError(item.label, "duplicate label")
        seen.add(item.label)
        if item.label not in _REGISTRY:
            raise AuditInputError(item.label, "unknown label: the audit has no check for it")
        want = _EXPECTED_KIND.get(item.label)
        if want is not None and item.kind != want:
            raise AuditInputError(item.label, f"kind {item.kind!r} but the audit expects {want!r}")
        if want is None and item.kind not in ("equation",):
            raise AuditInputError(
                item.label, f"kind {item.kind!r} but the audit expects 'equation'"
            )


def _judge(ctx: _Context, item: PrintedItem) -> AuditResult:
    if item.status_hint == "not-printed" or (
        item.kind != "number" and _residual_or_none(item) is None
    ):
        if item.label == "rabotnov:laplace":
            return _not_printed(ctx, item)
        return _result(item, "not-checked", "not printed in the paper: nothing to compare")
    try:
        return _REGISTRY[item.label](ctx, item)
    except Exception as exc:  # noqa: BLE001 - an entry the comparison cannot handle
        return _result(
            item, "not-checked", f"could not be compared: {type(exc).__name__}: {exc}"[:300]
        )


def _residual_or_none(item: PrintedItem) -> Any:
    return item.lhs if item.lhs is not None else item.expr


def run_audit(
    printed_items: Sequence[PrintedItem] | None = None, derivation: Any = None
) -> list[AuditResult]:
    """One :class:`AuditResult` per printed item, in the order of ``printed_items``.

    ``printed_items`` defaults to :func:`load_printed` (the packaged printed.toml),
    ``derivation`` to ``derive(Spec())``.  Raises :class:`AuditInputError` for a label the audit
    does not know.
    """
    items = list(load_printed() if printed_items is None else printed_items)
    validate_items(items)
    if derivation is None:
        from .pipeline import derive
        from .spec import Spec

        derivation = derive(Spec())
    ctx = _Context(derivation, items)
    out = []
    for item in items:
        key = _memo_key(derivation, item, ctx.items)
        if key not in _MEMO:
            _MEMO[key] = _judge(ctx, item)
        res = _MEMO[key]
        if res.status not in STATUSES:  # pragma: no cover - internal consistency
            raise AssertionError(f"{item.label}: status {res.status!r}")
        out.append(res)
    return out
