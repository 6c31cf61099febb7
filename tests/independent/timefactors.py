"""Independent high-precision reference for the time factors T_k, G_k (k = 1..4).

Derived here from the recurrence of the separated solution only; nothing is imported from
``pdlsym``.  Time is tau = t/t0 and p is conjugate to tau; with D(p) = 1 - K*(p/t0) (so
f = -D), the factors of a load with transform u0hat and initial value u0(0+) are

    T_1 = u0hat,   T_2 = (p^2 u0hat - p u0(0+))/D,   T_(k+1) = p^2 T_k/D,   G_k = D T_k.

A piecewise-linear load is a sum of pieces (t_i, J_i, S_i) -- u0(t) = sum J_i H(t - t_i) +
S_i (t - t_i)_+ -- and each piece is the unit jump (u0hat = 1/p, u0(0+) = 1) or the unit
slope (u0hat = 1/p^2, u0(0+) = 0) delayed by t_i, with weights J_i/h and S_i t0/h.  The
numerator p^2 u0hat - p u0(0+) is exactly 0 for the jump and 1 for the slope, so

* unit jump:  T_1 = 1/p, G_1 = D/p, and T_k = G_k = 0 for k >= 2;
* unit slope: T_1 = 1/p^2, G_1 = D/p^2, and for k >= 2
  T_k = p^(2(k-2)) / D^(k-1),  G_k = p^(2(k-2)) / D^(k-2)  (G_2 = 1).

Regular part
------------
For k >= 2 these transforms grow like a polynomial in p: their inverses are distributions
(impulses and derivatives at the kink) plus a function for t > t_i.  The *regular part* is
defined here as the Hankel integral

    X(s) = (1/(2 pi i)) int_C X^(p) e^(p s) dp,   s = (t - t_i)/t0 > 0,

over a contour C that comes from -inf below the negative real axis, encircles every
singularity (all on the negative real axis, the branch point p = 0 included) and returns to
-inf above it.  For a polynomial this integral is exactly 0 (the integrand is entire and
decays at both ends), so X(s) is the inverse with the impulses dropped; it is what a
left-going contour (Talbot, Weideman-Trefethen) computes in exact arithmetic.  For p^a with a
not a non-negative integer it is Hankel's s^(-a-1)/Gamma(-a) (1/Gamma = 0 at the poles).

Method
------
The Hankel integral is evaluated by the fixed Talbot rule (J. Abate, P. P. Valko,
Int. J. Numer. Meth. Engng 60 (2004) 979-993) in mpmath: M nodes p_j = r theta_j (cot theta_j
+ i), theta_j = j pi/M, r = 2M/(5 s), at ``dps`` working digits, which resolves ~0.6 M
significant digits when dps >= M (default M = dps = 72: ~43 digits).  The Talbot contour is
such a C (it wraps the whole negative axis), so the polynomial parts integrate to zero up to
the rule's error, relative to the scale of the terms -- resolved at these digits.  p s on
the nodes does not depend on s (p_j s = (2M/5) theta_j (cot theta_j + i)), so e^(p s), the
Talbot weights and log of the node shapes are computed once per M; a (kernel, s) pair costs
one power (tau p)^gamma and a few products per node, and all factors share those nodes.
Results are cached per (kernel, s).  The sum over pieces is done at the working precision
(the ramp's cancellation S [X(s) - X(s - T/t0)] costs no digits of the result) and the
shifted times s = (t - t_i)/t0 are formed from the exact binary values of t, t_i, t0.

The method is checked against closed forms (:func:`series_factor`, :func:`step_relaxation`,
tests/test_timefactors_reference.py).

Kernels (1 - K*(s), s = p/t0 in 1/s):

* ``rabotnov(gamma, tau, r)``: (r + x)/(1 + x), x = (tau s)^gamma (principal branch), r = E_inf/E0;
* ``prony(g, taus)``: 1 - sum g_i + sum g_i tau_i s/(1 + tau_i s);
* ``elastic()``: 1.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence

import mpmath as mp

__all__ = [
    "FACTORS",
    "elastic",
    "factors_of_load",
    "prony",
    "rabotnov",
    "series_factor",
    "step_relaxation",
    "unit_factors",
]

#: factor names, in the order of :func:`unit_factors` and :func:`factors_of_load`
FACTORS = ("T1", "T2", "T3", "T4", "G1", "G2", "G3", "G4")

#: default Talbot nodes and working digits
M_DEFAULT = 72


def rabotnov(gamma: float, tau: float, r: float = 0.0) -> tuple:
    """A Rabotnov kernel: 1 - K*(s) = (r + (tau s)^gamma)/(1 + (tau s)^gamma)."""
    if not (0.0 < gamma <= 1.0 and tau > 0.0 and 0.0 <= r < 1.0):
        raise ValueError(f"rabotnov({gamma!r}, {tau!r}, {r!r}): need 0<gamma<=1, tau>0, 0<=r<1")
    return ("rabotnov", float(gamma), float(tau), float(r))


def prony(g: Sequence[float], taus: Sequence[float]) -> tuple:
    """A Prony kernel: R(t) = 1 - sum g_i (1 - e^(-t/tau_i))."""
    g, taus = tuple(map(float, g)), tuple(map(float, taus))
    if len(g) != len(taus) or not g or min(taus) <= 0.0 or min(g) < 0.0 or sum(g) >= 1.0:
        raise ValueError(f"prony({g!r}, {taus!r}): need g_i >= 0, sum g < 1, tau_i > 0")
    return ("prony", g, taus)


def elastic() -> tuple:
    """No relaxation: 1 - K* = 1."""
    return ("elastic",)


def _one_minus_K(kernel: tuple, s, log_s):
    """1 - K*(s) in mpmath (s in 1/s); ``log_s``: the principal log s (for Rabotnov)."""
    kind = kernel[0]
    if kind == "rabotnov":
        _, g, tau, r = kernel
        x = mp.exp(mp.mpf(g) * (mp.log(mp.mpf(tau)) + log_s))  # (tau s)^gamma, principal
        return (mp.mpf(r) + x) / (1 + x)
    if kind == "prony":
        _, gs, taus = kernel
        out = 1 - mp.fsum(mp.mpf(g) for g in gs)
        for g, tau in zip(gs, taus, strict=True):
            ts = mp.mpf(tau) * s
            out += mp.mpf(g) * ts / (1 + ts)
        return out
    if kind == "elastic":
        return mp.mpf(1)
    raise ValueError(f"kernel={kernel!r}: need rabotnov(...), prony(...) or elastic()")


@functools.lru_cache(maxsize=8)
def _talbot_rule(M: int, dps: int):
    """Node shapes w_j = theta_j (cot theta_j + i) (p_j = r w_j) and the weights
    c_j = e^(2M/5 w_j) (1 + i sigma_j) of the fixed Talbot rule (c_0 real, halved)."""
    with mp.workdps(dps):
        k = mp.mpf(2 * M) / 5
        shapes, logs, weights = [mp.mpf(1)], [mp.mpf(0)], [mp.exp(k) / 2]
        for j in range(1, M):
            th = j * mp.pi / M
            cot = mp.cot(th)
            w = th * mp.mpc(cot, 1)
            sigma = th + (th * cot - 1) * cot
            shapes.append(w)
            logs.append(mp.log(w))  # principal: 0 < arg w < pi
            weights.append(mp.exp(k * w) * mp.mpc(1, sigma))
        return tuple(shapes), tuple(logs), tuple(weights)


def _transforms(p, D, jump: bool):
    """The unit transforms whose regular part needs a contour, by factor name."""
    if jump:  # T_1 = 1/p is H(s); T_k = G_k = 0 for k >= 2
        return {"G1": D / p}
    p2 = p * p
    iD = 1 / D
    q = p2 * iD  # p^2/D
    q2 = q * q
    return {"G1": D / p2, "T2": iD, "T3": q * iD, "T4": q2 * iD, "G3": q, "G4": q2}


@functools.lru_cache(maxsize=1 << 16)
def unit_factors(kernel: tuple, s, t0: float, jump: bool, M: int = M_DEFAULT, dps: int = 0):
    """Regular parts of every factor of the unit jump (or slope) at tau = s > 0 (an mpf).

    Returns ``(values, sizes)``, tuples in the order of :data:`FACTORS` (mpf, at ``dps``
    digits, default M).  ``sizes``: (r/M) sum_j |term_j| of the Talbot sum, the scale of its
    absolute error (~10^(-0.6 M) sizes; a factor whose value is below ~1e-25 sizes -- the
    polynomial factors, e.g. every k >= 2 of an elastic kernel -- has no regular part).
    """
    dps = dps or M
    if not s > 0:
        raise ValueError(f"s={s!r}: need s > 0 (at the kink use the initial values)")
    shapes, logs, weights = _talbot_rule(M, dps)
    with mp.workdps(dps):
        s = mp.mpf(s)
        r = mp.mpf(2 * M) / (5 * s)
        acc: dict[str, mp.mpf] = {}
        size: dict[str, mp.mpf] = {}
        unit = r / mp.mpf(t0)  # p/t0 = unit w_j, in 1/s
        log_unit = mp.log(unit)
        for j, (w, lw, c) in enumerate(zip(shapes, logs, weights, strict=True)):
            p = r * w
            D = _one_minus_K(kernel, unit * w, log_unit + lw)
            cr, ci = (c.real, c.imag) if j else (c, 0)
            for name, v in _transforms(p, D, jump).items():
                term = cr * v.real - ci * v.imag if j else cr * mp.re(v)  # Re(c v)
                acc[name] = acc.get(name, 0) + term
                size[name] = size.get(name, 0) + abs(term)
        scale = r / M
        out = {name: v * scale for name, v in acc.items()}
        sizes = {name: v * scale for name, v in size.items()}
        if jump:
            out["T1"] = mp.mpf(1)
        else:
            out["T1"] = s
            out["G2"] = mp.mpf(0)  # G_2 = 1: an impulse at the kink only
        zero = mp.mpf(0)
        return tuple(out.get(n, zero) for n in FACTORS), tuple(sizes.get(n, zero) for n in FACTORS)


def _initial(kernel: tuple) -> float:
    """R(0+) = lim_{s->inf} 1 - K*(s): 1 for all three families (K*(s) -> 0)."""
    del kernel
    return 1.0


def factors_of_load(
    kernel: tuple,
    pieces: Sequence[tuple[float, float, float]],
    t: Sequence[float],
    *,
    t0: float,
    h: float = 1.0,
    M: int = M_DEFAULT,
    dps: int = 0,
    sizes: bool = False,
):
    """Regular parts of T_1..T_4, G_1..G_4 of a load at the times ``t`` (s), as floats.

    ``pieces``: (t_i, J_i, S_i) in s, m and m/s; weights J_i/h and S_i t0/h.  Pieces with
    t_i > t contribute nothing; a piece with t_i == t contributes its initial values (the
    jump J_i R(0+) to G_1 and J_i to T_1, nothing else: the regular parts of k >= 2 start
    after the kink).  Returns one tuple per time, in the order of :data:`FACTORS`; with
    ``sizes``, also the sums of |weight| x the Talbot sizes (the scale of the reference's
    absolute error, see :func:`unit_factors`), as a second list.
    """
    dps = dps or M
    out, out_sizes = [], []
    with mp.workdps(dps):
        T0 = mp.mpf(t0)
        for ti in t:
            acc = [mp.mpf(0)] * len(FACTORS)
            siz = [mp.mpf(0)] * len(FACTORS)
            for tk, jk, sk in pieces:
                d = mp.mpf(ti) - mp.mpf(tk)  # exact: both are doubles, dps >= 40
                if d < 0:
                    continue
                if d == 0:
                    if jk:
                        acc[FACTORS.index("T1")] += mp.mpf(jk) / h
                        acc[FACTORS.index("G1")] += mp.mpf(jk) / h * _initial(kernel)
                    continue
                s = d / T0
                for unit, w in ((True, mp.mpf(jk) / h), (False, mp.mpf(sk) * T0 / h)):
                    if w:
                        vals, size = unit_factors(kernel, s, t0, unit, M, dps)
                        acc = [a + w * v for a, v in zip(acc, vals, strict=True)]
                        siz = [a + abs(w) * v for a, v in zip(siz, size, strict=True)]
            out.append(tuple(float(a) for a in acc))
            out_sizes.append(tuple(float(a) for a in siz))
    return (out, out_sizes) if sizes else out


# --------------------------------------------------------------------------- closed forms


def _guard(lam, gamma, s) -> int:
    """Guard digits for a series in (-lam s^gamma)^l / Gamma(gamma l + b): the largest term
    is ~exp((lam s^gamma)^(1/gamma))."""
    z = float(lam) * float(s) ** gamma
    return int(z ** (1.0 / gamma) / math.log(10.0)) + 15 if z > 0 else 10


def _prabhakar_inverse(gamma, beta, rho: int, lam, s, digits: int):
    """Regular part of p^(gamma rho - beta) / (p^gamma + lam)^rho at s > 0:
    s^(beta-1) E^rho_(gamma,beta)(-lam s^gamma) = sum_l (rho)_l (-lam)^l s^(gamma l + beta - 1)
    / (l! Gamma(gamma l + beta)) (the termwise Hankel inverse; 1/Gamma = 0 at its poles)."""
    with mp.workdps(digits + _guard(lam, float(gamma), s)):
        g, b, lam, s = mp.mpf(gamma), mp.mpf(beta), mp.mpf(lam), mp.mpf(s)
        z = -lam * s**g
        tol = mp.mpf(10) ** (-(digits + 5))
        total, l, coef, small = mp.mpf(0), 0, mp.mpf(1), 0  # coef = (rho)_l z^l / l!
        while True:
            term = coef * mp.rgamma(g * l + b)
            total += term
            if lam == 0 or rho == 0:
                break
            # past the largest term (g l + b > |z|^(1/g) + 2): stop after 3 negligible terms
            small = small + 1 if abs(term) <= tol * abs(total) else 0
            if small >= 3 and g * l + b > abs(z) ** (1 / g) + 2:
                break
            coef *= (rho + l) * z / (l + 1)
            l += 1
        return total * s ** (b - 1)


def series_factor(name: str, gamma: float, tau: float, r: float, s, t0: float, digits=40):
    """Closed form of the regular part of T_k or G_k (k >= 2) of the unit slope of a Rabotnov
    kernel at tau = s, by binomial expansion and the three-parameter Mittag-Leffler function.

    With x = (c p)^gamma, c = tau/t0, lam = r c^(-gamma):
    1/D = (1 + x)/(r + x) = 1 + (1 - r)/(r + x), so for m >= 0, n = 2(k - 2),

        p^n / D^m = sum_j C(m, j) (1 - r)^j c^(-gamma j) p^n (p^gamma + lam)^(-j),

    and p^n (p^gamma + lam)^(-j) = p^(gamma j - beta)/(p^gamma + lam)^j with beta = gamma j - n
    (the j = 0 term is the polynomial p^n: no regular part).  T_k has m = k - 1, G_k m = k - 2.
    The series cancels like exp(r^(1/gamma) t/tau): guard digits are added for that.
    """
    kind, k = name[0], int(name[1])
    if k < 2:
        raise ValueError("series_factor: orders k >= 2 only")
    m = k - 1 if kind == "T" else k - 2
    n = 2 * (k - 2)
    with mp.workdps(digits + 10):
        c = mp.mpf(tau) / mp.mpf(t0)
        g = mp.mpf(gamma)
        lam = mp.mpf(r) * c ** (-g)
        total = mp.mpf(0)
        for j in range(1, m + 1):
            w = mp.binomial(m, j) * (1 - mp.mpf(r)) ** j * c ** (-g * j)
            total += w * _prabhakar_inverse(g, g * j - n, j, lam, s, digits + 10)
        return total


def step_relaxation(gamma: float, tau: float, r: float, t, digits: int = 40):
    """G_1 of a unit step for a Rabotnov kernel: R(t) = r + (1 - r) E_gamma(-(t/tau)^gamma),
    by the power series of the Mittag-Leffler function with the guard digits it needs."""
    x = (float(t) / float(tau)) ** gamma
    with mp.workdps(digits + int(x ** (1.0 / gamma) / math.log(10.0)) + 15):
        g = mp.mpf(gamma)
        z = -((mp.mpf(t) / mp.mpf(tau)) ** g)
        tol = mp.mpf(10) ** (-(digits + 5))
        total, l, zl, small = mp.mpf(0), 0, mp.mpf(1), 0
        while True:
            term = zl * mp.rgamma(g * l + 1)
            total += term
            small = small + 1 if abs(term) <= tol * abs(total) else 0
            if small >= 3 and g * l + 1 > abs(z) ** (1 / g) + 2:
                break
            zl *= z
            l += 1
        return mp.mpf(r) + (1 - mp.mpf(r)) * total
