"""The derivation (package ``pdlsym_derivation``), verified by substitution, not by typed-in answers.

Every result of ``derive(spec)`` is checked by putting it back into the equation it claims to
solve -- symbolically (exact cancellation) and numerically with mpmath at 30+ digits at random
admissible parameters -- or against something written here independently from textbook
elasticity (Hooke's law, the polar equilibrium operator, Cartesian Navier equations) or
computed by the independent Chebyshev solver in ``tests/independent/annulus.py``.  No expected
value below was copied from the code's output.

The derivation of one spec takes 10-15 s; the session fixture ``derived`` (conftest.py) does
each spec once.
"""

from __future__ import annotations

import random
import sys
from collections import Counter
from pathlib import Path

import mpmath
import numpy as np
import pytest
import sympy as sp
from pdlsym_derivation import symbols as S
from pdlsym_derivation.pipeline import GAMMA, Derivation, field_constants, residual

sys.path.insert(0, str(Path(__file__).resolve().parent))
from independent.annulus import solve_chebyshev  # noqa: E402

ALL_SPECS = ["paper", "plane_stress", "harmonic2", "as_printed"]
#: boundary data of the order-0 unit problem, from the problem statement (not from the code):
#: u1(b) = 1, v1(b) = V_AT_B, u1(b1) = v1(b1) = 0 per unit root displacement
V_AT_B = {"rigid": -1, "as-printed": +1}
r, phi, nu = S.r, S.phi, S.nu


# ---------------------------------------------------------------------------------------
# Independent textbook elasticity (E = 1), written here and not imported from the package
# ---------------------------------------------------------------------------------------
def lame(plane):
    """Lame moduli for E = 1: plane strain, or the reduced lambda* = E nu / (1 - nu^2)."""
    mu = 1 / (2 * (1 + nu))
    lam = nu / ((1 + nu) * (1 - 2 * nu)) if plane == "strain" else nu / (1 - nu**2)
    return lam, mu


def polar_stress(ur, up, plane):
    """Stresses of the displacement (u_r, u_phi)(r, phi); sigma_zz from e_zz = 0 / sigma_zz = 0."""
    e_rr = sp.diff(ur, r)
    e_pp = (ur + sp.diff(up, phi)) / r
    g_rp = sp.diff(ur, phi) / r + sp.diff(up, r) - up / r  # engineering shear strain
    lam, mu = lame(plane)
    s_rr = lam * (e_rr + e_pp) + 2 * mu * e_rr
    s_pp = lam * (e_rr + e_pp) + 2 * mu * e_pp
    s_zz = nu * (s_rr + s_pp) if plane == "strain" else sp.Integer(0)
    return {"rr": s_rr, "pp": s_pp, "rp": mu * g_rp, "zz": s_zz}


def polar_divergence(sig):
    """(div sigma)_r, (div sigma)_phi in polar coordinates."""
    return (
        sp.diff(sig["rr"], r) + sp.diff(sig["rp"], phi) / r + (sig["rr"] - sig["pp"]) / r,
        sp.diff(sig["rp"], r) + sp.diff(sig["pp"], phi) / r + 2 * sig["rp"] / r,
    )


def is_zero(expr) -> bool:
    """Exact zero test for rational functions of the symbols, r, log r, cos, sin."""
    expr = sp.expand(expr)
    return expr == 0 or sp.cancel(expr) == 0 or sp.simplify(expr) == 0


def mp_fn(args, exprs):
    return sp.lambdify(args, exprs, modules="mpmath", cse=True)


def random_geometry(rng):
    """Admissible (nu, b, b1): thin to moderately thick annuli, compressible to nearly not."""
    nu_ = mpmath.mpf(rng.uniform(0.0, 0.49))
    b_ = mpmath.mpf(rng.uniform(0.1, 0.5))
    b1_ = b_ * mpmath.mpf(rng.uniform(1.02, 2.0))
    return nu_, b_, b1_


def apply_C(d: Derivation, X):
    C = d.hierarchy.C
    return tuple(C[i][0](X[0]) + C[i][1](X[1]) for i in range(2))


# ---------------------------------------------------------------------------------------
# Step 1, (2.4): operators a_ij and the inertia term
# ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["paper", "plane_stress"])
def test_a_ij_are_the_scaled_polar_equilibrium_operator(derived, name):
    """a_i1 U + a_i2 V = (1+nu)(1-2nu) r h/E0 (div sigma)_i, for arbitrary U(r, phi), V(r, phi).

    In r = r0/h with u_r = h U the strains are unchanged, sigma = E0 s and
    div_(r0) sigma = (E0/h) div_r s, so the factor on the dimensionless operator is r (1+nu)(1-2nu).
    """
    d = derived(name)
    U, V = sp.Function("U")(r, phi), sp.Function("V")(r, phi)
    div = polar_divergence(polar_stress(U, V, d.spec.plane))
    a = d.motion.a
    for i in range(2):
        lhs = a[i][0](U) + a[i][1](V)
        assert is_zero(lhs - r * (1 + nu) * (1 - 2 * nu) * div[i]), f"row {i + 1}"
    assert is_zero(d.motion.normalisation - r * (1 + nu) * (1 - 2 * nu) * S.h / S.E0)


@pytest.mark.parametrize("name", ["paper", "plane_stress"])
def test_a_ij_against_cartesian_navier(derived, name):
    """Dimensional Cartesian Navier equations, transformed to polar components, at random points.

    Checks the polar operator of the previous test and the scaling r0 = h r, u = h U together:
    mu grad^2 u + (lambda + mu) grad div u (E0-scaled moduli) times (1+nu)(1-2nu) r h/E0 equals
    a_ij applied to a concrete displacement field.
    """
    d = derived(name)
    lam, mu = lame(d.spec.plane)
    lam, mu = S.E0 * lam, S.E0 * mu
    ur = r**3 * sp.cos(phi) + sp.log(r) * sp.sin(2 * phi) + sp.cos(3 * phi) / r
    up = r**2 * sp.sin(phi) - sp.cos(2 * phi) / r**2 + r * sp.log(r) * sp.cos(phi)
    x, y = sp.symbols("x y", real=True)  # dimensional Cartesian coordinates
    R, P = sp.sqrt(x**2 + y**2) / S.h, sp.atan2(y, x)
    urd, upd = (S.h * e.subs({r: R, phi: P}, simultaneous=True) for e in (ur, up))
    ux = urd * sp.cos(P) - upd * sp.sin(P)
    uy = urd * sp.sin(P) + upd * sp.cos(P)
    div = sp.diff(ux, x) + sp.diff(uy, y)
    Fx = mu * (sp.diff(ux, x, 2) + sp.diff(ux, y, 2)) + (lam + mu) * sp.diff(div, x)
    Fy = mu * (sp.diff(uy, x, 2) + sp.diff(uy, y, 2)) + (lam + mu) * sp.diff(div, y)
    Fr = Fx * sp.cos(P) + Fy * sp.sin(P)
    Fp = -Fx * sp.sin(P) + Fy * sp.cos(P)
    norm = r * (1 + nu) * (1 - 2 * nu) * S.h / S.E0
    a = d.motion.a
    lhs = [a[i][0](ur) + a[i][1](up) for i in range(2)]
    f_lhs = mp_fn((r, phi, nu), lhs)
    f_rhs = mp_fn((x, y, nu, S.h, S.E0), [Fr, Fp])
    f_norm = mp_fn((r, nu, S.h, S.E0), norm)
    rng = random.Random(f"navier-{name}")
    with mpmath.workdps(30):
        for _ in range(4):
            rr_, pp_ = mpmath.mpf(rng.uniform(0.2, 2.0)), mpmath.mpf(rng.uniform(-3, 3))
            nu_ = mpmath.mpf(rng.uniform(-0.5, 0.49))
            h_, E_ = mpmath.mpf(rng.uniform(1e-3, 2e-2)), mpmath.mpf(rng.uniform(1e5, 1e9))
            got = f_lhs(rr_, pp_, nu_)
            F = f_rhs(h_ * rr_ * mpmath.cos(pp_), h_ * rr_ * mpmath.sin(pp_), nu_, h_, E_)
            want = [f_norm(rr_, nu_, h_, E_) * Fi for Fi in F]
            scale = max(abs(w) for w in want) + 1
            for g_, w_ in zip(got, want, strict=True):
                assert abs(g_ - w_) <= mpmath.mpf("1e-22") * scale


@pytest.mark.parametrize("name", ["paper", "plane_stress"])
def test_inertia_factor_is_eps_r(derived, name):
    d = derived(name)
    assert is_zero(d.motion.inertia - S.eps * r)
    # rho d^2(h u)/d(t0 t)^2 times the normalisation r (1+nu)(1-2nu) h / E0 = r eps d^2u/dt^2
    eps_def = S.rho * S.h**2 * (1 + nu) * (1 - 2 * nu) / (S.E0 * S.t0**2)
    assert is_zero(d.motion.eps_definition - eps_def)


# ---------------------------------------------------------------------------------------
# Step 2, (2.6): separation of variables
# ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["paper", "harmonic2", "plane_stress"])
def test_separated_operators_are_a_ij_on_the_angular_ansatz(derived, name):
    """a_ij (w(r) ang_j) = (A_ij w) ang_i with ang = (cos n phi, sin n phi)."""
    d = derived(name)
    n = d.spec.harmonic
    assert d.separated.harmonic == n
    assert is_zero(d.separated.inertia - d.motion.inertia)
    w = sp.Function("w")(r)
    ang = (sp.cos(n * phi), sp.sin(n * phi))
    rng = random.Random(f"sep-{name}")
    for i in range(2):
        for j in range(2):
            gap = d.motion.a[i][j](w * ang[j]) - d.separated.A[i][j](w) * ang[i]
            assert sp.simplify(sp.expand_trig(sp.expand(gap))) == 0, f"A{i + 1}{j + 1}"
            # and at random angles with a concrete w (no trigonometric simplification involved)
            conc = gap.subs(w, r**3 - 2 * sp.log(r) / r).doit()
            for _ in range(3):
                pt = {
                    r: sp.Rational(rng.randint(20, 300), 100),
                    phi: sp.Rational(rng.randint(-300, 300), 97),
                }
                pt[nu] = sp.Rational(rng.randint(-40, 49), 100)
                assert abs(sp.N(conc.subs(pt), 30)) < 1e-25


# ---------------------------------------------------------------------------------------
# Step 5, (2.12): characteristic polynomial, roots and the homogeneous basis
# ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ALL_SPECS)
def test_basis_functions_solve_C_symbolically(derived, name):
    d = derived(name)
    for idx, bf in enumerate(d.homogeneous.basis):
        u, v = bf.components()
        CX = apply_C(d, (u, v))
        assert is_zero(CX[0]) and is_zero(CX[1]), f"basis function {idx + 1}"
        # the same through the Laplace system itself at eps = 0 (f C X = 0)
        lap = [e.subs(S.eps, 0).subs({S.U(r): u, S.V(r): v}).doit() for e in d.laplace.equations]
        assert is_zero(lap[0]) and is_zero(lap[1]), f"basis function {idx + 1} in (2.8)"


@pytest.mark.parametrize("name", ALL_SPECS)
def test_basis_functions_solve_C_numerically(derived, name):
    d = derived(name)
    rng = random.Random(f"basis-num-{name}")
    for idx, bf in enumerate(d.homogeneous.basis):
        X = bf.components()
        CX = apply_C(d, X)
        parts = [*X, *(sp.diff(x, r) for x in X), *(sp.diff(x, r, 2) for x in X)]
        fn = mp_fn((r, nu), [*CX, *parts])
        with mpmath.workdps(30):
            for _ in range(5):
                r_, nu_ = mpmath.mpf(rng.uniform(0.05, 3.0)), mpmath.mpf(rng.uniform(-0.9, 0.49))
                out = fn(r_, nu_)
                res, (u, v, du, dv, d2u, d2v) = out[:2], out[2:]
                scale = (abs(u) + abs(v)) / r_**2 + (abs(du) + abs(dv)) / r_ + abs(d2u) + abs(d2v)
                for x in res:
                    assert abs(x) <= mpmath.mpf("1e-25") * scale, f"basis function {idx + 1}"


@pytest.mark.parametrize("name", ALL_SPECS)
def test_characteristic_roots_and_multiplicities(derived, name):
    d = derived(name)
    hom = d.homogeneous
    n = d.spec.harmonic
    (k,) = hom.charpoly.free_symbols - {nu}
    # the characteristic polynomial is det M(k) with C_ij r^k = r^(k-2) M_ij(k)
    M = sp.Matrix(
        2,
        2,
        lambda i, j: sp.simplify(
            sp.powsimp(sp.expand(d.hierarchy.C[i][j](r**k) * r ** (2 - k)), force=True)
        ),
    )
    assert not M.has(r)
    assert is_zero(M.det() - hom.charpoly)
    roots = sp.roots(sp.Poly(sp.numer(sp.together(hom.charpoly)), k))
    assert sum(roots.values()) == 4
    assert {sp.nsimplify(x): m for x, m in roots.items()} == {
        sp.nsimplify(x): m for x, m in hom.roots.items()
    }
    # plane elasticity (Michell): the exponents of one harmonic n are +-(n+1), +-(n-1)
    expected = Counter([n + 1, -(n + 1), n - 1, -(n - 1)])
    assert Counter({sp.Integer(x): m for x, m in roots.items()}) == expected
    # as many basis functions per root as its multiplicity, log powers 0 .. m-1
    per_root = Counter(sp.Integer(bf.exponent) for bf in hom.basis)
    assert per_root == Counter({sp.Integer(x): m for x, m in roots.items()})
    for x, m in roots.items():
        powers = sorted(bf.log_power for bf in hom.basis if bf.exponent == x)
        assert powers == list(range(m)), f"root {x}"


@pytest.mark.parametrize("name", ALL_SPECS)
def test_basis_is_linearly_independent(derived, name):
    """The 4x4 matrix [u, v, u', v'] of the basis (a Wronskian of the 2x2 second-order system)."""
    d = derived(name)
    rows = []
    for bf in d.homogeneous.basis:
        u, v = bf.components()
        rows.append([u, v, sp.diff(u, r), sp.diff(v, r)])
    fn = mp_fn((r, nu), rows)
    rng = random.Random(f"wronski-{name}")
    with mpmath.workdps(30):
        for _ in range(3):
            W = mpmath.matrix(
                fn(mpmath.mpf(rng.uniform(0.1, 2)), mpmath.mpf(rng.uniform(-0.5, 0.49)))
            )
            norms = [mpmath.norm(W[i, :]) for i in range(4)]
            assert abs(mpmath.det(W)) > mpmath.mpf("1e-8") * mpmath.fprod(norms)


# ---------------------------------------------------------------------------------------
# Step 6, (2.13): the particular solution of the second order
# ---------------------------------------------------------------------------------------
def _particular2_residual(d: Derivation):
    (u01, v01), (u02, v02) = d.hierarchy.unknowns[:2]
    c_to_p = {S.c(0, k): S.pconst(k) for k in range(1, 5)}
    u2, v2 = (g.subs(c_to_p) for g in d.general)
    sub = {
        u01(r): d.general[0],
        v01(r): d.general[1],
        u02(r): d.particular2[0],
        v02(r): d.particular2[1],
        S.u2(r): u2,
        S.v2(r): v2,
    }
    res = [e.subs(sub).doit() for e in d.hierarchy.equations[1]]
    return res, (u2, v2)


# plane stress differs from the paper by its constants only: its exact check in the long runs
# (the numeric checks of every spec stay in make test)
@pytest.mark.parametrize(
    "name",
    [
        "paper",
        pytest.param("plane_stress", marks=pytest.mark.long),
        pytest.param("harmonic2", marks=pytest.mark.long),  # its numeric check stays
    ],
)
def test_particular2_symbolically(derived, name):
    """f C(u02, v02) + p^2 (u01, v01) - p (u2, v2) = 0, u2 = general solution with c0k -> p0k."""
    d = derived(name)
    # hierarchy.equations[1] is that equation, for arbitrary functions
    (u01, v01), (u02, v02) = d.hierarchy.unknowns[:2]
    X2 = (u02(r), v02(r))
    CX2 = apply_C(d, X2)
    for i, X1, w0 in ((0, u01(r), S.u2(r)), (1, v01(r), S.v2(r))):
        form = S.f * CX2[i] + S.p**2 * X1 - S.p * w0
        assert is_zero(d.hierarchy.equations[1][i] - form)
    res, _ = _particular2_residual(d)
    assert is_zero(res[0]) and is_zero(res[1])


def test_particular2_of_as_printed_is_the_papers(derived):
    """The boundary set does not enter (2.13): same particular solution as the paper spec."""
    a, b_ = derived("as_printed"), derived("paper")
    assert all(is_zero(x - y) for x, y in zip(a.particular2, b_.particular2, strict=True))


@pytest.mark.parametrize("name", ALL_SPECS)
def test_particular2_numerically(derived, name):
    d = derived(name)
    res, (u2, v2) = _particular2_residual(d)
    cs = [S.c(0, k) for k in range(1, 5)]
    ps = [S.pconst(k) for k in range(1, 5)]
    fn = mp_fn((r, nu, S.p, S.f, *cs, *ps), [*res, *d.general, u2, v2])
    rng = random.Random(f"part2-{name}")

    def cplx():
        return mpmath.mpc(rng.uniform(-2, 2), rng.uniform(-2, 2))

    with mpmath.workdps(30):
        for _ in range(5):
            r_, nu_ = mpmath.mpf(rng.uniform(0.1, 2)), mpmath.mpf(rng.uniform(-0.5, 0.49))
            p_, f_ = 3 * cplx(), cplx()
            out = fn(r_, nu_, p_, f_, *[cplx() for _ in range(8)])
            (e1, e2), (u01, v01, u2_, v2_) = out[:2], out[2:]
            # the forcing p^2 X1 - p X2 that f C(u02, v02) must cancel
            scale = abs(p_) ** 2 * (abs(u01) + abs(v01)) + abs(p_) * (abs(u2_) + abs(v2_))
            assert abs(e1) <= mpmath.mpf("1e-25") * scale
            assert abs(e2) <= mpmath.mpf("1e-25") * scale


# ---------------------------------------------------------------------------------------
# Steps 6-7: the unit fields W_k and their boundary data
# ---------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "name",
    [pytest.param(n, marks=pytest.mark.long) if n == "plane_stress" else n for n in ALL_SPECS],
)
def test_unit_fields_satisfy_the_hierarchy_symbolically(derived, name):
    """C W_1 = 0 and C W_k = W_(k-1), with the constants kept as symbols (exact cancellation)."""
    d = derived(name)
    W = [(fld.u, fld.v) for fld in d.fields]
    assert residual(d, W[0]) == (0, 0)
    for k in range(1, len(W)):
        CW = apply_C(d, W[k])
        assert is_zero(CW[0] - W[k - 1][0]) and is_zero(CW[1] - W[k - 1][1]), f"W_{k + 1}"
        P = d.fields[k].particular
        CP = apply_C(d, P)
        assert is_zero(CP[0] - W[k - 1][0]) and is_zero(CP[1] - W[k - 1][1])


def _resolved_constants(derived, name):
    vals = derived.constant_values(name)
    syms = list(vals)
    fn = mp_fn((nu, S.b, S.b1), [vals[s] for s in syms])
    return syms, fn


@pytest.mark.parametrize("name", ALL_SPECS)
def test_unit_fields_numerically(derived, name):
    """At random admissible (nu, b, b1), 30 digits, constants from d.constant_values():

    W_1(b) = (1, V_AT_B), W_1(b1) = 0; C W_k = W_(k-1) and W_k(b) = W_k(b1) = 0 for k >= 2.
    Tolerances are relative to the sizes of the terms that cancel.
    """
    d = derived(name)
    syms, cfn = _resolved_constants(derived, name)
    comps = [bf.components() for bf in d.homogeneous.basis]
    checks = []
    for fld in d.fields:
        q = field_constants(fld.order)
        terms = [fld.particular[i] for i in range(2)]
        terms += [q[j] * comps[j][i] for j in range(4) for i in range(2)]  # u, v interleaved
        W = (fld.u, fld.v)
        CW = apply_C(d, W)
        prev = (0, 0) if fld.order == 1 else (d.fields[fld.order - 2].u, d.fields[fld.order - 2].v)
        parts = [sp.diff(w, r, m) for w in W for m in range(3)]
        checks.append(mp_fn((r, nu, *syms), [*W, *terms, CW[0] - prev[0], CW[1] - prev[1], *parts]))
    rng = random.Random(f"fields-{name}")
    with mpmath.workdps(30):
        for _ in range(3):
            nu_, b_, b1_ = random_geometry(rng)
            cv = cfn(nu_, b_, b1_)
            for k, fn in enumerate(checks, start=1):
                for rad, data in ((b_, (1, V_AT_B[d.spec.boundary])), (b1_, (0, 0))):
                    out = fn(rad, nu_, *cv)
                    W, terms = out[:2], out[2:12]
                    want = data if k == 1 else (0, 0)
                    scale_u = sum(abs(t) for t in terms[0:1] + terms[2::2])
                    scale_v = sum(abs(t) for t in terms[1:2] + terms[3::2])
                    assert abs(W[0] - want[0]) <= mpmath.mpf("1e-20") * scale_u, (k, rad)
                    assert abs(W[1] - want[1]) <= mpmath.mpf("1e-20") * scale_v, (k, rad)
                for _ in range(3):  # C W_k = W_(k-1) inside and outside the annulus
                    rad = mpmath.mpf(rng.uniform(0.05, 2.0))
                    out = fn(rad, nu_, *cv)
                    terms, gap, parts = out[2:12], out[12:14], out[14:]
                    # C W_k cancels the homogeneous terms q_j C phi_j numerically
                    scale = sum(abs(x) for x in [*terms, *parts]) / min(rad, 1) ** 2
                    assert abs(gap[0]) <= mpmath.mpf("1e-20") * scale, (k, rad)
                    assert abs(gap[1]) <= mpmath.mpf("1e-20") * scale, (k, rad)


# ---------------------------------------------------------------------------------------
# The assembled Laplace-domain solution satisfies (2.8) up to O(eps^orders)
# ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ALL_SPECS)
def test_displacement_hat_solves_the_laplace_system(derived, name):
    """(2.8) with U, V = displacement_hat() and u2, v2 = U0init W_1.

    Substituting U = sum_k eps^(k-1) T_k W_k into f C U + eps (p^2 U - p u2) leaves exactly
    eps^N p^2 T_N W_N (N = orders): residual / eps^N must be bounded as eps -> 0 -- the same
    at eps = 1e-10 and 1e-20 -- and equal to that remainder.  The load is u0 = exp(-0.7 t)
    (U0hat = 1/(p + 0.7), U0init = 1): for a step, U0hat = 1/p, T_2 = 0 and the eps-terms vanish.
    The r-derivatives of displacement_hat() are taken by mpmath.diff at 60 digits.
    """
    d = derived(name)
    N = d.spec.orders
    cv = derived.constant_values(name)
    W1 = [x.xreplace(cv) for x in (d.fields[0].u, d.fields[0].v)]
    WN = [x.xreplace(cv) for x in (d.fields[-1].u, d.fields[-1].v)]
    ph = sp.symbols("U0_ U1_ U2_ V0_ V1_ V2_ w_u w_v")
    rep = {
        sp.Derivative(S.U(r), (r, 2)): ph[2],
        sp.Derivative(S.U(r), r): ph[1],
        S.U(r): ph[0],
        sp.Derivative(S.V(r), (r, 2)): ph[5],
        sp.Derivative(S.V(r), r): ph[4],
        S.V(r): ph[3],
        S.u2(r): ph[6],
        S.v2(r): ph[7],
    }
    eqs = [e.xreplace(rep) for e in d.laplace.equations]
    assert not any(e.has(sp.Derivative) or e.has(S.U) or e.has(S.V) for e in eqs)
    args = (r, S.p, nu, S.b, S.b1, S.f, S.U0hat, S.U0init, S.eps)
    sol = derived.displacement_hat_mp(name)
    eq_fn = mp_fn((*args, *ph), eqs)
    aux = mp_fn((r, nu, S.b, S.b1), [*W1, *WN])
    T_N = mp_fn((S.p, S.f, S.U0hat, S.U0init), d.time_factors[-1])
    rng = random.Random(f"laplace-{name}")
    with mpmath.workdps(60):
        for _ in range(3):
            nu_, b_, b1_ = random_geometry(rng)
            r_ = b_ + (b1_ - b_) * mpmath.mpf(rng.uniform(0, 1))
            p_ = mpmath.mpc(rng.uniform(-1, 3), rng.uniform(-5, 5))
            f_ = -1 + 1 / (1 + p_ ** mpmath.mpf("0.3"))
            U0hat_, U0init_ = 1 / (p_ + mpmath.mpf("0.7")), mpmath.mpf(1)
            w1u, w1v, wNu, wNv = aux(r_, nu_, b_, b1_)
            remainder = [p_**2 * T_N(p_, f_, U0hat_, U0init_) * w for w in (wNu, wNv)]
            scaled = []
            for eps_ in (mpmath.mpf("1e-10"), mpmath.mpf("1e-20")):
                data = (r_, p_, nu_, b_, b1_, f_, U0hat_, U0init_, eps_)
                vals = []
                for i in range(2):

                    def comp(x, i=i, rest=data[1:]):
                        return sol(x, *rest)[i]

                    vals += [comp(r_), mpmath.diff(comp, r_), mpmath.diff(comp, r_, 2)]
                res = eq_fn(*data, *vals, U0init_ * w1u, U0init_ * w1v)
                scaled.append([x / eps_**N for x in res])
            for i in range(2):
                ref = abs(remainder[i])
                assert ref > 0
                assert abs(scaled[0][i] - scaled[1][i]) <= mpmath.mpf("1e-6") * ref
                assert abs(scaled[1][i] - remainder[i]) <= mpmath.mpf("1e-6") * ref


# ---------------------------------------------------------------------------------------
# Step 8: stresses
# ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ALL_SPECS)
def test_stress_of_W1_is_hookes_law(derived, name):
    """fields[0].stress = Hooke's law (written above) of u = W1_u cos n phi, v = W1_v sin n phi."""
    d = derived(name)
    n, plane = d.spec.harmonic, d.spec.plane
    fld = d.fields[0]
    mine = polar_stress(fld.u * sp.cos(n * phi), fld.v * sp.sin(n * phi), plane)
    ang = {"rr": sp.cos(n * phi), "pp": sp.cos(n * phi), "zz": sp.cos(n * phi)}
    ang["rp"] = sp.sin(n * phi)
    assert set(fld.stress) == {"rr", "pp", "rp", "zz"}
    for key in ("rr", "pp", "rp", "zz"):
        assert is_zero(mine[key] - fld.stress[key] * ang[key]), key


# the paper's exact check (and plane stress's sigma_zz = 0) in make test; the other specs'
# simplifications (~5 CPU-s each) in make test-long
SIGMA_ZZ_SHORT = ("paper", "plane_stress")


@pytest.mark.parametrize(
    "name",
    [n if n in SIGMA_ZZ_SHORT else pytest.param(n, marks=pytest.mark.long) for n in ALL_SPECS],
)
def test_sigma_zz(derived, name):
    """sigma_zz = nu (sigma_rr + sigma_pp) in plane strain (e_zz = 0), 0 in plane stress."""
    d = derived(name)
    for fld in d.fields:
        s = fld.stress
        if d.spec.plane == "strain":
            assert is_zero(s["zz"] - nu * (s["rr"] + s["pp"])), fld.order
        else:
            assert s["zz"] == 0


@pytest.mark.parametrize("name", ALL_SPECS)
def test_stress_of_higher_fields_is_hookes_law(derived, name):
    """The same for W_k, k >= 2, numerically at random values of every symbol (30 digits)."""
    d = derived(name)
    n, plane = d.spec.harmonic, d.spec.plane
    rng = random.Random(f"hooke-{name}")
    for fld in d.fields[1:]:
        mine = polar_stress(fld.u * sp.cos(n * phi), fld.v * sp.sin(n * phi), plane)
        keys = ("rr", "pp", "rp", "zz")
        exprs = [mine[key] for key in keys] + [fld.stress[key] for key in keys]
        syms = sorted(set().union(*(e.free_symbols for e in exprs)) - {r, phi, nu}, key=str)
        fn = mp_fn((r, phi, nu, *syms), exprs)
        with mpmath.workdps(30):
            for _ in range(3):
                phi_ = mpmath.mpf(rng.uniform(-3, 3))
                vals = [mpmath.mpf(rng.uniform(-2, 2)) for _ in syms]
                out = fn(
                    mpmath.mpf(rng.uniform(0.1, 2)),
                    phi_,
                    mpmath.mpf(rng.uniform(-0.5, 0.49)),
                    *vals,
                )
                ang = [mpmath.cos(n * phi_)] * 2 + [mpmath.sin(n * phi_), mpmath.cos(n * phi_)]
                scale = max(abs(x) for x in out[:4]) + 1
                for i, key in enumerate(keys):
                    assert abs(out[i] - out[4 + i] * ang[i]) <= mpmath.mpf("1e-24") * scale, key


# ---------------------------------------------------------------------------------------
# Elastic limit against the independent Chebyshev solver
# ---------------------------------------------------------------------------------------
NU_VALUES = (0.3, 0.45, 0.49, 0.4999)
#: the paper's geometry: root radius 3.9 mm * sqrt(0.5), ligament 0.229 mm, height 13 mm
B_PAPER = 3.9e-3 * np.sqrt(0.5) / 13e-3
B1_PAPER = B_PAPER + 0.229e-3 / 13e-3
N_POINTS = 7  # r = b, b1 and 5 interior points


def _radii(b_, b1_):
    return [b_ + (b1_ - b_) * mpmath.mpf(j) / (N_POINTS - 1) for j in range(N_POINTS)]


@pytest.fixture(scope="module")
def chebyshev():
    """Chebyshev-collocation solutions of the elastic annulus, one per (spec, nu)."""
    cache = {}

    def get(d: Derivation, nu_f: float):
        key = (d.spec.name, nu_f)
        if key not in cache:
            cache[key] = solve_chebyshev(
                d.spec.harmonic,
                mpmath.mpf(nu_f),
                mpmath.mpf(B_PAPER),
                mpmath.mpf(B1_PAPER),
                1,
                V_AT_B[d.spec.boundary],
                0,
                0,
                plane=d.spec.plane,
                N=40,
                dps=40,
            )
        return cache[key]

    return get


def _cheb_values(sol, n, rads):
    """U, V, sigma_rr, sigma_pp, sigma_rp, sigma_zz amplitudes (E = 1) at rads."""
    out = []
    with mpmath.workdps(40):
        for rad in rads:
            s0 = sol.stress(rad, 0)
            s1 = sol.stress(rad, mpmath.pi / (2 * n))
            out.append([sol.U(rad), sol.V(rad), s0[0], s0[1], s1[2], s0[3]])
    return out


#: nu of the W_1 comparison in `make test`: both ends of NU_VALUES (W_1 is a closed form in
#: nu); the values between are the denser map of `make test-long`
NU_ENDS = (NU_VALUES[0], NU_VALUES[-1])
W1_CASES = [
    pytest.param(name, nu_f, marks=() if nu_f in NU_ENDS else pytest.mark.long)
    for name in ALL_SPECS
    for nu_f in NU_VALUES
]
_W1_FNS: dict = {}


@pytest.mark.parametrize(("name", "nu_f"), W1_CASES)
def test_W1_matches_chebyshev(derived, chebyshev, name, nu_f):
    """W_1 and its stresses (constants resolved, mpmath 40 digits) = elastic annulus solution."""
    d = derived(name)
    if name not in _W1_FNS:  # one lambdified W_1 per spec, for every nu
        cv = derived.constant_values(name)
        fld = d.fields[0]
        exprs = [fld.u, fld.v] + [fld.stress[k] for k in ("rr", "pp", "rp", "zz")]
        exprs = [e.subs({g: cv[g] for g in GAMMA}) for e in exprs]
        _W1_FNS[name] = mp_fn((r, nu, S.b, S.b1), exprs)
    fn = _W1_FNS[name]
    sol = chebyshev(d, nu_f)
    assert sol.residual < 1e-30
    with mpmath.workdps(40):
        b_, b1_, nu_ = mpmath.mpf(B_PAPER), mpmath.mpf(B1_PAPER), mpmath.mpf(nu_f)
        rads = _radii(b_, b1_)
        mine = [fn(rad, nu_, b_, b1_) for rad in rads]
        ref = _cheb_values(sol, d.spec.harmonic, rads)
        worst = mpmath.mpf(0)
        for c in range(6):
            size = max(abs(row[c]) for row in ref)
            err = max(abs(m[c] - x[c]) for m, x in zip(mine, ref, strict=True))
            if size == 0:  # sigma_zz in plane stress
                assert err == 0
                continue
            worst = max(worst, err / size)
            assert err <= mpmath.mpf("1e-28") * size, f"component {c}"
    print(
        f"{name} nu={nu_f}: max rel. error of W_1 and its stresses vs Chebyshev {float(worst):.1e}"
    )


@pytest.mark.parametrize("nu_f", NU_VALUES)
def test_generated_paper_module_matches_chebyshev(derived, chebyshev, nu_f):
    """Double precision: pdlsym_generated.paper.fields vs the 40-digit Chebyshev solution.

    Pointwise relative error of sigma_rr, sigma_pp, sigma_zz at r = b, b1 and interior points;
    sigma_rp (which may pass near zero) and U, V relative to their maximum over the points.
    """
    import pdlsym_generated.paper as g

    d = derived("paper")
    sol = chebyshev(d, nu_f)
    rads_mp = _radii(mpmath.mpf(B_PAPER), mpmath.mpf(B1_PAPER))
    rads = np.array([float(x) for x in rads_mp])
    rads[0], rads[-1] = B_PAPER, B1_PAPER
    disp, stress = g.fields(rads, nu_f, B_PAPER, B1_PAPER)
    assert disp.shape == (g.ORDERS, 2, N_POINTS) and stress.shape == (g.ORDERS, 4, N_POINTS)
    ref = np.array(_cheb_values(sol, 1, [mpmath.mpf(x) for x in rads]), dtype=float)
    tol = 1e-8 if nu_f > 0.499 else 1e-10
    got = np.concatenate([disp[0], stress[0]]).T  # (points, 6)
    errs = {}
    for c, label in ((2, "rr"), (3, "pp"), (5, "zz")):
        errs[label] = np.max(np.abs(got[:, c] - ref[:, c]) / np.abs(ref[:, c]))
    errs["rp"] = np.max(np.abs(got[:, 4] - ref[:, 4])) / np.max(np.abs(ref[:, 2]))
    for c, label in ((0, "U"), (1, "V")):
        errs[label] = np.max(np.abs(got[:, c] - ref[:, c])) / np.max(np.abs(ref[:, c]))
    print(
        f"generated paper vs Chebyshev at nu={nu_f}: "
        + ", ".join(f"{k} {v:.1e}" for k, v in errs.items())
    )
    for label, e in errs.items():
        assert e <= tol, f"{label}: {e:.2e} > {tol:.0e}"
