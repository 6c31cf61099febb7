"""Self-checks of the independent annulus reference solver (tests/independent/annulus.py).

These tests do not touch pdlsym; they establish that the reference solver itself is right
(Navier operator vs. Cartesian elasticity, manufactured solutions, rigid motion, closed
form, scipy second opinion, convergence), so it can be trusted to check the derivation.
"""

import random
import sys
from pathlib import Path

import mpmath
import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
from independent.annulus import (  # noqa: E402
    _solve_fixed_point,
    homogeneous_basis,
    lame_moduli,
    navier_residual,
    reaction_force,
    solve_chebyshev,
    solve_exact,
    solve_scipy,
)

DPS = 40
THIN = ("0.2122", "0.2298")
WIDE = ("0.15", "0.85")


@pytest.fixture(autouse=True)
def _precision():
    with mpmath.workdps(DPS):
        yield


def _grid(b, b1, k=11):
    b, b1 = mpmath.mpf(b), mpmath.mpf(b1)
    return [b + (b1 - b) * j / (k - 1) for j in range(k)]


def _max_diff(sol, ref, rs):
    """Relative max differences (displacements, derivatives, stress amplitudes)."""
    du = max(max(abs(sol.U(r) - ref.U(r)), abs(sol.V(r) - ref.V(r))) for r in rs)
    su = max(max(abs(ref.U(r)), abs(ref.V(r))) for r in rs)
    dd = max(max(abs(sol.dU(r) - ref.dU(r)), abs(sol.dV(r) - ref.dV(r))) for r in rs)
    sd = max(max(abs(ref.dU(r)), abs(ref.dV(r))) for r in rs)
    ds = max(
        max(abs(x - y) for x, y in zip(sol.amplitudes(r), ref.amplitudes(r), strict=True))
        for r in rs
    )
    ss = max(max(abs(x) for x in ref.amplitudes(r)) for r in rs)
    return du / su, dd / sd, ds / ss


# --------------------------------------------------------------------------------------
# Manufactured solution: U, V smooth with hand-written derivatives
# --------------------------------------------------------------------------------------


def _mf(r, lib=mpmath):
    """(U, U', U'', V, V', V'') of the manufactured field (``lib``: mpmath or numpy)."""
    e = lib.exp(2 * r)
    U = e + 3 * r**3 - 1 / r
    dU = 2 * e + 9 * r**2 + 1 / r**2
    d2U = 4 * e + 18 * r - 2 / r**3
    V = lib.sin(3 * r) - r**2 + 2 * lib.log(r)
    dV = 3 * lib.cos(3 * r) - 2 * r + 2 / r
    d2V = -9 * lib.sin(3 * r) - 2 - 2 / r**2
    return U, dU, d2U, V, dV, d2V


def _forcing_stress_form(n, lam, mu, lib=mpmath):
    """Body force f = -div(sigma) from the *unexpanded* equilibrium equations.

    S_rr' + (n S_rp + S_rr - S_pp)/r + f_r = 0,  S_rp' + (2 S_rp - n S_pp)/r + f_phi = 0,
    with S' obtained by differentiating Hooke's law by hand (independent of the expanded
    operator used inside the solver).
    """
    K = lam + 2 * mu

    def parts(r):
        U, dU, d2U, V, dV, d2V = _mf(r, lib)
        w = (U + n * V) / r
        dw = (dU + n * dV) / r - (U + n * V) / r**2
        Srr = K * dU + lam * w
        dSrr = K * d2U + lam * dw
        Spp = lam * dU + K * w
        z = (V + n * U) / r
        dz = (dV + n * dU) / r - (V + n * U) / r**2
        Srp = mu * (dV - z)
        dSrp = mu * (d2V - dz)
        fr = -(dSrr + (n * Srp + Srr - Spp) / r)
        fp = -(dSrp + (2 * Srp - n * Spp) / r)
        return fr, fp

    return (lambda r: parts(r)[0]), (lambda r: parts(r)[1])


class _Manufactured:
    def __init__(self, n, nu, plane):
        self.n, self.plane = n, plane
        self.lam, self.mu = lame_moduli(nu, plane)

    def U(self, r):
        return _mf(r)[0]

    def dU(self, r):
        return _mf(r)[1]

    def V(self, r):
        return _mf(r)[3]

    def dV(self, r):
        return _mf(r)[4]

    def amplitudes(self, r):
        U, dU, _, V, dV, _ = _mf(r)
        n, lam, mu = self.n, self.lam, self.mu
        tr = dU + (U + n * V) / r
        return (
            lam * tr + 2 * mu * dU,
            lam * tr + 2 * mu * (U + n * V) / r,
            mu * (dV - (V + n * U) / r),
            lam * tr if self.plane == "strain" else mpmath.mpf(0),
        )


@pytest.mark.parametrize(
    "n, nu, plane, geom, N",
    [
        (1, "0.3", "strain", THIN, 40),
        (1, "0.4999", "strain", THIN, 40),
        (2, "0.49", "strain", THIN, 40),
        (3, "0.25", "stress", THIN, 40),
        (2, "-0.5", "strain", THIN, 40),
        (1, "0.4999", "strain", WIDE, 100),
    ],
)
def test_manufactured_solution(n, nu, plane, geom, N):
    b, b1 = (mpmath.mpf(x) for x in geom)
    ref = _Manufactured(n, nu, plane)
    forcing = _forcing_stress_form(n, ref.lam, ref.mu)
    sol = solve_chebyshev(
        n, nu, b, b1, ref.U(b), ref.V(b), ref.U(b1), ref.V(b1), plane=plane, N=N, forcing=forcing
    )
    du, dd, ds = _max_diff(sol, ref, _grid(b, b1, 13))
    assert du < 1e-20 and dd < 1e-20 and ds < 1e-20, (du, dd, ds)
    assert sol.tail() < 1e-25


def test_manufactured_solution_scipy():
    b, b1 = (mpmath.mpf(x) for x in THIN)
    for nu in ("0.3", "0.4999"):
        ref = _Manufactured(2, nu, "strain")
        forcing = _forcing_stress_form(2, float(ref.lam), float(ref.mu), lib=np)
        sol = solve_scipy(2, nu, b, b1, ref.U(b), ref.V(b), ref.U(b1), ref.V(b1), forcing=forcing)
        du, dd, ds = _max_diff(sol, ref, _grid(b, b1, 13))
        assert du < 1e-10 and dd < 1e-10 and ds < 1e-9, (nu, du, dd, ds)


# --------------------------------------------------------------------------------------
# The polar Navier operator against Cartesian elasticity (checks the derivation itself)
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize("n, plane", [(1, "strain"), (2, "stress"), (3, "strain")])
def test_polar_operator_matches_cartesian_navier(n, plane):
    lam, mu = lame_moduli("0.37", plane)

    def u_xy(x, y):
        r = mpmath.sqrt(x**2 + y**2)
        p = mpmath.atan2(y, x)
        U, _, _, V, _, _ = _mf(r)
        ur, up = U * mpmath.cos(n * p), V * mpmath.sin(n * p)
        return ur * mpmath.cos(p) - up * mpmath.sin(p), ur * mpmath.sin(p) + up * mpmath.cos(p)

    def ux(x, y):
        return u_xy(x, y)[0]

    def uy(x, y):
        return u_xy(x, y)[1]

    for r, p in [("0.22", "0.3"), ("0.5", "1.1"), ("0.31", "2.5")]:
        r, p = mpmath.mpf(r), mpmath.mpf(p)
        x, y = r * mpmath.cos(p), r * mpmath.sin(p)
        with mpmath.workdps(60):  # numerical differentiation at elevated precision

            def d(f, k, x=x, y=y):
                return mpmath.diff(f, (x, y), k)

            # Cartesian Navier-Cauchy: div sigma = mu lap u + (lam + mu) grad div u
            fx = (lam + 2 * mu) * d(ux, (2, 0)) + mu * d(ux, (0, 2)) + (lam + mu) * d(uy, (1, 1))
            fy = mu * d(uy, (2, 0)) + (lam + 2 * mu) * d(uy, (0, 2)) + (lam + mu) * d(ux, (1, 1))
        Lr = fx * mpmath.cos(p) + fy * mpmath.sin(p)
        Lp = -fx * mpmath.sin(p) + fy * mpmath.cos(p)
        Ar, Ap = navier_residual(n, lam, mu, r, *_mf(r))
        assert abs(Lr - Ar * mpmath.cos(n * p)) < 1e-25 * abs(Ar)
        assert abs(Lp - Ap * mpmath.sin(n * p)) < 1e-25 * abs(Ap)


def test_homogeneous_basis_solves_navier():
    """Each closed-form basis function (incl. the n = 1 log solution) is annihilated."""
    for n in (1, 2, 4):
        lam, mu = lame_moduli("0.45", "strain")
        for f in homogeneous_basis(n, lam, mu):
            for r in (mpmath.mpf("0.2"), mpmath.mpf("0.7")):
                U, V, dU, dV = f(r)
                d2U = mpmath.diff(lambda t, f=f: f(t)[2], r)
                d2V = mpmath.diff(lambda t, f=f: f(t)[3], r)
                assert abs(mpmath.diff(lambda t, f=f: f(t)[0], r) - dU) < 1e-30 * (1 + abs(dU))
                Lr, Lp = navier_residual(n, lam, mu, r, U, dU, d2U, V, dV, d2V)
                scale = (lam + 2 * mu) * (abs(U) + abs(V)) / r**2
                assert abs(Lr) < 1e-28 * scale and abs(Lp) < 1e-28 * scale


# --------------------------------------------------------------------------------------
# Rigid-body translation (n = 1): U = c, V = -c is stress free
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize("nu, plane", [("0.3", "strain"), ("0.4999", "strain"), ("0.2", "stress")])
def test_rigid_translation(nu, plane):
    b, b1 = (mpmath.mpf(x) for x in THIN)
    c = mpmath.mpf("0.37")
    for sol in (
        solve_chebyshev(1, nu, b, b1, c, -c, c, -c, plane=plane, N=24),
        solve_exact(1, nu, b, b1, c, -c, c, -c, plane=plane),
    ):
        for r in _grid(b, b1, 7):
            assert abs(sol.U(r) - c) < 1e-30 and abs(sol.V(r) + c) < 1e-30
            assert abs(sol.dU(r)) < 1e-26 and abs(sol.dV(r)) < 1e-26
            assert all(abs(s) < 1e-24 for s in sol.stress(r, "0.7", E=1e3))
        assert abs(reaction_force(sol)) < 1e-24


# --------------------------------------------------------------------------------------
# Chebyshev vs closed form, vs solve_bvp, and convergence
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "n, nu, plane, geom, N, tol",
    [
        (1, "0.4999", "strain", THIN, 40, 1e-30),
        (3, "0.49", "strain", THIN, 40, 1e-30),
        (2, "0.3", "stress", THIN, 40, 1e-30),
        (1, "0.0", "strain", THIN, 40, 1e-30),
        (3, "0.4999", "strain", WIDE, 100, 1e-28),
    ],
)
def test_chebyshev_vs_closed_form(n, nu, plane, geom, N, tol):
    b, b1 = geom
    bc = (1, "-0.7", "0.3", "0.2")
    sol = solve_chebyshev(n, nu, b, b1, *bc, plane=plane, N=N)
    ref = solve_exact(n, nu, b, b1, *bc, plane=plane, dps=80)
    errs = _max_diff(sol, ref, _grid(b, b1))
    assert max(errs) < tol, errs


@pytest.mark.parametrize(
    "n, nu, plane",
    [(1, "0.3", "strain"), (1, "0.4999", "strain"), (2, "0.49", "strain"), (3, "0.45", "stress")],
)
def test_chebyshev_vs_solve_bvp(n, nu, plane):
    """solve_bvp (double precision, tol 1e-12 relaxed up to 1e-10 when roundoff-limited)
    reaches ~1e-13 relative in displacements and ~1e-13 in stresses on the thin annulus."""
    b, b1 = THIN
    bc = (1, -1, "0.1", "-0.05")
    cheb = solve_chebyshev(n, nu, b, b1, *bc, plane=plane)
    sp = solve_scipy(n, nu, b, b1, *bc, plane=plane)
    du, dd, ds = _max_diff(sp, cheb, _grid(b, b1, 23))
    assert du < 1e-11 and dd < 1e-11 and ds < 1e-11, (du, dd, ds, sp.res.tol_used)
    if n == 1:
        F1, F2 = reaction_force(cheb), reaction_force(sp)
        assert abs(F1 - F2) < 1e-11 * abs(F1)


def test_solve_bvp_wide_annulus_vs_closed_form():
    b, b1 = WIDE
    sp = solve_scipy(2, "0.4999", b, b1, 1, -1, "0.3", "0.2", tol=1e-10)  # 1e-12 unreachable
    ref = solve_exact(2, "0.4999", b, b1, 1, -1, "0.3", "0.2")
    errs = _max_diff(sp, ref, _grid(b, b1, 23))
    assert max(errs) < 1e-10, errs


@pytest.mark.parametrize("nu", ["0.49", "0.4999"])
def test_convergence_in_N(nu):
    b, b1 = THIN
    s30 = solve_chebyshev(1, nu, b, b1, 1, -1, "0.2", "0.1", N=30)
    s50 = solve_chebyshev(1, nu, b, b1, 1, -1, "0.2", "0.1", N=50)
    assert max(_max_diff(s30, s50, _grid(b, b1, 17))) < 1e-20
    assert abs(reaction_force(s30) - reaction_force(s50)) < 1e-20 * abs(reaction_force(s50))


def test_precision_independence_near_incompressible():
    """dps 40 vs 70: the ill-conditioning at nu -> 1/2 costs < 15 digits."""
    b, b1 = THIN
    lo = solve_chebyshev(2, "0.4999", b, b1, 1, -1, N=30, dps=40)
    hi = solve_chebyshev(2, "0.4999", b, b1, 1, -1, N=30, dps=70)
    assert max(_max_diff(lo, hi, _grid(b, b1))) < 1e-28


# --------------------------------------------------------------------------------------
# Post-processing: reaction force, sigma_zz, E scaling
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize("plane", ["strain", "stress"])
def test_reaction_force(plane):
    b, b1 = (mpmath.mpf(x) for x in THIN)
    c = mpmath.mpf("0.01")
    sol = solve_chebyshev(1, "0.45", b, b1, c, -c, 0, 0, plane=plane, N=30)
    F = reaction_force(sol, E=2)
    # restoring: root displaced in +x, ligament pushes it back
    assert F < 0
    # closed form equals the defining integral of the traction sigma . e_r on r = b
    integrand = lambda p: (  # noqa: E731
        lambda s: (s[0] * mpmath.cos(p) - s[2] * mpmath.sin(p)) * b
    )(sol.stress(b, p, E=2))
    assert abs(mpmath.quad(integrand, [0, mpmath.pi, 2 * mpmath.pi]) - F) < 1e-28 * abs(F)
    # equilibrium of the ring b..r: the resultant is the same on every circle
    for r in _grid(b, b1, 5):
        assert abs(reaction_force(sol, E=2, r=r) - F) < 1e-28 * abs(F)
    # linear in E and in the imposed displacement
    assert abs(reaction_force(sol, E=1) * 2 - F) < 1e-30 * abs(F)
    sol2 = solve_chebyshev(1, "0.45", b, b1, 3 * c, -3 * c, 0, 0, plane=plane, N=30)
    assert abs(reaction_force(sol2, E=2) - 3 * F) < 1e-28 * abs(F)


def test_sigma_zz_and_E_scaling():
    b, b1 = THIN
    nu = mpmath.mpf("0.42")
    s = solve_chebyshev(2, nu, b, b1, 1, -1, "0.3", 0, plane="strain", N=30)
    p = solve_chebyshev(2, nu, b, b1, 1, -1, "0.3", 0, plane="stress", N=30)
    r, phi = mpmath.mpf("0.22"), mpmath.mpf("0.4")
    srr, spp, srp, szz = s.stress(r, phi, E=7)
    assert abs(szz - nu * (srr + spp)) < 1e-30 * abs(szz)
    assert p.stress(r, phi)[3] == 0
    one = s.stress(r, phi, E=1)
    assert all(
        abs(7 * x - y) < 1e-30 * (1 + abs(y))
        for x, y in zip(one, (srr, spp, srp, szz), strict=True)
    )


def test_fixed_point_elimination_matches_mpmath():
    rng = random.Random(1)
    n = 24
    A = [[mpmath.mpf(rng.uniform(-1, 1)) * 10 ** rng.randint(-6, 6) for _ in range(n)]]
    A += [[mpmath.mpf(rng.uniform(-1, 1)) for _ in range(n)] for _ in range(n - 1)]
    rhs = [mpmath.mpf(rng.uniform(-1, 1)) for _ in range(n)]
    z = _solve_fixed_point(A, rhs)
    ref = mpmath.lu_solve(mpmath.matrix(A), mpmath.matrix(rhs))
    assert max(abs(z[i] - ref[i]) for i in range(n)) < 1e-33 * max(abs(x) for x in ref)
