"""The evaluation core: binding by manifest, time factors of every order, one definition per quantity.

References used here are independent of ``pdlsym.timefactors``:

* closed forms of the time factors for a Rabotnov kernel with E_inf = 0, where
  1/(1 - K*) = 1 + (a p)^(-gamma) and every factor is a finite sum of powers of p whose
  regular inverses are tau^(-beta-1)/Gamma(-beta);
* a hand-written manifest module implementing the recurrence of (2.11) as the paper states
  it (T_1 = u0hat, T_2 = -(p^2 u0hat - p u0(0+))/f, T_(k+1) = -p^2 T_k/f) with fields that
  are arbitrary functions of r;
* direct evaluation: the generated ``fields`` times ``inversion.invert`` of the generated
  ``time_factors``, piece by piece, written out in the test.
"""

from __future__ import annotations

import math
import types

import numpy as np
import pytest
from scipy.special import binom, rgamma

from pdlsym import (
    Elastic,
    History,
    Model,
    Prony,
    Rabotnov,
    Ramp,
    Step,
    Superposition,
    inversion,
    quantities,
    solution,
    timefactors,
)
from pdlsym.solution import Solution, bind

T0 = 3600.0


def fake_module(orders: int) -> types.ModuleType:
    """A manifest module with the paper's recurrence and simple fields W_k = (r^k, -r^k)."""
    mod = types.ModuleType("fake_core_module")
    mod.SPEC = {"name": "fake", "harmonic": 1, "orders": orders, "plane": "strain"}
    mod.HARMONIC, mod.ORDERS, mod.PLANE, mod.BOUNDARY = 1, orders, "strain", "rigid"
    mod.STRESS_COMPONENTS = ("rr", "pp", "rp", "zz")
    mod.ANGULAR = {"u": "cos", "v": "sin", "rr": "cos", "pp": "cos", "rp": "sin", "zz": "cos"}

    def time_factors(p, f, U0hat, U0init):
        p, f, U0hat, U0init = np.broadcast_arrays(*map(np.asarray, (p, f, U0hat, U0init)))
        T = [U0hat + 0j]
        if orders > 1:
            T.append(-(p * p * U0hat - p * U0init) / f)
        for _ in range(2, orders):
            T.append(-p * p * T[-1] / f)
        return np.stack(T)

    def fields(r, nu, b, b1):
        r = np.asarray(r, dtype=float)
        W = np.stack([np.stack([r**k, -(r**k)]) for k in range(1, orders + 1)])
        S = np.stack([np.stack([k * r, r, -r, nu * r]) for k in range(1, orders + 1)])
        return W, S

    mod.time_factors = time_factors
    mod.fields = fields
    mod.order0_fields = lambda r, nu, b, b1: tuple(x[0] for x in fields(r, nu, b, b1))
    return mod


def regular_inverse(terms, tau):
    """sum c p^beta -> sum c tau^(-beta-1)/Gamma(-beta) for tau > 0 (0 for beta = 0, 1, ...)."""
    return sum(c * tau ** (-beta - 1.0) * rgamma(-beta) for c, beta in terms)


def closed_slope_factors(k: int, gamma: float, a: float, stress: bool):
    """Powers of p of T_k (or G_k) of the unit slope for 1/(1-K*) = 1 + (a p)^-gamma, k >= 2.

    T_k = p^(2(k-2)) (1/(1-K*))^(k-1) and G_k = (1 - K*) T_k = p^(2(k-2)) (1/(1-K*))^(k-2).
    """
    m = k - 2 if stress else k - 1
    return [(binom(m, j) * a ** (-j * gamma), 2 * (k - 2) - j * gamma) for j in range(m + 1)]


# ---------------------------------------------------------------------- time factors


#: measured accuracy of the contour inversion of order-k factors (docs/numerics.md): the
#: polynomial part p^(2(k-2)) integrates to zero only up to rounding of its growing terms
FACTOR_RTOL = {2: 1e-12, 3: 5e-9, 4: 2e-6}


@pytest.mark.parametrize("gamma", [0.3, 0.7])
@pytest.mark.parametrize("kind", ["stress", "displacement"])
def test_factors_of_every_order_match_closed_forms(gamma, kind) -> None:
    sol = Solution.from_module(fake_module(4))
    tau_k = 550.0
    kern = Rabotnov(gamma=gamma, tau=tau_k, relaxed_ratio=0.0)
    t = np.array([30.0, 300.0, 3600.0, 7200.0, 36000.0])
    slope = Superposition(((0.0, 0.0, 1.0 / T0),))  # u0/h = tau after h = 1
    X = timefactors.time_factors(sol, kern, slope, t, t0=T0, h=1.0, kind=kind)[:, 0]
    tau = t / T0
    # order 1: T_1 = 1/p^2 -> tau; G_1 = (1 - K*)/p^2 -> int_0^t R
    first = tau if kind == "displacement" else kern.relaxation_integral(t) / T0
    np.testing.assert_allclose(X[0], first, rtol=1e-12)
    for k in range(2, 5):
        ref = regular_inverse(closed_slope_factors(k, gamma, tau_k / T0, kind == "stress"), tau)
        if kind == "stress" and k == 2:
            assert np.all(X[1] == 0.0)  # G_2 = 1: an impulse, no regular part
            continue
        np.testing.assert_allclose(X[k - 1], ref, rtol=FACTOR_RTOL[k], err_msg=f"order {k}")


def test_jump_factors_vanish_above_order_one_and_relax_at_order_one() -> None:
    sol = Solution.from_module(fake_module(4))
    kern = Rabotnov(gamma=0.4, tau=200.0)
    t = np.array([0.0, 1.0, 100.0, 3600.0])
    G = timefactors.time_factors(sol, kern, Step(2.0), t, t0=T0, h=1.0)[:, 0]
    np.testing.assert_allclose(G[0], 2.0 * kern.relaxation(t), rtol=1e-13)
    T = timefactors.time_factors(sol, kern, Step(2.0), t, t0=T0, h=1.0, kind="displacement")
    assert np.array_equal(T[0, 0], np.full(t.size, 2.0))  # u0(t) itself, exactly
    assert not np.any(G[1:]) and not np.any(T[1:])


def test_batched_kernels_equal_one_at_a_time() -> None:
    sol = bind("paper")
    ks = [Rabotnov(0.3, 550.0), Rabotnov(0.8, 20.0, 0.3), Prony((0.5, 0.2), (10.0, 1e3)), Elastic()]
    load = History((0.0, 50.0, 400.0), (1e-6, 3e-6, 2e-6))
    t = np.array([0.0, 10.0, 50.0, 60.0, 400.0, 3600.0])
    both = timefactors.time_factors(sol, ks, load, t, t0=T0, h=0.013, kind="displacement")
    for j, k in enumerate(ks):
        one = timefactors.time_factors(sol, k, load, t, t0=T0, h=0.013, kind="displacement")
        for o in range(both.shape[0]):  # summation order differs (BLAS vs einsum): rounding
            scale = np.max(np.abs(one[o, 0]))
            np.testing.assert_allclose(both[o, j], one[o, 0], rtol=1e-13, atol=1e-13 * scale)


def test_time_factors_reject_bad_input() -> None:
    sol = bind("paper")
    with pytest.raises(ValueError, match="orders=3"):
        timefactors.time_factors(sol, Elastic(), Step(1.0), 1.0, t0=1.0, h=1.0, orders=3)
    with pytest.raises(ValueError, match="kind='strain'"):
        timefactors.time_factors(sol, Elastic(), Step(1.0), 1.0, t0=1.0, h=1.0, kind="strain")
    with pytest.raises(ValueError, match="method='talbot'"):
        timefactors.time_factors(sol, Elastic(), Step(1.0), 1.0, t0=1.0, h=1.0, method="talbot")
    with pytest.raises(ValueError, match="kernel="):
        timefactors.time_factors(sol, [Elastic(), "x"], Step(1.0), 1.0, t0=1.0, h=1.0)


def test_the_recurrence_of_the_generated_modules_is_the_papers() -> None:
    """Generated time_factors equal the recurrence of (2.11) at random complex p."""
    rng = np.random.default_rng(11)
    p = rng.uniform(0.1, 5, 20) * np.exp(1j * rng.uniform(-2.5, 2.5, 20))
    f = -1 + rng.uniform(0, 0.9, 20) / (1 + p**0.3)
    U0hat, U0init = rng.normal(size=20) / p, rng.normal(size=20)
    for name in solution.builtin():
        sol = bind(name)
        ref = fake_module(sol.orders).time_factors(p, f, U0hat, U0init)
        np.testing.assert_allclose(sol.time_factors(p, f, U0hat, U0init), ref, rtol=1e-14)


# ---------------------------------------------------------------------- binding


def test_builtin_specs_bind_by_manifest() -> None:
    for name in solution.builtin():
        sol = bind(name)
        mod = sol.module
        assert (sol.harmonic, sol.orders, sol.plane, sol.boundary) == (
            mod.HARMONIC,
            mod.ORDERS,
            mod.PLANE,
            mod.BOUNDARY,
        )
        m = Model(spec=name)
        assert (m.harmonic, m.orders, m.plane, m.boundary) == (
            sol.harmonic,
            sol.orders,
            sol.plane,
            sol.boundary,
        )
    assert Model().spec == "paper" and Model(boundary="as-printed").spec == "as_printed"
    assert Model(plane="stress").spec == "plane_stress"


def test_spec_replace_and_conflicts() -> None:
    m = Model(spec="harmonic2")
    assert m.replace(spec="paper") == Model()
    assert m.replace(nu=0.45).spec == "harmonic2"
    assert Model().replace(boundary="as-printed") == Model(spec="as_printed")
    with pytest.raises(ValueError, match="boundary='rigid' conflicts with spec='as_printed'"):
        Model(spec="as_printed", boundary="rigid")
    with pytest.raises(ValueError, match="orders=3 is out of range: need 1 <= orders <= 2"):
        Model(spec="harmonic2", orders=3)


@pytest.mark.parametrize(
    "spec,fragment",
    [
        ("papr", "spec='papr' is invalid: need a built-in spec name"),
        ("/nonexistent/x.py", "no such file"),
        (3, "spec=3 is invalid"),
    ],
)
def test_bad_specs_are_named(spec, fragment) -> None:
    with pytest.raises(ValueError, match=fragment):
        Model(spec=spec)


def test_a_file_without_manifest_is_refused(tmp_path) -> None:
    f = tmp_path / "notgen.py"
    f.write_text("X = 1\n")
    with pytest.raises(ValueError, match="not a pdlsym generated module: missing SPEC"):
        Model(spec=f)
    g = tmp_path / "broken.py"
    g.write_text("raise RuntimeError('boom')\n")
    with pytest.raises(ValueError, match="failed to import: boom"):
        Model(spec=g)


def test_a_module_file_is_a_spec(tmp_path) -> None:
    """A copy of a generated module, loaded by path, gives the built-in's results exactly."""
    src = bind("harmonic2").module.__file__
    f = tmp_path / "copy_of_h2.py"
    f.write_bytes(open(src, "rb").read())
    a, b = Model(spec=f), Model(spec="harmonic2")
    t = np.array([0.0, 600.0, 7200.0])
    load = Ramp(3e-6, 60.0)
    assert a.harmonic == 2
    sa, sb = a.stress(a.b, 0.4, t, load), b.stress(b.b, 0.4, t, load)
    assert np.array_equal(sa.rr, sb.rr) and np.array_equal(sa.rp, sb.rp)


# ---------------------------------------------------------------------- direct evaluation


def direct(model: Model, r, phi, t, load):
    """sum_k eps^(k-1) (fields of order k) x (inverse of the generated factor), piece by piece."""
    g = model.generated
    args = (r / model.h, model.nu, model.b / model.h, model.b1 / model.h)
    W, S = (np.array(x) for x in g.fields(*args))
    W[0], S[0] = g.order0_fields(*args)  # order 1 from order0_fields, as documented
    k = model.kernel
    tau = np.asarray(t, dtype=float) / model.t0
    G = np.zeros((g.ORDERS, tau.size))
    T = np.zeros((g.ORDERS, tau.size))
    for ti, ji, si in load.pieces():
        for amp, jump in ((ji / model.h, True), (si * model.t0 / model.h, False)):
            if amp == 0.0:
                continue
            s = tau - ti / model.t0
            pos = s > 0
            for order in range(g.ORDERS):

                def F(p, order=order, jump=jump, stress=True):
                    f = -(1 - k.K_star(p / model.t0))
                    u = 1 / p if jump else 1 / p**2
                    tf = g.time_factors(p, f, u, 1.0 if jump else 0.0)[order]
                    return -f * tf if stress else tf

                G[order, pos] += amp * inversion.invert(F, s[pos])
                T[order, pos] += amp * inversion.invert(lambda p, F=F: F(p, stress=False), s[pos])
            if jump:  # t = t_i: the initial values of order 1
                G[0, s == 0] += amp * k.initial
                T[0, s == 0] += amp
    e = model.eps ** np.arange(g.ORDERS)
    n = g.HARMONIC
    srr = model.E0 * np.einsum("k,k,kt->t", e, S[:, 0], G) * np.cos(n * phi)
    srp = model.E0 * np.einsum("k,k,kt->t", e, S[:, 2], G) * np.sin(n * phi)
    ur = model.h * np.einsum("k,k,kt->t", e, W[:, 0], T) * np.cos(n * phi)
    return srr, srp, ur


def rel(a, b):
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


LOADS = {
    "step": Step(2.4e-7),
    "ramp": Ramp(2.4e-7, 120.0),
    "history": History((0.0, 60.0, 900.0), (1e-7, 2.5e-7, 1.5e-7)),
}


@pytest.mark.parametrize("name", ["paper", "harmonic2", "as_printed"])
@pytest.mark.parametrize("load", list(LOADS))
def test_model_equals_direct_evaluation_of_generated_functions(name, load) -> None:
    m = Model(spec=name, t0=1.0)  # eps ~ 1e-8: the order-eps terms show in the sum
    r, phi = m.b + 0.3 * (m.b1 - m.b), 0.35
    t = np.array([0.0, 5.0, 60.0, 61.0, 500.0, 3600.0, 18000.0])
    srr, srp, ur = direct(m, r, phi, t, LOADS[load])
    s, d = m.stress(r, phi, t, LOADS[load]), m.displacement(r, phi, t, LOADS[load])
    assert rel(s.rr, srr) < 1e-13 and rel(s.rp, srp) < 1e-13
    assert rel(d.ur, ur) < 1e-13


def test_quantities_of_a_model_are_the_models() -> None:
    m = Model(nu=0.45)
    cols = quantities.Columns(
        E0=np.array([m.E0]),
        nu=np.array([m.nu]),
        h=np.array([m.h]),
        b=np.array([m.b]),
        b1=np.array([m.b1]),
        eps=np.array([m.eps]),
        kernels=(m.kernel,),
        kernel_index=np.array([0]),
        amplitude=np.array([1.0]),
        t0=m.t0,
    )
    load, t = Ramp(2e-7, 30.0), np.array([10.0, 3600.0])
    q = {
        k: quantities.evaluate(k, m.solution, cols, load, t)[0]
        for k in ("srr_inner_peak", "srr_outer", "reaction_force")
    }
    # the same core; only the order of the scalings by 1/h differs (rounding, amplified by
    # the ramp's S (int R(t) - int R(t - T)) cancellation)
    np.testing.assert_allclose(q["srr_inner_peak"], m.stress(m.b, 0.0, t, load).rr, rtol=1e-13)
    np.testing.assert_allclose(q["srr_outer"], m.stress(m.b1, 0.0, t, load).rr, rtol=1e-13)
    np.testing.assert_allclose(q["reaction_force"], m.reaction_force(t, load), rtol=1e-13)
    with pytest.raises(ValueError, match="quantity='stiff'"):
        quantities.evaluate("stiff", m.solution, cols, load, t)


def test_reaction_force_is_the_integral_of_the_traction() -> None:
    """F_x = int (sigma_rr cos - sigma_rphi sin) b dphi, by quadrature over phi."""
    m = Model(boundary="as-printed")
    phi = np.linspace(0, 2 * math.pi, 401)[:-1]
    t = np.array([0.0, 3600.0])
    s = m.stress(m.b, phi[:, None], t[None, :], Step(2e-7))
    trap = (
        (s.rr * np.cos(phi)[:, None] - s.rp * np.sin(phi)[:, None]).sum(0)
        * m.b
        * 2
        * math.pi
        / phi.size
    )
    np.testing.assert_allclose(m.reaction_force(t, Step(2e-7)), trap, rtol=1e-12)
    with pytest.raises(ValueError, match="first harmonic"):
        Model(spec="harmonic2").reaction_force(t, Step(2e-7))


def test_the_batched_relaxation_time_is_the_claims_definition() -> None:
    """quantities.relaxation_time (many kernels) = pdlsym.relaxation_time (one ratio)."""
    from pdlsym.relaxation_time import relaxation_time as scalar

    ks = [Rabotnov(0.6, 50.0), Rabotnov(1.0, 300.0, 0.05), Prony((0.5, 0.45), (20.0, 500.0))]
    batched = quantities.relaxation_time(bind("paper"), ks, Step(1.0), 1e6, 0.1)
    for k, got in zip(ks, batched, strict=True):
        want = scalar(lambda t, k=k: abs(float(k.relaxation(t))), 0.1, t_max=1e6)
        assert got == pytest.approx(want, rel=1e-10)
    none = quantities.relaxation_time(bind("paper"), [Rabotnov(0.3, 550.0, 0.2)], Step(1.0), 1e6)
    assert np.isnan(none[0])  # relaxes only to 20 %: never below 10 %


def test_no_positive_times_invert_to_nothing() -> None:
    assert inversion.invert(lambda p: 1 / p, np.array([])).shape == (0,)
    assert inversion.response(Rabotnov(), Step(1.0), np.array([])).shape == (0,)
