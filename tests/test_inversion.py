"""Tests of pdlsym.inversion: contour inversions and the hereditary response."""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from pdlsym.inversion import DEFAULT_N, invert, invert_mpmath, response
from pdlsym.kernels import Elastic, Prony, Rabotnov
from pdlsym.loads import History, Load, Ramp, Step, Superposition

T_FINE = np.logspace(0.0, math.log10(36000.0), 2004)  # 1 s ... 10 h
RABOTNOV = Rabotnov(gamma=0.3, tau=550.0)
PRONY = Prony((0.3, 0.25, 0.25), (5.0, 300.0, 8000.0))
METHODS = ("hyperbola", "talbot")


def max_rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a / b - 1)))


def ml_series(alpha: mp.mpf, z: mp.mpf, digits: int = 40) -> mp.mpf:
    """E_alpha(z), z < 0, by its power series with the guard digits its cancellation needs."""
    guard = int(float(abs(z)) ** (1 / float(alpha)) / math.log(10)) + 10
    with mp.workdps(digits + guard):
        total, n, tol = mp.mpf(0), 0, mp.mpf(10) ** (-(digits + guard))
        while True:
            term = mp.mpf(z) ** n / mp.gamma(alpha * n + 1)
            total += term
            if n > 10 and abs(term) < tol:
                return +total
            n += 1


# ----------------------------------------------------------------------------- invert


@pytest.mark.parametrize("method", METHODS)
def test_known_transforms(method: str) -> None:
    t = np.logspace(-3, 5, 50)
    cases = [
        (lambda p: 1 / p**2, t),
        (lambda p: 1 / np.sqrt(p), 1 / np.sqrt(math.pi * t)),  # branch cut at p <= 0
    ]
    tol = 1e-13 if method == "hyperbola" else 5e-12  # fixed Talbot: ~1e-12 in double
    for F, f in cases:
        assert max_rel(invert(F, t, method=method), f) < tol
    # Contour methods are accurate in the absolute sense: e^{-t/100} decays to 0.
    f = invert(lambda p: 1 / (p + 1e-2), t, method=method)
    assert np.max(np.abs(f - np.exp(-1e-2 * t))) < tol


def test_rabotnov_relaxation_vs_40_digit_reference() -> None:
    t = T_FINE[::80]
    with mp.workdps(60):
        g = mp.mpf(0.3)
        ref = np.array([float(ml_series(g, -((mp.mpf(ti) / 550) ** g))) for ti in t])
    assert max_rel(invert(RABOTNOV.relaxation_transform, t), ref) < 1e-13


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("kernel", [RABOTNOV, PRONY], ids=["rabotnov", "prony"])
def test_relaxation_inversion_vs_closed_form(kernel, method: str) -> None:
    f = invert(kernel.relaxation_transform, T_FINE, method=method)
    assert max_rel(f, kernel.relaxation(T_FINE)) < 1e-12


@pytest.mark.parametrize("kernel", [RABOTNOV, PRONY], ids=["rabotnov", "prony"])
def test_relaxation_integral_inversion_vs_closed_form(kernel) -> None:
    f = invert(lambda p: kernel.relaxation_transform(p) / p, T_FINE)
    assert max_rel(f, kernel.relaxation_integral(T_FINE)) < 1e-12


def test_agrees_with_mpmath_reference() -> None:
    g, tau = mp.mpf(0.3), mp.mpf(550)

    def F_mp(p):
        x = (tau * p) ** g
        return x / (p * (1 + x))

    t = np.array([2.0, 700.0, 30000.0])
    ref = invert_mpmath(F_mp, t, dps=30)
    assert max_rel(invert(RABOTNOV.relaxation_transform, t), ref) < 1e-13
    assert max_rel(ref, RABOTNOV.relaxation(t)) < 1e-14


@pytest.mark.parametrize("method", METHODS)
def test_error_estimate_covers_actual_error(method: str) -> None:
    t = T_FINE[::10]
    f, err = invert(RABOTNOV.relaxation_transform, t, method=method, return_error=True)
    actual = np.abs(f - RABOTNOV.relaxation(t))
    assert err.shape == t.shape
    assert np.all(err >= actual)  # closed form good to ~1e-15
    assert np.max(err) < (1e-13 if method == "hyperbola" else 1e-11)
    # A too-coarse rule must be flagged.
    f8, err8 = invert(RABOTNOV.relaxation_transform, t, N=12, M=8, return_error=True, method=method)
    assert np.max(err8) > 1e-9
    assert np.all(err8 >= 0.5 * np.abs(f8 - RABOTNOV.relaxation(t)))


def test_more_nodes_converge() -> None:
    t = T_FINE[::20]
    exact = RABOTNOV.relaxation(t)
    errs = [max_rel(invert(RABOTNOV.relaxation_transform, t, N=n), exact) for n in (16, 24, 32)]
    assert errs[0] > errs[1] > errs[2]


def test_hyperbola_uses_upper_half_nodes_one_contour_per_time() -> None:
    seen = []

    def F(p):
        seen.append(p.copy())
        return 1 / (p + 1)

    t = np.logspace(0, 4, 500)
    invert(F, t)
    nodes = np.concatenate([s.ravel() for s in seen])
    assert len(seen) == 1  # every time's contour in one call
    assert np.all(nodes.imag > 0)  # conjugate symmetry: upper half only
    assert nodes.size == t.size * DEFAULT_N  # N nodes per time: the unit contour scaled by 1/t


def test_a_time_does_not_depend_on_the_other_times_of_the_call() -> None:
    """The engine's contours are anchored at each time: bitwise the same value alone and in
    any grid (issue 24: k = 2 at 300 s was 2.5e-13 alone and 7e-12 in an 11-time grid)."""
    t = np.array([1.0, 7.0, 300.0, 3600.0, 36000.0])
    grid = np.concatenate([np.logspace(0, 4.6, 11), t])
    together = invert(RABOTNOV.relaxation_transform, grid)[-t.size :]
    alone = np.array([invert(RABOTNOV.relaxation_transform, x) for x in t])
    assert np.array_equal(together, alone)


def test_window_splitting_handles_unsorted_and_shaped_times() -> None:
    t = np.array([[36000.0, 1.0, 17.0], [0.001, 5e5, 3.0]])
    f = invert(RABOTNOV.relaxation_transform, t)
    assert f.shape == (2, 3)
    assert max_rel(f, RABOTNOV.relaxation(t)) < 1e-12
    assert np.ndim(invert(RABOTNOV.relaxation_transform, 10.0)) == 0


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"t": [0.0, 1.0]}, "t"),
        ({"t": [-1.0]}, "t"),
        ({"t": [np.nan]}, "t"),
        ({"method": "stehfest"}, "method"),
        ({"N": 2}, "N"),
        ({"N": 32.5}, "N"),
        ({"method": "talbot", "M": 3}, "M"),
        ({"window": 1.0}, "window"),
        ({"delta": 2.0}, "delta"),
    ],
)
def test_invert_rejects_bad_input(kwargs: dict, name: str) -> None:
    args = {"t": [1.0, 2.0], **kwargs}
    t = args.pop("t")
    with pytest.raises(ValueError, match=name):
        invert(RABOTNOV.relaxation_transform, t, **args)


def test_invert_rejects_shape_changing_F() -> None:
    with pytest.raises(ValueError, match="shape"):
        invert(lambda p: np.ones(3, dtype=complex), [1.0])


# ----------------------------------------------------------------------------- response


def hereditary_ramp(kernel, u0: float, T: float, t: float) -> float:
    """Direct quadrature of g(t) = int_0^min(t,T) R(t - s) u0/T ds."""
    val, _ = quad(
        lambda s: float(kernel.relaxation(t - s)),
        0.0,
        min(t, T),
        epsabs=0,
        epsrel=1e-13,
        limit=400,
    )
    return val * u0 / T


@pytest.mark.parametrize("method", ["hyperbola", "closed"])
@pytest.mark.parametrize("kernel", [RABOTNOV, PRONY], ids=["rabotnov", "prony"])
def test_ramp_and_hold_vs_hereditary_integral(kernel, method: str) -> None:
    u0, T = 1e-4, 60.0
    t = np.concatenate([np.logspace(0, math.log10(36000.0), 14), [T, 30.0]])
    ref = np.array([hereditary_ramp(kernel, u0, T, ti) for ti in t])
    g = response(kernel, Ramp(u0, T), t, method=method)
    assert max_rel(g, ref) < (1e-12 if method != "talbot" else 1e-10)


def test_step_response_is_relaxation() -> None:
    g = response(RABOTNOV, Step(2e-4), T_FINE)
    assert max_rel(g, 2e-4 * RABOTNOV.relaxation(T_FINE)) < 1e-12


@pytest.mark.parametrize("method", ["hyperbola", "closed"])
def test_t_zero_gives_instantaneous_elastic_response(method: str) -> None:
    t = np.array([0.0, 0.0, 1.0])
    for kernel in (RABOTNOV, PRONY, Elastic()):
        g = response(kernel, Step(3e-4), t, method=method)
        assert g[0] == g[1] == 3e-4 * kernel.initial
        assert not np.any(np.isnan(g))
        assert response(kernel, Ramp(3e-4, 5.0), 0.0, method=method) == 0.0
        assert response(kernel, History([0.0, 2.0], [1e-4, 5e-4]), 0.0, method=method) == 1e-4
        assert response(kernel, History([4.0], [1e-4]), [0.0, 3.9], method=method).tolist() == [
            0.0,
            0.0,
        ]


def test_delayed_jump_at_its_own_time() -> None:
    # At t = t_i a jump contributes J_i * R(0+); earlier pieces contribute as usual.
    load = History([0.0, 10.0], [1e-4, 1e-4]) + History([10.0], [5e-5])
    g = response(RABOTNOV, load, [10.0])
    expected = 1e-4 * RABOTNOV.relaxation(10.0) + 5e-5 * RABOTNOV.initial
    assert g[0] == pytest.approx(expected, rel=1e-13)


def test_elastic_response_is_the_load() -> None:
    load = History([0.0, 3.0, 20.0, 50.0], [1e-4, 2e-4, -1e-4, 0.5e-4])
    t = np.linspace(0.0, 100.0, 101)
    np.testing.assert_allclose(response(Elastic(), load, t), load.value(t), rtol=1e-12, atol=1e-17)


def test_time_shift() -> None:
    load = History([0.0, 30.0, 90.0], [0.0, 1e-4, 0.5e-4])
    shifted = History([200.0, 230.0, 290.0], [0.0, 1e-4, 0.5e-4])
    t = np.linspace(200.0, 5000.0, 40)
    np.testing.assert_allclose(
        response(PRONY, shifted, t), response(PRONY, load, t - 200.0), rtol=1e-12, atol=1e-18
    )


def test_history_response_matches_closed_path() -> None:
    load = History([0.0, 10.0, 100.0, 1000.0], [2e-5, 1e-4, 1e-4, 0.0])
    t = np.array([[0.5, 10.0, 55.0], [100.0, 999.0, 20000.0]])
    g = response(RABOTNOV, load, t)
    assert g.shape == (2, 3)
    # After the unloading the response is a small difference of O(1e-4) terms: compare
    # relative to the load scale there.
    np.testing.assert_allclose(
        g, response(RABOTNOV, load, t, method="closed"), rtol=1e-11, atol=1e-12 * 1e-4
    )


finite = st.floats(-1e-3, 1e-3, allow_nan=False)


@st.composite
def histories(draw: st.DrawFn) -> History:
    n = draw(st.integers(1, 4))
    start = draw(st.sampled_from([0.0, 2.0]))
    gaps = draw(st.lists(st.floats(1.0, 500.0), min_size=n - 1, max_size=n - 1))
    times = start + np.concatenate([[0.0], np.cumsum(gaps)])
    return History(times, draw(st.lists(finite, min_size=n, max_size=n)))


loads = st.one_of(
    st.builds(Step, finite), st.builds(Ramp, finite, st.floats(1.0, 300.0)), histories()
)
T_LIN = np.array([0.0, 1.0, 2.0, 40.0, 700.0, 36000.0])


@given(loads, loads, st.floats(-3.0, 3.0), st.sampled_from([RABOTNOV, PRONY]))
@settings(max_examples=25, deadline=None)
def test_response_is_linear_in_the_load(a: Load, b: Load, c: float, kernel) -> None:
    lhs = response(kernel, c * a + b, T_LIN)
    rhs = c * response(kernel, a, T_LIN) + response(kernel, b, T_LIN)
    scale = 1e-3 * (abs(c) + 1)
    np.testing.assert_allclose(lhs, rhs, rtol=0, atol=1e-11 * scale)


@pytest.mark.parametrize(
    ("args", "kwargs", "name"),
    [
        ((RABOTNOV, Step(1.0), [-1.0]), {}, "t"),
        ((RABOTNOV, Step(1.0), [np.inf]), {}, "t"),
        ((RABOTNOV, Step(1.0), [1.0]), {"method": "fourier"}, "method"),
        (("rabotnov", Step(1.0), [1.0]), {}, "kernel"),
        ((RABOTNOV, 1.0, [1.0]), {}, "load"),
    ],
)
def test_response_rejects_bad_input(args: tuple, kwargs: dict, name: str) -> None:
    with pytest.raises(ValueError, match=name):
        response(*args, **kwargs)


def test_invert_mpmath_rejects_bad_input() -> None:
    with pytest.raises(ValueError, match="t"):
        invert_mpmath(lambda p: 1 / p, [0.0])
    with pytest.raises(ValueError, match="dps"):
        invert_mpmath(lambda p: 1 / p, [1.0], dps=5)


@pytest.mark.parametrize(
    "load",
    [
        Step(2e-7),
        Superposition([(0.0, 0.0, 3e-9)]),  # a slope from 0: the unit contour scaled, unit 1
        Superposition([(0.0, 1e-7, 3e-9)]),  # a jump and a slope at 0: both units, one row
        Ramp(2e-7, 600.0),
        History([0.0, 30.0, 900.0, 4000.0], [0.0, 1e-7, 2e-7, 1.5e-7]),
    ],
    ids=["step", "slope", "jump+slope", "ramp", "history"],
)
def test_folded_weights_contract_as_the_load_transforms(load) -> None:
    """Plan.Qf = sum_u Q_u / z^(u+1): contracting 1 - K* with it equals contracting the
    stacked (1 - K*)/z, (1 - K*)/z^2 with Q (the unit jump's and slope's transforms)."""
    from pdlsym import engine
    from pdlsym.kernels import one_minus_K_star_nodes

    t = np.concatenate([np.logspace(-1.0, 4.5, 23), [600.0, 900.0]])
    plan, _ = engine.plan(load, t, t0=3600.0)
    omk = one_minus_K_star_nodes((Rabotnov(0.4, 300.0),), plan)
    z = plan.z
    H = np.stack([omk / z if u == 0 else omk / (z * z) for u in plan.units], axis=-3)
    want = engine.contract(plan, H[None])[0]
    got = engine.contract_nodes(plan, omk)
    assert np.max(np.abs(got - want)) <= 1e-14 * np.max(np.abs(want))
