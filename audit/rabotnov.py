"""Checker of Rabotnov's fractional-exponential function: its Laplace transform term by term."""

from __future__ import annotations

import mpmath as mp
import sympy as sp
from pdlsym_derivation.paper import PrintedItem

from pdlsym.verdicts import MATCH, MISMATCH, NOT_CHECKED

from .numeric import NUM_DPS
from .references import Context
from .results import AuditResult, make_result
from .vocab import gamma_, n_, p, short_text, t, tau_eps, to_vocab_source


def kernel_transform() -> sp.Expr:
    """K*(p) of the fractional-exponential kernel used by the runtime (pdlsym.kernels)."""
    return 1 / (1 + (tau_eps * p) ** gamma_)


def check_rabotnov(ctx: Context, item: PrintedItem) -> AuditResult:
    Tp = sp.Symbol("T", positive=True)
    Pp = sp.Symbol("P", positive=True)
    nn = sp.Symbol("nn", integer=True, nonnegative=True)
    e = item.expr
    sums = list(e.atoms(sp.Sum))
    # derived time-domain series: inverse transform of K* = sum_n (-1)^n (tau p)^(-gamma(n+1))
    a = gamma_ * (n_ + 1)
    term_d = (-1) ** n_ * sp.inverse_laplace_transform(Pp ** (-a), Pp, Tp).subs(sp.Heaviside(Tp), 1)
    derived = sp.Sum(sp.powsimp(term_d.subs(Tp, t) * tau_eps ** (-a)), (n_, 0, sp.oo))
    kst = kernel_transform()
    if len(sums) != 1:
        return make_result(item, MISMATCH, "not a single power series in t", derived)
    (ser,) = sums
    prefactor = sp.simplify(e / ser)
    if prefactor.has(sp.Sum) or ser.limits[0][1:] != (0, sp.oo):
        return make_result(item, MISMATCH, "not of the form prefactor * sum_{n>=0}", derived)
    var = ser.limits[0][0]
    term = (prefactor * ser.function).subs(var, nn).subs(t, Tp)
    term = sp.powsimp(sp.expand_power_base(term, force=True), force=True)
    lt = sp.laplace_transform(term, Tp, Pp, noconds=True)
    expected = (-1) ** nn * (tau_eps * Pp) ** (-gamma_ * (nn + 1))
    ratio = sp.simplify(sp.powsimp(sp.expand_power_base(lt / expected, force=True), force=True))
    symbolic_ok = ratio == 1
    # numeric second opinion, when the symbolic ratio is not proven to be 1
    if not symbolic_ok:
        worst = _numeric_residual(term, nn, Tp)
        if worst < 1e-10:
            return make_result(
                item, NOT_CHECKED, f"symbolic and numeric checks disagree ({worst:.1e})", derived
            )
    if symbolic_ok:
        return make_result(
            item,
            MATCH,
            "term n of the series transforms to (-1)^n (tau_eps p)^(-gamma(n+1)), the expansion of "
            "the kernel K*(p) = 1/(1 + (tau_eps p)^gamma) for |tau_eps p| > 1 (the paper does not "
            "state that K(t) is this function)",
            derived,
        )
    return make_result(
        item,
        MISMATCH,
        f"term-by-term Laplace transform is {short_text(lt, 60)}, kernel term {short_text(expected, 60)}; "
        f"K*(p) = {to_vocab_source(kst)}",
        derived,
    )


def _numeric_residual(term: sp.Expr, nn: sp.Symbol, Tp: sp.Symbol) -> float:
    """Worst relative error of the first terms' transforms (by quadrature) against the kernel
    series at gamma = 0.3, tau = 550, p = 0.05, and of the resummed series against K*(p)."""
    g, tau, pv = mp.mpf("0.3"), mp.mpf(550), mp.mpf("0.05")
    worst = 0.0
    vals = {gamma_: sp.Rational(3, 10), tau_eps: sp.Integer(550)}
    with mp.workdps(NUM_DPS):
        for k in range(4):
            fn = sp.lambdify(Tp, term.subs(nn, k).xreplace(vals), "mpmath")
            num = mp.quad(lambda x, fn=fn: fn(x) * mp.exp(-pv * x), [0, 1, 10, 100, 1000, mp.inf])
            ref = (-1) ** k * (tau * pv) ** (-g * (k + 1))
            worst = max(worst, float(abs(num - ref) / abs(ref)))
        partial = mp.nsum(lambda k: (-1) ** int(k) * (tau * pv) ** (-g * (k + 1)), [0, mp.inf])
        closed = 1 / (1 + (tau * pv) ** g)
        worst = max(worst, float(abs(partial - closed) / closed))
    return worst
