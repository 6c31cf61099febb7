"""1 - K* of Rabotnov kernels on an engine plan's nodes (a real exponential per row times a
complex one per unit node) against mpmath at 30 digits, for one kernel and many, from
the overflow of (tau p)^gamma to its underflow."""

from __future__ import annotations

import itertools

import mpmath as mp
import numpy as np
import pytest

from pdlsym import Rabotnov, Ramp, Step, engine
from pdlsym.kernels import one_minus_K_star_nodes

KERNELS = [
    Rabotnov(g, tau, r)
    for g, tau, r in itertools.product((0.05, 0.3, 1.0), (1e-6, 550.0, 1e300), (0.0, 0.3))
]
TIMES = np.array([1e-3, 3600.0, 1e8])


def _reference(k: Rabotnov, p: complex) -> complex:
    with mp.workdps(30):
        x = mp.power(mp.mpf(k.tau) * mp.mpc(p), k.gamma)  # principal branch
        return complex((k.relaxed_ratio + x) / (1 + x))


@pytest.mark.parametrize("load", [Step(1.0), Ramp(1.0, 50.0)], ids=["step", "ramp"])
def test_plan_nodes_against_mpmath(load):
    plan, _ = engine.plan(load, TIMES, t0=3600.0)
    zt0 = plan.zt0
    many = one_minus_K_star_nodes(tuple(KERNELS), plan)
    for i, k in enumerate(KERNELS):
        one = one_minus_K_star_nodes((k,), plan)[0]
        ref = np.array([[_reference(k, p) for p in row] for row in zt0])
        for got in (one, many[i]):
            assert np.all(np.isfinite(got))
            err = np.max(np.abs(got - ref) / np.abs(ref))
            assert err <= 1e-13, (k, err)  # measured: 3.6e-15
