"""Creep: the motion that a prescribed force history produces (the hereditary law inverted).

At order 1 of the eps-expansion (2.9) every force of the model is the elastic one times the
hereditary response of the displacement, F(t) = k int_0^t R(t - s) du(s), i.e. in the Laplace
domain F* = k (1 - K*(p)) u*.  A prescribed force therefore gives

    u(t) = (1/k) L^-1[ F*(p) / (1 - K*(p)) ](t) = (1/k) int_0^t J(t - s) dF(s),

with the creep function J = L^-1[1 / (p (1 - K*(p)))] (J(0+) = 1/R(0+); for the Rabotnov kernel
J(t) = 1 + (1 - r)/r (1 - E_gamma(-r (t/tau)^gamma)), r = E_inf/E0, and
J(t) = 1 + (t/tau)^gamma / Gamma(1 + gamma) for r = 0).  The inversion is the evaluation core's:
the load is split into shifted steps and ramps (:func:`pdlsym.inversion.shifted_pieces`) and
1/(p (1 - K*)), 1/(p^2 (1 - K*)) are inverted on one :class:`pdlsym.inversion.Contour` at all
shifted times, with 1 - K* from :func:`pdlsym.kernels.one_minus_K_star`.

The order-eps corrections (inertia, eps ~ 6e-16 for the paper's constants) are not included.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _validate as _v
from .inversion import DEFAULT_DELTA, DEFAULT_WINDOW, Contour, shifted_pieces
from .kernels import Kernel, one_minus_K_star
from .loads import Load

__all__ = ["creep_response"]


def creep_response(
    kernel: Kernel,
    load: Load,
    t: ArrayLike,
    *,
    N: int | None = None,
    window: float = DEFAULT_WINDOW,
    delta: float = DEFAULT_DELTA,
) -> NDArray[np.float64]:
    """c(t) = L^-1[y*(p) / (1 - K*(p))](t) = int_0^t J(t - s) dy(s) for a load history y(t).

    The inverse of :func:`pdlsym.inversion.response` (which gives int R dy): a force history
    divided by an elastic stiffness goes in, the creeping displacement comes out, in the
    units of ``y``.  ``t`` in s, any shape, >= 0; at t = t_i a jump J_i gives J_i / R(0+)
    (initial-value theorem).
    """
    if not isinstance(kernel, Kernel):
        raise ValueError(f"kernel={kernel!r} is invalid: need a pdlsym Kernel")
    if not isinstance(load, Load):
        raise ValueError(f"load={load!r} is invalid: need a pdlsym load (Step, Ramp, History)")
    x = _v.times(t)
    flat = x.ravel()
    out = np.zeros(flat.size)
    jump0, idx, s, jumps, slopes = shifted_pieces(load, flat)
    out += jump0 / kernel.initial
    if idx.size:
        c = Contour(s, N=N, window=window, delta=delta)
        z = c.nodes
        inv = 1.0 / one_minus_K_star(kernel, z)[0]
        vals: list[Any] = []
        if np.any(jumps != 0.0):
            vals.append(inv / z)
        if np.any(slopes != 0.0):
            vals.append(inv / (z * z))
        res = c.apply(np.stack(vals))
        k = 0
        w = np.zeros(s.size)
        if np.any(jumps != 0.0):
            w += jumps * res[k]
            k += 1
        if np.any(slopes != 0.0):
            w += slopes * res[k]
        out += np.bincount(idx, weights=w, minlength=flat.size)
    return out.reshape(x.shape)
