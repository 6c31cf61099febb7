"""The independent time-factor reference (tests/independent/timefactors.py) against closed forms.

* Rabotnov kernels, orders 2-4: binomial expansion of p^n/D^m and the three-parameter
  Mittag-Leffler (Prabhakar) series, with guard digits for its cancellation;
* order 1 of a Rabotnov step: R(t) = r + (1 - r) E_gamma(-(t/tau)^gamma) (power series);
* an elastic kernel: every factor of order >= 2 is a polynomial in p (no regular part), and
  G_1 of a unit slope is t/t0;
* a one-term Prony kernel is the Rabotnov kernel with gamma = 1, r = 1 - g (two code paths
  for 1 - K*);
* the load sum: a ramp is S [X(s) - X(s - T/t0)] (closed forms at 40 digits);
* convergence of the Talbot rule (M = 72 against M = 96) where no closed form exists.
"""

from __future__ import annotations

import mpmath as mp
import pytest
from independent import timefactors as ref

T0 = 3600.0
HIGHER = ("T2", "T3", "T4", "G3", "G4")


def _close(got, want, size, rtol=1e-18) -> bool:
    """|got - want| <= rtol |want| + 1e-50 size: the Talbot rule (M = 72) resolves ~1e-52 of
    the scale of its terms (``size``), which right after a kink (s = 1 s/t0) can be 1e40 times
    the regular part (gamma = 1: a smooth part under a large polynomial part)."""
    return abs(got - want) <= rtol * abs(want) + mp.mpf(10) ** -50 * size


@pytest.mark.parametrize("gamma", [0.1, 0.3, 0.7, 1.0])
@pytest.mark.parametrize(("tau", "r"), [(10.0, 0.0), (550.0, 0.2), (1e4, 0.2)])
def test_higher_orders_match_the_mittag_leffler_closed_form(gamma, tau, r) -> None:
    k = ref.rabotnov(gamma, tau, r)
    for s in (3e-4, 0.05, 1.0, 10.0):
        if r and r ** (1 / gamma) * s * T0 / tau > 300:  # the series would need > 150 digits
            continue
        vals, sizes = ref.unit_factors(k, mp.mpf(s), T0, False)
        for name in HIGHER:
            i = ref.FACTORS.index(name)
            want = ref.series_factor(name, gamma, tau, r, s, T0)
            assert _close(vals[i], want, sizes[i]), (name, s)


@pytest.mark.parametrize(
    ("gamma", "tau", "r"), [(0.3, 550.0, 0.0), (0.7, 10.0, 0.2), (1.0, 1e4, 0.0)]
)
def test_order_one_of_a_step_is_the_relaxation_function(gamma, tau, r) -> None:
    t = [1.0, 30.0, 500.0]
    got = ref.factors_of_load(ref.rabotnov(gamma, tau, r), [(0.0, 1.0, 0.0)], t, t0=T0)
    for ti, row in zip(t, got, strict=True):
        assert row[ref.FACTORS.index("T1")] == 1.0
        want = ref.step_relaxation(gamma, tau, r, ti)
        assert abs(row[ref.FACTORS.index("G1")] - want) <= 1e-15 * abs(want)
    # at the kink itself: the initial values (R(0+) = 1), no regular part
    at0 = ref.factors_of_load(ref.rabotnov(gamma, tau, r), [(0.0, 1.0, 0.0)], [0.0], t0=T0)[0]
    assert at0 == (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)


def test_elastic_factors_above_order_one_have_no_regular_part() -> None:
    for s in (3e-4, 1.0, 10.0):
        vals, sizes = ref.unit_factors(ref.elastic(), mp.mpf(s), T0, False)
        for name in HIGHER:
            i = ref.FACTORS.index(name)
            assert abs(vals[i]) <= 1e-35 * sizes[i], (name, s)
        assert abs(vals[ref.FACTORS.index("G1")] - s) <= 1e-30 * s  # (1/p^2) -> s
    jump, _ = ref.unit_factors(ref.elastic(), mp.mpf(0.5), T0, True)
    assert abs(jump[ref.FACTORS.index("G1")] - 1) < 1e-30  # 1/p -> 1


def test_one_term_prony_is_the_standard_linear_solid() -> None:
    for s in (3e-4, 0.2, 3.0):
        a, _ = ref.unit_factors(ref.prony((0.6,), (120.0,)), mp.mpf(s), T0, False)
        b, size = ref.unit_factors(ref.rabotnov(1.0, 120.0, 0.4), mp.mpf(s), T0, False)
        for name in ("G1", *HIGHER):
            i = ref.FACTORS.index(name)
            assert _close(a[i], b[i], size[i], 1e-25), (name, s)


def test_a_ramp_is_the_difference_of_two_shifted_slopes() -> None:
    gamma, tau, T = 0.3, 550.0, 20.0
    S = 1.0 / T  # Ramp(1, 20 s); weight S t0 per unit tau (h = 1)
    pieces = [(0.0, 0.0, S), (T, 0.0, -S)]
    t = [10.0, T + 1.0, 36000.0]
    got = ref.factors_of_load(ref.rabotnov(gamma, tau, 0.0), pieces, t, t0=T0)
    for ti, row in zip(t, got, strict=True):
        for name in HIGHER:
            with mp.workdps(40):
                want = (
                    mp.mpf(S) * T0 * ref.series_factor(name, gamma, tau, 0.0, mp.mpf(ti) / T0, T0)
                )
                if ti > T:
                    s2 = (mp.mpf(ti) - T) / T0
                    want -= mp.mpf(S) * T0 * ref.series_factor(name, gamma, tau, 0.0, s2, T0)
            assert abs(row[ref.FACTORS.index(name)] - want) <= 1e-15 * abs(want), (name, ti)


def test_the_talbot_rule_has_converged_for_a_two_term_prony_kernel() -> None:
    k = ref.prony((0.3, 0.4), (30.0, 2000.0))
    for s in (3e-4, 0.01, 1.0, 10.0):
        a, size = ref.unit_factors(k, mp.mpf(s), T0, False)
        b, _ = ref.unit_factors(k, mp.mpf(s), T0, False, 96)
        for name in ("G1", *HIGHER):
            i = ref.FACTORS.index(name)
            assert _close(a[i], b[i], size[i]), (name, s)
