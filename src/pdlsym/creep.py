"""Creep: the motion that a prescribed force history produces (the hereditary law inverted).

At order 1 of the eps-expansion (2.9) every force of the model is the elastic one times the
hereditary response of the displacement, F(t) = k int_0^t R(t - s) du(s), i.e. in the Laplace
domain F* = k (1 - K*(p)) u*.  A prescribed force therefore gives

    u(t) = (1/k) L^-1[ F*(p) / (1 - K*(p)) ](t) = (1/k) int_0^t J(t - s) dF(s),

with the creep function J = L^-1[1 / (p (1 - K*(p)))] (J(0+) = 1/R(0+); for the Rabotnov kernel
J(t) = 1 + (1 - r)/r (1 - E_gamma(-r (t/tau)^gamma)), r = E_inf/E0, and
J(t) = 1 + (t/tau)^gamma / Gamma(1 + gamma) for r = 0).  It is the evaluation core's force control: the history is wrapped as a
:class:`pdlsym.Force` of unit stiffness and its order-1 displacement factor T_1 = F*/(1 - K*) is
inverted by :func:`pdlsym.timefactors.time_factors` (one contour for all shifted pieces).

The order-eps corrections (inertia, eps ~ 6e-16 for the paper's constants) are not included.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import timefactors
from .forces import Force
from .kernels import Kernel
from .loads import Load
from .solution import Solution

__all__ = ["creep_response"]


def creep_response(
    solution: Solution,
    kernel: Kernel | Sequence[Kernel],
    load: Load,
    t: ArrayLike,
    **opts: Any,
) -> NDArray[np.float64]:
    """``c(t) = L^-1[y*(p) / (1 - K*(p))](t)`` = int_0^t J(t - s) dy(s) for a load history y(t).

    The inverse of :func:`pdlsym.inversion.response` (which gives int R dy): a force history
    divided by an elastic stiffness goes in, the creeping displacement comes out, in the
    units of ``y``.  ``t`` in s, any shape, >= 0; at t = t_i a jump J_i gives J_i / R(0+)
    (initial-value theorem).  ``solution`` is the model's bound module (its T_1 is used).
    One kernel gives the shape of ``t``; a sequence of K kernels (all on the same contour
    nodes) gives ``(K, *t.shape)``.
    """
    many = not isinstance(kernel, Kernel)
    ks: tuple[Kernel, ...] = (kernel,) if isinstance(kernel, Kernel) else tuple(kernel)
    for k in ks:
        if not isinstance(k, Kernel):
            raise ValueError(f"kernel={k!r} is invalid: need a pdlsym Kernel")
    if not isinstance(load, Load):
        raise ValueError(f"load={load!r} is invalid: need a pdlsym load (Step, Ramp, History)")
    X = timefactors.time_factors(
        solution,
        ks,
        Force(load),
        t,
        t0=1.0,
        h=1.0,
        kind="displacement",
        orders=1,
        stiffness=1.0,
        **opts,
    )
    return X[0] if many else X[0, 0]
