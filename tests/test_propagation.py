"""The generated unit fields as a matrix exponential (``_propagation``, emitted verbatim from
derivation/emitted/propagation.py, with ``_exp`` and ``_solve`` from derivation/emitted/expm.py):
exp(K log(r/b)) of the orders' constant-coefficient system, solved per parameter set and
propagated per (set, r) pair, in chunks.

A value must not depend on the chunk it lands in, its neighbours or the broadcasting (no
product mixes sets or points); the exponential (tested on the source module itself) must agree
with mpmath's and SciPy's, give exp(0) = I exactly and treat each matrix of a stack on its own; the boundary
data must hold exactly; and the Euler form the evaluator relies on must be refused when it does
not hold.  That each generated module carries the source's text verbatim: tests/test_codegen.py.
"""

from __future__ import annotations

import importlib
import warnings

import mpmath
import numpy as np
import pytest
import scipy.linalg
import sympy as sp
from pdlsym_derivation import symbols as S
from pdlsym_derivation.emitted.expm import _exp, _solve
from pdlsym_derivation.firstorder import EulerSystem, FirstOrderSystem, euler_form, spectrum
from pdlsym_generated import paper


def _thin_sets(n: int, seed: int = 7):
    rng = np.random.default_rng(seed)
    b = rng.uniform(0.13, 0.3, n)
    b1 = b * (1 + rng.uniform(0.03, 0.2, n))
    nu = rng.uniform(0.28, 0.49, n)
    r = b + rng.uniform(0, 1, n) * (b1 - b)
    return r, nu, b, b1


@pytest.mark.parametrize("fn", ["order0_fields", "fields"])
def test_sets_across_several_chunks_equal_one_set_at_a_time(fn, monkeypatch) -> None:
    """600 sets in three chunks (of 227) against single-set calls, bitwise."""
    monkeypatch.setattr(paper, "_CHUNK", 227)
    r, nu, b, b1 = _thin_sets(600)
    disp, stress = getattr(paper, fn)(r, nu, b, b1)
    for i in range(600):  # every set, so the chunk edges are among them
        d1, s1 = getattr(paper, fn)(r[i], nu[i], b[i], b1[i])
        assert np.array_equal(disp[..., i], d1), f"set {i}: displacement"
        assert np.array_equal(stress[..., i], s1), f"set {i}: stress"


def test_a_broadcast_grid_equals_its_points_one_at_a_time() -> None:
    """r on one axis, nu on another, repeated along a third (each (set, r) pair solved once)."""
    b, b1 = 0.2122, 0.2298
    r = np.linspace(b, b1, 7)[:, None, None]
    nu = np.array([0.3, 0.45, 0.4999])[None, :, None]
    disp, stress = paper.fields(r, nu, b, b1 + 0 * np.zeros((1, 1, 4)))
    assert disp.shape == (paper.ORDERS, 2, 7, 3, 4)
    for i in range(7):
        for j in range(3):
            d1, s1 = paper.fields(r[i, 0, 0], nu[0, j, 0], b, b1)
            for k in range(4):
                assert np.array_equal(disp[..., i, j, k], d1)
                assert np.array_equal(stress[..., i, j, k], s1)


#: the generated modules whose unit fields are an exponential: harmonics 0, 1 and 2
_MODULES = ("paper", "rotation", "harmonic2", "plane_stress")


def _module(name: str):
    return importlib.import_module(f"pdlsym_generated.{name}")


def _cases():
    """Orders 1 of every module and 2 of the paper's in the fast suite, the rest long (mpmath's
    expm of 8 x 8 and larger takes seconds)."""
    for orders in (1, 2, 4, 6):
        for name in _MODULES if orders < 6 else ("paper", "harmonic2"):
            fast = orders == 1 or (orders == 2 and name == "paper")
            yield pytest.param(name, orders, marks=() if fast else pytest.mark.long)


@pytest.mark.parametrize(("name", "orders"), list(_cases()))
def test_exponential_of_the_unit_field_systems_agrees_with_mpmath(name, orders) -> None:
    """exp(K t) of the orders' system K of each module at real and complex eta (thin to
    thick, nu from -0.5 to 0.49999, a p-dependent eta*), t from 1e-8 to log 100 (squarings
    from rho t > 3): normwise <= 2e-15 (orders 1, 2; measured <= 7.4e-16) and 6e-15 (orders
    4, 6: up to 9 squarings; measured <= 4.7e-15) against mpmath's 40-digit expm; the Pade exponential it replaced erred by up
    to 9.1e-16 at orders 1 and 2)."""
    mod = _module(name)
    spectrum = tuple(x - mod._POWER * k for k in range(orders) for x in mod._SPECTRUM)
    etas = np.array([1.0, 0.22, 0.05, 1e-3, 1e-5, 0.01 + 0.005j, 1e-4 + 3e-4j, 0.2 - 0.1j])
    ts = np.array([1e-8, 1e-3, 0.08, 0.3, 0.7, 1.386, 4.6])
    if orders > 1:  # mpmath's expm of 8 x 8 and larger is slow: a subset
        etas = etas[[1, 3, 5, 6]]
    if orders > 2:
        etas, ts = etas[:3], ts[[1, 3, 5, 6]]
    K, _, _ = mod._coefficients(etas, np.full(etas.size, 0.276), orders)
    KK, TT = np.repeat(K, ts.size, axis=0), np.tile(ts, etas.size)
    got = _exp(KK, TT, spectrum)
    worst = 0.0
    for k, t, g in zip(KK, TT, got, strict=True):
        with mpmath.workdps(40):
            want = np.array(mpmath.expm(mpmath.matrix(k.tolist()) * t).tolist(), dtype=complex)
        worst = max(worst, float(np.abs(g - want).max() / np.abs(want).max()))
    assert worst <= (2e-15 if orders <= 2 else 6e-15), f"{name}, orders {orders}: {worst:.1e}"


@pytest.mark.parametrize(
    "spectrum",
    [(2, 0, 0, -2), (3, 1, -1, -3), (1, 1, -1, -1), (0, 0, 0, 0), (2, 0, 0, -2, 0, -2, -2, -4)],
)
def test_exponential_of_any_matrix_with_the_spectrum(spectrum) -> None:
    """Cayley-Hamilton holds whatever the Jordan structure: random similarity transforms of
    a Jordan matrix with the spectrum (one block per repeated root) against SciPy's expm,
    normwise 3e-13 (conditioned by the transform; measured <= 1.1e-13) for |t| up to 2, both signs (the fields' |t|
    is at most log 4 where the exponential is used)."""
    rng = np.random.default_rng(len(spectrum) + sum(spectrum))
    n = len(spectrum)
    J = np.diag(np.array(spectrum, dtype=float))
    for i in range(n - 1):
        if spectrum[i] == spectrum[i + 1]:
            J[i, i + 1] = 1.0
    for t in (-2.0, -0.3, 1e-6, 0.4, 1.0, 2.0):
        V = rng.standard_normal((n, n)) + 3 * np.eye(n)
        A = V @ J @ np.linalg.inv(V)
        got = _exp(A[None], np.array([t]), spectrum)[0]
        ref = scipy.linalg.expm(A * t)
        err = np.abs(got - ref).max() / np.abs(ref).max()
        assert err <= 3e-13, f"{spectrum}, t = {t}: {err:.1e}"


def test_exponential_treats_each_matrix_on_its_own() -> None:
    """Bitwise: a stack (t needing 0 .. 6 squarings, NaN and inf entries) equals its matrices
    one at a time and any sub-stack; exp(K 0) = I exactly."""
    mod = _module("paper")
    spectrum = tuple(x - mod._POWER * k for k in range(2) for x in mod._SPECTRUM)
    etas = np.geomspace(1e-5, 1.0, 40)
    K, _, _ = mod._coefficients(etas, np.full(40, 0.276), 2)
    t = np.geomspace(1e-6, 50.0, 40)
    t[23] = 0.0
    K[5, 2, 3], K[17, 0, 0] = np.nan, np.inf
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with np.errstate(invalid="ignore", over="ignore"):  # the NaN and inf matrices
            got = _exp(K, t, spectrum)
            for i in range(40):
                one = _exp(K[i : i + 1], t[i : i + 1], spectrum)[0]
                assert np.array_equal(one, got[i], equal_nan=True), i
            assert np.array_equal(_exp(K[7:31], t[7:31], spectrum), got[7:31], equal_nan=True)
    assert np.array_equal(got[23], np.eye(8))  # exactly: c = (1, 0, .., 0) at t = 0
    assert np.isnan(got[5]).all() and not np.isfinite(got[17]).all()
    assert np.isfinite(np.delete(got, [5, 17], axis=0)).all()


def test_spectrum_is_derived_and_refused_when_it_depends_on_nu() -> None:
    """The spectrum the template prints is the Euler matrix's, for harmonics 0, 1, 2 (the
    exponents n + 1, n - 1, 1 - n, -1 - n); a matrix whose eigenvalues depend on nu, or are
    not integers, is refused by name."""
    for name, want in (("rotation", (1, 1, -1, -1)), ("paper", (2, 0, 0, -2))):
        assert _module(name)._SPECTRUM == want
    assert _module("harmonic2")._SPECTRUM == (3, 1, -1, -3)
    M = sp.Matrix([[S.nu, 0, 0, 0], [0, 1, 0, 0], [0, 0, -1, 0], [0, 0, 0, 2]])
    fake = EulerSystem(M=M, G=sp.zeros(4, 2), Ot=sp.zeros(2, 4), power=2)
    with pytest.raises(ValueError, match="depends on nu"):
        spectrum(fake)
    half = EulerSystem(
        M=sp.diag(sp.Rational(1, 2), 1, -1, 2), G=sp.zeros(4, 2), Ot=sp.zeros(2, 4), power=2
    )
    with pytest.raises(ValueError, match="not all integers"):
        spectrum(half)


def test_solve_gives_nan_for_a_singular_matrix_only() -> None:
    """One singular matrix in the stack: NaN for it, the others as np.linalg.solve alone."""
    rng = np.random.default_rng(5)
    A, B = rng.standard_normal((6, 4, 4)), rng.standard_normal((6, 4, 2))
    A[3] = 0.0
    got = _solve(A, B)
    assert np.isnan(got[3]).all()
    for i in (0, 1, 2, 4, 5):
        assert np.array_equal(got[i], np.linalg.solve(A[i], B[i]))


def test_boundary_data_hold_exactly() -> None:
    """W_1 = data and W_k = 0 (k >= 2) at r = b and b1, to the bit, thin and thick."""
    for nu, q in ((0.4999, 1.001), (0.3, 1.2), (0.45, 5.0)):
        b = 0.2122
        disp, _ = paper.fields(np.array([b, b * q]), nu, b, b * q)
        assert np.array_equal(disp[0, :, 0], paper._DATA[:2])
        assert np.array_equal(disp[0, :, 1], paper._DATA[2:])
        assert np.array_equal(disp[1:], np.zeros_like(disp[1:]))


@pytest.mark.parametrize("r", [0.21, 1.0, 2.0])  # 1.0, 2.0: b, b1 of the internal stand-in set
def test_sets_without_a_solution_give_nan_and_leave_the_others_alone(r) -> None:
    """b1 <= b, NaN, nu = 1/2 (a pole of G: W_2 diverges, W_1 is the incompressible limit)
    and nu = 1e308 (coefficients overflow: 2 eta = -inf; at 1e300 they are finite, ~1e300,
    and so is the exponential): NaN for those sets only, without an exception or a warning,
    also where r is the stand-in's wall."""
    nu = np.array([0.3, 0.3, 0.3, 0.3, 0.5, 1e308])
    b = np.array([0.2, 0.2, 0.2, np.nan, 0.2, 0.2])
    b1 = np.array([0.22, 0.2, 0.18, 0.22, 0.22, 0.22])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        disp, stress = paper.fields(r, nu, b, b1)
        d0, s0 = paper.order0_fields(r, nu, b, b1)
    assert np.isfinite(disp[..., 0]).all() and np.isfinite(stress[..., 0]).all()
    for out in (disp, stress):
        assert np.isnan(out[..., 1:]).all()
    for out in (d0, s0):
        assert np.isnan(out[..., [1, 2, 3, 5]]).all() and np.isfinite(out[..., [0, 4]]).all()
    near = paper.order0_fields(r, 0.5 - 1e-13, 0.2, 0.22)  # the limit nu -> 1/2 (linear in
    assert np.allclose(d0[..., 4], near[0], rtol=1e-8, atol=0)  # eta, slope ~4e4 here)
    d1, s1 = paper.fields(r, 0.3, 0.2, 0.22)
    assert np.array_equal(disp[..., 0], d1) and np.array_equal(stress[..., 0], s1)


def test_thick_ligaments_take_the_closed_form_and_agree_across_the_switch(monkeypatch) -> None:
    """Above b1/b = 4 the closed form is evaluated; at the switch both evaluators agree to
    1e-12 normwise (each is ~1e-13 from the 60-digit reference there, tests/test_accuracy.py)."""
    b = 0.2122
    b1 = b * np.exp(paper._THICK)
    r = b + (b1 - b) * np.linspace(0.0, 1.0, 9)
    for nu in (0.28, 0.49, 0.4999):
        closed = np.concatenate(paper.fields(r, nu, b, b1 * (1 + 1e-15)), axis=1)
        ref = np.concatenate(paper._closed_form(r, nu, b, b1 * (1 + 1e-15)), axis=1)
        assert np.array_equal(closed[:, 2:, 1:-1], ref[:, 2:, 1:-1])  # the closed form indeed
        monkeypatch.setattr(paper, "_THICK", np.inf)  # the exponential, at the same point
        expo = np.concatenate(paper.fields(r, nu, b, b1 * (1 + 1e-15)), axis=1)
        monkeypatch.undo()
        scale = np.max(np.abs(expo), axis=-1, keepdims=True)
        assert np.all(np.abs(expo - closed) <= 1e-12 * scale), f"nu={nu}"


def test_euler_form_refuses_a_system_that_is_not_equidimensional() -> None:
    """A coefficient with an extra power of r, or forcing without a power law, is an error."""
    r, nu = S.r, S.nu
    A = sp.Matrix(4, 4, lambda i, j: 1 / r if i == j else 0)
    F = sp.zeros(4, 2)
    F[2, 0] = F[3, 1] = 1 / (1 - 2 * nu)
    O = sp.zeros(2, 4)
    ok = euler_form(FirstOrderSystem(A=A, F=F, O=O))
    assert ok.power == 2 and not any(e.has(r) for e in ok.M)
    bad = A.copy()
    bad[0, 1] = 1  # d U/dr gains V: not r^-1 times a constant
    with pytest.raises(AssertionError, match="M of the Euler form depends on r"):
        euler_form(FirstOrderSystem(A=bad, F=F, O=O))
    F2 = F.copy()
    F2[3, 1] = 1 + r  # no single power of r
    with pytest.raises(AssertionError, match="G of the Euler form depends on r"):
        euler_form(FirstOrderSystem(A=A, F=F2, O=O))
