"""Tests of pdlsym.loads: values, pieces, transforms and linearity."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from pdlsym.loads import History, Load, Ramp, Step, Superposition

finite = st.floats(min_value=-1e-3, max_value=1e-3, allow_nan=False, allow_infinity=False)
factor = st.floats(min_value=-5.0, max_value=5.0, allow_nan=False, allow_infinity=False)


@st.composite
def histories(draw: st.DrawFn) -> History:
    n = draw(st.integers(min_value=1, max_value=5))
    start = draw(st.sampled_from([0.0, 0.5, 3.0]))
    gaps = draw(st.lists(st.floats(0.1, 50.0), min_size=n - 1, max_size=n - 1))
    times = start + np.concatenate([[0.0], np.cumsum(gaps)])
    values = draw(st.lists(finite, min_size=n, max_size=n))
    return History(times, values)


loads = st.one_of(
    st.builds(Step, finite),
    st.builds(Ramp, finite, st.floats(0.01, 100.0)),
    histories(),
)
T_PROBE = np.array([-1.0, 0.0, 1e-9, 0.3, 0.5, 1.0, 3.0, 7.5, 20.0, 60.0, 250.0, 1e4])


def from_pieces(load: Load, t: np.ndarray) -> np.ndarray:
    """u0(t) rebuilt independently from load.pieces() (right-continuous steps)."""
    out = np.zeros_like(t)
    for ti, ji, si in load.pieces():
        out += np.where(t >= ti, ji + si * (t - ti), 0.0)
    return out


# ----------------------------------------------------------------------------- basics


def test_step() -> None:
    s = Step(2e-4)
    np.testing.assert_array_equal(s.value([-1.0, 0.0, 5.0]), [0.0, 2e-4, 2e-4])
    assert s.initial == 2e-4
    assert s.kinks == (0.0,)
    assert s.pieces() == ((0.0, 2e-4, 0.0),)
    p = np.array([0.1 + 1j, 3.0])
    np.testing.assert_allclose(s.transform(p), 2e-4 / p, rtol=1e-15)


def test_ramp() -> None:
    r = Ramp(1e-4, 10.0)
    np.testing.assert_allclose(r.value([-1.0, 0.0, 2.5, 10.0, 99.0]), [0, 0, 2.5e-5, 1e-4, 1e-4])
    assert r.initial == 0.0
    assert r.kinks == (0.0, 10.0)
    p = np.array([0.05 + 0.3j, 2.0 - 1j])
    expected = 1e-4 / 10.0 * (1 - np.exp(-10.0 * p)) / p**2
    np.testing.assert_allclose(r.transform(p), expected, rtol=1e-13)


def test_history_delayed_start_and_hold() -> None:
    h = History([2.0, 4.0, 8.0], [1.0, 3.0, -1.0])
    t = np.array([0.0, 1.999, 2.0, 3.0, 4.0, 6.0, 8.0, 100.0])
    np.testing.assert_allclose(h.value(t), [0, 0, 1, 2, 3, 1, -1, -1], rtol=1e-15)
    assert h.initial == 0.0  # zero before times[0] > 0
    assert h.kinks == (2.0, 4.0, 8.0)


def test_history_jump_at_zero_plus() -> None:
    h = History([0.0, 5.0], [2.0, 4.0])
    assert h.initial == 2.0
    assert h.value(0.0) == 2.0 and h.value(-1e-12) == 0.0
    assert h.pieces()[0] == (0.0, 2.0, 0.4)


def test_history_collinear_point_is_not_a_kink() -> None:
    h = History([0.0, 1.0, 2.0, 3.0], [0.0, 1.0, 2.0, 2.0])
    assert h.kinks == (0.0, 2.0)


@given(loads)
@settings(max_examples=40, deadline=None)
def test_pieces_reproduce_value(load: Load) -> None:
    # The sum of pieces cancels after a hold; allow for its conditioning only.
    cond = sum(abs(j) + abs(s) * np.maximum(T_PROBE - ti, 0.0) for ti, j, s in load.pieces())
    np.testing.assert_allclose(
        load.value(T_PROBE), from_pieces(load, T_PROBE), rtol=0, atol=1e-14 * np.max(cond) + 1e-300
    )
    # ...and the generic segment-wise evaluation from pieces is accurate without that.
    generic = Superposition(load.pieces())
    np.testing.assert_allclose(generic.value(T_PROBE), load.value(T_PROBE), rtol=1e-13, atol=1e-16)


@pytest.mark.parametrize(
    "load",
    [Step(1.0), Ramp(2.0, 3.0), History([0.5, 1.5, 4.0], [1.0, -2.0, 0.5])],
)
def test_transform_matches_laplace_integral(load: Load) -> None:
    edges = [0.0, *(k for k in load.kinks if k > 0)]  # split quadrature at the kinks
    for p in (0.3, 1.7):

        def f(s: float, p: float = p) -> float:
            return math.exp(-p * s) * float(load.value(s))

        val = sum(
            quad(f, a, b, epsrel=1e-13)[0] for a, b in zip(edges[:-1], edges[1:], strict=True)
        )
        val += quad(f, edges[-1], np.inf, epsrel=1e-13)[0]
        assert complex(load.transform(p)).real == pytest.approx(val, rel=1e-10)


@given(loads, st.floats(1e-3, 1e3), st.floats(-1.5, 1.5))
@settings(max_examples=40, deadline=None)
def test_transform_conjugate_symmetry(load: Load, rho: float, phase: float) -> None:
    p = rho * np.exp(1j * phase)  # Re p > 0, where the Laplace integral converges
    np.testing.assert_allclose(
        load.transform(np.conj(p)), np.conj(load.transform(p)), rtol=1e-13, atol=1e-300
    )


# ----------------------------------------------------------------------------- linearity


@given(loads, loads, factor, factor)
@settings(max_examples=50, deadline=None)
def test_superposition_is_linear(a: Load, b: Load, ca: float, cb: float) -> None:
    combo = ca * a + b * cb
    scale = 1e-3 * (abs(ca) + abs(cb) + 1)
    np.testing.assert_allclose(
        combo.value(T_PROBE),
        ca * a.value(T_PROBE) + cb * b.value(T_PROBE),
        rtol=1e-12,
        atol=1e-13 * scale,
    )
    p = np.array([0.02 + 0.5j, 1.0, 4.0 - 3.0j])
    np.testing.assert_allclose(
        combo.transform(p),
        ca * a.transform(p) + cb * b.transform(p),
        rtol=1e-11,
        atol=1e-13 * scale * 1e3,
    )
    assert combo.initial == pytest.approx(ca * a.initial + cb * b.initial, abs=1e-15)
    assert set(combo.kinks) <= set(a.kinks) | set(b.kinks)


def test_sum_with_jump_after_zero_is_superposition() -> None:
    load = Step(1.0) + History([5.0], [2.0])  # jump at t = 5 > 0: not a History
    assert isinstance(load, Superposition)
    np.testing.assert_array_equal(load.value([0.0, 4.9, 5.0, 9.0]), [1.0, 1.0, 3.0, 3.0])
    assert load.kinks == (0.0, 5.0)


def test_scalar_multiplication_keeps_type() -> None:
    assert 2 * Step(1.5) == Step(3.0)
    assert Ramp(1.0, 4.0) * -0.5 == Ramp(-0.5, 4.0)
    assert np.float64(2.0) * History([0.0, 1.0], [1.0, 2.0]) == History([0.0, 1.0], [2.0, 4.0])
    assert sum([Step(1.0), Step(2.0)]).value(1.0) == 3.0
    diff = Ramp(1.0, 2.0) - Ramp(1.0, 2.0)
    assert diff.pieces() == () and diff.value(3.0) == 0.0
    with pytest.raises(TypeError):
        Step(1.0) * "x"
    with pytest.raises(TypeError):
        Step(1.0) * np.array([1.0, 2.0])
    with pytest.raises(ValueError, match="factor"):
        Step(1.0) * float("nan")


def test_loads_are_hashable() -> None:
    assert len({Step(1.0), Step(1.0), Ramp(1.0, 2.0), History([0.0], [1.0])}) == 3


# ----------------------------------------------------------------------------- validation


@pytest.mark.parametrize(
    ("make", "name"),
    [
        (lambda: Step(float("nan")), "u0"),
        (lambda: Ramp(float("inf"), 1.0), "u0"),
        (lambda: Ramp(1.0, 0.0), "T"),
        (lambda: Ramp(1.0, -2.0), "T"),
        (lambda: History([0.0, 1.0], [1.0]), "times"),
        (lambda: History([], []), "times"),
        (lambda: History([-1.0, 1.0], [0.0, 1.0]), "times"),
        (lambda: History([0.0, 2.0, 2.0], [0.0, 1.0, 1.0]), "times"),
        (lambda: History([0.0, 1.0], [0.0, float("nan")]), "values"),
        (lambda: Superposition(((-1.0, 1.0, 0.0),)), "t_i"),
        (lambda: Superposition(((1.0, 1.0),)), "pieces_"),
    ],
)
def test_bad_loads_rejected(make, name: str) -> None:
    with pytest.raises(ValueError, match=name):
        make()


def test_bad_arguments_rejected() -> None:
    with pytest.raises(ValueError, match="t"):
        Step(1.0).value([np.nan])
    with pytest.raises(ValueError, match="p"):
        Step(1.0).transform([0.0])
    with pytest.raises(ValueError, match="p"):
        Ramp(1.0, 1.0).transform([np.inf])


def test_a_segment_of_a_few_ulps_is_a_jump():
    """A History segment of ~3 ulps (3e-19 s at 5e-4 s) is evaluated as a jump: before, the
    slope changes that represent it rounded the neighbouring slope away (the response at
    100 s was -5e3 times the right one).  It equals a short ramp's to the ramp's length."""
    from pdlsym import Force, Model

    m = Model()
    t = np.array([1e-3, 1.0, 100.0])
    short = History(times=(0.0, 5e-4, 5e-4 + 3e-19), values=(1.0, 2.0, 1.0))
    ramp = History(times=(0.0, 5e-4, 5e-4 + 1e-10), values=(1.0, 2.0, 1.0))
    for f in (
        lambda L: m.stress(m.b, 0.0, t, L).rr,
        lambda L: m.root_displacement(t, Force(L)),
    ):
        np.testing.assert_allclose(f(short), f(ramp), rtol=1e-9, atol=0)
    assert short.value(5e-4 + 1e-19) > 1.0  # the value still interpolates inside the segment


def test_values_at_checked_times_are_the_values() -> None:
    """loads.values (the engine's u0 at validated times) is value() for the built-in loads,
    and a user's subclass is asked through its own value()."""
    from pdlsym.loads import values

    t = np.array([0.0, 1e-3, 5.0, 30.0, 600.0, 900.0, 4e3, 1e5])
    for load in (
        Step(2e-7),
        Ramp(2e-7, 600.0),
        History([0.0, 30.0, 900.0, 4000.0], [0.0, 1e-7, 2e-7, 1.5e-7]),
        Superposition([(5.0, 1e-7, 0.0), (600.0, 0.0, 3e-9)]),
    ):
        assert np.array_equal(values(load, t), load.value(t))

    class Doubled(Load):
        def pieces(self):
            return ((0.0, 1.0, 0.0),)

        def value(self, t):
            return 2.0 * np.ones_like(np.asarray(t, dtype=float))

    assert np.array_equal(values(Doubled(), t), 2.0 * np.ones(t.size))
