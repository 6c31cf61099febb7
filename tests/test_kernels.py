"""Tests of pdlsym.kernels against independent high-precision references."""

from __future__ import annotations

import math
from dataclasses import dataclass

import mpmath as mp
import numpy as np
import pytest
from scipy.integrate import quad

from pdlsym.kernels import Elastic, Kernel, Prony, Rabotnov

T_GRID = np.logspace(0.0, math.log10(36000.0), 25)  # 1 s ... 10 h


def ml_reference(alpha: mp.mpf, beta: int, z: mp.mpf, digits: int = 40) -> mp.mpf:
    """E_{alpha,beta}(z) for real z < 0 by its power series, to ``digits`` digits.

    The terms reach ~exp(|z|^(1/alpha)) before the sum cancels down to O(1)
    (docs/numerics.md), so that many guard digits are added; alpha and z are mpmath numbers.
    """
    guard = int(float(abs(z)) ** (1 / float(alpha)) / math.log(10)) + 10
    with mp.workdps(digits + guard):
        z = mp.mpf(z)
        tol = mp.mpf(10) ** (-(digits + guard))
        total, n = mp.mpf(0), 0
        while True:
            term = z**n / mp.gamma(alpha * n + beta)
            total += term
            if n > 10 and abs(term) < tol:
                return +total
            n += 1


def rabotnov_reference(t: float, gamma: float = 0.3, tau: float = 550.0, beta: int = 1) -> float:
    """E_{gamma,beta}(-(t/tau)^gamma) to 40 digits, for the double values of the inputs."""
    with mp.workdps(60):
        g = mp.mpf(gamma)
        z = -((mp.mpf(t) / mp.mpf(tau)) ** g)
        return float(ml_reference(g, beta, z))


@pytest.fixture(scope="module")
def e_ref() -> np.ndarray:
    return np.array([rabotnov_reference(t) for t in T_GRID])


# ----------------------------------------------------------------------------- Rabotnov


def test_reference_series_agrees_with_mpmath_inverse_laplace() -> None:
    # Validate the series reference itself with a different algorithm (Talbot at 40 digits):
    # L[E_g(-(t/tau)^g)] = tau^g p^(g-1) / (tau^g p^g + 1).
    with mp.workdps(40):
        g, tau = mp.mpf(0.3), mp.mpf(550)  # gamma is the double 0.3, as the code sees it
        for t in (3.0, 900.0, 36000.0):
            inv = mp.invertlaplace(
                lambda p: tau**g * p ** (g - 1) / (tau**g * p**g + 1), t, method="talbot"
            )
            ser = ml_reference(g, 1, -((mp.mpf(t) / tau) ** g))
            assert abs(inv - ser) < mp.mpf(10) ** -30


def test_rabotnov_relaxation_vs_40_digit_reference(e_ref: np.ndarray) -> None:
    k = Rabotnov(gamma=0.3, tau=550.0)
    np.testing.assert_allclose(k.relaxation(T_GRID), e_ref, rtol=1e-14, atol=0)


def test_rabotnov_relaxation_with_relaxed_ratio(e_ref: np.ndarray) -> None:
    r = 0.25
    k = Rabotnov(gamma=0.3, tau=550.0, relaxed_ratio=r)
    expected = 1 - (1 - r) * (1 - e_ref)
    np.testing.assert_allclose(k.relaxation(T_GRID), expected, rtol=1e-14, atol=0)


def test_rabotnov_relaxation_integral_vs_reference() -> None:
    k = Rabotnov(gamma=0.3, tau=550.0)
    t = T_GRID[::4]
    ref = np.array([ti * rabotnov_reference(ti, beta=2) for ti in t])
    np.testing.assert_allclose(k.relaxation_integral(t), ref, rtol=1e-14, atol=0)


def test_rabotnov_relaxation_integral_vs_quadrature() -> None:
    k = Rabotnov(gamma=0.45, tau=30.0, relaxed_ratio=0.1)
    for t in (0.5, 40.0, 5000.0):
        val, _ = quad(lambda s: float(k.relaxation(s)), 0, t, epsabs=0, epsrel=1e-12, limit=200)
        assert k.relaxation_integral(t) == pytest.approx(val, rel=1e-11)


def test_rabotnov_gamma_one_is_standard_linear_solid() -> None:
    k = Rabotnov(gamma=1.0, tau=20.0, relaxed_ratio=0.3)
    t = np.linspace(0.0, 200.0, 41)
    np.testing.assert_allclose(k.relaxation(t), 0.3 + 0.7 * np.exp(-t / 20.0), rtol=1e-14)
    p = np.array([0.01 + 0.5j, 3.0 - 1.0j])
    np.testing.assert_allclose(k.K_star(p), 0.7 / (1 + 20.0 * p), rtol=1e-14)


def test_rabotnov_transform_matches_laplace_integral_of_relaxation() -> None:
    # Links K_star to relaxation through an independent route (real-p quadrature).
    k = Rabotnov(gamma=0.3, tau=550.0, relaxed_ratio=0.2)
    for p in (1e-3, 0.05):
        val, _ = quad(
            lambda s, p=p: math.exp(-p * s) * float(k.relaxation(s)),
            0,
            np.inf,
            epsabs=0,
            epsrel=1e-11,
            limit=400,
        )
        assert complex(k.relaxation_transform(p)).real == pytest.approx(val, rel=1e-9)


def test_rabotnov_initial_and_relaxed_values() -> None:
    k = Rabotnov(gamma=0.3, tau=550.0, relaxed_ratio=0.4)
    assert k.initial == 1.0
    assert k.relaxation(0.0) == 1.0
    assert k.relaxed == 0.4
    # Slow algebraic decay: R(t) - R_inf ~ (1 - r)(t/tau)^-g / Gamma(1 - g).
    t = 550.0 * 1e30
    tail = 0.6 * (1e30) ** -0.3 / math.gamma(0.7)
    assert float(k.relaxation(t)) - 0.4 == pytest.approx(tail, rel=1e-6)


def test_rabotnov_K_star_limits() -> None:
    g, tau, r = 0.3, 550.0, 0.1
    k = Rabotnov(gamma=g, tau=tau, relaxed_ratio=r)
    for phase in (0.0, 1.0, 2.5):  # along rays in the cut plane
        big = 1e14 / tau * np.exp(1j * phase)
        x = (tau * big) ** g
        # p -> inf: K* ~ (1 - r) (tau p)^-g  ->  0
        assert abs(k.K_star(big) * x / (1 - r) - 1) < 1e-4
        small = 1e-14 / tau * np.exp(1j * phase)
        xs = (tau * small) ** g
        # p -> 0: K* -> (1 - r) (1 - (tau p)^g + ...)
        assert abs((k.K_star(small) - (1 - r)) / (-(1 - r) * xs) - 1) < 1e-3
    # 1 - K* stays accurate at tiny p (no cancellation): (r + x)/(1 + x) * 1/p
    small = np.array([1e-12 + 1e-12j])
    xs = (tau * small) ** g
    np.testing.assert_allclose(
        k.relaxation_transform(small) * small, (r + xs) / (1 + xs), rtol=1e-14
    )


def test_rabotnov_principal_branch_and_conjugate_symmetry() -> None:
    g, tau = 0.3, 550.0
    k = Rabotnov(gamma=g, tau=tau)
    rho = np.array([1e-4, 0.01, 3.0])
    for theta in (0.3, 2.0, math.pi - 1e-9):  # up to the cut from above
        p = rho * np.exp(1j * theta)
        x = (tau * rho) ** g * np.exp(1j * g * theta)  # principal branch, built by hand
        np.testing.assert_allclose(k.K_star(p), 1 / (1 + x), rtol=1e-13)
        np.testing.assert_allclose(k.K_star(np.conj(p)), np.conj(k.K_star(p)), rtol=1e-15)


def test_real_dtype_p_is_cast_to_complex() -> None:
    k = Rabotnov()
    p_real = np.array([-2.0, -1e-3, 0.5])
    out = k.K_star(p_real)
    assert np.all(np.isfinite(out))
    np.testing.assert_array_equal(out, k.K_star(p_real.astype(complex)))
    assert np.iscomplexobj(out)


def test_rabotnov_vectorised_shapes() -> None:
    k = Rabotnov()
    p = np.full((3, 4), 0.01 + 0.02j)
    assert k.K_star(p).shape == (3, 4)
    assert k.relaxation_transform(p).shape == (3, 4)
    assert k.relaxation(np.ones((2, 5))).shape == (2, 5)
    assert np.ndim(k.relaxation(2.0)) == 0


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"gamma": 0.0}, "gamma"),
        ({"gamma": 1.5}, "gamma"),
        ({"gamma": float("nan")}, "gamma"),
        ({"gamma": "abc"}, "gamma"),
        ({"tau": 0.0}, "tau"),
        ({"tau": -1.0}, "tau"),
        ({"tau": float("inf")}, "tau"),
        ({"relaxed_ratio": 1.0}, "relaxed_ratio"),
        ({"relaxed_ratio": -0.1}, "relaxed_ratio"),
    ],
)
def test_rabotnov_rejects_bad_parameters(kwargs: dict, name: str) -> None:
    with pytest.raises(ValueError, match=name):
        Rabotnov(**kwargs)


def test_range_message_format() -> None:
    with pytest.raises(ValueError, match=r"gamma=1\.5 is out of range: need 0 < gamma <= 1"):
        Rabotnov(gamma=1.5)


def test_bad_times_and_p_rejected() -> None:
    k = Rabotnov()
    with pytest.raises(ValueError, match="t="):
        k.relaxation([-1.0, 2.0])
    with pytest.raises(ValueError, match="t "):
        k.relaxation([np.nan])
    with pytest.raises(ValueError, match="p"):
        k.K_star([np.inf])
    with pytest.raises(ValueError, match="p=0"):
        k.relaxation_transform([0.0, 1.0])


# ----------------------------------------------------------------------------- Prony


def test_prony_closed_forms() -> None:
    g, tau = (0.3, 0.25, 0.25), (5.0, 300.0, 8000.0)
    k = Prony(g, tau)
    t = np.array([0.0, 1.0, 100.0, 36000.0])
    expected = [
        1 - sum(gi * (1 - math.exp(-ti / taui)) for gi, taui in zip(g, tau, strict=True))
        for ti in t
    ]
    np.testing.assert_allclose(k.relaxation(t), expected, rtol=1e-14)
    assert k.initial == 1.0
    assert k.relaxed == pytest.approx(0.2, rel=1e-15)


def test_prony_K_star_is_laplace_transform_of_kernel() -> None:
    g, tau = (0.6, 0.4), (2.0, 50.0)
    k = Prony(g, tau)

    def kern(s: float) -> float:
        return sum(gi / ti * math.exp(-s / ti) for gi, ti in zip(g, tau, strict=True))

    for p in (0.01, 0.3):
        val, _ = quad(lambda s, p=p: math.exp(-p * s) * kern(s), 0, np.inf, epsrel=1e-12, limit=200)
        assert complex(k.K_star(p)).real == pytest.approx(val, rel=1e-10)


def test_prony_relaxation_integral_vs_quadrature() -> None:
    k = Prony((0.3, 0.5), (10.0, 400.0))
    for t in (0.1, 25.0, 3000.0):
        val, _ = quad(lambda s: float(k.relaxation(s)), 0, t, epsabs=0, epsrel=1e-13)
        assert k.relaxation_integral(t) == pytest.approx(val, rel=1e-12)


def test_prony_conjugate_symmetry_and_small_p_accuracy() -> None:
    k = Prony((0.5, 0.5), (1.0, 100.0))
    p = np.array([0.1 + 2j, -0.5 + 0.01j])
    np.testing.assert_allclose(k.K_star(np.conj(p)), np.conj(k.K_star(p)), rtol=1e-15)
    # sum g = 1: (1 - K*)/p -> sum g_i tau_i = 50.5 as p -> 0, with no cancellation.
    tiny = np.array([1e-13 + 0j])
    np.testing.assert_allclose(k.relaxation_transform(tiny), 50.5, rtol=1e-10)


def test_prony_is_hashable_and_stores_tuples() -> None:
    a = Prony([0.2, 0.3], [1.0, 2.0])
    b = Prony((0.2, 0.3), np.array([1.0, 2.0]))
    assert a == b and hash(a) == hash(b)
    assert isinstance(a.moduli, tuple) and isinstance(a.times, tuple)
    assert len({a, b, Rabotnov(), Rabotnov()}) == 2


@pytest.mark.parametrize(
    ("moduli", "times", "name"),
    [
        ([0.5], [1.0, 2.0], "moduli"),
        ([], [], "moduli"),
        ([-0.1, 0.5], [1.0, 2.0], "moduli"),
        ([0.7, 0.6], [1.0, 2.0], "sum"),
        ([0.0, 0.0], [1.0, 2.0], "sum"),
        ([0.5], [0.0], "times"),
        ([0.5], [np.inf], "times"),
        ([np.nan], [1.0], "moduli"),
    ],
)
def test_prony_rejects_bad_parameters(moduli: list, times: list, name: str) -> None:
    with pytest.raises(ValueError, match=name):
        Prony(moduli, times)


def test_prony_accepts_rounding_at_unit_sum() -> None:
    k = Prony([0.7, 0.2, 0.1], [1.0, 2.0, 3.0])  # sums to 0.9999999999999999 in floats
    assert 0.0 <= k.relaxed < 1e-15


# ----------------------------------------------------------------------------- Elastic & base


def test_elastic() -> None:
    k = Elastic()
    p = np.array([1.0 + 1j, -3.0 + 0.1j])
    np.testing.assert_array_equal(k.K_star(p), 0)
    np.testing.assert_allclose(k.relaxation_transform(p), 1 / p, rtol=1e-15)
    np.testing.assert_array_equal(k.relaxation([0.0, 5.0]), [1.0, 1.0])
    np.testing.assert_array_equal(k.relaxation_integral([0.0, 5.0]), [0.0, 5.0])
    assert k.initial == k.relaxed == 1.0


@dataclass(frozen=True)
class _Maxwell(Kernel):
    """User kernel providing only K_star and relaxation (tests base-class defaults)."""

    tau: float = 7.0

    def K_star(self, p):  # noqa: N802 - math name
        return 1.0 / (1.0 + self.tau * np.asarray(p, dtype=complex))

    def relaxation(self, t):
        return np.exp(-np.asarray(t, dtype=float) / self.tau)

    @property
    def initial(self) -> float:
        return 1.0

    @property
    def relaxed(self) -> float:
        return 0.0


@dataclass(frozen=True)
class _NoClosedForm(Kernel):
    def K_star(self, p):  # noqa: N802
        return np.zeros(np.shape(p), dtype=complex)

    @property
    def initial(self) -> float:
        return 1.0

    @property
    def relaxed(self) -> float:
        return 1.0


def test_base_class_defaults() -> None:
    k = _Maxwell()
    t = np.array([0.0, 3.0, 50.0])
    np.testing.assert_allclose(k.relaxation_integral(t), 7.0 * -np.expm1(-t / 7.0), rtol=1e-12)
    p = np.array([0.2 + 0.1j])
    np.testing.assert_allclose(k.relaxation_transform(p), 1 / (p + 1 / 7.0), rtol=1e-14)
    with pytest.raises(NotImplementedError):
        _NoClosedForm().relaxation(1.0)


def test_many_kernels_equal_the_constructor_and_refuse_the_first_bad_value() -> None:
    """Rabotnov.many (a sweep's 1e5 kernels, checked once): each kernel equals (and hashes as)
    the one the constructor makes from the same floats; a value out of range anywhere raises
    the constructor's own message for the first such element."""
    rng = np.random.default_rng(3)
    g, tau, r = rng.uniform(0.05, 1.0, 50), 10 ** rng.uniform(-3, 4, 50), rng.uniform(0, 0.99, 50)
    g[7] = 1.0
    many = Rabotnov.many(g, tau, r)
    for k, args in zip(many, zip(g, tau, r, strict=True), strict=True):
        one = Rabotnov(*map(float, args))
        assert k == one and hash(k) == hash(one) and type(k.gamma) is float
        assert k.relaxation(3.0) == one.relaxation(3.0)
    assert Rabotnov.many(0.5, [1.0, 2.0], 0.0) == (Rabotnov(0.5, 1.0), Rabotnov(0.5, 2.0))
    for bad, match in (
        ((g, tau, np.r_[r[:-1], 1.0]), "relaxed_ratio=1.0 is out of range"),
        ((np.r_[g[:3], 0.0, g[4:]], tau, r), "gamma=0.0 is out of range"),
        ((g, np.r_[tau[:5], np.nan, tau[6:]], r), "tau=nan"),
        ((g, np.r_[tau[:5], np.inf, tau[6:]], r), "tau=inf"),
    ):
        with pytest.raises(ValueError, match=match):
            Rabotnov.many(*bad)
