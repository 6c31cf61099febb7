"""Accuracy map of pdlsym.timefactors (orders 2-4) against the independent mpmath reference
(tests/independent/timefactors.py), on a hand-written recurrence module with four orders.

The documented accuracy (docs/numerics.md: a pure slope, t >= 30 s) must hold, and the
targets of issue 24 with the engine's contours anchored at each time: the same accuracy for a
ramp pointwise from 1 s after its kink, for a 5-piece history relative to the largest factor
of the curve (pointwise it is limited where the pieces cancel: 1.3e-11 for T_2 at 36000 s,
27000 s after the last kink, measured), and a value at t that does not depend on the other
times in the call.
"""

from __future__ import annotations

import types

import numpy as np
import pytest
from independent import timefactors as ref

from pdlsym import History, Rabotnov, Ramp, Superposition, timefactors
from pdlsym.solution import Solution

T0 = 3600.0
KERNELS = [(g, tau, r) for g in (0.3, 0.7) for tau in (10.0, 550.0) for r in (0.0, 0.2)]
DOC_RTOL = {2: 1e-12, 3: 5e-9, 4: 2e-6}  # docs/numerics.md, a pure slope at t >= 30 s
TARGET = {2: 1e-12, 3: 1e-9, 4: 1e-6}  # issue 24: for every load, from 1 s after a kink


def _module(orders: int = 4):
    mod = types.ModuleType("recurrence_module")
    mod.SPEC = {"name": "recurrence", "harmonic": 1, "orders": orders, "plane": "strain"}
    mod.HARMONIC, mod.ORDERS, mod.PLANE, mod.BOUNDARY = 1, orders, "strain", "rigid"
    mod.STRESS_COMPONENTS = ("rr", "pp", "rp", "zz")
    mod.ANGULAR = {"u": "cos", "v": "sin", "rr": "cos", "pp": "cos", "rp": "sin", "zz": "cos"}

    def time_factors(p, f, U0hat, U0init):
        p, f, U0hat, U0init = np.broadcast_arrays(*map(np.asarray, (p, f, U0hat, U0init)))
        T = [U0hat + 0j, -(p * p * U0hat - p * U0init) / f]
        for _ in range(2, orders):
            T.append(-p * p * T[-1] / f)
        return np.stack(T)

    def fields(r, nu, b, b1):
        r = np.asarray(r, dtype=float)
        W = np.stack([np.stack([r**k, -(r**k)]) for k in range(1, orders + 1)])
        S = np.stack([np.stack([k * r, r, -r, nu * r]) for k in range(1, orders + 1)])
        return W, S

    mod.time_factors, mod.fields = time_factors, fields
    mod.order0_fields = lambda r, nu, b, b1: tuple(x[0] for x in fields(r, nu, b, b1))
    return Solution.from_module(mod)


def _worst(load, t, kind, company: int = 1, curve: bool = False):
    """Worst pointwise relative error per order 2..4 over KERNELS and t (``curve``: relative
    to the largest value of the curve), each time evaluated in a call with ``company - 1``
    other log-spaced times."""
    sol = _module()
    ks = [Rabotnov(*k) for k in KERNELS]
    letter = "G" if kind == "stress" else "T"
    got = np.empty((4, len(ks), t.size))
    others = np.geomspace(1.0, 36000.0, company - 1) * (1 + 1e-9) if company > 1 else []
    for i, ti in enumerate(t):
        tt = np.concatenate([[ti], others])
        got[:, :, i] = timefactors.time_factors(sol, ks, load, tt, t0=T0, h=1.0, kind=kind)[..., 0]
    worst = {}
    for j, k in enumerate(KERNELS):
        want = np.array(ref.factors_of_load(ref.rabotnov(*k), load.pieces(), t.tolist(), t0=T0)).T
        for order in (2, 3, 4):
            if kind == "stress" and order == 2:
                continue  # G_2 of a displacement load is impulses only
            w = want[ref.FACTORS.index(f"{letter}{order}")]
            scale = np.max(np.abs(w)) if curve else np.abs(w)
            e = np.max(np.abs(got[order - 1, j] - w) / scale)
            worst[order] = max(worst.get(order, 0.0), float(e))
    return worst


@pytest.mark.parametrize("kind", ["displacement", "stress"])
def test_a_pure_slope_meets_the_documented_accuracy(kind) -> None:
    slope = Superposition(((0.0, 0.0, 1.0 / T0),))
    worst = _worst(slope, np.array([30.0, 300.0, 3600.0, 36000.0]), kind)
    for order, e in worst.items():
        assert e <= DOC_RTOL[order], (order, e)


RAMP = Ramp(1.0, 20.0)
HISTORY = History((0.0, 20.0, 200.0, 2000.0, 9000.0), (0.2, 1.0, 0.7, 0.9, 0.4))


@pytest.mark.parametrize(
    ("load", "curve", "company"),
    # the history among other times in make test-long (the ramp shows the independence of
    # the call's other times in make test; the history alone is checked in both)
    [
        (RAMP, False, 1),
        (RAMP, False, 11),
        (HISTORY, True, 1),
        pytest.param(HISTORY, True, 11, marks=pytest.mark.long),
    ],
    ids=["ramp", "ramp-in-grid", "history", "history-in-grid"],
)
def test_real_loads_meet_the_target_accuracy(load, curve, company) -> None:
    t = np.array([21.0, 30.0, 201.0, 300.0, 2001.0, 3600.0, 9001.0, 36000.0])
    worst = _worst(load, t, "displacement", company, curve)
    for order, e in worst.items():
        assert e <= TARGET[order], (order, e)


def test_a_value_does_not_depend_on_the_other_times_in_the_call() -> None:
    sol = _module()
    k = Rabotnov(0.3, 550.0, 0.0)
    alone = timefactors.time_factors(sol, k, RAMP, [300.0], t0=T0, h=1.0, kind="displacement")
    grid = np.concatenate([[300.0], np.geomspace(1.0, 36000.0, 10) * (1 + 1e-9)])
    many = timefactors.time_factors(sol, k, RAMP, grid, t0=T0, h=1.0, kind="displacement")
    np.testing.assert_array_equal(many[1:, 0, 0], alone[1:, 0, 0])  # bitwise
