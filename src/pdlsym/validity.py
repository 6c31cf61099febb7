"""Where the model is valid: parameter ranges, the bound on eps, and the window after kinks.

The runtime refuses, by name, every input for which it could not return finite and accurate
numbers (docs/evaluation.md, "Validation rules"):

* **eps <= EPS_MAX.**  The quasi-static expansion (2.9) is a series in eps = rho h^2 (1 + nu)
  (1 - 2 nu) / (E0 t0^2); its terms grow by ~eps (t0/s)^2 from one order to the next at a
  time s after a kink (T_(k+1) = -p^2 T_k / f with ``abs(f)`` ~ 1), so eps ~ 1 leaves no time at
  which it converges.  The paper's eps is 6e-16.
* **Geometry.**  b/h and b1/h in [RADIUS_RATIO_MIN, RADIUS_RATIO_MAX] and a relative thickness
  (b1 - b)/b >= THICKNESS_RATIO_MIN: the fields of a thinner annulus cancel in r^2 and r^-2
  and lose ~1e-16 / ratio^2 (measured: boundary conditions met to 8e-9 u0 at the bound for
  nu <= 0.4999, to 3e-12 u0 at nu = 0.3; 3e+1 u0 at ratio 1e-9).
* **t0 in [T0_MIN, T0_MAX], t <= TAU_MAX t0.**  t0 only scales time (tau = t/t0; eps t0^2 is
  independent of t0), but the contour works in tau, and its nodes ~1/tau overflow their
  squares outside 1e-150 <= tau <= 1e150; a shifted time t - t_i < 1e-150 t0 counts as
  the kink itself (the limit s -> 0+).
* **Kink window.**  Within kink_window(eps, t0) = t0 sqrt(eps) = h sqrt(rho (1+nu)(1-2nu)/E0)
  after a kink -- the time inertia needs to matter, about that of an elastic wave along the
  root height -- the quasi-static expansion is not valid: the order-eps displacement grows
  like (t - t_i)^(gamma - 1) there (Rabotnov kernel) and the impulses at the kink, which
  carry the inertia, are not represented (at 1e-30 s after a step the order-eps term was
  5e37 times the stress under a Force, 3.5e37 times the displacement under a Ramp).  Inside
  the window every result is the quasi-static order alone (:func:`in_kink_window`, applied
  to the time factors by :meth:`pdlsym.transfer.Separable.factors`; a coupled transfer is
  quasi-static anyway): the reaction under a Force is -F(t) exactly
  (:func:`pdlsym.quantities.reaction`).  Displacements with ``orders >= 2`` warn
  (:class:`ExpansionWarning`) at such times, and wherever the order-eps correction exceeds
  CORRECTION_MAX max ``abs(u0)`` so far.  For the paper's parameters the window is 89 us;
  just after it the order-eps term is 3e-7 of the response (a step of that size at the
  window's end).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "EPS_MAX",
    "ExpansionWarning",
    "OrdersWarning",
    "check_eps",
    "check_finite",
    "check_geometry",
    "check_t0",
    "in_kink_window",
    "kink_window",
    "order_sizes",
    "orders_warning",
    "warn_invalid_expansion",
]

#: largest accepted eps (the expansion's small parameter)
EPS_MAX = 1e-2
#: largest order-eps correction of a displacement (relative to order 1) returned silently
CORRECTION_MAX = 1e-2
T0_MIN, T0_MAX = 1e-9, 1e12
RADIUS_RATIO_MIN, RADIUS_RATIO_MAX = 1e-6, 1e6
THICKNESS_RATIO_MIN = 1e-3


class ExpansionWarning(UserWarning):
    """Results at times where the eps-expansion (2.9) is not valid (see :mod:`pdlsym.validity`)."""


class OrdersWarning(UserWarning):
    """eps-orders of a spec that cannot change a result at the model's constants
    (:func:`orders_warning`)."""


#: relative size below which an eps-order cannot change a double-precision result
ORDER_NEGLIGIBLE = 2.0**-52


def order_sizes(solution, eps: float, nu: float, b: float, b1: float) -> NDArray[np.float64]:
    """Size of each eps-order's stress relative to order 1, k = 1 .. orders.

    eps^(k-1) max abs(S_k(b)) / max abs(S_1(b)) over the stress components of the unit fields
    at the root surface (``b``, ``b1`` divided by h): the order's share of the stress
    eps^(k-1) G_k S_k a time t0 after a kink, where the time factors are of the size of
    G_1 (closer to a kink the share grows like (t0/s)^(2(k-1)), the module docstring).
    """
    _, S = solution.unit_fields(b, nu, b, b1)
    mag = np.max(np.abs(np.asarray(S).reshape(S.shape[0], -1)), axis=1)
    return eps ** np.arange(len(mag), dtype=float) * mag / mag[0]


def orders_warning(
    solution, orders: int, eps: float, t0: float, nu: float, b: float, b1: float
) -> str | None:
    """A message when the highest of ``orders`` eps-orders is below double precision
    (:data:`ORDER_NEGLIGIBLE`) at these constants, else None.

    Names eps, the highest order's relative size (:func:`order_sizes`), the number of orders
    that does matter, and the time after a kink within which the highest order still exceeds
    double precision.  ``b``, ``b1`` are divided by h.  At the paper's constants
    (eps = 6.1e-16, t0 = 1 h) the eps^2 term of an orders-3 spec is of order 1e-31.
    """
    if orders < 2 or getattr(solution, "outer", "rigid") != "rigid":
        return None
    size = order_sizes(solution, eps, nu, b, b1)[:orders]
    if not size[-1] < ORDER_NEGLIGIBLE:
        return None
    keep = max(k + 1 for k in range(orders) if k == 0 or size[k] >= ORDER_NEGLIGIBLE)
    within = t0 * (size[-1] / ORDER_NEGLIGIBLE) ** (1 / (2 * (orders - 1)))
    return (
        f"orders={orders} of spec {solution.name!r} is numerically irrelevant here: at "
        f"eps={eps:.3g} the eps^{orders - 1} term is {size[-1]:.2g} of the order-1 stress "
        f"(r = b, a time t0 = {t0:g} s after a kink), below double precision "
        f"{ORDER_NEGLIGIBLE:.2g}; results equal orders = {keep} except within {within:.2g} s "
        "of a kink"
    )


def check_eps(rho: float, h: float, nu: float, E0: float, t0: float) -> float:
    """eps, computed without overflow; a ValueError naming the parameters if eps > EPS_MAX."""
    from .quantities import eps

    value = float(eps(rho, h, nu, E0, t0))
    if not value <= EPS_MAX:
        raise ValueError(
            f"eps={value!r} is out of range: need eps = rho h^2 (1+nu)(1-2nu) / (E0 t0^2) "
            f"<= {EPS_MAX:g} for the eps-expansion to hold (rho={rho!r}, h={h!r}, nu={nu!r}, "
            f"E0={E0!r}, t0={t0!r})"
        )
    return value


def check_geometry(b: float, b1: float, h: float) -> None:
    """0 < b < b1, radii within the supported multiples of h, thickness not too small."""
    if not 0 < b < b1:
        raise ValueError(f"b={b!r}, b1={b1!r} are out of range: need 0 < b < b1")
    for name, r in (("b", b), ("b1", b1)):
        if not RADIUS_RATIO_MIN <= r / h <= RADIUS_RATIO_MAX:
            raise ValueError(
                f"{name}={r!r} m is out of range for h={h!r} m: need "
                f"{RADIUS_RATIO_MIN:g} <= {name}/h <= {RADIUS_RATIO_MAX:g}"
            )
    if not (b1 - b) / b >= THICKNESS_RATIO_MIN:
        raise ValueError(
            f"b1={b1!r} m is out of range for b={b!r} m: need (b1 - b)/b >= "
            f"{THICKNESS_RATIO_MIN:g} (a thinner annulus loses ~1e-16/ratio^2 to cancellation)"
        )


def check_t0(t0: float) -> None:
    if not T0_MIN <= t0 <= T0_MAX:
        raise ValueError(
            f"t0={t0!r} s is out of range: need {T0_MIN:g} <= t0 <= {T0_MAX:g} s (t0 only "
            "scales time; the default is 1 h)"
        )


def kink_window(eps: float, t0: float) -> float:
    """t0 sqrt(eps), s: after a kink, the time scale on which inertia is not negligible."""
    return t0 * math.sqrt(eps)


def in_kink_window(load, t, window) -> NDArray[np.bool_]:
    """True where a time lies in [t_i, t_i + window) after a kink t_i of ``load``.

    ``t`` and ``window`` broadcast (a window per parameter column: shape (n, 1) against times
    (T,)).  Inside, only the quasi-static order is valid (module docstring, "Kink window")."""
    t = np.asarray(t, dtype=float)
    w = np.asarray(window, dtype=float)
    shape = np.broadcast_shapes(t.shape, w.shape)
    kinks = np.asarray(load.kinks, dtype=float)
    if not kinks.size:
        return np.zeros(shape, dtype=bool)
    # the last kink at or before each t: the window after an earlier kink ends before it
    # unless kinks are closer than the window, in which case the nearest one decides
    k = np.searchsorted(kinks, t, side="right") - 1
    s = t - kinks[np.maximum(k, 0)]
    return np.broadcast_to((k >= 0) & (s < w), shape)


def history_max(load, t: NDArray[np.float64]) -> NDArray[np.float64]:
    """max ``abs(u0(t'))`` over 0 <= t' <= t (m): the scale of the order-1 displacement (``abs(W_1)`` <= 1).

    u0 is piecewise linear, so the maximum is at a kink (either side of a jump) or at t."""
    kinks = np.asarray(load.kinks, dtype=float)
    at_t = np.abs(np.asarray(load.value(t), dtype=float))
    if not kinks.size:
        return at_t
    before = np.abs(np.asarray(load.value(np.nextafter(kinks, -np.inf).clip(0.0)), dtype=float))
    after = np.abs(np.asarray(load.value(kinks), dtype=float))
    peak = np.maximum.accumulate(np.maximum(before, after))
    k = np.searchsorted(kinks, t, side="right") - 1
    return np.maximum(at_t, np.where(k >= 0, peak[np.maximum(k, 0)], 0.0))


def warn_invalid_expansion(load, t, window: float, correction) -> None:
    """ExpansionWarning if some t lies in (t_i, t_i + window) after a kink t_i, or if the
    order-eps ``correction`` (m; broadcasts against t) exceeds CORRECTION_MAX times
    :func:`history_max`."""
    t = np.asarray(t, dtype=float)
    kinks = load.kinks
    big = np.abs(correction) > CORRECTION_MAX * history_max(load, t)
    if np.any(big):
        warnings.warn(
            f"the order-eps displacement exceeds {CORRECTION_MAX:g} max|u0| at {int(np.count_nonzero(big))} point(s): the eps-expansion is not "
            "valid there (pdlsym.validity; use orders=1 for the quasi-static response)",
            ExpansionWarning,
            stacklevel=3,
        )
        return
    if window <= 0 or not len(kinks):
        return
    s = t.ravel()[:, None] - np.asarray(kinks, dtype=float)[None, :]
    near = (s > 0) & (s < window)
    if np.any(near):
        i, k = np.argwhere(near)[0]
        warnings.warn(
            f"{int(np.count_nonzero(np.any(near, axis=1)))} time(s), e.g. t={float(t.ravel()[i])!r} s, "
            f"lie within {window:.3g} s after a load kink (t_i={float(kinks[k])!r} s), where "
            "the eps-expansion is invalid (inertia acts on that time scale): the result there "
            "is the quasi-static order alone (pdlsym.validity)",
            ExpansionWarning,
            stacklevel=3,
        )


def check_finite(what: str, value: NDArray[np.float64], context: str) -> NDArray[np.float64]:
    """``value`` if finite; otherwise a ValueError saying which inputs overflowed."""
    if not np.all(np.isfinite(value)):
        raise ValueError(
            f"{what} is not finite (overflow) for {context}: need smaller |u0|, E0 or slopes "
            "so that the result fits in a float64 (<= 1.8e308)"
        )
    return value
