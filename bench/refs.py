"""High-precision references for the benchmarks (mpmath; slow, never used at run time).

* :func:`ml_series` -- the two-parameter Mittag-Leffler function E_{a,b}(-x) by its power series,
  with the guard digits its cancellation needs (terms reach ~1e28 for t of hours; docs/numerics.md).
* :func:`mp_fields` -- the closed form of the unit fields W_k, S_k (the derivation's symbolic
  result as printed into a generated module, ``_closed_form`` and the helpers it calls)
  executed with mpmath numbers (``np.log`` -> ``mpmath.log`` ...): exact algebra without double
  rounding, and not the code path of the generated ``fields`` (collocation).
* :func:`step_transform`, :func:`ramp_piece_transform` -- the Laplace-domain stress of the
  benchmarks, built with mpmath for ``mpmath.invertlaplace``.
"""

from __future__ import annotations

import ast
import inspect
import math
from collections.abc import Callable, Sequence
from types import SimpleNamespace
from typing import Any

import mpmath as mp

MPF = mp.mpf


def ml_series(alpha: float, beta: float, xs: Sequence[Any], digits: int = 30) -> list[Any]:
    """E_{alpha,beta}(-x) for every x >= 0 in ``xs`` (mpf or float) to ~``digits`` digits.

    ``alpha`` and ``beta`` are the exact binary values of the floats passed.  The largest term
    of the series is ~exp(x^(1/alpha)) (~1e28 for t = 10 h), so the working precision is
    ``digits + x_max^(1/alpha)/ln 10 + 15``; 1/Gamma(alpha k + beta) is shared by all x.
    """
    xmax = max([float(x) for x in xs] + [0.0])
    guard = int(xmax ** (1.0 / alpha) / math.log(10.0)) + 15
    out = []
    with mp.workdps(digits + guard):
        a, b = MPF(alpha), MPF(beta)
        tol = MPF(10) ** (-(digits + guard))
        rgam: list[Any] = []
        for x in xs:
            z = -MPF(x)
            peak = float(x) ** (1.0 / alpha) / alpha  # index of the largest term
            total, power, k = MPF(0), MPF(1), 0
            while True:
                while len(rgam) <= k:
                    rgam.append(mp.rgamma(a * len(rgam) + b))
                term = power * rgam[k]
                total += term
                if k > peak + 10 and abs(term) < tol:
                    break
                power *= z
                k += 1
            out.append(+total)
    return out


def _arguments(gamma: float, tau: float, t: Sequence[float], digits: int) -> list[Any]:
    with mp.workdps(digits + 20):
        return [(MPF(float(ti)) / MPF(tau)) ** MPF(gamma) for ti in t]


def rabotnov_R(gamma: float, tau: float, rr: float, t: Sequence[float], digits: int = 30) -> list:
    """R(t) = r + (1 - r) E_gamma(-(t/tau)^gamma), r = E_inf/E0 (mpf list)."""
    e = ml_series(gamma, 1.0, _arguments(gamma, tau, t, digits), digits)
    with mp.workdps(digits + 10):
        return [MPF(rr) + (1 - MPF(rr)) * v for v in e]


def rabotnov_int_R(gamma: float, tau: float, rr: float, t: Sequence[float], digits: int = 30):
    """int_0^t R = t (r + (1 - r) E_{gamma,2}(-(t/tau)^gamma)) (mpf list, seconds)."""
    e = ml_series(gamma, 2.0, _arguments(gamma, tau, t, digits), digits)
    with mp.workdps(digits + 10):
        return [MPF(float(ti)) * (MPF(rr) + (1 - MPF(rr)) * v) for ti, v in zip(t, e, strict=True)]


# ----------------------------------------------------------------------------- fields


class _MpNumpy(SimpleNamespace):
    """The few ``np.*`` functions the generated scalar expressions use, in mpmath."""

    def __init__(self) -> None:
        super().__init__(
            log=mp.log, log1p=mp.log1p, exp=mp.exp, sqrt=mp.sqrt, sin=mp.sin, cos=mp.cos, pi=mp.pi
        )


def mp_fields(module: Any, r: float, nu: float, b: float, b1: float, dps: int = 40) -> dict:
    """Every scalar ``module._closed_form`` computes (gamma1, q2_1, W1_u, S1_rr, ...), in mpmath.

    The module's source runs with ``np`` standing for mpmath (its import and the module-level
    constants that call NumPy dropped), so the private helpers it calls (``_gamma``,
    ``_field1``, ...) evaluate in mpmath too.
    From its body the docstring, the ``_inputs`` broadcast and the final
    ``np.stack`` are dropped; every other statement is executed with r, nu, b, b1 as mpf at
    ``dps`` digits, and the tuples W_k, S_k are unpacked into W1_u, ..., S1_rr, ...
    """
    tree = ast.parse(inspect.getsource(module))
    defs = [  # the functions, and the module-level constants that need no NumPy array
        s
        for s in tree.body
        if isinstance(s, ast.FunctionDef)
        or not isinstance(s, ast.Import | ast.ImportFrom)
        and not any(
            isinstance(n, ast.Attribute) and getattr(n.value, "id", "") == "np" for n in ast.walk(s)
        )
    ]
    fn = next(s for s in tree.body if isinstance(s, ast.FunctionDef) and s.name == "_closed_form")
    body = []
    for stmt in fn.body:
        if isinstance(stmt, ast.Expr) and isinstance(stmt.value, ast.Constant):
            continue  # docstring
        if isinstance(stmt, ast.Return):
            continue
        if isinstance(stmt, ast.Assign):
            tgt, val = stmt.targets[0], stmt.value
            if isinstance(val, ast.Call) and getattr(val.func, "id", "") == "_inputs":
                continue  # r, nu, b, b1 = _inputs(...)
            if isinstance(tgt, ast.Name) and tgt.id in ("disp", "stress"):
                continue
        body.append(stmt)
    name = module.__name__
    with mp.workdps(dps):
        ns: dict[str, Any] = {"np": _MpNumpy(), "__name__": f"<mp {name}>"}
        exec(compile(ast.Module(body=defs, type_ignores=[]), f"<mp {name}>", "exec"), ns)  # noqa: S102
        ns.update(r=MPF(r), nu=MPF(nu), b=MPF(b), b1=MPF(b1))
        exec(
            compile(ast.Module(body=body, type_ignores=[]), f"<mp {name}._closed_form>", "exec"), ns
        )  # noqa: S102 - our own generated source
        for k in range(1, module.ORDERS + 1):
            ns.update(zip((f"W{k}_u", f"W{k}_v"), ns[f"W{k}"], strict=True))
            ns.update(
                zip([f"S{k}_{c}" for c in module.STRESS_COMPONENTS], ns[f"S{k}"], strict=True)
            )
    return {k: v for k, v in ns.items() if isinstance(v, mp.mpf)}


# ----------------------------------------------------------------------------- transforms


def one_minus_K(p: Any, gamma: float, tau: float, rr: float) -> Any:
    """1 - K*(p) = (r + x)/(1 + x), x = (tau p)^gamma (principal branch), in mpmath."""
    x = (MPF(tau) * p) ** MPF(gamma)
    return (MPF(rr) + x) / (1 + x)


def step_transform(scale: float, gamma: float, tau: float, rr: float) -> Callable[[Any], Any]:
    """F(p) = scale (1 - K*(p)) / p with scale = E0 S1(b) u0 / h (Pa s)."""

    def F(p: Any) -> Any:
        return MPF(scale) * one_minus_K(p, gamma, tau, rr) / p

    return F


def ramp_piece_transform(scale: float, gamma: float, tau: float, rr: float) -> Callable:
    """F(p) = scale (1 - K*(p)) / p^2: one ramp piece; the delay is a time shift."""

    def F(p: Any) -> Any:
        return MPF(scale) * one_minus_K(p, gamma, tau, rr) / (p * p)

    return F


def invert(F: Callable[[Any], Any], t: Sequence[float], dps: int | None = None) -> list[Any]:
    """mpmath.invertlaplace (talbot) at each t (> 0), at ``dps`` digits (None: the current)."""
    if dps is None:
        return [mp.invertlaplace(F, float(ti), method="talbot") for ti in t]
    with mp.workdps(dps):
        return [mp.invertlaplace(F, MPF(float(ti)), method="talbot") for ti in t]
