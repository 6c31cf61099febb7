"""Independent reference solver: linear elastostatics of an annulus, one angular harmonic.

Derived here from textbook plane elasticity only; nothing is imported from ``pdlsym``
or ``pdlsym_derivation``.

Geometry and unknowns
---------------------
Annulus ``b <= r <= b1`` (dimensionless radii).  Displacements are separated into one
angular harmonic ``n >= 1``::

    u_r   = U(r) cos(n phi),        u_phi = V(r) sin(n phi).

Kinematics (small strain, polar coordinates)::

    e_rr     = dU/dr                                   * cos(n phi)
    e_phiphi = (U + n V) / r                           * cos(n phi)
    e_rphi   = 1/2 (dV/dr - (V + n U) / r)             * sin(n phi)

Hooke's law ``sigma = lam tr(e) I + 2 mu e`` with, for plane strain,
``lam = E nu / ((1 + nu)(1 - 2 nu))``, ``mu = E / (2 (1 + nu))`` and, for plane stress,
``lam* = 2 lam mu / (lam + 2 mu) = E nu / (1 - nu^2)``.  Writing ``K = lam + 2 mu``::

    sigma_rr     = E [K U' + lam (U + n V)/r]          cos(n phi)   =: E S_rr(r) cos
    sigma_phiphi = E [lam U' + K (U + n V)/r]          cos(n phi)   =: E S_pp(r) cos
    sigma_rphi   = E [mu (V' - (V + n U)/r)]           sin(n phi)   =: E S_rp(r) sin
    sigma_zz     = E lam (U' + (U + n V)/r) cos(n phi) (plane strain; = nu (s_rr + s_pp))
    sigma_zz     = 0                                    (plane stress)

where ``lam, mu`` above are the moduli for ``E = 1`` (results scale linearly in ``E``).

Equilibrium with a body force ``E f`` (``f`` = body force per unit ``E``, amplitudes
``f_r(r) cos(n phi)``, ``f_phi(r) sin(n phi)``)::

    d sigma_rr/dr + (1/r) d sigma_rphi/dphi + (sigma_rr - sigma_phiphi)/r + E f_r   = 0
    (1/r) d sigma_phiphi/dphi + d sigma_rphi/dr + 2 sigma_rphi / r         + E f_phi = 0

i.e. ``S_rr' + (n S_rp + S_rr - S_pp)/r + f_r = 0`` and ``S_rp' + (2 S_rp - n S_pp)/r +
f_phi = 0``.  Expanded (constant moduli), these are the two coupled Navier ODEs::

    K U'' + K U'/r - (K + mu n^2) U/r^2 + n (lam + mu) V'/r - n (lam + 3 mu) V/r^2 = -f_r
    mu V'' + mu V'/r - (mu + n^2 K) V/r^2 - n (lam + mu) U'/r - n (lam + 3 mu) U/r^2 = -f_phi

solved with Dirichlet data ``U(b) = Ua, V(b) = Va, U(b1) = Ub, V(b1) = Vb``.

Solvers
-------
* :func:`solve_chebyshev` -- Chebyshev collocation on Gauss-Lobatto points, matrices built
  in mpmath at ``dps`` digits and solved by partially pivoted Gaussian elimination in
  scaled-integer (fixed-point, ``prec + 64`` bits) arithmetic, which is ~20x faster than
  ``mpmath.lu_solve`` at the same accuracy.
* :func:`solve_exact` -- closed-form power/log (Michell-type) solution of the homogeneous
  ODEs, exponents ``s = +-(n+1), +-(n-1)`` (``n = 1``: ``2, 0, 0, -2`` with a ``ln r``
  companion), coefficients from a 4x4 mpmath solve.  No discretisation error.
* :func:`solve_exact_moduli` -- the same closed form for given Lame moduli ``lam, mu``
  (real, or complex mpc: the Laplace-domain moduli of a viscoelastic annulus by the
  correspondence principle, :mod:`independent.shear_bulk`); stresses then come per unit of
  the moduli's own unit, not per unit ``E``.
* :func:`solve_scipy` -- ``scipy.integrate.solve_bvp`` on the first-order system, double
  precision second opinion.

Precision note: numeric inputs are converted with ``mpmath.mpf``; a Python float such as
``0.2122`` is taken as its exact binary value (differs from decimal 0.2122 at ~1e-17).  Pass
strings (``"0.2122"``) or mpf values when a decimal value must be exact to 1e-25.
"""

from __future__ import annotations

import mpmath
import numpy as np

__all__ = [
    "AnnulusSolution",
    "ChebyshevSolution",
    "ExactSolution",
    "ScipySolution",
    "lame_moduli",
    "navier_residual",
    "reaction_force",
    "solve_chebyshev",
    "solve_exact",
    "solve_exact_conditions",
    "solve_exact_moduli",
    "solve_scipy",
]


def _mpf(x):
    return mpmath.mpf(x)


def _num(x):
    """``mpf`` for a real value, unchanged for a complex ``mpc`` (complex moduli)."""
    return x if isinstance(x, mpmath.mpc) else mpmath.mpf(x)


def lame_moduli(nu, plane="strain", E=1):
    """Return ``(lam, mu)`` (mpmath numbers at the current precision).

    ``plane="strain"``: ``lam = E nu/((1+nu)(1-2nu))``; ``plane="stress"``: the reduced
    ``lam* = 2 lam mu/(lam + 2 mu)``.  ``mu = E/(2(1+nu))`` in both cases.
    """
    nu = _mpf(nu)
    E = _mpf(E)
    if not (-1 < nu < mpmath.mpf(1) / 2):
        raise ValueError(f"Poisson ratio must lie in (-1, 0.5), got {nu}")
    lam = E * nu / ((1 + nu) * (1 - 2 * nu))
    mu = E / (2 * (1 + nu))
    if plane == "strain":
        return lam, mu
    if plane == "stress":
        return 2 * lam * mu / (lam + 2 * mu), mu
    raise ValueError(f"plane must be 'strain' or 'stress', got {plane!r}")


def navier_residual(n, lam, mu, r, U, dU, d2U, V, dV, d2V):
    """Expanded Navier operator (amplitudes of div sigma for E = 1).

    Returns ``(L_r, L_phi)``; the equilibrium equations read ``L_r + f_r = 0`` and
    ``L_phi + f_phi = 0``.
    """
    K = lam + 2 * mu
    Lr = (
        K * d2U
        + K * dU / r
        - (K + mu * n**2) * U / r**2
        + n * (lam + mu) * dV / r
        - n * (lam + 3 * mu) * V / r**2
    )
    Lp = (
        mu * d2V
        + mu * dV / r
        - (mu + n**2 * K) * V / r**2
        - n * (lam + mu) * dU / r
        - n * (lam + 3 * mu) * U / r**2
    )
    return Lr, Lp


class AnnulusSolution:
    """Common post-processing (Hooke's law) for all solvers.

    Subclasses provide ``U, V, dU, dV`` as functions of ``r`` and the attributes
    ``n, nu, b, b1, plane, lam, mu, dps``.
    """

    def _work(self):
        return mpmath.workdps(self.dps)

    def amplitudes(self, r):
        """Radial stress amplitudes for ``E = 1``: ``(S_rr, S_pp, S_rp, S_zz)``.

        ``sigma_rr = E S_rr cos(n phi)``, ``sigma_phiphi = E S_pp cos(n phi)``,
        ``sigma_rphi = E S_rp sin(n phi)``, ``sigma_zz = E S_zz cos(n phi)``.
        """
        with self._work():
            r = _mpf(r)
            n, lam, mu = self.n, self.lam, self.mu
            U, V, dU, dV = (_num(f(r)) for f in (self.U, self.V, self.dU, self.dV))
            err = dU
            epp = (U + n * V) / r
            tr = err + epp
            Srr = lam * tr + 2 * mu * err
            Spp = lam * tr + 2 * mu * epp
            Srp = mu * (dV - (V + n * U) / r)  # 2 mu e_rphi
            Szz = lam * tr if self.plane == "strain" else mpmath.mpf(0)
            return Srr, Spp, Srp, Szz

    def stress(self, r, phi, E=1.0):
        """``(sigma_rr, sigma_phiphi, sigma_rphi, sigma_zz)`` at ``(r, phi)`` as mpf."""
        with self._work():
            E = _mpf(E)
            c = mpmath.cos(self.n * _mpf(phi))
            s = mpmath.sin(self.n * _mpf(phi))
            Srr, Spp, Srp, Szz = self.amplitudes(r)
            return (+E * Srr * c, +E * Spp * c, +E * Srp * s, +E * Szz * c)

    def displacement(self, r, phi):
        """``(u_r, u_phi)`` at ``(r, phi)``."""
        with self._work():
            return (
                self.U(r) * mpmath.cos(self.n * _mpf(phi)),
                self.V(r) * mpmath.sin(self.n * _mpf(phi)),
            )


# --------------------------------------------------------------------------------------
# Chebyshev collocation
# --------------------------------------------------------------------------------------


def _cheb_matrices(N):
    """Gauss-Lobatto nodes ``x_j = cos(pi j/N)`` and first/second derivative matrices.

    Off-diagonals use the trigonometric form of ``x_i - x_j``; diagonals use the
    negative-sum trick; ``D2`` from the Weideman-Reddy recursion
    ``D2_ij = 2 D_ij (D_ii - 1/(x_i - x_j))``.
    """
    pi = mpmath.pi
    x = [mpmath.cos(pi * j / N) for j in range(N + 1)]
    x[0], x[N] = mpmath.mpf(1), mpmath.mpf(-1)
    if N % 2 == 0:
        x[N // 2] = mpmath.mpf(0)
    c = [2 if j in (0, N) else 1 for j in range(N + 1)]
    D = [[mpmath.mpf(0)] * (N + 1) for _ in range(N + 1)]
    inv_dx = [[None] * (N + 1) for _ in range(N + 1)]
    for i in range(N + 1):
        for j in range(N + 1):
            if i != j:
                dx = -2 * mpmath.sin(pi * (i + j) / (2 * N)) * mpmath.sin(pi * (i - j) / (2 * N))
                inv_dx[i][j] = 1 / dx
                D[i][j] = mpmath.mpf(c[i]) / c[j] * (-1) ** (i + j) * inv_dx[i][j]
        D[i][i] = -mpmath.fsum(D[i][j] for j in range(N + 1) if j != i)
    D2 = [[mpmath.mpf(0)] * (N + 1) for _ in range(N + 1)]
    for i in range(N + 1):
        for j in range(N + 1):
            if i != j:
                D2[i][j] = 2 * D[i][j] * (D[i][i] - inv_dx[i][j])
        D2[i][i] = -mpmath.fsum(D2[i][j] for j in range(N + 1) if j != i)
    return x, D, D2


def _solve_fixed_point(A, rhs, guard_bits=64):
    """Solve ``A z = rhs`` (lists of mpf) by Gaussian elimination with partial pivoting.

    Each row is scaled to unit max-norm and converted to integers ``round(a 2^S)`` with
    ``S = prec + guard_bits``; elimination is done in exact integer arithmetic with a
    truncation of ``2^-S`` per operation (i.e. fixed-point with S fractional bits).
    """
    n = len(A)
    S = mpmath.mp.prec + guard_bits
    M = []
    for row, bi in zip(A, rhs, strict=True):
        sc = max(abs(a) for a in row)
        if sc == 0:
            raise ZeroDivisionError("zero row in collocation matrix")
        M.append([int(mpmath.ldexp(a / sc, S)) for a in row] + [int(mpmath.ldexp(bi / sc, S))])
    for k in range(n):
        p = max(range(k, n), key=lambda i: abs(M[i][k]))
        if M[p][k] == 0:
            raise ZeroDivisionError("singular collocation matrix")
        M[k], M[p] = M[p], M[k]
        rk = M[k]
        piv = rk[k]
        tail = rk[k + 1 :]
        for i in range(k + 1, n):
            ri = M[i]
            a = ri[k]
            if not a:
                continue
            f = (a << S) // piv
            ri[k + 1 :] = [
                rij - ((f * rkj) >> S) for rij, rkj in zip(ri[k + 1 :], tail, strict=True)
            ]
    z = [0] * n
    for i in range(n - 1, -1, -1):
        row = M[i]
        s = row[n] - (sum(row[j] * z[j] for j in range(i + 1, n)) >> S)
        z[i] = (s << S) // row[i]
    return [mpmath.ldexp(mpmath.mpf(v), -S) for v in z]


class ChebyshevSolution(AnnulusSolution):
    """Collocation solution; ``U, V, dU, dV`` by barycentric interpolation (degree N)."""

    def __init__(self, n, nu, b, b1, plane, N, dps, lam, mu, x, r, Uj, Vj, dUj, dVj, residual):
        self.n, self.nu, self.b, self.b1, self.plane = n, nu, b, b1, plane
        self.N, self.dps, self.lam, self.mu = N, dps, lam, mu
        self.x, self.r = x, r
        self.Uj, self.Vj, self.dUj, self.dVj = Uj, Vj, dUj, dVj
        self.residual = residual  # max |A z - rhs| / max|A| (row-scaled), diagnostic
        self._w = [(-1) ** j * (mpmath.mpf(1) / 2 if j in (0, N) else 1) for j in range(N + 1)]

    def cheb_coeffs(self, vals):
        """Chebyshev coefficients ``a_k`` of the degree-N interpolant of node values."""
        N = self.N
        with self._work():
            cosines = [mpmath.cos(mpmath.pi * m / N) for m in range(2 * N)]
            a = []
            for k in range(N + 1):
                t = mpmath.fsum(
                    (vals[j] / 2 if j in (0, N) else vals[j]) * cosines[(j * k) % (2 * N)]
                    for j in range(N + 1)
                )
                a.append(t * (1 if k in (0, N) else 2) / N)
            return a

    def tail(self):
        """A-posteriori truncation estimate: ``max |a_k|, k >= N - 2`` of U and V, relative
        to the largest coefficient.  Should be far below the accuracy you rely on."""
        with self._work():
            cs = self.cheb_coeffs(self.Uj) + [None] + self.cheb_coeffs(self.Vj)
            aU, aV = cs[: self.N + 1], cs[self.N + 2 :]
            top = max(abs(c) for c in aU + aV)
            return max(abs(c) for c in aU[-3:] + aV[-3:]) / top

    def _interp(self, vals, r):
        with self._work():
            r = _mpf(r)
            tol = mpmath.mpf(10) ** -10 * (self.b1 - self.b)  # tiny extrapolation is harmless
            if r < self.b - tol or r > self.b1 + tol:
                raise ValueError(f"r = {r} outside [{self.b}, {self.b1}]")
            xx = (2 * r - self.b - self.b1) / (self.b1 - self.b)
            num = den = mpmath.mpf(0)
            for xj, wj, fj in zip(self.x, self._w, vals, strict=True):
                d = xx - xj
                if d == 0:
                    return +fj
                t = wj / d
                num += t * fj
                den += t
            return num / den

    def U(self, r):
        return self._interp(self.Uj, r)

    def V(self, r):
        return self._interp(self.Vj, r)

    def dU(self, r):
        return self._interp(self.dUj, r)

    def dV(self, r):
        return self._interp(self.dVj, r)


def solve_chebyshev(
    n,
    nu,
    b,
    b1,
    Ua,
    Va,
    Ub=0,
    Vb=0,
    plane="strain",
    N=40,
    dps=40,
    forcing=None,
):
    """Chebyshev-Lobatto collocation of the Navier ODEs at ``dps`` decimal digits.

    ``forcing``: optional pair ``(f_r, f_phi)`` of callables ``r -> number`` giving the
    body force per unit ``E`` (amplitudes of ``cos(n phi)`` and ``sin(n phi)``); the
    equations solved are ``L[U, V] + f = 0`` (see module docstring and
    :func:`navier_residual`).  The callables are evaluated with mpf ``r`` at ``dps``.

    The collocation nodes are ``r_j = (b + b1)/2 + (b1 - b)/2 cos(pi j/N)``, so node 0 is
    ``r = b1`` and node N is ``r = b``.
    """
    if n < 1 or int(n) != n:
        raise ValueError("n must be a positive integer")
    n = int(n)
    with mpmath.workdps(dps):
        b, b1, nu = _mpf(b), _mpf(b1), _mpf(nu)
        Ua, Va, Ub, Vb = (_mpf(v) for v in (Ua, Va, Ub, Vb))
        if not (0 < b < b1):
            raise ValueError("need 0 < b < b1")
        lam, mu = lame_moduli(nu, plane)
        K = lam + 2 * mu
        x, D, D2 = _cheb_matrices(N)
        h = (b1 - b) / 2
        rc = (b1 + b) / 2
        r = [rc + h * xj for xj in x]
        r[0], r[N] = b1, b
        Dr = [[d / h for d in row] for row in D]
        D2r = [[d / h**2 for d in row] for row in D2]
        m = N + 1
        zero = mpmath.mpf(0)
        A = []
        rhs = []

        def unit(k):
            row = [zero] * (2 * m)
            row[k] = mpmath.mpf(1)
            return row

        # Dirichlet rows
        A += [unit(0), unit(N), unit(m), unit(m + N)]
        rhs += [Ub, Ua, Vb, Va]
        for i in range(1, N):
            ri = r[i]
            fr, fp = (zero, zero) if forcing is None else (_mpf(g(ri)) for g in forcing)
            # equations multiplied by r^2 (equidimensional form)
            row1 = [zero] * (2 * m)
            row2 = [zero] * (2 * m)
            for j in range(m):
                row1[j] = K * (ri**2 * D2r[i][j] + ri * Dr[i][j])
                row1[m + j] = n * (lam + mu) * ri * Dr[i][j]
                row2[m + j] = mu * (ri**2 * D2r[i][j] + ri * Dr[i][j])
                row2[j] = -n * (lam + mu) * ri * Dr[i][j]
            row1[i] -= K + mu * n**2
            row1[m + i] -= n * (lam + 3 * mu)
            row2[m + i] -= mu + n**2 * K
            row2[i] -= n * (lam + 3 * mu)
            A += [row1, row2]
            rhs += [-fr * ri**2, -fp * ri**2]
        z = _solve_fixed_point(A, rhs)
        amax = max(abs(a) for row in A for a in row)
        res = max(
            abs(mpmath.fsum(a * zk for a, zk in zip(row, z, strict=True)) - bi)
            for row, bi in zip(A, rhs, strict=True)
        )
        Uj, Vj = z[:m], z[m:]
        dUj = [mpmath.fsum(d * u for d, u in zip(row, Uj, strict=True)) for row in Dr]
        dVj = [mpmath.fsum(d * v for d, v in zip(row, Vj, strict=True)) for row in Dr]
        return ChebyshevSolution(
            n, nu, b, b1, plane, N, dps, lam, mu, x, r, Uj, Vj, dUj, dVj, res / amax
        )


# --------------------------------------------------------------------------------------
# Closed-form (Michell-type) solution of the homogeneous problem
# --------------------------------------------------------------------------------------


def _char_matrix(s, n, lam, mu):
    """``L[(a1, a2) r^s] = M(s) (a1, a2) r^(s-2)`` for the Navier operator."""
    K = lam + 2 * mu
    return (
        (K * (s**2 - 1) - mu * n**2, n * ((lam + mu) * s - (lam + 3 * mu))),
        (-n * ((lam + mu) * s + (lam + 3 * mu)), mu * (s**2 - 1) - n**2 * K),
    )


class ExactSolution(AnnulusSolution):
    """``U = sum_k c_k A_k(r)``, ``V = sum_k c_k B_k(r)`` with power/log basis functions."""

    def __init__(self, n, nu, b, b1, plane, dps, lam, mu, basis, coef):
        self.n, self.nu, self.b, self.b1, self.plane = n, nu, b, b1, plane
        self.dps, self.lam, self.mu = dps, lam, mu
        self.basis, self.coef = basis, coef

    def _eval(self, idx, r):
        with self._work():
            r = _mpf(r)
            return mpmath.fsum(c * f(r)[idx] for c, f in zip(self.coef, self.basis, strict=True))

    def U(self, r):
        return self._eval(0, r)

    def V(self, r):
        return self._eval(1, r)

    def dU(self, r):
        return self._eval(2, r)

    def dV(self, r):
        return self._eval(3, r)


def homogeneous_basis(n, lam, mu):
    """Four independent solutions ``r -> (A, B, A', B')`` of the homogeneous ODEs.

    Exponents ``s = n+1, n-1, -(n-1), -(n+1)``; the null vector of ``M(s)`` is taken from
    the adjugate, ``a(s) = (M12(s), -M11(s))`` (or the other row if that vanishes).  For
    ``n = 1`` the double root ``s = 0`` supplies ``d/ds [a(s) r^s]_{s=0} = a'(0) + a(0) ln r``
    (valid because ``det M`` is even in ``s`` and vanishes at 0, so ``det'(0) = 0``).
    """
    n = int(n)
    K = lam + 2 * mu
    basis = []

    def power(s):
        (m11, m12), (m21, m22) = _char_matrix(s, n, lam, mu)
        det = m11 * m22 - m12 * m21
        scale = max(abs(m11), abs(m12), abs(m21), abs(m22)) ** 2
        if abs(det) > mpmath.mpf(10) ** (-mpmath.mp.dps + 8) * scale:
            raise AssertionError(f"s = {s} is not a characteristic exponent (det = {det})")
        a1, a2 = (m12, -m11) if abs(m12) + abs(m11) >= abs(m22) + abs(m21) else (m22, -m21)
        nrm = max(abs(a1), abs(a2))
        a1, a2 = a1 / nrm, a2 / nrm

        def f(r, s=s, a1=a1, a2=a2):
            p = r**s
            dp = s * r ** (s - 1)
            return a1 * p, a2 * p, a1 * dp, a2 * dp

        return f

    if n == 1:
        exps = [mpmath.mpf(2), mpmath.mpf(0), mpmath.mpf(-2)]
    else:
        exps = [mpmath.mpf(s) for s in (n + 1, n - 1, -(n - 1), -(n + 1))]
    basis = [power(s) for s in exps]
    if n == 1:
        # a(s) = (M12(s), -M11(s)) = (n((lam+mu)s - (lam+3mu)), -(K(s^2-1) - mu n^2))
        a1, a2 = -(lam + 3 * mu), K + mu  # a(0) for n = 1 (K + mu = lam + 3 mu)
        da1, da2 = lam + mu, mpmath.mpf(0)  # a'(0)
        nrm = abs(a1)

        def flog(r, a1=a1 / nrm, a2=a2 / nrm, da1=da1 / nrm, da2=da2 / nrm):
            lr = mpmath.log(r)
            return da1 + a1 * lr, da2 + a2 * lr, a1 / r, a2 / r

        basis.append(flog)
    return basis


def solve_exact(n, nu, b, b1, Ua, Va, Ub=0, Vb=0, plane="strain", dps=40):
    """Closed-form solution of the homogeneous Dirichlet problem (no forcing)."""
    n = int(n)
    with mpmath.workdps(dps):
        b, b1, nu = _mpf(b), _mpf(b1), _mpf(nu)
        lam, mu = lame_moduli(nu, plane)
        basis = homogeneous_basis(n, lam, mu)
        rows = []
        for r0 in (b, b1):
            vals = [f(r0) for f in basis]
            rows.append([v[0] for v in vals])
            rows.append([v[1] for v in vals])
        coef = mpmath.lu_solve(mpmath.matrix(rows), mpmath.matrix([Ua, Va, Ub, Vb]))
        return ExactSolution(n, nu, b, b1, plane, dps, lam, mu, basis, list(coef))


def solve_exact_conditions(n, nu, b, b1, conditions, plane="strain", dps=40):
    """:func:`solve_exact` for mixed conditions: ``conditions`` are four ``(surface, quantity,
    value)`` with surface ``"inner"`` (r = b) or ``"outer"`` (r = b1) and quantity ``u_r``
    (U), ``u_phi`` (V), ``t_rr`` (S_rr) or ``t_rphi`` (S_rp), the stress amplitudes of
    :meth:`AnnulusSolution.amplitudes` (per unit E, outward normal +e_r).  Each row is the
    quantity of one basis function at its surface (the amplitudes of the solution with that
    basis function alone)."""
    n = int(n)
    with mpmath.workdps(dps):
        b, b1, nu = _mpf(b), _mpf(b1), _mpf(nu)
        lam, mu = lame_moduli(nu, plane)
        basis = homogeneous_basis(n, lam, mu)
        units = [
            ExactSolution(n, nu, b, b1, plane, dps, lam, mu, basis, [int(j == k) for j in range(4)])
            for k in range(4)
        ]
        rows, rhs = [], []
        for surface, quantity, value in conditions:
            r0 = {"inner": b, "outer": b1}[surface]
            if quantity in ("u_r", "u_phi"):
                row = [(u.U if quantity == "u_r" else u.V)(r0) for u in units]
            else:
                row = [u.amplitudes(r0)[0 if quantity == "t_rr" else 2] for u in units]
            rows.append(row)
            rhs.append(_mpf(value))
        coef = mpmath.lu_solve(mpmath.matrix(rows), mpmath.matrix(rhs))
        return ExactSolution(n, nu, b, b1, plane, dps, lam, mu, basis, list(coef))


def solve_exact_moduli(n, lam, mu, b, b1, Ua, Va, Ub=0, Vb=0, dps=40):
    """:func:`solve_exact` (plane strain) for given Lame moduli ``lam, mu`` instead of ``nu``.

    ``lam, mu`` may be complex (``mpc`` or Python complex): the basis, the 4 x 4 solve and
    :meth:`AnnulusSolution.amplitudes` then run in mpmath complex arithmetic.  The stress
    amplitudes are in the unit of ``lam, mu`` (per unit strain), not per unit ``E``; only
    ``U, V, amplitudes`` (and :func:`reaction_force` with ``E = 1``) are complex-safe (``stress``
    and ``displacement`` take real parts nowhere, but are meant for real moduli).  The
    solution's ``nu`` is ``None``.
    """
    n = int(n)
    with mpmath.workdps(dps):
        b, b1 = _mpf(b), _mpf(b1)
        lam, mu = mpmath.mpmathify(lam), mpmath.mpmathify(mu)
        Ua, Va, Ub, Vb = (mpmath.mpmathify(v) for v in (Ua, Va, Ub, Vb))
        if not (0 < b < b1):
            raise ValueError("need 0 < b < b1")
        if mu == 0 or lam + 2 * mu == 0:
            raise ValueError(f"degenerate moduli lam={lam}, mu={mu}")
        basis = homogeneous_basis(n, lam, mu)
        rows = []
        for r0 in (b, b1):
            vals = [f(r0) for f in basis]
            rows.append([v[0] for v in vals])
            rows.append([v[1] for v in vals])
        coef = mpmath.lu_solve(mpmath.matrix(rows), mpmath.matrix([Ua, Va, Ub, Vb]))
        return ExactSolution(n, None, b, b1, "strain", dps, lam, mu, basis, list(coef))


# --------------------------------------------------------------------------------------
# scipy.integrate.solve_bvp second opinion
# --------------------------------------------------------------------------------------


class ScipySolution(AnnulusSolution):
    """Wrapper around a ``solve_bvp`` result (double precision).

    State ``y(t) = (U, V, T_r, T_p)`` on ``t = (r - b)/h``, ``h = b1 - b``, with
    ``T_r = h S_rr/mu``, ``T_p = h S_rp/mu`` (scaled traction amplitudes, E = 1).
    """

    def __init__(self, n, nu, b, b1, plane, lam, mu, res):
        self.n, self.nu, self.b, self.b1, self.plane = n, nu, b, b1, plane
        self.dps = 17
        self.lam, self.mu = mpmath.mpf(lam), mpmath.mpf(mu)
        self._lam, self._mu, self._h = lam, mu, b1 - b
        self.res = res

    def _state(self, r):
        r = float(r)
        return r, self.res.sol((r - self.b) / self._h)

    def U(self, r):
        return mpmath.mpf(float(self._state(r)[1][0]))

    def V(self, r):
        return mpmath.mpf(float(self._state(r)[1][1]))

    def dU(self, r):
        r, (U, V, Tr, _) = self._state(r)
        lam, mu, n = self._lam, self._mu, self.n
        return mpmath.mpf(float((mu * Tr / self._h - lam * (U + n * V) / r) / (lam + 2 * mu)))

    def dV(self, r):
        r, (U, V, _, Tp) = self._state(r)
        return mpmath.mpf(float(Tp / self._h + (V + self.n * U) / r))


def _vectorize(g):
    """Use ``g`` on float arrays directly if it supports them (NumPy code), else pointwise."""

    def f(r):
        try:
            out = np.asarray(g(r), dtype=float)
            if out.shape == r.shape:
                return out
        except (TypeError, ValueError):
            pass
        return np.array([float(g(x)) for x in r])

    return f


def solve_scipy(
    n,
    nu,
    b,
    b1,
    Ua,
    Va,
    Ub=0,
    Vb=0,
    plane="strain",
    tol=1e-12,
    forcing=None,
    nodes=50,
    max_nodes=10000,
    rescale=True,
    relax=True,
):
    """Same BVP via ``scipy.integrate.solve_bvp``, as a first-order system in mixed form.

    ``forcing`` as in :func:`solve_chebyshev`; callables that accept NumPy arrays are used
    vectorised (much faster than pointwise mpmath evaluation).  ``tol`` is relaxed 10x at a
    time (up to 1e-8) when solve_bvp hits its roundoff floor (``relax=True``); the value
    actually used is ``sol.res.tol_used``.  ``rescale`` does a preliminary 1e-6 solve to
    normalise the unknowns to O(1) before the final solve.

    Unknowns ``y = (U, V, T_r, T_p)`` (displacements and scaled tractions, see
    :class:`ScipySolution`) on ``t in [0, 1]``.  Eliminating ``U'`` through ``S_rr`` gives
    coefficients that stay bounded as ``lam -> oo`` (``lam/K <= 1``,
    ``4 (lam + mu)/K <= 4``), so the nearly incompressible limit is not ill-conditioned::

        dU/dt   = (mu T_r - q lam (U + n V)) / K
        dV/dt   = T_p + q (V + n U)
        dT_r/dt = -q (n T_p + (2 mu/K) T_r) + q^2 (4 (lam + mu)/K) (U + n V) - h^2 f_r/mu
        dT_p/dt = -q (2 T_p - n (lam/K) T_r) + n q^2 (4 (lam + mu)/K) (U + n V) - h^2 f_phi/mu

    with ``q = h/r``.  These follow from ``S_pp = (lam/K) S_rr + (4 mu (lam + mu)/K)(U + n V)/r``.
    """
    from scipy.integrate import solve_bvp

    n = int(n)
    b, b1 = float(b), float(b1)
    lam_mp, mu_mp = lame_moduli(nu, plane)
    lam, mu = float(lam_mp), float(mu_mp)
    K = lam + 2 * mu
    h = b1 - b
    Ua, Va, Ub, Vb = (float(v) for v in (Ua, Va, Ub, Vb))
    g = 4 * (lam + mu) / K
    if forcing is not None:
        fr, fp = (_vectorize(g) for g in forcing)

    def coeffs(t):
        q = h / (b + h * t)
        A = np.zeros((4, 4, t.size))
        A[0, 0] = -q * lam / K
        A[0, 1] = -q * n * lam / K
        A[0, 2] = mu / K
        A[1, 0] = q * n
        A[1, 1] = q
        A[1, 3] = 1.0
        A[2, 0] = q**2 * g
        A[2, 1] = q**2 * g * n
        A[2, 2] = -q * 2 * mu / K
        A[2, 3] = -q * n
        A[3, 0] = n * q**2 * g
        A[3, 1] = n * q**2 * g * n
        A[3, 2] = q * n * lam / K
        A[3, 3] = -2 * q
        return A

    def fun(t, y):
        dy = np.einsum("ijk,jk->ik", coeffs(t), y)
        if forcing is not None:
            r = b + h * t
            dy[2] -= h**2 * fr(r) / mu
            dy[3] -= h**2 * fp(r) / mu
        return dy

    def bc(ya, yb):
        return np.array([ya[0] - Ua, ya[1] - Va, yb[0] - Ub, yb[1] - Vb])

    def bc_jac(ya, yb):
        Ja = np.zeros((4, 4))
        Jb = np.zeros((4, 4))
        Ja[0, 0] = Ja[1, 1] = 1.0
        Jb[2, 0] = Jb[3, 1] = 1.0
        return Ja, Jb

    def run(scale, tol, t, y0):
        # solve for z = y / scale so that every component is O(1) (solve_bvp's tolerance
        # is relative to 1 + |z'|, i.e. effectively absolute for small components)
        S = scale[:, None]

        def zfun(t, z):
            return fun(t, z * S) / S

        def zjac(t, z):
            return coeffs(t) * (scale[None, :, None] / scale[:, None, None])

        def zbc(za, zb):
            return bc(za * scale, zb * scale)

        Ja, Jb = bc_jac(None, None)
        res = solve_bvp(
            zfun,
            zbc,
            t,
            y0 / S,
            fun_jac=zjac,
            bc_jac=lambda za, zb: (Ja * scale, Jb * scale),
            tol=tol,
            bc_tol=tol,
            max_nodes=max_nodes,
        )
        if not res.success:
            raise RuntimeError(f"solve_bvp failed (tol={tol:g}): {res.message}")
        return res, S

    t = np.linspace(0.0, 1.0, nodes)
    y0 = np.zeros((4, t.size))
    y0[0] = Ua + (Ub - Ua) * t
    y0[1] = Va + (Vb - Va) * t
    scale = np.ones(4)
    if rescale:
        res, S = run(scale, max(tol, 1e-6), t, y0)
        y = res.y * S
        scale = np.maximum(np.abs(y).max(axis=1), 1e-300)
        scale = np.where(scale > 0, scale, 1.0)
        t, y0 = res.x, y
    while True:
        try:
            res, S = run(scale, tol, t, y0)
            break
        except RuntimeError:
            # roundoff floor of the residual (~eps/h_mesh) reached: relax tol by 10x
            if not relax or tol >= 1e-8:
                raise
            tol *= 10
    res.tol_used = tol
    sol_z = res.sol
    res.sol = lambda tt: sol_z(tt) * (S if np.ndim(tt) else S[:, 0])
    res.y = res.y * S
    res.scale = scale
    return ScipySolution(n, mpmath.mpf(nu), b, b1, plane, lam, mu, res)


# --------------------------------------------------------------------------------------
# Reaction force (n = 1)
# --------------------------------------------------------------------------------------


def reaction_force(sol, E=1.0, r=None):
    """x-force per unit length exerted BY the annulus ON the inner body ``r < b`` (n = 1).

    The inner body's outward normal on ``r = b`` is ``e_r``; the traction the annulus
    applies to it is ``sigma . e_r = sigma_rr e_r + sigma_rphi e_phi``, whose x-component is
    ``sigma_rr cos(phi) - sigma_rphi sin(phi)``.  Hence::

        F_x = + int_0^{2 pi} (sigma_rr cos(phi) - sigma_rphi sin(phi)) b dphi
            = pi b E (S_rr(b) - S_rp(b))

    using ``int cos^2 = int sin^2 = pi``.  With the inner body displaced by ``+c`` in x
    (``U(b) = c, V(b) = -c``) and the outer rim clamped, this is negative (restoring):
    the ligament pushes the root back.  (The negated integral is the force on the annulus.)

    ``r`` (default ``b``) evaluates the same expression on another circle; without body
    force it is independent of ``r`` (equilibrium of the ring between ``b`` and ``r``).
    """
    if sol.n != 1:
        raise ValueError("reaction_force is defined for the n = 1 harmonic only")
    with mpmath.workdps(sol.dps):
        r = sol.b if r is None else _mpf(r)
        Srr, _, Srp, _ = sol.amplitudes(r)
        return mpmath.pi * r * _mpf(E) * (Srr - Srp)
