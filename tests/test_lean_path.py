"""The lean evaluation path: caches change the cost, not the values.

* order 1 of the engine equals the Mittag-Leffler and Prony closed forms, many kernels at once
  as each alone;
* plans, memoised fields and angular factors never leak between loads, times, kernels or
  calls (a result a caller mutates does not change the next call);
* the single-kernel and batched kernel evaluations agree;
* order0_fields (two LU solves on new parameter sets) agrees with fields()[0] (the shared
  inverse) to 1e-13 per component over thin and nearly incompressible ligaments (both are
  within 4e-14 of the 60-digit closed form there; bench/accuracy.py).
"""

from __future__ import annotations

import numpy as np
import pdlsym_generated
import pytest

from pdlsym import History, Model, Prony, Rabotnov, Ramp, Step, engine, timefactors
from pdlsym.inversion import response
from pdlsym.kernels import one_minus_K_star, one_minus_K_star_unchecked

T = np.logspace(0.0, np.log10(36000.0), 37)
LOADS = {
    "step": Step(2e-7),
    "ramp": Ramp(2e-7, 600.0),
    "history": History([0.0, 30.0, 900.0, 4000.0], [0.0, 1e-7, 2e-7, 1.5e-7]),
}


def _cold() -> None:
    engine._cached.cache_clear()


@pytest.mark.parametrize("name", sorted(LOADS))
def test_order1_matches_the_closed_forms(name):
    """Against the closed forms (Mittag-Leffler, Prony exponentials: inversion.response
    method="closed"), for several kernels in one call and each alone."""
    load = LOADS[name]
    kernels = (Rabotnov(), Rabotnov(0.7, 80.0, 0.1), Prony((0.3, 0.4), (20.0, 900.0)))
    m = Model()
    sol = m.solution
    ref = np.array([response(k, load, T, method="closed") / m.h for k in kernels])
    scale = np.max(np.abs(ref), axis=-1)
    _cold()
    many = timefactors.time_factors(sol, kernels, load, T, t0=m.t0, h=m.h, orders=1)[0]
    one = np.array(
        [timefactors.time_factors(sol, k, load, T, t0=m.t0, h=m.h, orders=1)[0, 0] for k in kernels]
    )
    err = np.max(np.abs(many - ref), axis=-1) / scale
    assert np.all(err <= 1e-12), err
    assert np.max(np.abs(many - one)) <= 1e-15 * np.max(scale)


def test_lean_stress_matches_the_closed_form():
    """sigma_rr(b, 0, t) of a step = E0 S_1(b) u0/h R(t), R by pymittagleffler (Garrappa)."""
    m = Model().replace(kernel=Rabotnov(0.3, 550.0, 0.05))
    u0 = 2e-7
    _, S = m.solution.unit_fields(np.asarray(m.b / m.h), m.nu, m.b / m.h, m.b1 / m.h, 1)
    want = m.E0 * S[0, 0] * u0 / m.h * m.kernel.relaxation(T)
    for _ in range(2):  # cold plan, then the cached plan
        got = m.stress(m.b, 0.0, T, Step(u0)).rr
        assert np.max(np.abs(got / want - 1)) <= 1e-13
    for t in T[::9]:  # one time per call
        got = m.stress(m.b, 0.0, float(t), Step(u0)).rr
        assert abs(got / (want[np.searchsorted(T, t)]) - 1) <= 1e-13


def test_plans_are_keyed_by_load_times_and_kernel():
    m = Model()
    other = m.replace(kernel=Rabotnov(0.6, 100.0))
    warm = {}
    for name, load in LOADS.items():  # interleaved: every plan is reused by a later call
        for model in (m, other):
            warm[name, model.kernel] = model.stress(m.b, 0.0, T, load).rr
            warm[name, model.kernel, "late"] = model.stress(m.b, 0.0, T[5:], load).rr
    for (name, kernel, *late), got in warm.items():
        _cold()
        model = m.replace(kernel=kernel)
        want = model.stress(m.b, 0.0, T[5:] if late else T, LOADS[name]).rr
        np.testing.assert_array_equal(got, want)


def test_results_are_fresh_arrays():
    """Memoised fields and angles are read-only inside; what a caller gets is its own."""
    m = Model()
    load = LOADS["ramp"]
    s = m.stress(m.b, 0.3, T, load)
    keep = s.rr.copy()
    s.rr[:] = 0.0
    s.pp[:] = np.nan
    again = m.stress(m.b, 0.3, T, load)
    np.testing.assert_array_equal(again.rr, keep)
    assert np.all(np.isfinite(again.pp))
    d = m.displacement(m.b1, 0.3, T, load)
    d.ur[:] = 1.0
    assert not np.any(m.displacement(m.b1, 0.3, T, load).ur == 1.0)
    f = m.reaction_force(T, load)
    f[:] = 0.0
    assert np.all(m.reaction_force(T, load) != 0.0)


def test_single_and_batched_kernels_agree():
    rng = np.random.default_rng(3)
    z = (rng.uniform(-5, 5, 64) + 1j * rng.uniform(0, 5, 64)) * 10.0 ** rng.uniform(-4, 4, 64)
    ks = (Rabotnov(0.3, 550.0), Rabotnov(0.9, 2.0, 0.2), Prony((0.5,), (10.0,)))
    batched = one_minus_K_star(ks, z)
    for i, k in enumerate(ks):
        one = one_minus_K_star_unchecked((k,), z, np.log(z))[0]
        np.testing.assert_allclose(one, batched[i], rtol=4e-16, atol=0)


@pytest.mark.parametrize("name", sorted(pdlsym_generated.MODULES))
def test_order0_propagator_agrees_with_the_all_orders_one(name):
    g = pdlsym_generated.load(name)
    if getattr(g, "OUTER", "rigid") == "bone":
        pytest.skip("the two-layer module's fields take beta (p-dependent): no propagator")
    b = 0.2122
    for nu in (0.28, 0.49, 0.4999):
        for q in (1.001, 1.03, 1.2, 5.0):
            r = np.linspace(b, b * q, 9)
            r[-1] = b * q
            d1, s1 = g.order0_fields(r, nu, b, b * q)  # order 1 alone: a 4 x 4 exponential
            d, s = g.fields(r, nu, b, b * q)  # every order: one block-triangular exponential
            for got, ref in ((d1, d[0]), (s1, s[0])):
                scale = np.max(np.abs(ref), axis=-1)
                err = np.max(np.abs(got - ref), axis=-1) / np.where(scale > 0, scale, 1.0)
                assert np.all(err <= 1e-13), f"{name} nu={nu} b1/b={q}: {err.max():.1e}"
