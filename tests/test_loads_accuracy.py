"""Short ramps and near-duplicate history times keep their digits (no cancellation).

A ramp of rise time T contributes S [F(t) - F(t - T)] with S = u0/T; summed directly that
difference loses ~1e-16 t/T of the result (+176 % at T/t = 1e-16).  The evaluation core sums
close kinks as moments of a Taylor series instead (:func:`pdlsym.engine.clustered_pieces`).
References: the Prony kernel's ramp response in closed form, evaluated with expm1 (no
cancellation), and the elastic kernel, for which a ramp is a step once it is held.
"""

from __future__ import annotations

import numpy as np
import pytest

import pdlsym.engine as engine
from pdlsym import Elastic, History, Model, Prony, Rabotnov, Ramp, Step

U0 = 2.4e-7
G = np.array([0.3, 0.4])
TAU = np.array([5.0, 500.0])


def prony_ramp(t: float, T: float) -> float:
    """(1/T) int_{t-T}^t R(s) ds for R = 1 - sum g_i (1 - e^{-s/tau_i}), without cancellation."""
    return (1 - G.sum()) + float(np.sum(G * TAU * np.exp(-t / TAU) * np.expm1(T / TAU) / T))


@pytest.mark.parametrize("t", [10.0, 1e4])
def test_short_ramp_and_history_against_prony_closed_form(t):
    m = Model(kernel=Prony(tuple(G), tuple(TAU)))
    unit = m.stress(m.b, 0.0, 0.0, Step(U0)).rr  # E0 S_1(b) u0/h R(0+), R(0+) = 1
    worst = 0.0
    for e in range(-16, 0):
        T = t * 10.0**e
        ref = prony_ramp(t, T)
        for load in (Ramp(U0, T), History([0.0, T / 3, T], [0.0, U0 / 3, U0])):
            got = float(m.stress(m.b, 0.0, t, load).rr / unit)
            worst = max(worst, abs(got / ref - 1))
    assert worst < 1e-13, worst  # measured 7e-16; the direct sum lost up to 1.76


@pytest.mark.parametrize("T", [1e-14, 1e-12, 1e-6])
def test_elastic_short_ramp_is_a_step(T):
    m = Model(kernel=Elastic())
    t = np.array([1e-3, 10.0, 1e4])
    ramp = m.stress(m.b, 0.0, t, Ramp(U0, T)).rr
    step = m.stress(m.b, 0.0, t, Step(U0)).rr
    np.testing.assert_allclose(ramp, step, rtol=1e-14, atol=0)  # old: +24 % at T = 1e-14 s


@pytest.mark.parametrize("kernel", [Rabotnov(), Rabotnov(gamma=0.7, tau=5.0)])
def test_moments_agree_with_the_direct_sum_where_it_is_accurate(kernel, monkeypatch):
    """The Taylor series (derivatives p^k F on the contour, up to k = 8) against the direct
    sum, for T/t where the direct sum loses only ~1e-16 t/T."""
    m = Model(kernel=kernel)
    t = np.array([1.0, 1e3, 1e5])
    for ratio in (9e-3, 3e-3, 1e-3):
        loads = [Ramp(U0, float(ti * ratio)) for ti in t]
        series = [m.stress(m.b, 0.0, ti, L).rr for ti, L in zip(t, loads, strict=True)]
        monkeypatch.setitem(engine.clustered_pieces.__kwdefaults__, "span", 0.0)
        direct = [m.stress(m.b, 0.0, ti, L).rr for ti, L in zip(t, loads, strict=True)]
        monkeypatch.undo()
        np.testing.assert_allclose(series, direct, rtol=20 * 1e-16 / ratio + 1e-13, atol=0)


def test_clustered_pieces_moments_of_a_ramp():
    """About t_c = T: M_0 = S - S = 0 exactly and M_k = S T^k / k! = u0 T^(k-1) / k!."""
    import math

    T = 1e-3
    jump0, idx, s, jumps, slopes = engine.clustered_pieces(Ramp(U0, T), np.array([1.0]))
    assert idx.tolist() == [0] and s[0] == 1.0 - T and not np.any(jumps) and not np.any(jump0)
    assert slopes[0, 0] == 0.0
    want = [U0 * T ** (k - 1) / math.factorial(k) for k in range(1, slopes.shape[0])]
    np.testing.assert_allclose(slopes[1:, 0], want, rtol=1e-14)
    # seen from t = 2T the kinks are far apart: two lone pieces, no moments
    _, idx, s, _, slopes = engine.clustered_pieces(Ramp(U0, T), np.array([2 * T]))
    assert sorted(s.tolist()) == [T, 2 * T] and not np.any(slopes[1:])
